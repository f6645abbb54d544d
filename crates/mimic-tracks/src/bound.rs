//! The warnings and errors of producing tracks, found without producing
//! them where they cannot occur.
//!
//! Compiling a long program samples every frame of every track, far too
//! slow to run on each keystroke in an editor. Clamping (W0602) is only
//! possible for a parameter with a `min` or `max` whose blended value can
//! leave them: a cheap bound of the blended value (every shape stays
//! between its levels; `add` sums offsets from rest of the actions active
//! together, `average` and `overwrite` stay within their levels) tells
//! which parameters are safe. Only the actions of the others are compiled.
//! The sample limit (E0601) is checked with the estimate of the sampling
//! instants; a non-finite value (E0603) needs a non-finite bound.

use std::collections::BTreeMap;

use mimic_analysis::{AtomicAction, Curve, Name, ResolvedProgram, Time};

use crate::Options;
use crate::instants::{Instants, upper_bound};
use crate::report::{TrackDiagnostic, compile_with_diagnostics};

/// The range of levels an action's curve takes.
fn levels(action: &AtomicAction) -> (f64, f64) {
    match &action.curve {
        Curve::Fade {
            from, value, to, ..
        } => (from.min(*value).min(*to), from.max(*value).max(*to)),
        Curve::Oscillation { min, max, .. } => (min.min(*max), min.max(*max)),
        Curve::Keyframes { values, .. } => values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            }),
    }
}

/// A bound `[lo, hi]` of the blended value of the actions `ids` (one
/// parameter with rest `rest`), over all time.
pub fn blended_bound(actions: &[AtomicAction], ids: &[usize], rest: f64) -> (f64, f64) {
    let mut lo = rest;
    let mut hi = rest;
    // Sweep of the sums of positive and negative offsets of active actions;
    // intervals are closed so that touching actions count as overlapping.
    let mut events: Vec<(Time, bool, f64, f64)> = Vec::new();
    for &i in ids {
        let action = &actions[i];
        let Some((from, to)) = action.active else {
            continue;
        };
        let (l, h) = levels(action);
        lo = lo.min(l);
        hi = hi.max(h);
        let up = (h - rest).max(0.0);
        let down = (l - rest).min(0.0);
        events.push((from, true, up, down));
        events.push((to, false, up, down));
    }
    // Starts before ends at one instant.
    events.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
    let (mut up, mut down) = (0.0f64, 0.0f64);
    for (_, start, u, d) in events {
        if start {
            up += u;
            down += d;
            hi = hi.max(rest + up);
            lo = lo.min(rest + down);
        } else {
            up -= u;
            down -= d;
        }
    }
    (lo, hi)
}

/// Whether the blended value of the actions `ids` (rest `rest`) is surely
/// finite: every level is, and the rest plus the sum of all their positive
/// (negative) offsets stays finite with a factor of two to spare, which
/// bounds the sum of any of them active together however it is rounded.
/// One pass, no sorting: enough for a parameter without a range.
fn surely_finite(actions: &[AtomicAction], ids: &[usize], rest: f64) -> bool {
    let (mut up, mut down) = (0.0f64, 0.0f64);
    for &i in ids {
        let action = &actions[i];
        if action.active.is_none() {
            continue;
        }
        let (l, h) = levels(action);
        if !l.is_finite() || !h.is_finite() {
            return false;
        }
        up += (h - rest).max(0.0);
        down += (l - rest).min(0.0);
    }
    (rest + 2.0 * up).is_finite() && (rest + 2.0 * down).is_finite()
}

/// Whether the track of `ids` may be clamped or not finite.
fn at_risk(program: &ResolvedProgram, name: &Name, ids: &[usize]) -> bool {
    let info = program.parameters.get(name).copied().unwrap_or_default();
    if info.min.is_none() && info.max.is_none() && surely_finite(&program.actions, ids, info.rest) {
        return false;
    }
    let (lo, hi) = blended_bound(&program.actions, ids, info.rest);
    !lo.is_finite()
        || !hi.is_finite()
        || info.min.is_some_and(|min| lo < min)
        || info.max.is_some_and(|max| hi > max)
}

/// The estimate of the sampling instants of every track (`members`: the
/// actions of each parameter).
fn estimate(
    program: &ResolvedProgram,
    members: &BTreeMap<&Name, &[usize]>,
    options: &Options,
) -> f64 {
    members
        .values()
        .map(|ids| {
            Instants::new(
                ids.iter().map(|&i| &program.actions[i]),
                program.duration,
                options.rate,
            )
            .estimate()
        })
        .sum()
}

/// The diagnostics of compiling `program`, computed as cheaply as possible;
/// `by_parameter` are its actions of each parameter
/// ([`ResolvedProgram::actions_by_parameter`]).
pub fn check_program(
    program: &ResolvedProgram,
    by_parameter: &[(Name, Vec<usize>)],
    options: &Options,
) -> Vec<TrackDiagnostic> {
    let members: BTreeMap<&Name, &[usize]> = by_parameter
        .iter()
        .map(|(name, ids)| (name, ids.as_slice()))
        .collect();
    // The cheap bound first: most programs are far below the limit.
    let bound: f64 = members
        .values()
        .map(|ids| {
            let actions = ids.iter().map(|&i| &program.actions[i]);
            upper_bound(actions, program.duration, options.rate)
        })
        .sum();
    let limit = options.max_samples as f64;
    if bound > limit && estimate(program, &members, options) > limit {
        return compile_with_diagnostics(program, options).1;
    }
    let risky: Vec<&Name> = members
        .iter()
        .filter(|(name, ids)| at_risk(program, name, ids))
        .map(|(name, _)| *name)
        .collect();
    if risky.is_empty() {
        return Vec::new();
    }
    if risky.len() == members.len() {
        return compile_with_diagnostics(program, options).1;
    }
    // Compile only the risky parameters; the timeline is kept whole so
    // that the actions' entries (where warnings are reported) stay valid.
    let mut part = ResolvedProgram {
        duration: program.duration,
        timeline: program.timeline.clone(),
        actions: Vec::new(),
        parameters: BTreeMap::new(),
    };
    for action in &program.actions {
        if risky.contains(&&action.parameter) {
            let mut action = action.clone();
            if let Curve::Fade { next, .. } = &mut action.curve {
                *next = None;
            }
            part.actions.push(action);
        }
    }
    for name in risky {
        if let Some(info) = program.parameters.get(name) {
            part.parameters.insert(name.clone(), *info);
        }
    }
    compile_with_diagnostics(&part, options).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use mimic_analysis::config::Config;
    use mimic_analysis::{NoFiles, analyze};

    fn check(config: &str, text: &str) -> (Vec<String>, Vec<String>) {
        let config = Config::from_project_toml(config, None).unwrap();
        let parse = mimic_syntax::parse(text);
        let analysis = analyze(text, &parse, &config, &NoFiles);
        let program = analysis.program.as_ref().unwrap();
        let options = Options::from_config(&config);
        let cheap = check_program(program, &program.actions_by_parameter(), &options);
        let full = compile_with_diagnostics(program, &options).1;
        let show = |ds: &[TrackDiagnostic]| {
            ds.iter()
                .map(|d| format!("{:?} {}", analysis.source_map.place_at(d).range, d.message))
                .collect()
        };
        (show(&cheap), show(&full))
    }

    #[test]
    fn cheap_check_finds_what_compile_finds() {
        let config = "[parameters.jaw]\nmin = 0\nmax = 1\n[parameters.brow]\nmax = 1\n";
        for text in [
            "main [ jaw <in=1, hold=1, out=1, value=0.6>; jaw <in=2, out=2, value=0.6>; brow <in=1, value=0.2>; ]",
            "main { jaw <in=1, hold=1, out=1, value=0.6>; jaw <in=2, out=2, value=0.6>; }",
            "main [ jaw <min=-0.5, max=0.5, period=2, duration=4>; brow ( 0 1; 0 2; ) ]",
            "main [ jaw <in=1, value=0.9>; jaw <in=1, value=0.9, overwrite>; ]",
        ] {
            let (cheap, full) = check(config, text);
            assert_eq!(cheap, full, "{text}");
        }
    }

    #[test]
    fn without_a_range_only_an_overflowing_sum_is_at_risk() {
        for (text, at_risk) in [
            (
                "main [ a <value=1e308, hold=1>; a <value=1e308, hold=1>; ]",
                true,
            ),
            (
                "main [ a <value=1e300, hold=1>; a <value=1e300, hold=1>; ]",
                false,
            ),
            (
                "main { a <value=1e308, hold=1>; a <value=1e308, hold=1>; }",
                true,
            ),
        ] {
            let (cheap, full) = check("", text);
            assert_eq!(cheap, full, "{text}");
            // The sum of two of 1e308 overflows whether or not they overlap
            // in the sweep: the cheap pass sends both to the full check.
            let parse = mimic_syntax::parse(text);
            let analysis = analyze(text, &parse, &Config::default(), &NoFiles);
            let program = analysis.program.unwrap();
            assert_eq!(
                !surely_finite(&program.actions, &[0, 1], 0.0),
                at_risk,
                "{text}"
            );
        }
        let (cheap, _) = check(
            "",
            "main [ a <value=1e308, hold=1>; a <value=1e308, hold=1>; ]",
        );
        assert_eq!(cheap.len(), 1, "{cheap:?}");
    }

    #[test]
    fn touching_actions_are_bounded_together() {
        let actions_text = "main { jaw <in=1, value=0.6>; jaw <out=1, value=0.6>; }";
        let parse = mimic_syntax::parse(actions_text);
        let analysis = analyze(actions_text, &parse, &Config::default(), &NoFiles);
        let program = analysis.program.unwrap();
        let (lo, hi) = blended_bound(&program.actions, &[0, 1], 0.0);
        assert_eq!((lo, hi), (0.0, 1.2));
    }
}
