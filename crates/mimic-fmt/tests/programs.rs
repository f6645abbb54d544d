//! The formatter over every example and conformance program: idempotent,
//! comments kept, meaning (timeline, atomic actions, tracks) unchanged, LF
//! and CRLF alike.

use std::path::{Path, PathBuf};

use mimic_analysis::{Config, FsLoader, analyze};
use mimic_fmt::format_text;

/// Every example and conformance program.
fn programs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut out = Vec::new();
    for dir in ["examples", "tests/conformance/cases"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "mimic") {
                out.push(path);
            }
        }
    }
    out.sort();
    assert!(out.len() >= 40, "found {} programs", out.len());
    out
}

/// What a program means: every timeline entry without its lines, every
/// atomic action, and the tracks.
fn meaning(path: &Path, text: &str) -> String {
    let parse = mimic_syntax::parse(text);
    let loader = FsLoader {
        dir: path.parent().unwrap().to_path_buf(),
    };
    let analysis = analyze(text, &parse, &Config::default(), &loader);
    let program = analysis.program.expect("a program");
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
fn examples_keep_their_meaning_and_comments() {
    for path in programs() {
        let text = std::fs::read_to_string(&path).unwrap();
        let formatted =
            format_text(&text).unwrap_or_else(|| panic!("{} not formatted", path.display()));
        assert_eq!(
            format_text(&formatted).as_deref(),
            Some(formatted.as_str()),
            "{} not idempotent",
            path.display()
        );
        let comments = |t: &str| {
            mimic_syntax::lex(t)
                .iter()
                .filter(|(k, _)| {
                    matches!(
                        k,
                        mimic_syntax::SyntaxKind::LINE_COMMENT
                            | mimic_syntax::SyntaxKind::BLOCK_COMMENT
                    )
                })
                .count()
        };
        assert_eq!(comments(&text), comments(&formatted), "{}", path.display());
        assert_eq!(
            meaning(&path, &text),
            meaning(&path, &formatted),
            "{}",
            path.display()
        );
        let lf = formatted.replace("\r\n", "\n");
        let crlf = lf.replace('\n', "\r\n");
        assert_eq!(
            format_text(&crlf).as_deref(),
            Some(crlf.as_str()),
            "{} CRLF",
            path.display()
        );
        assert_eq!(
            format_text(&lf).as_deref(),
            Some(lf.as_str()),
            "{} LF",
            path.display()
        );
    }
}
