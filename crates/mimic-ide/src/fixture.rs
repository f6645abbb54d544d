//! Test fixtures: programs with `$0` cursor markers, optionally several
//! files (`//- /name` headers), loaded into a host.

use std::path::PathBuf;
use std::sync::Arc;

use crate::{AnalysisHost, FileId, IdeDiagnostic, Snapshot, TextEdit};

/// The folder of fixture files (it does not exist on disk).
pub(crate) const ROOT: &str = "/mimic-fixture";

/// A host loaded with fixture files.
pub(crate) struct Fixture {
    /// The host.
    pub(crate) host: AnalysisHost,
    /// The file with the markers (or the first file).
    pub(crate) file: FileId,
    /// The offsets of the `$0` markers, removed from the text.
    pub(crate) offsets: Vec<u32>,
    /// The text of `file` without markers.
    pub(crate) text: String,
}

impl Fixture {
    /// One program `main.mimic`, or several files when `spec` starts with
    /// `//- /name` lines.
    pub(crate) fn new(spec: &str) -> Fixture {
        let mut host = AnalysisHost::new();
        let sections: Vec<(String, String)> = if spec.starts_with("//- ") {
            spec.split("//- ")
                .filter(|s| !s.is_empty())
                .map(|s| {
                    let (name, body) = s.split_once('\n').unwrap_or((s, ""));
                    (
                        name.trim().trim_start_matches('/').to_string(),
                        body.to_string(),
                    )
                })
                .collect()
        } else {
            vec![("main.mimic".to_string(), spec.to_string())]
        };
        // Expression and project files first, so that programs find them.
        let mut order: Vec<usize> = (0..sections.len()).collect();
        order.sort_by_key(|&i| sections[i].0.ends_with(".mimic"));
        let mut loaded = vec![None; sections.len()];
        for i in order {
            let (name, body) = &sections[i];
            let mut text = body.clone();
            let mut offsets = Vec::new();
            while let Some(at) = text.find("$0") {
                offsets.push(at as u32);
                text.replace_range(at..at + 2, "");
            }
            let id = host.set_file_text(&path(name), Arc::from(text.as_str()));
            loaded[i] = Some((id, offsets, text));
        }
        let marked = loaded
            .iter()
            .position(|l| l.as_ref().is_some_and(|(_, o, _)| !o.is_empty()))
            .or_else(|| {
                sections
                    .iter()
                    .position(|(name, _)| name.ends_with(".mimic"))
            })
            .unwrap_or(0);
        let main = loaded.swap_remove(marked);
        let (file, offsets, text) = main.unwrap_or((FileId(0), Vec::new(), String::new()));
        Fixture {
            host,
            file,
            offsets,
            text,
        }
    }

    /// A snapshot of the host.
    pub(crate) fn snap(&self) -> Snapshot {
        self.host.snapshot()
    }

    /// The first marker.
    pub(crate) fn offset(&self) -> u32 {
        self.offsets.first().copied().unwrap_or(0)
    }

    /// The range between the first two markers (or at the first).
    pub(crate) fn range(&self) -> (u32, u32) {
        match self.offsets.as_slice() {
            [a, b, ..] => (*a, *b),
            [a] => (*a, *a),
            [] => (0, self.text.len() as u32),
        }
    }

    /// The file name of an id, relative to the fixture folder.
    pub(crate) fn name(&self, file: FileId) -> String {
        let path = self.host.path(file);
        path.strip_prefix(ROOT)
            .map(|p| p.display().to_string())
            .unwrap_or_else(|_| path.display().to_string())
    }
}

/// The path of a fixture file.
pub(crate) fn path(name: &str) -> PathBuf {
    PathBuf::from(ROOT).join(name)
}

/// Diagnostics as text, one per line, with the ranged text.
pub(crate) fn render_diagnostics(f: &Fixture, file: FileId) -> String {
    let diagnostics = f.snap().diagnostics(file).unwrap_or_default();
    render_diagnostic_list(f, &diagnostics)
}

/// A list of diagnostics as text.
pub(crate) fn render_diagnostic_list(f: &Fixture, diagnostics: &[IdeDiagnostic]) -> String {
    let mut out = String::new();
    for d in diagnostics {
        out.push_str(&format!(
            "{}..{} {:?} {} {}{}\n",
            d.range.0,
            d.range.1,
            d.severity,
            d.code,
            d.message,
            if d.unnecessary { " (unnecessary)" } else { "" }
        ));
        if let Some(help) = &d.help {
            out.push_str(&format!("  help: {help}\n"));
        }
        for (at, message) in &d.related {
            out.push_str(&format!(
                "  related {}..{} in {}: {message}\n",
                at.range.0,
                at.range.1,
                f.name(at.file)
            ));
        }
    }
    out
}

/// `text` with `edits` applied (sorted, non-overlapping).
pub(crate) fn apply_edits(text: &str, edits: &[TextEdit]) -> String {
    let mut edits = edits.to_vec();
    edits.sort_by_key(|e| e.range);
    let mut out = String::new();
    let mut at = 0usize;
    for edit in edits {
        let (a, b) = (edit.range.0 as usize, edit.range.1 as usize);
        assert!(a >= at, "overlapping edits");
        out.push_str(&text[at..a]);
        out.push_str(&edit.new_text);
        at = b;
    }
    out.push_str(&text[at..]);
    out
}

/// `text` with `⟦` and `⟧` around each range.
pub(crate) fn mark_ranges(text: &str, ranges: &[(u32, u32)]) -> String {
    let mut marks: Vec<(usize, bool)> = Vec::new();
    for &(a, b) in ranges {
        marks.push((a as usize, true));
        marks.push((b as usize, false));
    }
    // Closing marks before opening ones at the same offset.
    marks.sort_by_key(|&(at, open)| (at, open));
    let mut out = String::new();
    let mut at = 0;
    for (offset, open) in marks {
        out.push_str(&text[at..offset]);
        out.push(if open { '⟦' } else { '⟧' });
        at = offset;
    }
    out.push_str(&text[at..]);
    out
}
