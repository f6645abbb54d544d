//! The sampling instants of one track (spec 8): every frame and every
//! breakpoint in `[0, T]`, sorted and distinct.
//!
//! [`Instants`] generates frames and oscillation half periods lazily, so that
//! a huge frequency or rate is counted, and refused, without being
//! materialised; [`sample_instants`] builds the list once the count is known
//! to be within the limit.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use mimic_analysis::time::NANOS_PER_SECOND;
use mimic_analysis::{AtomicAction, Curve, Ratio, Time};

/// A lazily generated progression `base + step(m)` for `m = first, first+1, ...`,
/// up to `last` inclusive.
#[derive(Clone, Debug)]
struct Progression {
    base: Time,
    ratio: Ratio,
    /// 1 for frames, 2 for half periods.
    divisor: i64,
    next: i64,
    last: Time,
}

impl Progression {
    fn instant(&self, m: i64) -> Option<Time> {
        self.ratio
            .nth_step(m, self.divisor)
            .and_then(|step| self.base.checked_add(step))
    }

    /// A progression of the instants in `[from, to]`.
    fn new(base: Time, ratio: Ratio, divisor: i64, from: Time, to: Time) -> Progression {
        let mut first = 0i64;
        if from > base {
            // Start a little before `from` and walk up to the first instant in range.
            let estimate = ratio.steps_within(from.saturating_sub(base), divisor) - 1.0;
            first = estimate.clamp(0.0, i64::MAX as f64 / 4.0) as i64;
        }
        let mut progression = Progression {
            base,
            ratio,
            divisor,
            next: first,
            last: to,
        };
        while let Some(t) = progression.instant(progression.next) {
            if t >= from {
                break;
            }
            progression.next += 1;
        }
        progression
    }

    /// An upper bound of the number of instants left, as `f64`.
    fn estimate(&self) -> f64 {
        match self.instant(self.next) {
            Some(t) if t <= self.last => {
                self.ratio
                    .steps_within(self.last.saturating_sub(t), self.divisor)
                    + 2.0
            }
            _ => 0.0,
        }
    }

    fn pop(&mut self) -> Option<Time> {
        let t = self.instant(self.next)?;
        if t > self.last {
            return None;
        }
        self.next = self.next.checked_add(1)?;
        Some(t)
    }
}

/// The sorted distinct sampling instants of one parameter's track.
#[derive(Clone, Debug)]
pub struct Instants {
    /// Discrete breakpoints, sorted and deduplicated.
    points: Vec<Time>,
    cursor: usize,
    /// Frames and half periods.
    progressions: Vec<Progression>,
    /// The next instant of every progression, smallest first.
    heap: BinaryHeap<Reverse<(Time, usize)>>,
    last: Option<Time>,
}

impl Instants {
    /// The instants of the track of the actions `actions` (all on one
    /// parameter) in a program of length `duration` sampled at `rate`.
    pub fn new<'a>(
        actions: impl IntoIterator<Item = &'a AtomicAction>,
        duration: Time,
        rate: Ratio,
    ) -> Instants {
        let (points, waves) = breaks_and_wave_progressions(actions, duration);
        let mut progressions = vec![Progression::new(Time::ZERO, rate, 1, Time::ZERO, duration)];
        progressions.extend(waves);
        let mut instants = Instants {
            points,
            cursor: 0,
            heap: BinaryHeap::with_capacity(progressions.len()),
            progressions,
            last: None,
        };
        for index in 0..instants.progressions.len() {
            instants.refill(index);
        }
        instants
    }

    fn refill(&mut self, index: usize) {
        if let Some(t) = self.progressions[index].pop() {
            self.heap.push(Reverse((t, index)));
        }
    }

    /// An upper bound of the number of instants, cheap to compute.
    pub fn estimate(&self) -> f64 {
        let pending: f64 = self.progressions.iter().map(Progression::estimate).sum();
        (self.points.len() - self.cursor) as f64 + self.heap.len() as f64 + pending
    }
}

impl Iterator for Instants {
    type Item = Time;

    fn next(&mut self) -> Option<Time> {
        loop {
            let from_points = self.points.get(self.cursor).copied();
            let from_heap = self.heap.peek().map(|Reverse((t, _))| *t);
            let t = match (from_points, from_heap) {
                (None, None) => return None,
                (Some(p), Some(h)) if h < p => self.pop_heap(),
                (Some(p), _) => {
                    self.cursor += 1;
                    p
                }
                (None, Some(_)) => self.pop_heap(),
            };
            if self.last != Some(t) {
                self.last = Some(t);
                return Some(t);
            }
        }
    }
}

impl Instants {
    fn pop_heap(&mut self) -> Time {
        match self.heap.pop() {
            Some(Reverse((t, index))) => {
                self.refill(index);
                t
            }
            None => Time::ZERO,
        }
    }
}

/// An upper bound of the number of sample instants of the track of
/// `actions`, computed without generating any: enough to know that most
/// outputs are within the sample limit.
pub fn upper_bound<'a>(
    actions: impl IntoIterator<Item = &'a AtomicAction>,
    duration: Time,
    rate: Ratio,
) -> f64 {
    let frames = rate.steps_within(duration, 1) + 2.0;
    let per_action: f64 = actions
        .into_iter()
        .map(|action| match &action.curve {
            Curve::Oscillation { frequency, .. } => {
                let span = action
                    .end
                    .min(duration)
                    .saturating_sub(action.start.max(Time::ZERO));
                4.0 + frequency.steps_within(span.max(Time::ZERO), 2) + 2.0
            }
            Curve::Keyframes { times, .. } => 4.0 + times.len() as f64,
            Curve::Fade { .. } => 6.0,
        })
        .sum();
    2.0 + frames + per_action
}

/// Every frame `round(k·10⁹/R)` in `[0, T]`, distinct (above 10⁹ frames
/// per second, several frames round to one nanosecond).
pub fn frames(duration: Time, rate: Ratio) -> Vec<Time> {
    let expected = rate.steps_within(duration.max(Time::ZERO), 1) + 2.0;
    let mut out = Vec::with_capacity(expected.clamp(0.0, 1e8) as usize);
    let push = |out: &mut Vec<Time>, t: Time| {
        if out.last() != Some(&t) {
            out.push(t);
        }
    };
    let mut k = 0;
    if let Some(mut steps) = FrameSteps::new(rate) {
        loop {
            match steps.next_frame() {
                Some(t) if t <= duration => push(&mut out, t),
                Some(_) => return out,
                None => break,
            }
            k += 1;
        }
    }
    while let Some(t) = rate.nth_step(k, 1)
        && t <= duration
    {
        push(&mut out, t);
        k += 1;
    }
    out
}

/// The frames `round(k·10⁹·den/num)`, `k = 0, 1, ...`, by exact integer
/// increments instead of a division each: the quotient and remainder of
/// `k·10⁹·den` by `num` grow by fixed amounts. The result is the exact
/// rounded quotient, as [`Ratio::nth_step`] computes it.
struct FrameSteps {
    num: i64,
    /// `⌊10⁹·den / num⌋` and the remainder.
    step_q: i64,
    step_r: i64,
    /// `k·10⁹·den` divided by `num`: quotient and remainder.
    q: i64,
    r: i64,
}

impl FrameSteps {
    fn new(rate: Ratio) -> Option<FrameSteps> {
        let Ratio::Exact { num, den } = rate else {
            return None;
        };
        let num = i64::try_from(num).ok()?;
        let step = i64::try_from(den).ok()?.checked_mul(NANOS_PER_SECOND)?;
        // `2·r` and `r + step_r` below stay far from overflow.
        if num > i64::MAX / 4 {
            return None;
        }
        Some(FrameSteps {
            num,
            step_q: step / num,
            step_r: step % num,
            q: 0,
            r: 0,
        })
    }

    /// The next frame, halves rounded away from zero; `None` once the
    /// quotient would overflow.
    fn next_frame(&mut self) -> Option<Time> {
        let rounded = if 2 * self.r >= self.num {
            self.q.checked_add(1)?
        } else {
            self.q
        };
        self.q = self.q.checked_add(self.step_q)?;
        self.r += self.step_r;
        if self.r >= self.num {
            self.r -= self.num;
            self.q = self.q.checked_add(1)?;
        }
        Some(Time::from_nanos(rounded))
    }
}

/// What a sampling instant is.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum InstantKind {
    /// Only a frame.
    Frame,
    /// An oscillation's half period (and maybe a frame): a corner of a
    /// triangle wave.
    Wave,
    /// A discrete breakpoint: a start, end, phase edge or keyframe time, the
    /// only instants where the left limit can differ from the value.
    Break,
}

/// The one set-up of the instants of a track, shared by the lazy
/// [`Instants`] and the listed [`breaks_and_waves`]: the discrete
/// breakpoints in `[0, T]` of `actions` (all on one parameter), sorted and
/// distinct, and the half periods of each oscillation within it, lazily.
fn breaks_and_wave_progressions<'a>(
    actions: impl IntoIterator<Item = &'a AtomicAction>,
    duration: Time,
) -> (Vec<Time>, Vec<Progression>) {
    let mut points = vec![Time::ZERO, duration];
    let mut waves = Vec::new();
    for action in actions {
        breakpoints(action, &mut points);
        if let Curve::Oscillation { frequency, .. } = &action.curve {
            let to = action.end.min(duration);
            if action.start < to {
                waves.push(Progression::new(
                    action.start,
                    *frequency,
                    2,
                    Time::ZERO,
                    to,
                ));
            }
        }
    }
    points.retain(|t| Time::ZERO <= *t && *t <= duration);
    points.sort_unstable();
    points.dedup();
    (points, waves)
}

/// The discrete breakpoints and the oscillation half periods in `[0, T]`
/// of the track of `actions` (all on one parameter), each list sorted and
/// distinct.
pub fn breaks_and_waves(actions: &[&AtomicAction], duration: Time) -> (Vec<Time>, Vec<Time>) {
    let (points, progressions) = breaks_and_wave_progressions(actions.iter().copied(), duration);
    let mut waves = Vec::new();
    for mut progression in progressions {
        while let Some(t) = progression.pop() {
            waves.push(t);
        }
    }
    waves.sort_unstable();
    waves.dedup();
    (points, waves)
}

/// The sorted distinct sampling instants of the track of `actions` (all on
/// one parameter), each with its kind: the definition that compilation
/// follows interval by interval.
pub fn sample_instants(
    actions: &[&AtomicAction],
    duration: Time,
    frames: &[Time],
) -> Vec<(Time, InstantKind)> {
    let (points, waves) = breaks_and_waves(actions, duration);
    let mut out = Vec::with_capacity(frames.len() + points.len() + waves.len());
    let (mut f, mut p, mut w) = (0, 0, 0);
    let far = Time::MAX;
    loop {
        let (tf, tp, tw) = (
            frames.get(f).copied().unwrap_or(far),
            points.get(p).copied().unwrap_or(far),
            waves.get(w).copied().unwrap_or(far),
        );
        let t = tf.min(tp).min(tw);
        if f >= frames.len() && p >= points.len() && w >= waves.len() {
            break;
        }
        let kind = if tp == t {
            InstantKind::Break
        } else if tw == t {
            InstantKind::Wave
        } else {
            InstantKind::Frame
        };
        f += usize::from(tf == t);
        p += usize::from(tp == t);
        w += usize::from(tw == t);
        out.push((t, kind));
    }
    out
}

/// Pushes the discrete breakpoints of one action: start, activation, end,
/// connect-hold end, phase edges and keyframe times.
fn breakpoints(action: &AtomicAction, out: &mut Vec<Time>) {
    let a = action.start;
    out.push(a);
    out.push(action.end);
    out.push(action.activation());
    if let Some((_, active_end)) = action.active {
        out.push(active_end);
    }
    match &action.curve {
        Curve::Fade { .. } => {
            let [p1, p2, _] = action.fade_edges().unwrap_or([a; 3]);
            out.push(p1);
            out.push(p2);
        }
        Curve::Keyframes { times, .. } => {
            out.extend(times.iter().map(|&k| a.saturating_add(k)));
        }
        Curve::Oscillation { .. } => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mimic_analysis::{Blend, Shape};

    fn oscillation(start: i64, end: i64, frequency: Ratio) -> AtomicAction {
        AtomicAction {
            parameter: "jaw".into(),
            entry: 0,
            start: Time::from_secs(start),
            end: Time::from_secs(end),
            shape: Shape::Sin,
            blend: Blend::Add,
            curve: Curve::Oscillation {
                min: 0.0,
                max: 1.0,
                frequency,
            },
            active: Some((Time::from_secs(start), Time::from_secs(end))),
        }
    }

    #[test]
    fn merges_frames_breakpoints_and_half_periods() {
        // Rate 1 Hz over 3 s; an oscillation of period 1.5 s from -1 s to 2 s.
        let osc = oscillation(-1, 2, Ratio::new(2, 3).unwrap());
        let instants: Vec<i64> =
            Instants::new([&osc], Time::from_secs(3), Ratio::new(1, 1).unwrap())
                .map(|t| t.nanos() / 250_000_000)
                .collect();
        // Half periods at -1, -0.25, 0.5, 1.25, 2.0 s.
        assert_eq!(instants, vec![0, 2, 4, 5, 8, 12]);
    }

    #[test]
    fn materialised_instants_match_the_lazy_ones() {
        let osc = oscillation(-1, 2, Ratio::new(2, 3).unwrap());
        let rate = Ratio::new(7, 2).unwrap();
        let duration = Time::from_secs(3);
        let lazy: Vec<Time> = Instants::new([&osc], duration, rate).collect();
        let listed = sample_instants(&[&osc], duration, &frames(duration, rate));
        assert_eq!(lazy, listed.iter().map(|(t, _)| *t).collect::<Vec<_>>());
        let breaks: Vec<Time> = listed
            .iter()
            .filter(|(_, k)| *k == InstantKind::Break)
            .map(|(t, _)| *t)
            .collect();
        assert_eq!(
            breaks,
            vec![Time::ZERO, Time::from_secs(2), Time::from_secs(3)]
        );
    }

    #[test]
    fn frames_are_the_exact_rounded_quotients() {
        let one_by_one = |duration: Time, rate: Ratio| -> Vec<Time> {
            (0..)
                .map_while(|k| rate.nth_step(k, 1).filter(|&t| t <= duration))
                .collect()
        };
        let cases = [
            (Ratio::new(60, 1).unwrap(), Time::from_secs(100)),
            (Ratio::new(2997, 100).unwrap(), Time::from_secs(100)),
            (Ratio::new(24000, 1001).unwrap(), Time::from_secs(100)),
            (Ratio::new(7, 3).unwrap(), Time::from_nanos(100_000_000_001)),
            (Ratio::new(1, 7).unwrap(), Time::from_secs(100)),
            (
                Ratio::new(1_000_000_007, 3).unwrap(),
                Time::from_nanos(20_000),
            ),
            // Beyond the incremental form: one division each.
            (
                Ratio::new((1 << 62) + 1, 1 << 62).unwrap(),
                Time::from_secs(100),
            ),
            (Ratio::Approx(59.94), Time::from_secs(10)),
        ];
        for (rate, duration) in cases {
            assert_eq!(
                frames(duration, rate),
                one_by_one(duration, rate),
                "{rate:?}"
            );
        }
        // Above 10⁹ frames per second, frames share nanoseconds: listed once.
        let fine = frames(
            Time::from_nanos(1000),
            Ratio::new(3_000_000_000, 1).unwrap(),
        );
        assert_eq!(fine, (0..=1000).map(Time::from_nanos).collect::<Vec<_>>());
        assert_eq!(
            frames(Time::ZERO, Ratio::new(60, 1).unwrap()),
            vec![Time::ZERO]
        );
    }

    #[test]
    fn the_upper_bound_bounds_the_count() {
        let osc = oscillation(-1, 2, Ratio::new(2, 3).unwrap());
        let rate = Ratio::new(7, 2).unwrap();
        let duration = Time::from_secs(3);
        let count = Instants::new([&osc], duration, rate).count() as f64;
        let bound = upper_bound([&osc], duration, rate);
        assert!(count <= bound && bound <= count + 12.0, "{count} {bound}");
    }

    #[test]
    fn huge_frequencies_are_estimated_not_generated() {
        let osc = oscillation(0, 10, Ratio::new(1_000_000_000_000, 1).unwrap());
        let instants = Instants::new([&osc], Time::from_secs(10), Ratio::new(60, 1).unwrap());
        assert!(instants.estimate() > 1e13);
    }
}
