//! The formatter over every example and conformance program and every
//! diagnostic fixture, with several sets of options: idempotent (format
//! twice = format once), comments kept, meaning (timeline, atomic actions,
//! tracks) and diagnostic codes unchanged, LF and CRLF alike.

use std::path::{Path, PathBuf};

use mimic_analysis::{Analysis, Config, FsLoader, analyze};
use mimic_fmt::{FormatOptions, format_with};

/// The options every program is formatted with.
const OPTIONS: [FormatOptions; 4] = [
    FormatOptions::DEFAULT,
    FormatOptions {
        indent_width: 4,
        use_tabs: false,
        max_width: 100,
    },
    FormatOptions {
        indent_width: 8,
        use_tabs: true,
        max_width: 100,
    },
    FormatOptions {
        indent_width: 2,
        use_tabs: false,
        max_width: 40,
    },
];

/// The `.mimic` files of the folders `dirs` of the repository.
fn files(dirs: &[&str]) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut out = Vec::new();
    for dir in dirs {
        let entries =
            std::fs::read_dir(root.join(dir)).unwrap_or_else(|e| panic!("cannot read {dir}: {e}"));
        for entry in entries.flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "mimic") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn analysis_of(path: &Path, text: &str) -> Analysis {
    let loader = FsLoader {
        dir: path.parent().unwrap().to_path_buf(),
    };
    analyze(
        text,
        &mimic_syntax::parse(text),
        &Config::default(),
        &loader,
    )
}

fn comments(text: &str) -> usize {
    mimic_syntax::lex(text)
        .iter()
        .filter(|(k, _)| {
            matches!(
                k,
                mimic_syntax::SyntaxKind::LINE_COMMENT | mimic_syntax::SyntaxKind::BLOCK_COMMENT
            )
        })
        .count()
}

/// Formats `text` with `options`, checks that formatting again changes
/// nothing (also in LF and in CRLF) and that the comments are kept.
fn formatted(path: &Path, text: &str, options: &FormatOptions) -> Option<String> {
    let out = format_with(text, options)?;
    let what = format!("{} with {options:?}", path.display());
    assert_eq!(
        format_with(&out, options).as_deref(),
        Some(out.as_str()),
        "{what}: not idempotent"
    );
    assert_eq!(comments(text), comments(&out), "{what}: comments");
    let lf = out.replace("\r\n", "\n");
    let crlf = lf.replace('\n', "\r\n");
    for (name, t) in [("LF", &lf), ("CRLF", &crlf)] {
        assert_eq!(
            format_with(t, options).as_deref(),
            Some(t.as_str()),
            "{what}: {name}"
        );
    }
    Some(out)
}

/// What a program means: every timeline entry without its lines, every
/// atomic action, and the tracks.
fn meaning(path: &Path, text: &str) -> String {
    let program = analysis_of(path, text).program.expect("a program");
    let mut out = String::new();
    for e in &program.timeline {
        out.push_str(&format!(
            "{:?} {:?} {} {} {}\n",
            e.kind, e.parameter, e.start, e.end, e.depth
        ));
    }
    for a in &program.actions {
        out.push_str(&format!(
            "{} {} {} {:?} {:?} {:?} {:?}\n",
            a.parameter, a.start, a.end, a.shape, a.blend, a.curve, a.active
        ));
    }
    let tracks =
        mimic_tracks::compile(&program, &mimic_tracks::Options::default()).expect("tracks");
    out.push_str(&format!("{:?}", tracks.tracks));
    out
}

#[test]
fn examples_and_conformance_programs_keep_their_meaning() {
    let programs = files(&["examples", "tests/conformance/cases"]);
    assert!(programs.len() >= 40, "found {} programs", programs.len());
    for path in programs {
        let text = std::fs::read_to_string(&path).unwrap();
        let before = meaning(&path, &text);
        for options in &OPTIONS {
            let out = formatted(&path, &text, options)
                .unwrap_or_else(|| panic!("{} not formatted", path.display()));
            assert_eq!(
                before,
                meaning(&path, &out),
                "{} with {options:?}",
                path.display()
            );
        }
    }
}

#[test]
fn programs_with_diagnostics_keep_their_codes() {
    let fixtures = files(&["crates/mimic-tracks/test_data/diagnostics"]);
    assert!(fixtures.len() >= 40, "found {} fixtures", fixtures.len());
    let codes = |path: &Path, text: &str| -> Vec<String> {
        let analysis = analysis_of(path, text);
        let mut codes: Vec<String> = analysis
            .diagnostics
            .iter()
            .map(|d| d.code.as_str().to_string())
            .collect();
        if !analysis.has_errors()
            && let Some(program) = &analysis.program
        {
            let options = mimic_tracks::Options::default();
            let (_, found) = mimic_tracks::report::compile_with_diagnostics(program, &options);
            codes.extend(found.iter().map(|d| d.code.as_str().to_string()));
        }
        codes
    };
    let mut formatted_some = 0;
    for path in fixtures {
        let text = std::fs::read_to_string(&path).unwrap();
        let before = codes(&path, &text);
        for options in &OPTIONS {
            // Files with syntax errors are not formatted.
            if let Some(out) = formatted(&path, &text, options) {
                assert_eq!(
                    before,
                    codes(&path, &out),
                    "{} with {options:?}",
                    path.display()
                );
                formatted_some += 1;
            }
        }
    }
    assert!(formatted_some >= 100, "only {formatted_some} formatted");
}
