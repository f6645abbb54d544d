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
    let mut diagnostics = Vec::new();
    let activations: Vec<Time> = program.actions.iter().map(|a| a.activation()).collect();
    // Each action's group; the candidates of each group: its actions of
    // non-zero duration by activation (stable, so ties stay in index order).
    let mut group_of = vec![0usize; program.actions.len()];
    let mut candidates: Vec<Vec<usize>> = Vec::with_capacity(groups.len());
    for (group, (_, ids)) in groups.iter().enumerate() {
        let mut group_candidates = Vec::with_capacity(ids.len());
        for &i in ids {
            group_of[i] = group;
            if program.actions[i].duration() > Time::ZERO {
                group_candidates.push(i);
            }
        }
        group_candidates.sort_by_key(|&i| activations[i]);
        candidates.push(group_candidates);
    }
    let rests: Vec<f64> = groups.iter().map(|(name, _)| rest_of(name)).collect();
    let mut targets = vec![false; program.actions.len()];
    let mut nexts: Vec<Option<usize>> = vec![None; program.actions.len()];
    for (i, action) in program.actions.iter().enumerate() {
        let Curve::Fade {
            connect: true,
            fade_in,
            hold,
            ..
        } = &action.curve
        else {
            continue;
        };
        let after = action.start.saturating_add(*fade_in).saturating_add(*hold);
        let candidates = candidates[group_of[i]].as_slice();
        let first = candidates.partition_point(|&c| activations[c] < after);
        let next = candidates[first..].iter().copied().find(|&c| c != i);
        match next {
            Some(next) => {
                nexts[i] = Some(next);
                targets[next] = true;
            }
            None => {
                let entry = &program.timeline[action.entry];
                diagnostics.push(
                    NodeDiagnostic::new(
                        Code::ConnectWithoutNext,
                        entry.source,
                        format!(
                            "`connect` finds no later action on `{}`, so this fade returns to rest",
                            action.parameter
                        ),
                    )
                    .with_help("remove `connect`, or add an action on the same parameter after it"),
                );
            }
        }
    }
    let start_levels: Vec<f64> = program.actions.iter().map(|a| a.start_level()).collect();
    for (i, action) in program.actions.iter_mut().enumerate() {
        let rest = rests[group_of[i]];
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
                *from = if targets[i] { *value } else { rest };
                *next = nexts[i];
                *to = nexts[i].map_or(rest, |n| start_levels[n]);
                let end = start.saturating_add(duration);
                let active_end = nexts[i].map_or(end, |n| end.max(activations[n]));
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
