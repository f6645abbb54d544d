//! `compile` walks the instants interval by interval, with each action's
//! piece worked out once per interval, on several threads. These tests
//! hold it to the direct definition: every instant of `sample_instants`,
//! blended one by one by the `Sweep`, clamped, thinned. The times and the
//! thinning's choices are the same exactly; the values to the bit, but for
//! the `sin` and `exp` shapes, which `compile` turns from frame to frame by
//! a recurrence: those within `10⁻¹²` (relative to the value's size).

mod common;

use std::collections::BTreeMap;

use common::random::random_program;
use common::{config, resolve_with};
use mimic_analysis::{Config, Ratio, ResolvedProgram, Time};
use mimic_tracks::instants::{InstantKind, sample_instants};
use mimic_tracks::thin::{Sample, thin};
use mimic_tracks::{Options, Sweep, Tracks, TracksError, compile};
use proptest::prelude::*;

/// Every frame by its own exact division.
fn frames_one_by_one(duration: Time, rate: Ratio) -> Vec<Time> {
    (0..)
        .map_while(|k| rate.nth_step(k, 1).filter(|&t| t <= duration))
        .collect()
}

/// The tracks by the definition, one instant at a time.
fn direct(program: &ResolvedProgram, options: &Options) -> Result<Tracks, TracksError> {
    let duration = program.duration;
    let frames = frames_one_by_one(duration, options.rate);
    let mut members: BTreeMap<_, Vec<usize>> = BTreeMap::new();
    for (i, action) in program.actions.iter().enumerate() {
        members.entry(action.parameter.clone()).or_default().push(i);
    }
    let mut tracks = BTreeMap::new();
    for (name, ids) in members {
        let info = program.parameters.get(&name).copied().unwrap_or_default();
        let actions: Vec<_> = ids.iter().map(|&i| &program.actions[i]).collect();
        let skippable = info.min.is_none() && info.max.is_none() && options.tolerance >= 0.0;
        let clamp = |v: f64| {
            let v = info.min.map_or(v, |min| v.max(min));
            info.max.map_or(v, |max| v.min(max))
        };
        let mut sweep = Sweep::new(&program.actions, &ids, info.rest);
        let mut samples = Vec::new();
        // The last frame skipped since the last sample: the end of a
        // linear stretch, which a small jump after it would hide.
        let mut skipped: Option<(Time, f64)> = None;
        for (t, kind) in sample_instants(&actions, duration, &frames) {
            if kind == InstantKind::Frame && skippable && sweep.is_linear_at(t) {
                skipped = Some((t, clamp(sweep.at(t, false).0) + 0.0));
                continue;
            }
            let (value, left) = sweep.at(t, kind == InstantKind::Break);
            if let Some((at, end)) = skipped.take() {
                let jump = (value - left).abs();
                if kind == InstantKind::Break
                    && t != duration
                    && jump > 0.0
                    && jump <= options.tolerance.max(0.0)
                {
                    samples.push(Sample {
                        time: at,
                        value: end,
                        fixed: false,
                    });
                }
            }
            if !(value.is_finite() && left.is_finite()) {
                return Err(TracksError::NotFinite {
                    parameter: name,
                    time: t,
                });
            }
            let (value, left) = (clamp(value) + 0.0, clamp(left) + 0.0);
            let sample = |value, fixed| Sample {
                time: t,
                value,
                fixed,
            };
            if t == Time::ZERO {
                samples.push(sample(value, true));
            } else if t == duration {
                samples.push(sample(left, true));
            } else if (value - left).abs() > options.tolerance.max(0.0) {
                samples.push(sample(left, true));
                samples.push(sample(value, true));
            } else {
                samples.push(sample(value, false));
            }
        }
        tracks.insert(name, thin(&samples, options.tolerance));
    }
    Ok(Tracks {
        duration,
        rate_text: options.rate_text.clone(),
        tracks,
        clamped: Vec::new(),
    })
}

/// Every track's name and pairs as nanoseconds and values.
type TrackPairs = Vec<(String, Vec<(i64, f64)>)>;

/// The pairs of every track, or the error's text.
fn pairs_of(result: &Result<Tracks, TracksError>) -> Result<TrackPairs, String> {
    match result {
        Ok(tracks) => Ok(tracks
            .tracks
            .iter()
            .map(|(name, pairs)| {
                let pairs = pairs.iter().map(|(t, v)| (t.nanos(), *v));
                (name.to_string(), pairs.collect())
            })
            .collect()),
        Err(error) => Err(error.to_string()),
    }
}

/// Whether `got` has the tracks and errors of `expected`, and each track
/// the same curve: the same times and number of pairs, with every value
/// within `10⁻¹²` of it (relative to its size, at least 1); or, where
/// rounding differences of that size tipped a thinning decision (as at a
/// `sin` shape's inflection, which is straight to the last bits, when the
/// tolerance is 0), a polyline that is within `2ε + 10⁻¹²` of the other
/// at every instant of either.
fn same(
    got: &Result<TrackPairs, String>,
    expected: &Result<TrackPairs, String>,
    tolerance: f64,
) -> bool {
    let close = |a: f64, b: f64, slack: f64| (a - b).abs() <= slack + 1e-12 * b.abs().max(1.0);
    let same_pairs = |p1: &[(i64, f64)], p2: &[(i64, f64)]| {
        p1.len() == p2.len()
            && p1
                .iter()
                .zip(p2)
                .all(|(&(t1, v1), &(t2, v2))| t1 == t2 && close(v1, v2, 0.0))
    };
    let same_curve = |p1: &[(i64, f64)], p2: &[(i64, f64)]| {
        let slack = 2.0 * tolerance.max(0.0);
        p1.first().map(|p| p.0) == p2.first().map(|p| p.0)
            && p1.last().map(|p| p.0) == p2.last().map(|p| p.0)
            && p1.iter().chain(p2).all(|&(t, _)| {
                [true, false]
                    .into_iter()
                    .all(|left| close(value_at(p1, t, left), value_at(p2, t, left), slack))
            })
    };
    match (got, expected) {
        (Ok(got), Ok(expected)) => {
            got.len() == expected.len()
                && got.iter().zip(expected).all(|((n1, p1), (n2, p2))| {
                    n1 == n2 && (same_pairs(p1, p2) || same_curve(p1, p2))
                })
        }
        (got, expected) => got == expected,
    }
}

/// The value of the polyline `pairs` at `t` (within its span): the first
/// pair at `t` for `left`, the last one otherwise, interpolated between.
fn value_at(pairs: &[(i64, f64)], t: i64, left: bool) -> f64 {
    let at = if left {
        pairs.partition_point(|p| p.0 < t)
    } else {
        pairs.partition_point(|p| p.0 <= t)
    };
    if left && pairs.get(at).is_some_and(|p| p.0 == t) {
        return pairs[at].1;
    }
    if !left && at > 0 && pairs[at - 1].0 == t {
        return pairs[at - 1].1;
    }
    match (at.checked_sub(1).map(|i| pairs[i]), pairs.get(at)) {
        (Some((t0, v0)), Some(&(t1, v1))) => v0 + (v1 - v0) * ((t - t0) as f64 / (t1 - t0) as f64),
        _ => f64::NAN,
    }
}

/// Sampling options that exercise the paths of the interval walk.
fn options_for(seed: u64) -> Options {
    let rates = [(60, 1), (2997, 100), (7, 3), (1000, 1), (3, 1)];
    let (num, den) = rates[(seed % rates.len() as u64) as usize];
    let tolerance = [1e-6, 1e-3, 0.0, -1.0, 0.05][(seed / 7 % 5) as usize];
    Options {
        rate: Ratio::new(num, den).unwrap(),
        rate_text: "r".into(),
        tolerance,
        ..Options::default()
    }
}

/// A profile with ranges on some of the random programs' parameters, so
/// that clamping (which keeps every frame) is exercised.
fn ranged() -> Config {
    config("[parameters.jaw]\nmin = 0\nmax = 0.6\n\n[parameters.brow]\nmin = -0.2\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn compile_equals_the_instant_by_instant_definition(seed in any::<u64>()) {
        let text = random_program(seed);
        let cfg = if seed % 3 == 0 { ranged() } else { Config::default() };
        let program = resolve_with(&text, &cfg);
        let options = options_for(seed);
        let expected = pairs_of(&direct(&program, &options));
        let one = pairs_of(&compile(&program, &Options { jobs: 1, ..options.clone() }));
        for jobs in [1, 2, 3] {
            let got = pairs_of(&compile(&program, &Options { jobs, ..options.clone() }));
            // Every number of threads gives the same values, to the bit.
            prop_assert!(got == one, "jobs {} differs from jobs 1", jobs);
            prop_assert!(same(&got, &expected, options.tolerance), "jobs {}: {:?}\nexpected {:?}\n{}", jobs, got, expected, text);
        }
    }
}

#[test]
fn long_generated_programs_equal_the_definition() {
    // Every shape, connects, oscillations and keyframes side by side.
    let text = mimic_tracks::generate::long_program(600, 6, 300.0);
    let program = resolve_with(&text, &Config::default());
    let options = Options::default();
    let expected = pairs_of(&direct(&program, &options));
    assert!(expected.as_ref().is_ok_and(|t| t.len() == 6));
    for jobs in [0, 1, 2, 4] {
        let got = pairs_of(&compile(
            &program,
            &Options {
                jobs,
                ..options.clone()
            },
        ));
        assert!(
            same(&got, &expected, options.tolerance),
            "jobs {jobs} differs"
        );
    }
}

#[test]
fn a_non_finite_value_is_reported_for_the_same_track_and_instant() {
    let text = "main [ a <value=1e308,hold=1>; a <value=1e308,hold=1>; \
                b <value=1e308,hold=1>; b <value=1e308,hold=1>; ]";
    let program = resolve_with(text, &Config::default());
    for jobs in [1, 2] {
        let got = compile(
            &program,
            &Options {
                jobs,
                ..Options::default()
            },
        );
        assert_eq!(
            got.map(|_| ()),
            direct(&program, &Options::default()).map(|_| ())
        );
    }
}
