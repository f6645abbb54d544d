//! The invariants of the layering that docs/architecture.md states, read
//! off the manifests and sources: lower layers never depend on higher
//! ones, the IDE has no LSP types, and syntax, analysis and tracks do no
//! I/O except through the expression loader and the project-file search.

use std::path::{Path, PathBuf};

fn crates() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The names of the `[dependencies]` (not dev- or build-) of a crate.
fn dependencies(name: &str) -> Vec<String> {
    let manifest = std::fs::read_to_string(crates().join(name).join("Cargo.toml"))
        .unwrap_or_else(|e| panic!("{name}/Cargo.toml: {e}"));
    let mut in_section = false;
    let mut out = Vec::new();
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_section = line == "[dependencies]";
            continue;
        }
        if in_section && let Some((key, _)) = line.split_once('=') {
            let key = key.trim();
            out.push(key.strip_suffix(".workspace").unwrap_or(key).to_string());
        }
    }
    out
}

/// The source files of a crate, without their test modules (everything
/// from `#[cfg(test)]` on).
fn sources(name: &str) -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let mut dirs = vec![crates().join(name).join("src")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs")
                && !path.to_string_lossy().ends_with("_tests.rs")
            {
                let text = std::fs::read_to_string(&path).unwrap();
                let code = text.split("#[cfg(test)]").next().unwrap_or("").to_string();
                out.push((path, code));
            }
        }
    }
    out
}

#[test]
fn lower_layers_never_depend_on_higher_ones() {
    // Each layer and the workspace crates it may use (mimic-files is the
    // bounded file access below everything; the exporters and the preview
    // stand beside tracks, below the IDE).
    let layers: [(&str, &[&str]); 5] = [
        ("mimic-syntax", &["mimic-files"]),
        // The formatter works on the syntax tree alone.
        ("mimic-fmt", &["mimic-syntax"]),
        // The formatter's options are part of the configuration.
        (
            "mimic-analysis",
            &["mimic-syntax", "mimic-files", "mimic-fmt"],
        ),
        (
            "mimic-tracks",
            &["mimic-syntax", "mimic-analysis", "mimic-files"],
        ),
        (
            "mimic-ide",
            &[
                "mimic-syntax",
                "mimic-analysis",
                "mimic-tracks",
                "mimic-files",
                "mimic-fmt",
                "mimic-export",
                "mimic-preview",
            ],
        ),
    ];
    for (name, allowed) in layers {
        for dep in dependencies(name) {
            assert!(
                !dep.starts_with("mimic-") || allowed.contains(&dep.as_str()),
                "{name} depends on {dep}, a layer above it or beside it"
            );
        }
    }
}

#[test]
fn the_ide_has_no_lsp_types() {
    for dep in dependencies("mimic-ide") {
        assert!(!dep.contains("lsp"), "mimic-ide depends on {dep}");
    }
    for (path, code) in sources("mimic-ide") {
        for word in ["lsp_types", "tower_lsp", "lsp::", "ls_types"] {
            assert!(!code.contains(word), "{} mentions {word}", path.display());
        }
    }
}

#[test]
fn syntax_formatter_analysis_and_tracks_do_no_io_of_their_own() {
    // The only places that touch the file system: the loader of expression
    // files and the search for mimic.toml.
    let allowed = ["mimic-analysis/src/lib.rs", "mimic-analysis/src/config.rs"];
    for name in [
        "mimic-syntax",
        "mimic-fmt",
        "mimic-analysis",
        "mimic-tracks",
    ] {
        for (path, code) in sources(name) {
            let shown = path.to_string_lossy().replace('\\', "/");
            if allowed.iter().any(|a| shown.ends_with(a)) {
                continue;
            }
            for word in [
                "std::fs",
                "std::net",
                "std::process",
                "std::env::var",
                "File::open",
                "File::create",
                "OpenOptions",
                "stdin()",
                "stdout()",
                "stderr()",
            ] {
                assert!(!code.contains(word), "{shown} uses {word}");
            }
        }
    }
}

#[test]
fn every_crate_inherits_the_workspace_lints() {
    for entry in std::fs::read_dir(crates()).unwrap().flatten() {
        let manifest = entry.path().join("Cargo.toml");
        let Ok(text) = std::fs::read_to_string(&manifest) else {
            continue;
        };
        assert!(
            text.contains("[lints]\nworkspace = true"),
            "{} does not inherit [workspace.lints]",
            manifest.display()
        );
    }
}
