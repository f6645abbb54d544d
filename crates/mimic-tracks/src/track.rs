//! One parameter's track: evaluated, blended, clamped, sampled and thinned,
//! independently of every other track.
//!
//! The instants are visited interval by interval: each discrete breakpoint
//! is evaluated directly (value and left limit, by the [`Sweep`]), and the
//! frames and half periods strictly between two breakpoints through one
//! [`IntervalBlend`] made for that interval. The visited instants and the
//! values are those of [`crate::instants::sample_instants`] and the direct
//! blend, exactly.

use mimic_analysis::{AtomicAction, Name, ParameterInfo, ResolvedProgram, Time};

use crate::blend::{Sweep, is_linear_around};
use crate::clamp::Clamp;
use crate::instants::breaks_and_waves;
use crate::interval::IntervalBlend;
use crate::thin::{Sample, thin};
use crate::{ClampedRun, Options, TracksError};

/// What one track needs besides the program: its parameter, its actions and
/// what the profile says about it.
pub(crate) struct TrackPlan<'a> {
    /// The parameter.
    pub name: &'a Name,
    /// Indices into the program's actions, in program order.
    pub ids: Vec<usize>,
    /// Its rest value and range.
    pub info: ParameterInfo,
}

/// A finished track.
pub(crate) struct TrackOutput {
    /// The thinned time/value pairs.
    pub pairs: Vec<(Time, f64)>,
    /// The runs of clamped samples, in time order.
    pub clamped: Vec<ClampedRun>,
}

/// Compiles one track; `frames` are the program's frames.
pub(crate) fn compile_track(
    program: &ResolvedProgram,
    plan: &TrackPlan<'_>,
    frames: &[Time],
    options: &Options,
) -> Result<TrackOutput, TracksError> {
    let duration = program.duration;
    let all = &program.actions[..];
    let actions: Vec<&AtomicAction> = plan.ids.iter().map(|&i| &all[i]).collect();
    let (points, waves) = breaks_and_waves(&actions, duration);
    let info = plan.info;
    // Clamping bends a linear blend, so ranged parameters keep every
    // frame; so does a negative tolerance ("no thinning").
    let skippable = info.min.is_none() && info.max.is_none() && options.tolerance >= 0.0;
    let mut sweep = Sweep::new(all, &plan.ids, info.rest);
    let mut out = Samples {
        name: plan.name,
        duration,
        tolerance: options.tolerance,
        clamp: Clamp::new(plan.name, info.min, info.max),
        samples: Vec::with_capacity(frames.len() + points.len() + waves.len()),
        program,
        ids: &plan.ids,
    };
    let mut blend = IntervalBlend::new(info.rest);
    // The instants of one interval (frames and half periods merged) and
    // their values.
    let (mut merged, mut values) = (Vec::new(), Vec::new());
    let (mut f, mut w) = (0, 0);
    // The last frame of a skipped linear stretch, kept only if the
    // breakpoint that ends the stretch will not show its end.
    let mut stretch_end: Option<(Time, f64)> = None;
    for (i, &at) in points.iter().enumerate() {
        let (value, left) = sweep.at(at, true);
        if let Some((t, end)) = stretch_end.take()
            && hides_left_limit(value, left, options.tolerance)
            && at != duration
        {
            out.push_inner(t, end)?;
        }
        out.push_break(at, value, left)?;
        let Some(&next) = points.get(i + 1) else {
            break;
        };
        // The frames and half periods strictly inside `(at, next)`.
        while frames.get(f).is_some_and(|&t| t <= at) {
            f += 1;
        }
        while waves.get(w).is_some_and(|&t| t <= at) {
            w += 1;
        }
        let f_end = f + count_before(&frames[f..], next);
        let w_end = w + count_before(&waves[w..], next);
        let inner_frames = &frames[f..f_end];
        let inner_waves = &waves[w..w_end];
        (f, w) = (f_end, w_end);
        let first = match (inner_frames.first(), inner_waves.first()) {
            (Some(&a), Some(&b)) => a.min(b),
            (Some(&t), None) | (None, Some(&t)) => t,
            (None, None) => continue,
        };
        sweep.advance(first);
        let live = sweep.live();
        blend.start(all, live, first);
        // A blend of linear pieces is linear, so its frames would all be
        // thinned away: skipping them leaves the output within the
        // tolerance at every frame as long as thinning sees both ends of
        // the stretch. Wave corners are kept; so is the last frame when no
        // corner follows it and the breakpoint after it hides its left
        // limit (see `hides_left_limit`).
        if skippable && live.iter().all(|&i| is_linear_around(&all[i], first)) {
            for &t in inner_waves {
                let value = blend.at(all, live, t);
                out.push_inner(t, value)?;
            }
            stretch_end = match (inner_frames.last(), inner_waves.last()) {
                (Some(&t), wave) if wave.is_none_or(|&w| w < t) => {
                    Some((t, blend.at(all, live, t)))
                }
                _ => None,
            };
            continue;
        }
        let instants = if inner_waves.is_empty() {
            inner_frames
        } else {
            merge(inner_frames, inner_waves, &mut merged);
            &merged[..]
        };
        values.clear();
        blend.fill(all, live, instants, &mut values);
        out.push_run(instants, &values)?;
    }
    let mut clamped = Vec::new();
    out.clamp
        .finish(&mut clamped, || Sweep::new(all, &plan.ids, info.rest));
    Ok(TrackOutput {
        pairs: thin(&out.samples, options.tolerance),
        clamped,
    })
}

/// Whether a breakpoint with this value and left limit keeps only its
/// value: a jump no larger than the tolerance is one sample, so the end of
/// the stretch before it is not among the samples thinning checks.
pub(crate) fn hides_left_limit(value: f64, left: f64, tolerance: f64) -> bool {
    let jump = (value - left).abs();
    jump > 0.0 && jump <= tolerance.max(0.0)
}

/// The sorted `frames` and `waves` in one sorted list, each instant once.
fn merge(frames: &[Time], waves: &[Time], merged: &mut Vec<Time>) {
    merged.clear();
    let (mut fi, mut wi) = (0, 0);
    loop {
        let t = match (frames.get(fi), waves.get(wi)) {
            (Some(&a), Some(&b)) => {
                fi += usize::from(a <= b);
                wi += usize::from(b <= a);
                a.min(b)
            }
            (Some(&t), None) => {
                fi += 1;
                t
            }
            (None, Some(&t)) => {
                wi += 1;
                t
            }
            (None, None) => break,
        };
        merged.push(t);
    }
}

/// How many of the sorted `instants` come before `end`, found by galloping
/// from the front: the answer is usually near, and a binary search over the
/// whole list of frames would miss the cache at every step.
fn count_before(instants: &[Time], end: Time) -> usize {
    let mut reach = 1;
    while reach < instants.len() && instants[reach - 1] < end {
        reach *= 2;
    }
    let from = reach / 2;
    let to = reach.min(instants.len());
    from + instants[from..to].partition_point(|&t| t < end)
}

/// The samples of one track as they are produced: checked, clamped and
/// turned into output pairs.
struct Samples<'a> {
    name: &'a Name,
    duration: Time,
    tolerance: f64,
    clamp: Clamp<'a>,
    samples: Vec<Sample>,
    program: &'a ResolvedProgram,
    ids: &'a [usize],
}

impl Samples<'_> {
    /// Adds the instant `t` strictly between two breakpoints, where the
    /// left limit is the value: what [`Self::push_break`] does for it, inline.
    #[inline]
    fn push_inner(&mut self, t: Time, value: f64) -> Result<(), TracksError> {
        if !value.is_finite() {
            return Err(TracksError::NotFinite {
                parameter: self.name.clone(),
                time: t,
            });
        }
        let (program, ids) = (self.program, self.ids);
        let (value, _) = self
            .clamp
            .apply(t, value, value, || active_action(program, ids, t));
        self.samples.push(Sample {
            time: t,
            value: value + 0.0,
            fixed: false,
        });
        Ok(())
    }

    /// [`Self::push_inner`] for each of `times` with its value.
    fn push_run(&mut self, times: &[Time], values: &[f64]) -> Result<(), TracksError> {
        if !self.clamp.is_unranged() {
            for (&t, &value) in times.iter().zip(values) {
                self.push_inner(t, value)?;
            }
            return Ok(());
        }
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(TracksError::NotFinite {
                parameter: self.name.clone(),
                time: times.get(k).copied().unwrap_or(Time::ZERO),
            });
        }
        // One reservation and a loop without checks: the length is known.
        self.samples
            .extend(times.iter().zip(values).map(|(&time, &value)| Sample {
                time,
                value: value + 0.0,
                fixed: false,
            }));
        Ok(())
    }

    /// Adds the breakpoint `t` with its value and left limit: `[0, value]`
    /// first, `[T, left]` last, and both pairs of a jump in between.
    fn push_break(&mut self, t: Time, value: f64, left: f64) -> Result<(), TracksError> {
        if !(value.is_finite() && left.is_finite()) {
            return Err(TracksError::NotFinite {
                parameter: self.name.clone(),
                time: t,
            });
        }
        let (program, ids) = (self.program, self.ids);
        let (value, left) = self
            .clamp
            .apply(t, value, left, || active_action(program, ids, t));
        // `+ 0.0` writes negative zero as zero.
        let sample = |value: f64, fixed| Sample {
            time: t,
            value: value + 0.0,
            fixed,
        };
        if t == Time::ZERO {
            self.samples.push(sample(value, true));
        } else if t == self.duration {
            self.samples.push(sample(left, true));
        } else if (value - left).abs() > self.tolerance.max(0.0) {
            self.samples.push(sample(left, true));
            self.samples.push(sample(value, true));
        } else {
            self.samples.push(sample(value, false));
        }
        Ok(())
    }
}

/// The first action of `ids` active at `t`, for locating a warning.
fn active_action(program: &ResolvedProgram, ids: &[usize], t: Time) -> Option<usize> {
    ids.iter().copied().find(|&i| {
        program.actions[i]
            .active
            .is_some_and(|(act, end)| act <= t && t <= end)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn galloping_counts_like_a_binary_search() {
        let instants: Vec<Time> = (0..1000).map(|k| Time::from_nanos(3 * k)).collect();
        for len in [0, 1, 2, 3, 7, 64, 1000] {
            let slice = &instants[..len];
            for end in -2..3005 {
                let end = Time::from_nanos(end);
                assert_eq!(
                    count_before(slice, end),
                    slice.partition_point(|&t| t < end),
                    "{len} {end:?}"
                );
            }
        }
    }
}
