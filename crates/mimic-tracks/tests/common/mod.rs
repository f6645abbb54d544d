//! Helpers shared by the integration tests: compile a program from text.

#![allow(dead_code)]

pub mod random;

use std::collections::BTreeMap;

use mimic_analysis::{Analysis, Config, Diagnostic, NoFiles, ResolvedProgram, analyze};
use mimic_tracks::{Options, Tracks, compile};

/// Analyses `text` under `config` (no expression files).
pub fn analyze_with(text: &str, config: &Config) -> Analysis {
    analyze(text, &mimic_syntax::parse(text), config, &NoFiles)
}

/// The errors and warnings of `text`.
pub fn diagnostics(text: &str) -> Vec<Diagnostic> {
    analyze_with(text, &Config::default()).diagnostics
}

/// The resolved program of an error-free `text`.
pub fn resolve_with(text: &str, config: &Config) -> ResolvedProgram {
    let analysis = analyze_with(text, config);
    let errors: Vec<_> = analysis
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .collect();
    assert!(
        errors.is_empty(),
        "unexpected errors in {text:?}: {errors:#?}"
    );
    analysis.program.expect("a resolved program")
}

/// The tracks of an error-free `text` with `options`.
pub fn tracks_with(text: &str, config: &Config, options: &Options) -> Tracks {
    compile(&resolve_with(text, config), options).expect("tracks")
}

/// The tracks of `text` as seconds/value pairs.
pub fn pairs(text: &str) -> BTreeMap<String, Vec<(f64, f64)>> {
    pairs_of(&tracks_with(text, &Config::default(), &Options::default()))
}

/// Tracks as seconds/value pairs.
pub fn pairs_of(tracks: &Tracks) -> BTreeMap<String, Vec<(f64, f64)>> {
    tracks
        .tracks
        .iter()
        .map(|(k, v)| {
            (
                k.to_string(),
                v.iter().map(|(t, x)| (t.as_secs_f64(), *x)).collect(),
            )
        })
        .collect()
}

/// The single track of `text`.
pub fn track(text: &str) -> Vec<(f64, f64)> {
    let all = pairs(text);
    assert_eq!(all.len(), 1, "{all:?}");
    all.into_values().next().unwrap_or_default()
}

/// Asserts two pair lists agree to 1e-12.
pub fn assert_pairs(actual: &[(f64, f64)], expected: &[(f64, f64)]) {
    let same = actual.len() == expected.len()
        && actual
            .iter()
            .zip(expected)
            .all(|(a, e)| (a.0 - e.0).abs() < 1e-12 && (a.1 - e.1).abs() < 1e-12);
    assert!(same, "\n  actual: {actual:?}\nexpected: {expected:?}");
}

/// (start, end) in seconds of the timeline entries of `text`.
pub fn times(text: &str) -> Vec<(String, f64, f64)> {
    resolve_with(text, &Config::default())
        .timeline
        .iter()
        .map(|e| {
            let name = match &e.parameter {
                Some(p) => format!("{} {p}", e.kind.as_str()),
                None => e.kind.as_str().to_string(),
            };
            (name, e.start.as_secs_f64(), e.end.as_secs_f64())
        })
        .collect()
}

/// Parses a project file for tests.
pub fn config(toml: &str) -> Config {
    Config::from_project_toml(toml, None).expect("valid mimic.toml")
}
