//! Property tests on random valid programs and random mutations of them.

mod common;

use common::random::{Rng, random_program};
use common::{analyze_with, resolve_with};
use mimic_analysis::{Config, Time};
use mimic_tracks::{Options, compile};
use proptest::prelude::*;

/// The value of a thinned track at `t` (right value), interpolating.
fn value_at(pairs: &[(Time, f64)], t: Time) -> f64 {
    let hi = pairs.partition_point(|p| p.0 <= t);
    if hi > 0 && pairs[hi - 1].0 == t {
        return pairs[hi - 1].1;
    }
    let ((t0, v0), (t1, v1)) = (pairs[hi - 1], pairs[hi]);
    v0 + (v1 - v0) * (t.nanos() - t0.nanos()) as f64 / (t1.nanos() - t0.nanos()) as f64
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_programs_compile_and_thinning_stays_within_tolerance(seed in any::<u64>()) {
        let text = random_program(seed);
        let program = resolve_with(&text, &Config::default());
        let tolerance = 1e-3;
        let thinned = compile(&program, &Options { tolerance, ..Options::default() }).unwrap();
        let full = compile(&program, &Options { tolerance: -1.0, ..Options::default() }).unwrap();
        for (name, pairs) in &thinned.tracks {
            prop_assert_eq!(pairs.first().unwrap().0, Time::ZERO);
            prop_assert_eq!(pairs.last().unwrap().0, program.duration);
            prop_assert!(pairs.windows(2).all(|w| w[0].0 <= w[1].0), "times decrease in {}", name);
            prop_assert!(pairs.len() <= full.tracks[name].len());
            // Every sample of the unthinned output (every frame and
            // breakpoint) is within the tolerance of the thinned curve.
            let samples = &full.tracks[name];
            for (i, &(t, v)) in samples.iter().enumerate() {
                let jump_left = samples.get(i + 1).is_some_and(|n| n.0 == t);
                if jump_left {
                    continue;
                }
                let got = value_at(pairs, t);
                prop_assert!((got - v).abs() <= tolerance * (1.0 + 1e-9), "{} at {:?}: {} vs {}\n{}", name, t, got, v, text);
            }
        }
    }

    #[test]
    fn random_mutations_never_panic(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let mut bytes = random_program(seed ^ 0x55).into_bytes();
        for _ in 0..1 + rng.below(6) {
            let at = rng.below(bytes.len() as u64 + 1) as usize;
            match rng.below(3) {
                0 if at < bytes.len() => { bytes.remove(at); }
                1 => bytes.insert(at.min(bytes.len()), b"{}[]<>();,=-.e0x"[rng.below(16) as usize]),
                _ => {
                    let (a, b) = (at.min(bytes.len()), (at + rng.below(12) as usize).min(bytes.len()));
                    bytes.drain(a..b);
                }
            }
        }
        let text = String::from_utf8_lossy(&bytes).to_string();
        let analysis = analyze_with(&text, &Config::default());
        if !analysis.has_errors()
            && let Some(program) = &analysis.program
        {
            let _ = compile(program, &Options::default());
        }
    }
}
