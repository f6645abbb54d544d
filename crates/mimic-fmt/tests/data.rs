//! Data-driven layout tests: every `test_data/*.mimic` file is formatted
//! and compared with the `.formatted` file next to it; the formatted text
//! formats to itself.
//!
//! Refresh the snapshots with `UPDATE_EXPECT=1 cargo test -p mimic-fmt`.

use std::path::{Path, PathBuf};

use mimic_fmt::format_text;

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

#[test]
fn fixtures_format_to_their_snapshots() {
    for path in fixtures() {
        let text = std::fs::read_to_string(&path).expect("fixture is UTF-8");
        let formatted =
            format_text(&text).unwrap_or_else(|| panic!("{} has syntax errors", path.display()));
        expect_test::expect_file![path.with_extension("formatted")].assert_eq(&formatted);
        assert_eq!(
            format_text(&formatted).as_deref(),
            Some(formatted.as_str()),
            "{} is not idempotent",
            path.display()
        );
    }
}
