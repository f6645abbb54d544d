//! Data-driven layout tests: every `test_data/*.mimic` file is formatted
//! and compared with the `.formatted` file next to it; the formatted text
//! formats to itself. A first line `// options: indent_width = 4, use_tabs
//! = true, max_width = 60` sets options (the rest are the defaults).
//!
//! Refresh the snapshots with `UPDATE_EXPECT=1 cargo test -p mimic-fmt`.

use std::path::{Path, PathBuf};

use mimic_fmt::{FormatOptions, format_with};

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("test_data");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "mimic"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no fixtures in {}", dir.display());
    files
}

/// The options of the fixture's first line.
fn options_of(text: &str) -> FormatOptions {
    let mut options = FormatOptions::DEFAULT;
    let Some(list) = text
        .lines()
        .next()
        .and_then(|l| l.strip_prefix("// options:"))
    else {
        return options;
    };
    for pair in list.split(',') {
        let (key, value) = pair.split_once('=').expect("`key = value`");
        let value = value.trim();
        match key.trim() {
            "indent_width" => options.indent_width = value.parse().expect("a width"),
            "use_tabs" => options.use_tabs = value.parse().expect("true or false"),
            "max_width" => options.max_width = value.parse().expect("a width"),
            other => panic!("unknown option `{other}`"),
        }
    }
    options
}

#[test]
fn fixtures_format_to_their_snapshots() {
    for path in fixtures() {
        let text = std::fs::read_to_string(&path).expect("fixture is UTF-8");
        let options = options_of(&text);
        let formatted = format_with(&text, &options)
            .unwrap_or_else(|| panic!("{} has syntax errors", path.display()));
        expect_test::expect_file![path.with_extension("formatted")].assert_eq(&formatted);
        assert_eq!(
            format_with(&formatted, &options).as_deref(),
            Some(formatted.as_str()),
            "{} is not idempotent",
            path.display()
        );
    }
}
