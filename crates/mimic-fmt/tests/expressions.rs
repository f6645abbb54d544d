//! The formatter of expression files over every `.xpr` file of the
//! repository and the layout fixture `test_data/expression.xpr`:
//! idempotent, LF and CRLF alike, the levels and diagnostics read from the
//! file unchanged, the editor's edits giving the formatted text; files with
//! bad lines (E0401) are left alone.

use std::path::{Path, PathBuf};

use expect_test::expect_file;
use mimic_analysis::parse_expression_file;
use mimic_fmt::{expression_edits, format_expression};

/// The `.xpr` files under the folders `dirs` of the repository.
fn files(dirs: &[&str]) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut out = Vec::new();
    let mut todo: Vec<PathBuf> = dirs.iter().map(|d| root.join(d)).collect();
    while let Some(dir) = todo.pop() {
        let entries =
            std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("cannot read {dir:?}: {e}"));
        for path in entries.flatten().map(|e| e.path()) {
            if path.is_dir() {
                todo.push(path);
            } else if path.extension().is_some_and(|e| e == "xpr") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// What a reader of the file sees: the levels and the diagnostic codes.
fn meaning(text: &str) -> (Vec<(String, f64)>, Vec<&'static str>) {
    let file = parse_expression_file(text, &|name| name != "unknown_here");
    (
        file.levels
            .iter()
            .map(|l| (l.parameter.clone(), l.level))
            .collect(),
        file.diagnostics.iter().map(|d| d.code.as_str()).collect(),
    )
}

#[test]
fn every_expression_file_formats_idempotently_and_keeps_its_levels() {
    let paths = files(&[
        "examples",
        "tests/conformance/cases",
        "crates/mimic-tracks/test_data/diagnostics",
        "crates/mimic-fmt/test_data",
    ]);
    assert!(paths.len() > 10, "{paths:?}");
    let mut formatted = 0;
    for path in &paths {
        let lf = std::fs::read_to_string(path).expect("expression files are UTF-8");
        for text in [lf.clone(), lf.replace('\n', "\r\n")] {
            let Some(out) = format_expression(&text) else {
                assert!(
                    meaning(&text).1.contains(&"E0401"),
                    "{} is refused without a bad line",
                    path.display()
                );
                continue;
            };
            formatted += 1;
            let mut applied = text.clone();
            for e in expression_edits(&text, &out).iter().rev() {
                applied.replace_range(e.range.0 as usize..e.range.1 as usize, &e.new_text);
            }
            assert_eq!(applied, out, "the edits of {}", path.display());
            assert_eq!(
                format_expression(&out).as_deref(),
                Some(out.as_str()),
                "{} is not idempotent",
                path.display()
            );
            assert_eq!(meaning(&out), meaning(&text), "{}", path.display());
            assert!(out.is_empty() || out.ends_with('\n'));
            assert!(out.lines().all(|l| l == l.trim_end()), "{}", path.display());
            let crlf = text.contains("\r\n");
            assert_eq!(out.contains("\r\n"), crlf && !out.is_empty());
        }
    }
    assert!(formatted > 10);
}

#[test]
fn the_layout_fixture_formats_to_its_snapshot() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("test_data");
    let text = std::fs::read_to_string(dir.join("expression.xpr")).expect("fixture");
    let out = format_expression(&text).expect("the fixture has no bad line");
    expect_file![dir.join("expression.xpr.formatted")].assert_eq(&out);
}
