//! Connect resolution and active intervals (spec 6.2, 6.4).
//!
//! A fade with `connect` fades out to the start level of its *next action*:
//! the other atomic action on the same parameter, of non-zero duration, with
//! the earliest activation at or after the end of its hold (ties: first in
//! the expanded program). The next action becomes a connect target (its
//! fade-in is flat at its value), and the connecting fade holds the level
//! until the next action activates.

use crate::diagnostic::{Code, NodeDiagnostic};
use crate::resolved::{Curve, Name, ResolvedProgram};
use crate::time::Time;

/// Fills in start and end levels, connect targets and active intervals;
/// warns about connects without a next action. `groups` are the actions
/// of each parameter ([`ResolvedProgram::actions_by_parameter`]).
pub fn resolve_levels(
    program: &mut ResolvedProgram,
    groups: &[(Name, Vec<usize>)],
    rest_of: &dyn Fn(&str) -> f64,
) -> Vec<NodeDiagnostic> {
    let count = program.actions.len();
    let mut group_of = vec![0usize; count];
    for (group, (_, ids)) in groups.iter().enumerate() {
        for &i in ids {
            group_of[i] = group;
        }
    }
    let rests: Vec<f64> = groups.iter().map(|(name, _)| rest_of(name)).collect();
    // The next action of each connecting fade, with its start level and
    // activation (read before any level changes), and whether an action
    // is one; empty when no fade connects.
    let mut nexts: Vec<Option<(usize, f64, Time)>> = Vec::new();
    let mut targets: Vec<bool> = Vec::new();
    let mut without_next = Vec::new();
    for (_, ids) in groups {
        let actions = &program.actions;
        let mut connecting = ids
            .iter()
            .copied()
            .filter(|&i| connects(&actions[i]))
            .peekable();
        if connecting.peek().is_none() {
            continue;
        }
        if nexts.is_empty() {
            nexts = vec![None; count];
            targets = vec![false; count];
        }
        // The candidates: the group's actions of non-zero duration by
        // activation (stable, so ties stay in index order).
        let mut candidates: Vec<(Time, usize)> = ids
            .iter()
            .filter(|&&i| actions[i].duration() > Time::ZERO)
            .map(|&i| (actions[i].activation(), i))
            .collect();
        candidates.sort_by_key(|&(activation, _)| activation);
        for i in connecting {
            let Curve::Fade { fade_in, hold, .. } = &actions[i].curve else {
                continue;
            };
            let after = actions[i]
                .start
                .saturating_add(*fade_in)
                .saturating_add(*hold);
            let first = candidates.partition_point(|&(activation, _)| activation < after);
            match candidates[first..]
                .iter()
                .map(|&(_, c)| c)
                .find(|&c| c != i)
            {
                Some(next) => {
                    let level = actions[next].start_level();
                    nexts[i] = Some((next, level, actions[next].activation()));
                    targets[next] = true;
                }
                None => without_next.push(i),
            }
        }
    }
    without_next.sort_unstable();
    let diagnostics = without_next
        .into_iter()
        .map(|i| {
            let action = &program.actions[i];
            NodeDiagnostic::new(
                Code::ConnectWithoutNext,
                program.timeline[action.entry].source,
                format!(
                    "`connect` finds no later action on `{}`, so this fade returns to rest",
                    action.parameter
                ),
            )
            .with_help("remove `connect`, or add an action on the same parameter after it")
        })
        .collect();
    for (i, action) in program.actions.iter_mut().enumerate() {
        let rest = rests[group_of[i]];
        let next_of = nexts.get(i).copied().flatten();
        let duration = action.duration();
        let start = action.start;
        action.active = match &mut action.curve {
            Curve::Fade {
                from,
                value,
                to,
                next,
                ..
            } => {
                *from = if targets.get(i).copied().unwrap_or(false) {
                    *value
                } else {
                    rest
                };
                *next = next_of.map(|(n, _, _)| n);
                *to = next_of.map_or(rest, |(_, level, _)| level);
                let end = start.saturating_add(duration);
                let active_end = next_of.map_or(end, |(_, _, activation)| end.max(activation));
                (duration > Time::ZERO).then_some((start, active_end))
            }
            Curve::Oscillation { .. } => {
                (duration > Time::ZERO).then_some((start, start.saturating_add(duration)))
            }
            Curve::Keyframes { times, .. } => {
                let first = start.saturating_add(times.first().copied().unwrap_or_default());
                let last = start.saturating_add(times.last().copied().unwrap_or_default());
                (first < last).then_some((first, last))
            }
        };
    }
    diagnostics
}

/// Whether an action is a fade that connects.
fn connects(action: &crate::resolved::AtomicAction) -> bool {
    matches!(action.curve, Curve::Fade { connect: true, .. })
}
