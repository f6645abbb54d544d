//! Blending of the active actions of one parameter (spec 7), as a sweep over
//! the sampling instants in time order.

use mimic_analysis::{AtomicAction, Blend, Curve, Shape, Time};

use crate::curve::{Side, evaluate};

/// The blended value and left limit of one parameter, evaluated at
/// increasing instants.
pub struct Sweep<'a> {
    actions: &'a [AtomicAction],
    /// Indices (into `actions`) of the active actions, by activation.
    by_activation: Vec<usize>,
    next_to_activate: usize,
    /// Actions activated at or before the current instant and not yet ended.
    live: Vec<usize>,
    /// The earliest active end among `live`.
    next_expiry: Time,
    rest: f64,
}

impl<'a> Sweep<'a> {
    /// A sweep over `members` (indices into `actions`, all on one parameter
    /// with rest value `rest`).
    pub fn new(actions: &'a [AtomicAction], members: &[usize], rest: f64) -> Sweep<'a> {
        let mut by_activation: Vec<usize> = members
            .iter()
            .copied()
            .filter(|&i| actions[i].active.is_some())
            .collect();
        by_activation.sort_by_key(|&i| (actions[i].active.map(|(act, _)| act), i));
        Sweep {
            actions,
            by_activation,
            next_to_activate: 0,
            live: Vec::new(),
            next_expiry: Time::MAX,
            rest,
        }
    }

    /// The value at `t` and the left limit at `t`. Instants must not decrease
    /// from one call to the next. Unless `is_break`, no action starts, ends or
    /// changes phase at `t`, so the left limit is the value.
    pub fn at(&mut self, t: Time, is_break: bool) -> (f64, f64) {
        self.advance(t);
        let value = self.blend(t, Side::At);
        let left = if is_break {
            self.blend(t, Side::Before)
        } else {
            value
        };
        (value, left)
    }

    /// Whether every action active at `t` is linear around it (advancing the
    /// sweep to `t`), so that the blend is linear there too.
    pub fn is_linear_at(&mut self, t: Time) -> bool {
        self.advance(t);
        let actions = self.actions;
        self.live.iter().all(|&i| is_linear_around(&actions[i], t))
    }

    /// Moves the sweep to `t`: afterwards the live actions are those with
    /// activation `≤ t` and active end `≥ t`.
    pub(crate) fn advance(&mut self, t: Time) {
        while let Some(&i) = self.by_activation.get(self.next_to_activate) {
            match self.actions[i].active {
                Some((act, end)) if act <= t => {
                    self.live.push(i);
                    self.next_expiry = self.next_expiry.min(end);
                    self.next_to_activate += 1;
                }
                _ => break,
            }
        }
        if t > self.next_expiry {
            let actions = self.actions;
            let end_of = |i: usize| actions[i].active.map_or(Time::MIN, |(_, end)| end);
            self.live.retain(|&i| end_of(i) >= t);
            self.next_expiry = self
                .live
                .iter()
                .map(|&i| end_of(i))
                .min()
                .unwrap_or(Time::MAX);
        }
    }

    /// The value at `t` after the instant `lo` the sweep was last moved to,
    /// without moving it: right as long as no action starts or ends in
    /// `(lo, t]`, as between two consecutive sampling instants.
    pub(crate) fn value_after(&self, t: Time) -> f64 {
        self.blend(t, Side::At)
    }

    /// The live actions (indices into the program's actions), by
    /// activation then program order.
    pub(crate) fn live(&self) -> &[usize] {
        &self.live
    }

    fn blend(&self, t: Time, side: Side) -> f64 {
        let actions = self.actions;
        let in_set = |i: &usize| match actions[*i].active {
            Some((act, end)) => match side {
                Side::At => act <= t && t < end,
                Side::Before => act < t && t <= end,
            },
            None => false,
        };
        // The overwriting action with the latest activation, ties to the
        // later one in program order (`live` is ordered by both).
        let overwrite = self
            .live
            .iter()
            .filter(|i| in_set(i) && actions[**i].blend == Blend::Overwrite)
            .max_by_key(|&&i| (actions[i].activation(), i));
        if let Some(&i) = overwrite {
            return evaluate(&actions[i], t, side);
        }
        let mut count = 0usize;
        let mut sum = 0.0;
        let mut offsets = 0.0;
        let mut average = false;
        for i in self.live.iter().filter(|i| in_set(i)) {
            let action = &actions[*i];
            let c = evaluate(action, t, side);
            count += 1;
            sum += c;
            offsets += c - self.rest;
            average |= action.blend == Blend::Average;
        }
        if count == 0 {
            self.rest
        } else if average {
            sum / count as f64
        } else {
            self.rest + offsets
        }
    }
}

/// Whether `action` is linear around `t` (not a breakpoint of it): a linear
/// shape, or a fade holding a level.
pub(crate) fn is_linear_around(action: &AtomicAction, t: Time) -> bool {
    if action.shape == Shape::Linear {
        return true;
    }
    match &action.curve {
        Curve::Fade { fade_in, hold, .. } => {
            let hold_start = action.start.saturating_add(*fade_in);
            let hold_end = hold_start.saturating_add(*hold);
            (hold_start < t && t < hold_end) || t > action.end
        }
        _ => false,
    }
}
