//! Clamping of a track to its profile range, with the runs of clamped
//! samples that become warnings.
//!
//! The samples say which values were clamped; the warning says when the
//! blended curve itself leaves and re-enters the range. Those instants lie
//! between a sample inside the range and the next one outside (or the
//! reverse), where no action starts or ends, so they are found by
//! bisection on the continuous curve, to the nanosecond.

use mimic_analysis::{Name, Time};

use crate::ClampedRun;
use crate::blend::Sweep;

/// A run being collected, with what its ends need for the bisection.
struct Open {
    run: ClampedRun,
    /// The last sample inside the range before the run.
    before: Option<Time>,
    /// Whether the run's first sample jumps out of the range (its left
    /// limit is inside): the curve leaves the range exactly there.
    jumps_out: bool,
    /// Whether the value (not only the left limit) at the run's last sample
    /// is outside the range.
    ends_outside: bool,
}

/// Clamping of one track to its profile range, collecting clamped runs.
pub(crate) struct Clamp<'a> {
    parameter: &'a Name,
    min: Option<f64>,
    max: Option<f64>,
    run: Option<Open>,
    /// The last sample inside the range.
    last_inside: Option<Time>,
    /// Closed runs, with the first sample inside the range after each.
    done: Vec<(Open, Time)>,
}

impl<'a> Clamp<'a> {
    pub(crate) fn new(parameter: &'a Name, min: Option<f64>, max: Option<f64>) -> Clamp<'a> {
        Clamp {
            parameter,
            min,
            max,
            run: None,
            last_inside: None,
            done: Vec::new(),
        }
    }

    /// Whether the parameter has no range: [`Clamp::apply`] changes nothing.
    pub(crate) fn is_unranged(&self) -> bool {
        self.min.is_none() && self.max.is_none()
    }

    /// How far `v` lies outside the range, and the bound it is clamped to.
    fn excess(&self, v: f64) -> Option<(f64, f64)> {
        excess(self.min, self.max, v)
    }

    /// Clamps the value and left limit at `t`, extending or closing the
    /// current run; `locate` names an action active at `t`.
    #[inline]
    pub(crate) fn apply(
        &mut self,
        t: Time,
        value: f64,
        left: f64,
        locate: impl FnOnce() -> Option<usize>,
    ) -> (f64, f64) {
        if self.min.is_none() && self.max.is_none() {
            return (value, left);
        }
        self.apply_to_range((t, value, left), locate)
    }

    /// [`Clamp::apply`] for a parameter with a range: `sample` is the
    /// instant, the value and the left limit.
    fn apply_to_range(
        &mut self,
        (t, value, left): (Time, f64, f64),
        locate: impl FnOnce() -> Option<usize>,
    ) -> (f64, f64) {
        let (value_excess, left_excess) = (self.excess(value), self.excess(left));
        let value_outside = value_excess.is_some();
        let left_inside = left_excess.is_none();
        let worst = [(value_excess, value), (left_excess, left)]
            .into_iter()
            .filter_map(|(excess, v)| excess.map(|(e, b)| (e, b, v)))
            .max_by(|x, y| x.0.total_cmp(&y.0));
        match worst {
            Some((excess, bound, v)) => match &mut self.run {
                Some(open) => {
                    let run = &mut open.run;
                    run.to = t;
                    open.ends_outside = value_outside;
                    if excess > (run.extreme - run.bound).abs() {
                        run.extreme = v;
                        run.bound = bound;
                        run.action = locate().or(run.action);
                    }
                }
                None => {
                    self.run = Some(Open {
                        run: ClampedRun {
                            parameter: self.parameter.clone(),
                            from: t,
                            to: t,
                            extreme: v,
                            bound,
                            action: locate(),
                        },
                        before: self.last_inside,
                        jumps_out: left_inside,
                        ends_outside: value_outside,
                    })
                }
            },
            None => {
                self.done.extend(self.run.take().map(|open| (open, t)));
                self.last_inside = Some(t);
            }
        }
        let clamp = |v: f64| {
            let v = self.min.map_or(v, |min| v.max(min));
            self.max.map_or(v, |max| v.min(max))
        };
        (clamp(value), clamp(left))
    }

    /// Closes the last run and appends every run to `out`, its ends moved
    /// from the samples to where the curve crosses the range's bounds;
    /// `sweep` gives a fresh sweep of the track, made only if a run needs
    /// it.
    pub(crate) fn finish<'s>(
        mut self,
        out: &mut Vec<ClampedRun>,
        sweep: impl FnOnce() -> Sweep<'s>,
    ) {
        let last = self.run.take();
        if self.done.is_empty() && last.is_none() {
            return;
        }
        let mut sweep = sweep();
        let (min, max) = (self.min, self.max);
        let outside = |sweep: &Sweep<'_>, t: i64| {
            excess(min, max, sweep.value_after(Time::from_nanos(t))).is_some()
        };
        let closed = self
            .done
            .into_iter()
            .map(|(open, after)| (open, Some(after)));
        for (open, after) in closed.chain(last.map(|open| (open, None))) {
            let mut run = open.run;
            if let Some(before) = open.before
                && !open.jumps_out
            {
                // Inside at `before`, outside at (or just before) `from`.
                sweep.advance(before);
                let beyond = crossing(before.nanos(), run.from.nanos(), |t| outside(&sweep, t));
                run.from = Time::from_nanos(beyond);
            }
            if let Some(after) = after
                && open.ends_outside
            {
                // Outside at `to`, inside at (and just before) `after`.
                sweep.advance(run.to);
                let beyond = crossing(after.nanos(), run.to.nanos(), |t| outside(&sweep, t));
                run.to = Time::from_nanos(beyond);
            }
            out.push(run);
        }
    }
}

/// The instant, to the nanosecond, where `outside` starts to hold, between
/// `inside` (where it does not) and `beyond` (where it does), in either
/// order: bisection, always halving at the lower instant plus half the gap.
fn crossing(mut inside: i64, mut beyond: i64, outside: impl Fn(i64) -> bool) -> i64 {
    while inside.abs_diff(beyond) > 1 {
        let (low, high) = (inside.min(beyond), inside.max(beyond));
        let mid = low + (high - low) / 2;
        if outside(mid) {
            beyond = mid;
        } else {
            inside = mid;
        }
    }
    beyond
}

/// How far `v` lies outside `[min, max]`, and the bound it is clamped to.
fn excess(min: Option<f64>, max: Option<f64>, v: f64) -> Option<(f64, f64)> {
    match (min, max) {
        (Some(min), _) if v < min => Some((min - v, min)),
        (_, Some(max)) if v > max => Some((v - max, max)),
        _ => None,
    }
}
