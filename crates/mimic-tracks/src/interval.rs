//! The blend of one parameter between two breakpoints, with each active
//! action's current piece worked out once.
//!
//! Between consecutive breakpoints no action starts, ends or changes phase,
//! so the set of blended actions and the piece of each curve stay the same.
//! [`IntervalBlend`] caches them and evaluates the blend at increasing
//! instants with exactly the floating-point operations of
//! [`crate::curve::evaluate`] and the direct blend: the values are
//! identical to the bit. The exact oscillation phase is kept as an integer
//! remainder that grows with the instant instead of being recomputed with a
//! division.

use mimic_analysis::{AtomicAction, Blend, Curve, Ratio, Shape, Time};

use crate::curve::{Side, evaluate};
use crate::runs::{RampRun, WaveRun};
use crate::shapes::with_shape;

/// One action's contribution on the interval.
#[derive(Clone, Debug)]
enum Term<'a> {
    /// A constant level.
    Level(f64),
    /// `x + dy·f(u)` with `u = ((t ⊖ origin) − t0) / span` clamped to
    /// `[0, 1]` (`⊖` saturating, as keyframe times are relative).
    Ramp {
        shape: Shape,
        x: f64,
        dy: f64,
        origin: Time,
        t0: i64,
        span: f64,
    },
    /// An oscillation with an exact phase counter.
    Wave {
        shape: Shape,
        min: f64,
        range: f64,
        start: Time,
        phase: Phase,
    },
    /// Anything else, evaluated directly.
    Direct(&'a AtomicAction),
}

impl Term<'_> {
    /// The term of `action` for side `At` at `t`, and the first instant
    /// after `t` at which it may change.
    fn of(action: &AtomicAction, t: Time) -> (Term<'_>, Time) {
        match &action.curve {
            Curve::Fade {
                from, value, to, ..
            } => {
                let a = action.start;
                let [p1, p2, p3] = action.fade_edges().unwrap_or([a; 3]);
                let ramp = |x: f64, y: f64, t0: Time, t1: Time| Term::Ramp {
                    shape: action.shape,
                    x,
                    dy: y - x,
                    origin: Time::ZERO,
                    t0: t0.nanos(),
                    span: (t1.nanos() - t0.nanos()) as f64,
                };
                // Every test below compares `t` with these four instants,
                // so the piece holds until the next of them.
                let next = [a, p1, p2, p3].into_iter().filter(|&b| b > t).min();
                let term = if a <= t && t < p1 {
                    ramp(*from, *value, a, p1)
                } else if p1 <= t && t < p2 {
                    Term::Level(*value)
                } else if p2 <= t && t < p3 {
                    ramp(*value, *to, p2, p3)
                } else {
                    Term::Level(*to)
                };
                (term, next.unwrap_or(Time::MAX))
            }
            Curve::Oscillation {
                min,
                max,
                frequency,
            } => (
                Term::Wave {
                    shape: action.shape,
                    min: *min,
                    range: max - min,
                    start: action.start,
                    phase: Phase::new(*frequency),
                },
                Time::MAX,
            ),
            Curve::Keyframes { times, values } => keyframe_term(action, times, values, t),
        }
    }

    fn at(&mut self, t: Time) -> f64 {
        match self {
            Term::Level(v) => *v,
            Term::Ramp {
                shape,
                x,
                dy,
                origin,
                t0,
                span,
            } => {
                let rel = t.saturating_sub(*origin).nanos();
                let u = ((rel - *t0) as f64 / *span).clamp(0.0, 1.0);
                *x + *dy * shape.apply(u)
            }
            Term::Wave {
                shape,
                min,
                range,
                start,
                phase,
            } => {
                let p = phase.at(t.saturating_sub(*start));
                let w = if p <= 0.5 {
                    shape.apply(2.0 * p)
                } else {
                    shape.apply(2.0 - 2.0 * p)
                };
                *min + *range * w
            }
            Term::Direct(action) => evaluate(action, t, Side::At),
        }
    }
}

impl Term<'_> {
    /// `put(out[k], self.at(times[k]))` for every `k`, with the kind of term
    /// and its shape chosen once for the run.
    fn fill(&mut self, times: &[Time], out: &mut [f64], put: impl Fn(&mut f64, f64)) {
        match self {
            Term::Level(v) => {
                for o in out.iter_mut() {
                    put(o, *v);
                }
            }
            &mut Term::Ramp {
                shape,
                x,
                dy,
                origin,
                t0,
                span,
            } => with_shape(
                shape,
                RampRun {
                    x,
                    dy,
                    origin,
                    t0,
                    span,
                    times,
                    out,
                    put,
                },
            ),
            Term::Wave {
                shape,
                min,
                range,
                start,
                phase,
            } => with_shape(
                *shape,
                WaveRun {
                    min: *min,
                    range: *range,
                    start: *start,
                    phase,
                    times,
                    out,
                    put,
                },
            ),
            Term::Direct(action) => {
                for (o, &t) in out.iter_mut().zip(times) {
                    put(o, evaluate(action, t, Side::At));
                }
            }
        }
    }
}

/// The keyframe segment of `action` at `t` (side `At`), as
/// `curve::evaluate` finds it, and the instant at which the next key
/// takes over.
fn keyframe_term<'a>(
    action: &'a AtomicAction,
    times: &[Time],
    values: &[f64],
    t: Time,
) -> (Term<'a>, Time) {
    let a = action.start;
    let rel = t.saturating_sub(a);
    let after = times.partition_point(|&k| k <= rel);
    // The term holds while `t ⊖ a` stays below the next key; when that
    // instant cannot be told exactly, evaluate directly.
    let Some(next) = times
        .get(after)
        .map_or(Some(Time::MAX), |&k| a.checked_add(k))
    else {
        return (Term::Direct(action), Time::MAX);
    };
    if t.checked_sub(a).is_none() {
        return (Term::Direct(action), Time::MAX);
    }
    let Some(j) = after.checked_sub(1) else {
        return (Term::Level(values.first().copied().unwrap_or(0.0)), next);
    };
    let term = match (times.get(j + 1), values.get(j), values.get(j + 1)) {
        (Some(&t1), Some(&v0), Some(&v1)) if times[j] < t1 => Term::Ramp {
            shape: action.shape,
            x: v0,
            dy: v1 - v0,
            origin: a,
            t0: times[j].nanos(),
            span: (t1.nanos() - times[j].nanos()) as f64,
        },
        _ => Term::Level(values.get(j).copied().unwrap_or(0.0)),
    };
    (term, next)
}

/// The phase of a wave, `frac(f·τ)`, as the exact remainder
/// `τ·num mod den·10⁹` carried from one instant to the next: a later `τ`
/// adds `Δτ·num`, which usually needs one comparison instead of a
/// division. The result equals [`Ratio::phase`] to the bit.
#[derive(Clone, Debug)]
pub(crate) struct Phase {
    frequency: Ratio,
    /// `num` and `den·10⁹` when both fit comfortably in 64 bits.
    exact: Option<(i64, i64)>,
    /// The last `τ` and its remainder.
    last: Option<(i64, i64)>,
}

impl Phase {
    /// The phase `frac(f·Δτ)` that `Δτ` nanoseconds add, from the exact
    /// remainder (a division), when the phase is exact.
    pub(crate) fn step(&self, dtau: i64) -> Option<f64> {
        let (num, divisor) = self.exact?;
        let rem = dtau.checked_mul(num)?.rem_euclid(divisor);
        Some(rem as f64 / divisor as f64)
    }

    /// Whether the phase is carried exactly (and [`Phase::step`] answers).
    pub(crate) fn is_exact(&self) -> bool {
        self.exact.is_some()
    }

    /// The phase of a wave of `frequency`.
    pub(crate) fn new(frequency: Ratio) -> Phase {
        let exact = match frequency {
            Ratio::Exact { num, den } => i64::try_from(num)
                .ok()
                .zip(i64::try_from(den).ok())
                .and_then(|(num, den)| Some((num, den.checked_mul(1_000_000_000)?)))
                .filter(|&(_, divisor)| divisor < i64::MAX / 2),
            Ratio::Approx(_) => None,
        };
        Phase {
            frequency,
            exact,
            last: None,
        }
    }

    /// The phase at `tau`.
    #[inline]
    pub(crate) fn at(&mut self, tau: Time) -> f64 {
        let Some((num, divisor)) = self.exact else {
            return self.frequency.phase(tau);
        };
        let tau = tau.nanos();
        let carried = self.last.and_then(|(last, rem)| {
            let step = tau.checked_sub(last)?.checked_mul(num)?;
            (0..divisor).contains(&step).then(|| {
                let rem = rem + step;
                if rem >= divisor { rem - divisor } else { rem }
            })
        });
        let rem = match carried {
            Some(rem) => rem,
            None => match tau.checked_mul(num) {
                Some(scaled) => scaled.rem_euclid(divisor),
                None => {
                    self.last = None;
                    return self.frequency.phase(Time::from_nanos(tau));
                }
            },
        };
        self.last = Some((tau, rem));
        rem as f64 / divisor as f64
    }
}

/// How the terms combine.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Mode {
    /// One overwriting action: its value.
    Overwrite,
    /// The mean of the values.
    Average,
    /// Rest plus the sum of offsets from rest.
    Add,
}

/// The blend of one parameter on an interval without breakpoints.
#[derive(Clone, Debug)]
pub struct IntervalBlend<'a> {
    terms: Vec<Term<'a>>,
    mode: Mode,
    rest: f64,
    /// The terms are valid for instants before this one.
    valid_until: Time,
}

impl<'a> IntervalBlend<'a> {
    /// A blend for a parameter with rest value `rest`, to be
    /// [started](Self::start) on each interval.
    pub fn new(rest: f64) -> Self {
        IntervalBlend {
            terms: Vec::new(),
            mode: Mode::Add,
            rest,
            valid_until: Time::MIN,
        }
    }

    /// Makes the blend the one at and after `t` of the actions `live`
    /// (indices into `actions`, ordered by activation then program order,
    /// as the sweep keeps them) on the interval around `t`.
    pub fn start(&mut self, actions: &'a [AtomicAction], live: &[usize], t: Time) {
        self.rebuild(actions, live, t);
    }

    /// Works out the terms at `t`, choosing the actions as the direct blend
    /// does for side `At`.
    fn rebuild(&mut self, actions: &'a [AtomicAction], live: &[usize], t: Time) {
        self.terms.clear();
        let in_set = |i: &usize| {
            actions[*i]
                .active
                .is_some_and(|(act, end)| act <= t && t < end)
        };
        let overwrite = live
            .iter()
            .filter(|i| in_set(i) && actions[**i].blend == Blend::Overwrite)
            .max_by_key(|&&i| (actions[i].activation(), i));
        let mut terms = std::mem::take(&mut self.terms);
        let mut valid_until = Time::MAX;
        let mut push = |action: &'a AtomicAction| {
            let (term, until) = Term::of(action, t);
            valid_until = valid_until.min(until);
            terms.push(term);
        };
        if let Some(&i) = overwrite {
            self.mode = Mode::Overwrite;
            push(&actions[i]);
        } else {
            let mut average = false;
            for &i in live.iter().filter(|i| in_set(i)) {
                average |= actions[i].blend == Blend::Average;
                push(&actions[i]);
            }
            self.mode = if average { Mode::Average } else { Mode::Add };
        }
        self.terms = terms;
        self.valid_until = valid_until;
    }

    /// The blended value at `t`: instants must increase, and stay inside
    /// the interval the blend was made for.
    pub fn at(&mut self, actions: &'a [AtomicAction], live: &[usize], t: Time) -> f64 {
        if t >= self.valid_until {
            self.rebuild(actions, live, t);
        }
        match self.mode {
            Mode::Overwrite => self.terms[0].at(t),
            _ if self.terms.is_empty() => self.rest,
            Mode::Average => {
                let mut sum = 0.0;
                for term in &mut self.terms {
                    sum += term.at(t);
                }
                sum / self.terms.len() as f64
            }
            Mode::Add => {
                let mut offsets = 0.0;
                for term in &mut self.terms {
                    offsets += term.at(t) - self.rest;
                }
                self.rest + offsets
            }
        }
    }
}

impl<'a> IntervalBlend<'a> {
    /// Appends to `values` the blended value at each of `times` (increasing,
    /// inside the interval the blend was made for): [`Self::at`] for each,
    /// with the same operations in the same order, term by term over runs
    /// of instants.
    pub fn fill(
        &mut self,
        actions: &'a [AtomicAction],
        live: &[usize],
        mut times: &[Time],
        values: &mut Vec<f64>,
    ) {
        while let Some(&first) = times.first() {
            if first >= self.valid_until {
                self.rebuild(actions, live, first);
            }
            let n = times.partition_point(|&t| t < self.valid_until).max(1);
            let (run, later) = times.split_at(n);
            times = later;
            let from = values.len();
            let rest = self.rest;
            if self.terms.is_empty() {
                values.resize(from + n, rest);
                continue;
            }
            values.resize(from + n, 0.0);
            let out = &mut values[from..];
            match self.mode {
                Mode::Overwrite => self.terms[0].fill(run, out, |o, v| *o = v),
                Mode::Average => {
                    for term in &mut self.terms {
                        term.fill(run, out, |o, v| *o += v);
                    }
                    let count = self.terms.len() as f64;
                    for o in out.iter_mut() {
                        *o /= count;
                    }
                }
                Mode::Add => {
                    for term in &mut self.terms {
                        term.fill(run, out, |o, v| *o += v - rest);
                    }
                    for o in out.iter_mut() {
                        *o += rest;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_carried_phase_equals_the_direct_phase_to_the_bit() {
        let frequencies = [
            Ratio::new(10, 7).unwrap(),
            Ratio::new(1, 3).unwrap(),
            Ratio::new(2997, 100).unwrap(),
            Ratio::new(1_000_000_000_000, 1).unwrap(),
            Ratio::new(3, 1_000_000_000_000).unwrap(),
            Ratio::Exact {
                num: 4 * 10i128.pow(20),
                den: 10i128.pow(21),
            },
            Ratio::Approx(1.7),
        ];
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut random = |n: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % n
        };
        for frequency in frequencies {
            let mut phase = Phase::new(frequency);
            let mut tau = 0i64;
            for _ in 0..20_000 {
                // Mostly frame steps, sometimes a jump or a repeat.
                tau += match random(10) {
                    0 => random(1 << 40) as i64,
                    1 => 0,
                    _ => 16_666_666 + random(2) as i64,
                };
                let t = Time::from_nanos(tau);
                assert_eq!(
                    phase.at(t).to_bits(),
                    frequency.phase(t).to_bits(),
                    "{frequency:?} at {tau}"
                );
            }
        }
    }
}
