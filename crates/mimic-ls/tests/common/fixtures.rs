//! Helpers shared by the end-to-end tests: projects in temp dirs, a started
//! server, documents opened from disk, JSON shorthands.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::{Client, file_uri, server_binary};

/// The repository's `examples/` folder.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// A temp dir holding copies of the examples (program and `smile.xpr`).
pub fn project() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("tempdir");
    for name in ["paper-table2.mimic", "paper-figure3.mimic", "smile.xpr"] {
        std::fs::copy(examples().join(name), dir.path().join(name)).expect("copy example");
    }
    dir
}

/// A server initialized with explicit settings (no profile), offering
/// UTF-8 too if `utf8`.
pub fn start(utf8: bool) -> Client {
    let mut c = Client::spawn(server_binary());
    c.initialize(
        utf8,
        json!({ "mimic": { "profile": "", "rate": 60, "inlayHints": { "enable": true } } }),
    );
    c
}

/// Opens `name` of `dir` (its text from disk); returns URI and text.
pub fn open(c: &mut Client, dir: &Path, name: &str) -> (String, String) {
    let path = dir.join(name);
    let text = std::fs::read_to_string(&path).expect("read");
    let uri = file_uri(&path);
    let lang = if name.ends_with(".xpr") {
        "mimic-xpr"
    } else {
        "mimic"
    };
    c.open(&uri, lang, 1, &text);
    (uri, text)
}

/// Writes `text` as `name` in `dir` and opens it.
pub fn open_text(c: &mut Client, dir: &Path, name: &str, text: &str) -> String {
    std::fs::write(dir.join(name), text).expect("write");
    open(c, dir, name).0
}

/// The titles of the code lenses of a `textDocument/codeLens` answer.
pub fn lens_titles(lenses: &Value) -> Vec<&str> {
    lenses
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|l| l["command"]["title"].as_str())
        .collect()
}

/// The errors (severity 1) among `diags`.
pub fn errors(diags: &[Value]) -> Vec<&Value> {
    diags.iter().filter(|d| d["severity"] == 1).collect()
}

/// `TextDocumentPositionParams` JSON.
pub fn at(uri: &str, (line, character): (u32, u32)) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": character } })
}

/// Applies LSP text edits (UTF-16 positions, on a text with LF lines) to `text`.
pub fn apply_edits(text: &str, edits: &[Value]) -> String {
    let offset = |p: &Value| -> usize {
        let (line, col) = (
            p["line"].as_u64().unwrap_or(0) as usize,
            p["character"].as_u64().unwrap_or(0) as usize,
        );
        let start: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
        let mut units = 0;
        for (i, ch) in text[start..].char_indices() {
            if units >= col || ch == '\n' {
                return start + i;
            }
            units += ch.len_utf16();
        }
        text.len()
    };
    let mut spans: Vec<(usize, usize, String)> = edits
        .iter()
        .map(|e| {
            (
                offset(&e["range"]["start"]),
                offset(&e["range"]["end"]),
                e["newText"].as_str().unwrap_or("").to_owned(),
            )
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse(s.0));
    let mut out = text.to_owned();
    for (s, e, t) in spans {
        out.replace_range(s..e, &t);
    }
    out
}
