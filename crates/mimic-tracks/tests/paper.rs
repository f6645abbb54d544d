//! Golden tests of the paper's examples: the timeline of Table 2 as the
//! spec's section 11 gives it, key values of the blended tracks, and
//! snapshots of the whole output.

use std::path::{Path, PathBuf};

use expect_test::expect_file;
use mimic_analysis::{Config, FsLoader, LineIndex, ResolvedProgram, Time, TimelineEntry, analyze};
use mimic_tracks::{Options, Tracks, compile, output, plot};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The resolved program of an example, with the source lines of its
/// timeline entries.
fn resolve(name: &str) -> (ResolvedProgram, impl Fn(&TimelineEntry) -> (u32, u32)) {
    let text = std::fs::read_to_string(examples().join(name)).unwrap();
    let analysis = analyze(
        &text,
        &mimic_syntax::parse(&text),
        &Config::default(),
        &FsLoader { dir: examples() },
    );
    assert!(!analysis.has_errors(), "{:?}", analysis.diagnostics);
    let index = LineIndex::new(&text);
    let map = analysis.source_map;
    (analysis.program.unwrap(), move |e: &TimelineEntry| {
        map.entry_lines(e, &index)
    })
}

/// (value at t, left limit at t) of a thinned track.
fn at(tracks: &Tracks, name: &str, t: f64) -> (f64, f64) {
    let pairs = &tracks.tracks[name];
    let t = Time::from_nanos((t * 1e9).round() as i64);
    let lo = pairs.partition_point(|p| p.0 < t);
    let hi = pairs.partition_point(|p| p.0 <= t);
    if lo < hi {
        return (pairs[hi - 1].1, pairs[lo].1);
    }
    let ((t0, v0), (t1, v1)) = (pairs[lo - 1], pairs[lo]);
    let v = v0 + (v1 - v0) * (t.nanos() - t0.nanos()) as f64 / (t1.nanos() - t0.nanos()) as f64;
    (v, v)
}

#[test]
fn table2_timeline_matches_section_11() {
    let (program, lines) = resolve("paper-table2.mimic");
    assert_eq!(program.duration, Time::from_secs(262));
    // (first line, last line, kind, parameter, start, end), from the spec.
    let expected: &[(u32, u32, &str, &str, i64, i64)] = &[
        (1, 45, "sequence", "", 0, 262),
        (2, 26, "parallel", "", 0, 132),
        (3, 3, "oscillation", "eyelid_right", 0, 132),
        (4, 25, "sequence", "", 0, 132),
        (5, 5, "fade", "jaw", 0, 30),
        (6, 7, "keyframes", "jaw", 30, 35),
        (8, 14, "parallel", "", 35, 72),
        (9, 10, "keyframes", "eyelid_right", 35, 72),
        (11, 12, "oscillation", "jaw", 50, 60),
        (13, 13, "fade", "jaw", 45, 65),
        (15, 15, "fade", "jaw", 72, 97),
        (16, 24, "parallel", "", 97, 132),
        (17, 17, "fade", "jaw", 97, 122),
        (18, 23, "sequence", "", 107, 132),
        (19, 20, "oscillation", "jaw", 107, 117),
        (21, 22, "oscillation", "jaw", 122, 132),
        (27, 31, "parallel", "", 132, 152),
        (28, 28, "oscillation", "eyelid_right", 132, 152),
        (29, 30, "keyframes", "jaw", 132, 152),
        (32, 44, "parallel", "", 152, 262),
        (33, 33, "oscillation", "eyelid_right", 152, 262),
        (34, 41, "sequence", "", 152, 262),
        (35, 35, "fade", "jaw", 152, 182),
        (36, 37, "keyframes", "jaw", 182, 187),
        (38, 38, "fade", "jaw", 197, 212),
        (39, 39, "fade", "jaw", 212, 237),
        (40, 40, "fade", "jaw", 237, 262),
        (42, 43, "keyframes", "eyelid_right", 162, 252),
    ];
    let actual: Vec<(u32, u32, &str, &str, i64, i64)> = program
        .timeline
        .iter()
        .map(|e| {
            (
                lines(e).0,
                lines(e).1,
                e.kind.as_str(),
                e.parameter.as_deref().unwrap_or(""),
                e.start.nanos() / 1_000_000_000,
                e.end.nanos() / 1_000_000_000,
            )
        })
        .collect();
    assert_eq!(actual, expected);
    assert!(
        program
            .timeline
            .iter()
            .all(|e| e.start.nanos() % 1_000_000_000 == 0)
    );
    let atomic = program
        .timeline
        .iter()
        .filter(|e| e.action.is_some())
        .count();
    assert_eq!((atomic, program.timeline.len() - atomic), (19, 9));
}

#[test]
fn table2_connects_as_section_11_says() {
    use mimic_analysis::Curve;
    let (program, lines) = resolve("paper-table2.mimic");
    let line = |i: usize| lines(&program.timeline[program.actions[i].entry]).0;
    let connects: Vec<(u32, u32, f64)> = program
        .actions
        .iter()
        .enumerate()
        .filter_map(|(i, a)| match &a.curve {
            Curve::Fade {
                next: Some(n), to, ..
            } => Some((line(i), line(*n), *to)),
            _ => None,
        })
        .collect();
    assert_eq!(
        connects,
        vec![(5, 6, 0.2), (15, 17, 0.1), (17, 21, 0.05), (39, 40, 0.3)]
    );
    // Connect targets fade in flat at their value.
    for target in [17u32, 40] {
        let a = program
            .actions
            .iter()
            .find(|a| lines(&program.timeline[a.entry]).0 == target)
            .unwrap();
        let Curve::Fade { from, value, .. } = a.curve else {
            panic!()
        };
        assert_eq!(from, value, "line {target}");
    }
}

#[test]
fn table2_tracks_jump_where_section_11_says() {
    let (program, lines) = resolve("paper-table2.mimic");
    let tracks = compile(&program, &Options::default()).unwrap();
    let close =
        |(v, l): (f64, f64), (ev, el): (f64, f64)| (v - ev).abs() < 1e-12 && (l - el).abs() < 1e-12;
    assert!(
        close(at(&tracks, "jaw", 35.0), (0.0, 0.22)),
        "{:?}",
        at(&tracks, "jaw", 35.0)
    );
    assert!(
        close(at(&tracks, "jaw", 50.0), (0.3, 0.2)),
        "{:?}",
        at(&tracks, "jaw", 50.0)
    );
    assert!(
        close(at(&tracks, "eyelid_right", 35.0), (0.425, 0.325)),
        "{:?}",
        at(&tracks, "eyelid_right", 35.0)
    );
    for (name, pairs) in &tracks.tracks {
        assert_eq!(pairs.first().unwrap().0, Time::ZERO, "{name}");
        assert_eq!(pairs.last().unwrap().0, Time::from_secs(262), "{name}");
    }
    let mut json = Vec::new();
    output::write_tracks(&tracks, output::Format::Json, &mut json).unwrap();
    expect_file!["../test_data/paper-table2.tracks.json"]
        .assert_eq(&String::from_utf8(json).unwrap());
    let mut timeline = Vec::new();
    output::write_timeline_json(&program, &lines, &mut timeline).unwrap();
    expect_file!["../test_data/paper-table2.timeline.json"]
        .assert_eq(&String::from_utf8(timeline).unwrap());
}

#[test]
fn figure3_resolves_and_blends_the_smile() {
    let (program, lines) = resolve("paper-figure3.mimic");
    assert_eq!(program.duration, Time::from_secs(40));
    let tracks = compile(&program, &Options::default()).unwrap();
    // The smile is faded in over 20..25 s and held at its levels.
    assert!((at(&tracks, "zygomatic_major_left", 27.0).0 - 0.8).abs() < 1e-12);
    assert!((at(&tracks, "risorius_right", 22.5).0 - 0.15).abs() < 1e-12);
    // The jaw fade: left=2, in=3, hold=4 at 0.25.
    assert!((at(&tracks, "jaw", 7.0).0 - 0.25).abs() < 1e-12);
    let mut json = Vec::new();
    output::write_tracks(&tracks, output::Format::Json, &mut json).unwrap();
    expect_file!["../test_data/paper-figure3.tracks.json"]
        .assert_eq(&String::from_utf8(json).unwrap());
    let mut text = Vec::new();
    output::write_timeline_text(&program, &lines, &mut text).unwrap();
    expect_file!["../test_data/paper-figure3.timeline.txt"]
        .assert_eq(&String::from_utf8(text).unwrap());
}

#[test]
fn plots_both_panels() {
    let (program, lines) = resolve("paper-table2.mimic");
    let tracks = compile(&program, &Options::default()).unwrap();
    let svg = plot::render_svg(&program, &tracks, true, &|e| lines(e).0).unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..100]);
    for label in [
        "\njaw\n",
        "\neyelid_right\n",
        "\n42\n",
        "\n5\n",
        "time (s)",
        "source lines",
    ] {
        assert!(svg.contains(label), "missing {label}");
    }
    std::fs::write(
        Path::new(env!("CARGO_TARGET_TMPDIR")).join("paper-table2.svg"),
        svg,
    )
    .unwrap();
}
