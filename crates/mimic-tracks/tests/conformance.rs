//! The conformance suite (`tests/conformance/`): every case's tracks and
//! timeline must match, compared as its README says.

use std::path::{Path, PathBuf};

use mimic_analysis::{Config, FsLoader, analyze};
use mimic_tracks::{Options, compile, output};
use serde_json::Value;

fn cases_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/conformance/cases")
}

/// A piecewise-linear track where two pairs at one time are a jump.
struct Curve(Vec<(f64, f64)>);

impl Curve {
    fn from_json(v: &Value) -> Curve {
        Curve(
            v.as_array()
                .unwrap()
                .iter()
                .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                .collect(),
        )
    }

    /// (value at t, left limit at t).
    fn at(&self, t: f64) -> (f64, f64) {
        let pts = &self.0;
        let interp = |i: usize| {
            let (t0, v0) = pts[i];
            let (t1, v1) = pts[i + 1];
            if (t0 - t1).abs() < 0.5e-9 {
                v1
            } else {
                v0 + (v1 - v0) * (t - t0) / (t1 - t0)
            }
        };
        // The pairs at t (stamps within half a nanosecond are one instant).
        let lo = pts.partition_point(|p| p.0 < t - 0.5e-9);
        let hi = pts.partition_point(|p| p.0 <= t + 0.5e-9);
        if lo < hi {
            return (pts[hi - 1].1, pts[lo].1);
        }
        let i = lo;
        if i == 0 {
            return (pts[0].1, pts[0].1);
        }
        if i >= pts.len() {
            let v = pts[pts.len() - 1].1;
            return (v, v);
        }
        let v = interp(i - 1);
        (v, v)
    }

    fn stamps(&self) -> impl Iterator<Item = f64> + '_ {
        self.0.iter().map(|p| p.0)
    }
}

fn compare_tracks(name: &str, expected: &Value, actual: &Value) -> Vec<String> {
    let mut problems = Vec::new();
    let te = expected["duration"].as_f64().unwrap();
    let ta = actual["duration"].as_f64().unwrap();
    if (te - ta).abs() > 1e-9 {
        problems.push(format!("{name}: duration {ta} != {te}"));
    }
    let ke: Vec<&String> = expected["tracks"].as_object().unwrap().keys().collect();
    let ka: Vec<&String> = actual["tracks"].as_object().unwrap().keys().collect();
    if ke != ka {
        problems.push(format!("{name}: parameters {ka:?} != {ke:?}"));
        return problems;
    }
    for key in ke {
        let e = Curve::from_json(&expected["tracks"][key]);
        let a = Curve::from_json(&actual["tracks"][key]);
        let frames = (0..)
            .map(|k| (k as f64 * 1e9 / 60.0).round() / 1e9)
            .take_while(|&t| t <= te + 1e-12);
        let mut times: Vec<f64> = frames.chain(e.stamps()).chain(a.stamps()).collect();
        times.sort_by(f64::total_cmp);
        let mut reported = 0;
        for t in times {
            let (ve, le) = e.at(t);
            let (va, la) = a.at(t);
            if ((ve - va).abs() > 1e-5 || (le - la).abs() > 1e-5) && reported < 3 {
                problems.push(format!(
                    "{name}/{key} at {t}: value {va} (expected {ve}), left limit {la} (expected {le})"
                ));
                reported += 1;
            }
        }
    }
    problems
}

fn compare_timeline(name: &str, expected: &Value, actual: &Value) -> Vec<String> {
    let e = expected.as_array().unwrap();
    let a = actual.as_array().unwrap();
    let mut problems = Vec::new();
    if e.len() != a.len() {
        problems.push(format!(
            "{name}: timeline has {} entries, expected {}",
            a.len(),
            e.len()
        ));
    }
    for (i, (x, y)) in e.iter().zip(a).enumerate() {
        let same_keys = ["kind", "parameter", "line_start", "line_end"]
            .iter()
            .all(|k| x[k] == y[k]);
        let close = ["start", "end"]
            .iter()
            .all(|k| (x[k].as_f64().unwrap() - y[k].as_f64().unwrap()).abs() <= 1e-9);
        if !same_keys || !close {
            problems.push(format!("{name}: timeline entry {i}: {y} expected {x}"));
            break;
        }
    }
    problems
}

#[test]
fn conformance_suite() {
    let dir = cases_dir();
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "mimic"))
        .collect();
    names.sort();
    assert!(
        names.len() >= 40,
        "conformance cases missing in {}",
        dir.display()
    );
    let mut problems = Vec::new();
    for path in &names {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(path).unwrap();
        let parse = mimic_syntax::parse(&text);
        let analysis = analyze(
            &text,
            &parse,
            &Config::default(),
            &FsLoader { dir: dir.clone() },
        );
        let errors: Vec<_> = analysis
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .collect();
        if !errors.is_empty() {
            problems.push(format!("{name}: unexpected errors {errors:?}"));
            continue;
        }
        let program = analysis.program.as_ref().unwrap();
        let index = mimic_analysis::LineIndex::new(&text);
        let lines = |e: &mimic_analysis::TimelineEntry| analysis.source_map.entry_lines(e, &index);
        let mut timeline = Vec::new();
        output::write_timeline_json(program, &lines, &mut timeline).unwrap();
        let expected: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("{name}.timeline.json"))).unwrap(),
        )
        .unwrap();
        problems.extend(compare_timeline(
            &name,
            &expected,
            &serde_json::from_slice(&timeline).unwrap(),
        ));
        let expected: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(format!("{name}.tracks.json"))).unwrap(),
        )
        .unwrap();
        // On the calling thread alone and on two: the same bytes.
        let mut outputs = Vec::new();
        for jobs in [1, 2] {
            let tracks = compile(
                program,
                &Options {
                    jobs,
                    ..Options::default()
                },
            )
            .unwrap();
            let mut json = Vec::new();
            output::write_tracks_on(&tracks, output::Format::Json, jobs, &mut json).unwrap();
            outputs.push(json);
        }
        if outputs[0] != outputs[1] {
            problems.push(format!("{name}: --jobs 1 and --jobs 2 differ"));
        }
        problems.extend(compare_tracks(
            &name,
            &expected,
            &serde_json::from_slice(&outputs[0]).unwrap(),
        ));
    }
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}
