//! Connect resolution and active intervals (spec 6.2, 6.4).
//!
//! A fade with `connect` fades out to the start level of its *next action*:
//! the other atomic action on the same parameter, of non-zero duration, with
//! the earliest activation at or after the end of its hold (ties: first in
//! the expanded program). The next action becomes a connect target (its
//! fade-in is flat at its value), and the connecting fade holds the level
//! until the next action activates.

use std::collections::HashMap;

use rustc_hash::FxBuildHasher;

use crate::diagnostic::{Code, NodeDiagnostic};
use crate::resolved::{Curve, Name, ResolvedProgram};
use crate::time::Time;

/// Fills in start and end levels, connect targets and active intervals;
/// warns about connects without a next action.
pub fn resolve_levels(
    program: &mut ResolvedProgram,
    rest_of: &dyn Fn(&str) -> f64,
) -> Vec<NodeDiagnostic> {
    let mut diagnostics = Vec::new();
    let activations: Vec<Time> = program.actions.iter().map(|a| a.activation()).collect();
    let mut by_parameter: HashMap<&str, Vec<usize>, FxBuildHasher> = HashMap::default();
    for (i, action) in program.actions.iter().enumerate() {
        if action.duration() > Time::ZERO {
            by_parameter.entry(&action.parameter).or_default().push(i);
        }
    }
    for candidates in by_parameter.values_mut() {
        // Stable, and pushed in index order: ties stay in index order.
        candidates.sort_by_key(|&i| activations[i]);
    }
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
        let candidates = by_parameter
            .get(&*action.parameter)
            .map_or(&[][..], Vec::as_slice);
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
    let mut rests: HashMap<Name, f64, FxBuildHasher> = HashMap::default();
    for (i, action) in program.actions.iter_mut().enumerate() {
        let rest = match rests.get(&action.parameter) {
            Some(&rest) => rest,
            None => {
                let rest = rest_of(&action.parameter);
                rests.insert(action.parameter.clone(), rest);
                rest
            }
        };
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
