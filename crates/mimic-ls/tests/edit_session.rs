//! A 2,000-edit session over stdio on a mid-size program: random, seeded
//! edits sent as they come; after every 100 the last published diagnostics
//! must equal those of a fresh analysis of the text (a new host, as
//! `mimic check` analyses a file), positions included. And positions of
//! diagnostics and hovers on texts with LF, CRLF, lone CR, tabs and
//! astral-plane characters, in every negotiated encoding.

mod common;

#[path = "../benches/support/program.rs"]
#[allow(dead_code)]
mod program;

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use common::{Client, Rng, file_uri, server_binary};
use mimic_ide::LineIndex;
use mimic_ls::convert::{self, Encoding};
use serde_json::{Value, json};

const SNIPPETS: &[&str] = &[
    "5",
    "0.",
    " ",
    "\n",
    "\r\n",
    "\r",
    "\t",
    ";",
    "<",
    ">",
    "{",
    "}",
    "[",
    "]",
    "jaw <in=1,value=0.5>;",
    "blink;",
    "nod;",
    "blnk;",
    "😀",
    "𝄞",
    "é",
    "// note\n",
    "/*",
    "*/",
];

/// Where a column in `enc` of a character counts.
fn width(c: char, enc: Encoding) -> u32 {
    match enc {
        Encoding::Utf8 => c.len_utf8() as u32,
        Encoding::Utf16 => c.len_utf16() as u32,
        Encoding::Utf32 => 1,
    }
}

/// The LSP position of byte `at`, walking the characters (independent of
/// the line index).
fn position(text: &str, at: usize, enc: Encoding) -> (u32, u32) {
    let (mut line, mut col) = (0u32, 0u32);
    let mut chars = text[..at].chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\n' || (c == '\r' && chars.peek() != Some(&'\n')) {
            line += 1;
            col = 0;
        } else if c == '\r' {
            // The CR of a CRLF: part of the line break.
        } else {
            col += width(c, enc);
        }
    }
    (line, col)
}

fn range_json(a: (u32, u32), b: (u32, u32)) -> Value {
    json!({ "start": { "line": a.0, "character": a.1 }, "end": { "line": b.0, "character": b.1 } })
}

/// A char boundary of `text`, not inside a CRLF.
fn boundary(text: &str, rng: &mut Rng) -> usize {
    let mut at = rng.below(text.len() + 1);
    while !text.is_char_boundary(at)
        || (at > 0 && text[..at].ends_with('\r') && text[at..].starts_with('\n'))
    {
        at -= 1;
    }
    at
}

/// The diagnostics of a fresh host for `text` at `path` with the `mimic`
/// settings `settings`, as LSP JSON.
fn fresh(path: &Path, text: &str, enc: Encoding, settings: Value) -> Vec<Value> {
    let mut host = mimic_ide::AnalysisHost::new();
    let (settings, warnings) =
        mimic_ls::config::settings_from_json(&json!({ "mimic": settings })).expect("settings");
    assert!(warnings.is_empty(), "{warnings:?}");
    host.set_settings(settings);
    let file = host.set_file_text(path, Arc::from(text));
    let snap = host.snapshot();
    let index = LineIndex::lsp(text);
    let mut texts = convert::Texts::new(&snap, None);
    let uri_of = |f| tower_lsp_server::ls_types::Uri::from_file_path(host.path(f));
    snap.diagnostics(file)
        .expect("not cancelled")
        .iter()
        .map(|d| {
            let p = convert::diagnostic(&index, d, &mut texts, enc).expect("not cancelled");
            serde_json::to_value(p.finish(&uri_of)).expect("json")
        })
        .collect()
}

fn published(c: &mut Client, uri: &str, version: i64) -> Vec<Value> {
    let (_, p) = c
        .wait_for_at(
            "textDocument/publishDiagnostics",
            Duration::from_secs(60),
            |p| p["uri"] == uri && p["version"] == version,
        )
        .unwrap_or_else(|| panic!("no diagnostics for version {version}:\n{}", c.stderr()));
    p["diagnostics"].as_array().cloned().unwrap_or_default()
}

#[test]
fn two_thousand_edits_keep_the_diagnostics_of_a_fresh_analysis() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("session.mimic");
    let mut text = program::generate(700);
    std::fs::write(&path, &text).expect("write");
    let uri = file_uri(&path);
    let enc = Encoding::Utf16;

    let mut c = Client::spawn(server_binary());
    c.initialize(false, json!({ "mimic": { "profile": "" } }));
    c.open(&uri, "mimic", 0, &text);
    let none = || json!({ "profile": "" });
    assert_eq!(published(&mut c, &uri, 0), fresh(&path, &text, enc, none()));
    let mut rng = Rng(0x0DD_BA11_5EED_0008);
    for version in 1..=2000i64 {
        let a = boundary(&text, &mut rng);
        let (b, insert) = if rng.below(3) == 0 {
            let mut b = (a + 1 + rng.below(40)).min(text.len());
            while !text.is_char_boundary(b)
                || (text[..b].ends_with('\r') && text[b..].starts_with('\n'))
            {
                b += 1;
            }
            (b.min(text.len()), "")
        } else {
            (a, SNIPPETS[rng.below(SNIPPETS.len())])
        };
        let (p, q) = (position(&text, a, enc), position(&text, b, enc));
        text.replace_range(a..b, insert);
        let change = json!({ "range": range_json(p, q), "text": insert });
        c.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": uri, "version": version }, "contentChanges": [change] }),
        );
        if version % 100 == 0 {
            let got = published(&mut c, &uri, version);
            assert_eq!(
                got,
                fresh(&path, &text, enc, none()),
                "after {version} edits"
            );
        }
    }
    assert!(c.shutdown().success());
}

/// `blnk` (a misspelt macro) on the last line of each text, after a
/// comment with tabs and wide characters.
const TEXTS: &[(&str, &str)] = &[
    (
        "lf",
        "def blink { jaw <in=1,value=0.5>; }\n// \t😀 𝄞 é\nmain {\n\t\t𝄞; blnk;\n}\n",
    ),
    (
        "crlf",
        "def blink { jaw <in=1,value=0.5>; }\r\n// \t😀 𝄞 é\r\nmain {\r\n\t\t𝄞; blnk;\r\n}\r\n",
    ),
    // A line comment runs to the next LF (spec 1): block comments here.
    (
        "lone cr",
        "def blink { jaw <in=1,value=0.5>; }\r/* \t😀 𝄞 é */\rmain {\r\t\t𝄞; blnk;\r}\r",
    ),
    (
        "mixed",
        "def blink { jaw <in=1,value=0.5>; }\r\n/* \t😀 𝄞 é */\rmain {\n\t\t𝄞; blnk;\r\n}",
    ),
];

#[test]
fn positions_in_every_encoding_and_line_break() {
    for (enc, name) in [
        (Encoding::Utf8, "utf-8"),
        (Encoding::Utf16, "utf-16"),
        (Encoding::Utf32, "utf-32"),
    ] {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut c = Client::spawn(server_binary());
        let caps = json!({ "general": { "positionEncodings": [name] } });
        let init = c.call(
            "initialize",
            json!({ "processId": null, "rootUri": null, "capabilities": caps,
                    "initializationOptions": { "mimic": { "profile": "paper" } } }),
        );
        assert_eq!(init["capabilities"]["positionEncoding"], name);
        c.notify("initialized", json!({}));
        for (i, (label, text)) in TEXTS.iter().enumerate() {
            let path = dir.path().join(format!("t{i}.mimic"));
            let uri = file_uri(&path);
            c.open(&uri, "mimic", 1, text);
            let diags = published(&mut c, &uri, 1);
            let at = text.find("blnk").expect("blnk");
            let want = range_json(position(text, at, enc), position(text, at + 4, enc));
            let d = diags
                .iter()
                .find(|d| d["message"].as_str().is_some_and(|m| m.contains("`blnk`")))
                .unwrap_or_else(|| panic!("{name} {label}: no E0101 in {diags:?}"));
            assert_eq!(d["range"], want, "{name} {label}");
            let paper = json!({ "profile": "paper" });
            assert_eq!(diags, fresh(&path, text, enc, paper), "{name} {label}");
            // Hover on the fade inside `blink` (line 0, after the tabs of no line).
            let jaw = text.find("jaw").expect("jaw");
            let (line, col) = position(text, jaw + 1, enc);
            let hover = c.call(
                "textDocument/hover",
                json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": col } }),
            );
            let end = text.find("0.5>;").expect("fade") + "0.5>;".len();
            let want = range_json(position(text, jaw, enc), position(text, end, enc));
            assert_eq!(hover["range"], want, "{name} {label}: {hover}");
            // A hover after the astral characters of the last line lands on `blnk`.
            let (line, col) = position(text, at + 2, enc);
            let hover = c.call(
                "textDocument/hover",
                json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": col } }),
            );
            if let Some(r) = hover.get("range") {
                let start = &r["start"];
                assert_eq!(start["line"], line, "{name} {label}: {hover}");
            }
        }
        assert!(c.shutdown().success());
    }
}
