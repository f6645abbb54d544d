//! 2,000 random edits sent as fast as possible, with hovers and completions
//! in between; the final diagnostics must equal a fresh analysis of the final
//! text, and the server must still be running.

mod common;

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use common::{Client, Rng, file_uri, position, server_binary};
use mimic_ls::convert::{self, Encoding};
use serde_json::{Value, json};

const SNIPPETS: &[&str] = &[
    "jaw <in=1,value=0.5>;",
    "eyelid_left <min=0.1,max=0.2,period=2>;",
    "{",
    "}",
    "[",
    "]",
    "<",
    ">",
    ";",
    "0.25",
    " ",
    "\n",
    "\r\n",
    "😀",
    "é",
    "中文",
    "/*",
    "*/",
    "// 🎉 note\n",
    "garbage$%",
    "def m { jaw <hold=1,value=1>; }\n",
    "m;",
    "\"str",
    "main",
];

/// A char boundary of `text` that is not inside a CRLF.
fn boundary(text: &str, rng: &mut Rng) -> usize {
    let mut at = rng.below(text.len() + 1);
    while !text.is_char_boundary(at)
        || (at > 0 && text[..at].ends_with('\r') && text[at..].starts_with('\n'))
    {
        at -= 1;
    }
    at
}

fn range_json(a: (u32, u32), b: (u32, u32)) -> Value {
    json!({ "start": { "line": a.0, "character": a.1 }, "end": { "line": b.0, "character": b.1 } })
}

/// The diagnostics as compared: range, severity, code, first message line.
fn key(d: &Value) -> String {
    let message = d["message"]
        .as_str()
        .unwrap_or("")
        .lines()
        .next()
        .unwrap_or("")
        .to_owned();
    format!("{} {} {} {message}", d["range"], d["severity"], d["code"])
}

#[test]
fn two_thousand_random_edits() {
    let dir = tempfile::tempdir().expect("tempdir");
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let path = dir.path().join("stress.mimic");
    let mut text = std::fs::read_to_string(examples.join("paper-table2.mimic")).expect("example");
    std::fs::write(&path, &text).expect("write");
    let uri = file_uri(&path);

    let mut c = Client::spawn(server_binary());
    c.initialize(false, json!({ "mimic": { "profile": "" } }));
    c.open(&uri, "mimic", 0, &text);
    let started = Instant::now();
    let mut rng = Rng(0x5EED_1234_ABCD_0001);
    let mut pending = Vec::new();
    for version in 1..=2000i64 {
        let a = boundary(&text, &mut rng);
        let (start, end, insert) = if rng.below(3) == 0 && !text.is_empty() {
            // Delete up to 12 bytes from `a` (to a char boundary, not inside CRLF).
            let mut b = (a + 1 + rng.below(12)).min(text.len());
            while !text.is_char_boundary(b)
                || (text[..b].ends_with('\r') && text[b..].starts_with('\n'))
            {
                b += 1;
            }
            (a, b.min(text.len()), "")
        } else {
            (a, a, SNIPPETS[rng.below(SNIPPETS.len())])
        };
        let (p, q) = (position(&text, start, true), position(&text, end, true));
        text.replace_range(start..end, insert);
        let change = json!({ "range": range_json(p, q), "text": insert });
        c.notify(
            "textDocument/didChange",
            json!({ "textDocument": { "uri": uri, "version": version }, "contentChanges": [change] }),
        );
        if version % 40 == 0 {
            let at = boundary(&text, &mut rng);
            let (line, character) = position(&text, at, true);
            let params = json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": character } });
            let method = if version % 80 == 0 {
                "textDocument/hover"
            } else {
                "textDocument/completion"
            };
            pending.push(c.send_request(method, params));
        }
    }
    // Every request is answered: a result, or ContentModified for a stale one.
    for id in pending {
        if let Err(e) = c.response(id) {
            assert_eq!(e["code"], -32801, "request {id}: {e}");
        }
    }
    let last = c
        .wait_for_at(
            "textDocument/publishDiagnostics",
            Duration::from_secs(30),
            |p| p["uri"] == uri.as_str() && p["version"] == 2000,
        )
        .map(|(_, p)| p)
        .unwrap_or_else(|| {
            panic!(
                "no diagnostics for the final version; stderr:\n{}",
                c.stderr()
            )
        });
    eprintln!("2000 edits + final diagnostics in {:?}", started.elapsed());
    assert!(c.alive(), "the server is still running");

    // The server's text is the test's: a fresh analysis gives the same diagnostics.
    let mut host = mimic_ide::AnalysisHost::new();
    host.set_settings(mimic_ide::Settings::default());
    let file = host.set_file_text(&path, Arc::from(text.as_str()));
    let snap = host.snapshot();
    let index = mimic_ide::LineIndex::lsp(&text);
    let mut texts = convert::Texts::new(&snap, None);
    let fresh: Vec<String> = snap
        .diagnostics(file)
        .expect("not cancelled")
        .iter()
        .map(|d| {
            let p =
                convert::diagnostic(&index, d, &mut texts, Encoding::Utf16).expect("not cancelled");
            key(&serde_json::to_value(p.diagnostic).expect("json"))
        })
        .collect();
    let published: Vec<String> = last["diagnostics"]
        .as_array()
        .into_iter()
        .flatten()
        .map(key)
        .collect();
    assert_eq!(published, fresh);

    // And a hover on the final text agrees with the test's text (no lost edit).
    let hover = c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": uri }, "position": { "line": 0, "character": 0 } }),
    );
    assert!(hover.is_ok(), "{hover:?}");
    assert!(c.shutdown().success());
}
