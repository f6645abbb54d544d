//! End-to-end tests: the real `mimic-ls --stdio` binary over JSON-RPC —
//! initialization, documents and edits, encodings, files on disk, settings,
//! exit.

mod common;

use std::process::Command;
use std::time::Duration;

use common::fixtures::*;
use common::{Client, file_uri, position, server_binary};
use serde_json::{Value, json};

#[test]
fn initialize_negotiates_utf16_only() {
    let mut c = Client::spawn(server_binary());
    let r = c.initialize(false, Value::Null);
    let caps = &r["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    assert_eq!(caps["textDocumentSync"]["change"], 2, "incremental sync");
    assert_eq!(caps["renameProvider"]["prepareProvider"], true);
    assert!(
        caps["semanticTokensProvider"]["legend"]["tokenTypes"]
            .as_array()
            .is_some_and(|t| !t.is_empty())
    );
    assert_eq!(caps["semanticTokensProvider"]["range"], true);
    let commands = caps["executeCommandProvider"]["commands"].to_string();
    for cmd in ["mimic.compile", "mimic.timeline", "mimic.plot"] {
        assert!(commands.contains(cmd), "{commands}");
    }
    assert_eq!(r["serverInfo"]["name"], "mimic-ls");
    assert!(c.shutdown().success());
}

#[test]
fn initialize_negotiates_utf8_when_offered() {
    let mut c = Client::spawn(server_binary());
    let r = c.initialize(true, Value::Null);
    assert_eq!(r["capabilities"]["positionEncoding"], "utf-8");
    // The file watchers are registered dynamically.
    let reg = c.server_request("client/registerCapability").to_string();
    assert!(
        reg.contains("**/*.xpr") && reg.contains("**/mimic.toml"),
        "{reg}"
    );
    assert!(c.shutdown().success());
}

#[test]
fn paper_table2_features() {
    let dir = project();
    let mut c = start(false);
    let (uri, text) = open(&mut c, dir.path(), "paper-table2.mimic");
    let diags = c.diagnostics(&uri, Some(1));
    assert!(errors(&diags).is_empty(), "{diags:?}");

    // Hover on the `[` of line 2 (0-based line 1).
    let col = text
        .lines()
        .nth(1)
        .and_then(|l| l.find('['))
        .expect("bracket") as u32;
    let hover = c.call("textDocument/hover", at(&uri, (1, col)));
    let md = hover["contents"]["value"].as_str().unwrap_or_default();
    assert!(
        md.contains("parallel") && md.contains("0 s → 132 s"),
        "{hover}"
    );

    let lenses = c.call(
        "textDocument/codeLens",
        json!({ "textDocument": { "uri": uri } }),
    );
    let titles = lens_titles(&lenses);
    assert!(!titles.is_empty(), "{lenses}");
    let commands: Vec<&str> = lenses
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|l| l["command"]["command"].as_str())
        .filter(|c| !c.is_empty())
        .collect();
    // Nine lenses: `main` and its eight groups.
    assert_eq!(titles.len(), 9, "{lenses}");
    // Only `main` runs a command: the preview; the lens's command runs as
    // it is (its argument carries the URI).
    assert_eq!(commands, ["mimic.preview"], "{lenses}");
    let lens = lenses
        .as_array()
        .into_iter()
        .flatten()
        .find(|l| l["command"]["command"] == "mimic.preview")
        .map(|l| l["command"].clone())
        .unwrap_or_default();
    assert_eq!(lens["arguments"][0]["uri"], uri, "{lens}");
    let run = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.preview", "arguments": lens["arguments"] }),
    );
    assert!(
        run["url"]
            .as_str()
            .is_some_and(|u| u.starts_with("http://127.0.0.1:")),
        "{run}"
    );

    // Completion inside the `< >` of a fade: fade parameters, no oscillation ones.
    let fade = "main { jaw <in=1,value=0.5,>; }\n";
    let fade_uri = open_text(&mut c, dir.path(), "fade.mimic", fade);
    let col = fade.find(",>").expect(",>") as u32 + 1;
    let items = c.call("textDocument/completion", at(&fade_uri, (0, col)));
    let labels: Vec<&str> = items
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|i| i["label"].as_str())
        .collect();
    assert!(labels.contains(&"hold"), "{labels:?}");
    assert!(!labels.contains(&"min"), "{labels:?}");
    // Each item is documented and inserted by a textEdit at the cursor.
    let hold = items
        .as_array()
        .into_iter()
        .flatten()
        .find(|i| i["label"] == "hold")
        .cloned()
        .unwrap_or_default();
    assert_eq!(hold["documentation"]["kind"], "markdown", "{hold}");
    assert_eq!(hold["textEdit"]["newText"], "hold=", "{hold}");
    assert_eq!(
        hold["textEdit"]["range"]["start"]["character"], col,
        "{hold}"
    );
    assert_eq!(hold["textEdit"]["range"]["end"]["character"], col, "{hold}");

    let compiled = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": [{ "uri": uri, "format": "json" }] }),
    );
    let tracks: Value =
        serde_json::from_str(compiled["text"].as_str().expect("text")).expect("json output");
    assert!(
        tracks["tracks"]["jaw"].is_array() && tracks["tracks"]["eyelid_right"].is_array(),
        "{tracks}"
    );

    let tokens = c.call(
        "textDocument/semanticTokens/full",
        json!({ "textDocument": { "uri": uri } }),
    );
    let data = tokens["data"].as_array().map_or(0, Vec::len);
    assert!(data > 0 && data.is_multiple_of(5), "{tokens}");
    assert!(c.shutdown().success());
}

#[test]
fn incremental_edits_introduce_then_clear_an_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = start(false);
    let uri = open_text(
        &mut c,
        dir.path(),
        "edit.mimic",
        "main {\n  jaw <in=1,value=0.5>;\n}\n",
    );
    assert!(errors(&c.diagnostics(&uri, Some(1))).is_empty());
    // Delete the `;` of line 2: a syntax error.
    c.edit(&uri, 2, (1, 22), (1, 23), "");
    let diags = c.diagnostics(&uri, Some(2));
    assert!(!errors(&diags).is_empty(), "{diags:?}");
    assert!(
        diags
            .iter()
            .all(|d| d["source"] == "mimic" && d["code"].is_string()),
        "{diags:?}"
    );
    c.edit(&uri, 3, (1, 22), (1, 22), ";");
    assert!(errors(&c.diagnostics(&uri, Some(3))).is_empty());
    // Closing clears the diagnostics.
    c.notify(
        "textDocument/didClose",
        json!({ "textDocument": { "uri": uri } }),
    );
    let cleared = c.wait_for("textDocument/publishDiagnostics", |p| {
        p["uri"] == uri.as_str() && p["version"].is_null()
    });
    assert_eq!(cleared["diagnostics"], json!([]));
    assert!(c.shutdown().success());
}

#[test]
fn utf16_edit_after_emoji_lands_in_place() {
    for utf8 in [false, true] {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut c = start(utf8);
        let text = "main { /* 😀 é */ jaw <in=1,value=0.5>; }\n";
        let uri = open_text(&mut c, dir.path(), "emoji.mimic", text);
        assert!(errors(&c.diagnostics(&uri, Some(1))).is_empty());
        // Replace `jaw` by `$jaw` (a stray character right after the comment).
        let at_jaw = text.find("jaw").expect("jaw");
        let (line, col) = position(text, at_jaw, !utf8);
        c.edit(&uri, 2, (line, col), (line, col), "$");
        let diags = c.diagnostics(&uri, Some(2));
        let e = errors(&diags);
        assert_eq!(e.len(), 1, "{diags:?}");
        assert_eq!(
            e[0]["range"]["start"],
            json!({ "line": line, "character": col }),
            "utf8={utf8} {diags:?}"
        );
        // Hover on `jaw`, now one column further, still finds it.
        let hover = c.call("textDocument/hover", at(&uri, (line, col + 2)));
        assert!(hover.to_string().contains("jaw"), "{hover}");
        assert!(c.shutdown().success());
    }
}

#[test]
fn watched_xpr_change_updates_diagnostics() {
    let dir = project();
    let mut c = start(false);
    let (uri, _) = open(&mut c, dir.path(), "paper-figure3.mimic");
    assert!(errors(&c.diagnostics(&uri, Some(1))).is_empty());
    let xpr = dir.path().join("smile.xpr");
    std::fs::write(&xpr, "zygomatic_major_left 0.8\nthis is not a line\n").expect("write xpr");
    let change = json!({ "changes": [{ "uri": file_uri(&xpr), "type": 2 }] });
    c.notify("workspace/didChangeWatchedFiles", change);
    let diags = c.diagnostics(&uri, None);
    assert!(!errors(&diags).is_empty(), "{diags:?}");
    // The expression file's own diagnostics are published too.
    let xpr_uri = file_uri(&xpr);
    let own = c.diagnostics(&xpr_uri, None);
    assert!(!errors(&own).is_empty(), "{own:?}");
    std::fs::copy(examples().join("smile.xpr"), &xpr).expect("restore");
    c.notify(
        "workspace/didChangeWatchedFiles",
        json!({ "changes": [{ "uri": xpr_uri, "type": 2 }] }),
    );
    assert!(errors(&c.diagnostics(&uri, None)).is_empty());
    assert!(c.shutdown().success());
}

#[test]
fn open_xpr_document_gets_diagnostics() {
    let dir = project();
    let mut c = start(false);
    let (uri, _) = open(&mut c, dir.path(), "paper-figure3.mimic");
    c.diagnostics(&uri, Some(1));
    let xpr = file_uri(&dir.path().join("smile.xpr"));
    c.open(
        &xpr,
        "mimic-xpr",
        1,
        "risorius_left 0.3\nrisorius_left 0.4\n",
    );
    let own = c.diagnostics(&xpr, Some(1));
    assert!(!errors(&own).is_empty(), "a repeated name: {own:?}");
    let program = c.diagnostics(&uri, Some(1));
    assert!(
        !errors(&program).is_empty(),
        "the program sees the open xpr: {program:?}"
    );
    // Hover on a line of the open `.xpr`: its level and the program using it.
    let hover = c.call("textDocument/hover", at(&xpr, (0, 15)));
    let md = hover["contents"]["value"].as_str().unwrap_or_default();
    assert!(
        md.contains("**level** `risorius_left` = 0.3") && md.contains("`paper-figure3.mimic` as"),
        "{hover}"
    );
    assert!(c.shutdown().success());
}

#[test]
fn configuration_change_refreshes_diagnostics() {
    let dir = project();
    let mut c = start(false);
    let (uri, _) = open(&mut c, dir.path(), "paper-table2.mimic");
    assert!(errors(&c.diagnostics(&uri, Some(1))).is_empty());
    // Under ARKit, `jaw` is no parameter.
    c.notify(
        "workspace/didChangeConfiguration",
        json!({ "settings": { "mimic": { "profile": "arkit" } } }),
    );
    let diags = c.diagnostics(&uri, Some(1));
    assert!(!errors(&diags).is_empty(), "{diags:?}");
    // Pull model: null settings, then workspace/configuration is asked.
    c.config = json!({ "profile": "" });
    c.notify(
        "workspace/didChangeConfiguration",
        json!({ "settings": null }),
    );
    assert!(errors(&c.diagnostics(&uri, Some(1))).is_empty());
    c.server_request("workspace/inlayHint/refresh");
    assert!(c.shutdown().success());
}

#[test]
fn requests_on_unknown_documents_are_empty() {
    let mut c = start(false);
    assert_eq!(
        c.call("textDocument/hover", at("file:///nope.mimic", (0, 0))),
        Value::Null
    );
    let bad = c.request(
        "workspace/executeCommand",
        json!({ "command": "mimic.plot", "arguments": [{ "uri": "file:///nope.mimic" }] }),
    );
    assert!(bad.is_err());
    assert!(c.shutdown().success());
}

#[test]
fn exit_codes_and_flags() {
    let mut c = Client::spawn(server_binary());
    c.initialize(false, Value::Null);
    c.notify("exit", Value::Null);
    let status = c.wait_exit(Duration::from_secs(10)).expect("exits");
    assert_eq!(status.code(), Some(1), "exit without shutdown");

    let bin = server_binary();
    let out = Command::new(bin).arg("--version").output().expect("run");
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).starts_with("mimic-ls "));
    let out = Command::new(bin).arg("--help").output().expect("run");
    assert!(out.status.success() && String::from_utf8_lossy(&out.stdout).contains("--stdio"));
    let out = Command::new(bin).arg("--bogus").output().expect("run");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("Usage"));
}
