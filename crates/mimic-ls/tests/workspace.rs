//! End-to-end tests of the files around a program and of clients that
//! name no document: expression files deleted or checked against a profile,
//! untitled documents in the workspace folder, `mimic.toml` errors published
//! in `mimic.toml`, commands without arguments (Helix), log texts and
//! work-done progress.
//!
//! `MIMIC_LS_TEST_BIN=/path/to/mimic-ls` runs them against another build.

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::{Client, file_uri, server_binary};
use serde_json::{Value, json};

fn binary() -> PathBuf {
    std::env::var_os("MIMIC_LS_TEST_BIN")
        .map_or_else(|| server_binary().to_path_buf(), PathBuf::from)
}

/// `initialize` with `root` as the workspace folder and `window` as the
/// client's window capabilities, then `initialized`.
fn start(env: &[(&str, &str)], root: Option<&Path>, window: Value) -> Client {
    let mut c = Client::spawn_with_env(&binary(), env);
    let folders = root.map(|r| json!([{ "uri": file_uri(r), "name": "project" }]));
    let params = json!({
        "processId": std::process::id(),
        "rootUri": root.map(file_uri),
        "workspaceFolders": folders,
        "capabilities": {
            "window": window,
            "textDocument": { "publishDiagnostics": { "relatedInformation": true } }
        },
        "initializationOptions": { "mimic": { "inlayHints": false } }
    });
    c.call("initialize", params);
    c.notify("initialized", json!({}));
    c
}

fn codes(diags: &[Value]) -> Vec<String> {
    diags
        .iter()
        .map(|d| {
            format!(
                "{}:{} {}",
                d["range"]["start"]["line"].as_u64().unwrap_or(99) + 1,
                d["range"]["start"]["character"].as_u64().unwrap_or(99) + 1,
                d["code"].as_str().unwrap_or("-")
            )
        })
        .collect()
}

/// Waits for a publication of `uri` whose diagnostics satisfy `pred`.
fn wait_diagnostics(c: &mut Client, uri: &str, pred: impl Fn(&[Value]) -> bool) -> Vec<Value> {
    let uri = uri.to_owned();
    let p = c.wait_for("textDocument/publishDiagnostics", move |p| {
        p["uri"] == uri.as_str() && pred(p["diagnostics"].as_array().map_or(&[], Vec::as_slice))
    });
    p["diagnostics"].as_array().cloned().unwrap_or_default()
}

fn has(diags: &[Value], code: &str) -> bool {
    diags.iter().any(|d| d["code"] == code)
}

const PROGRAM: &str = "defxpr smile \"smile.xpr\";\nmain { smile <in=1,value=1>; }\n";

#[test]
fn a_deleted_expression_file_loses_its_diagnostics() {
    let dir = tempfile::tempdir().expect("tempdir");
    let xpr = dir.path().join("smile.xpr");
    std::fs::write(&xpr, "jaw 0.5 0.6\n").expect("xpr");
    std::fs::write(dir.path().join("a.mimic"), PROGRAM).expect("program");
    let mut c = start(&[], Some(dir.path()), json!({}));
    let program = file_uri(&dir.path().join("a.mimic"));
    c.open(&program, "mimic", 1, PROGRAM);
    wait_diagnostics(&mut c, &file_uri(&xpr), |d| has(d, "E0401"));
    std::fs::remove_file(&xpr).expect("delete");
    let deleted = json!({ "changes": [{ "uri": file_uri(&xpr), "type": 3 }] });
    c.notify("workspace/didChangeWatchedFiles", deleted);
    // The program now says the file is missing; the file itself has nothing.
    wait_diagnostics(&mut c, &program, |d| has(d, "E0400"));
    let cleared = c.wait_for_at(
        "textDocument/publishDiagnostics",
        Duration::from_secs(10),
        |p| p["uri"] == file_uri(&xpr).as_str(),
    );
    let cleared = cleared.map(|(_, p)| p["diagnostics"].clone());
    assert_eq!(
        cleared,
        Some(json!([])),
        "the deleted file keeps diagnostics"
    );
}

#[test]
fn an_expression_file_is_checked_against_the_profile_when_the_program_opens() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("mimic.toml"), "profile = \"paper\"\n").expect("toml");
    let xpr = dir.path().join("smile.xpr");
    std::fs::write(&xpr, "jaw 0.5\nzygomatic 0.3\n").expect("xpr");
    let mut c = start(&[], Some(dir.path()), json!({}));
    let program = file_uri(&dir.path().join("a.mimic"));
    c.open(&program, "mimic", 1, PROGRAM);
    // No watch event: the first publication already has E0403.
    let first = c
        .wait_for_at(
            "textDocument/publishDiagnostics",
            Duration::from_secs(20),
            |p| p["uri"] == file_uri(&xpr).as_str(),
        )
        .map(|(_, p)| codes(p["diagnostics"].as_array().map_or(&[], Vec::as_slice)));
    assert_eq!(first, Some(vec!["2:1 E0403".to_owned()]));
    let on_program = c.diagnostics(&program, Some(1));
    assert!(has(&on_program, "E0404"), "{on_program:?}");
}

#[test]
fn an_untitled_document_reads_the_workspace_folder() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("smile.xpr"), "jaw 0.5\n").expect("xpr");
    std::fs::write(dir.path().join("mimic.toml"), "rate = 25\n").expect("toml");
    // The server runs elsewhere: nothing beside its working directory helps.
    let mut c = start(&[], Some(dir.path()), json!({}));
    let untitled = "untitled:Untitled-1";
    c.open(untitled, "mimic", 1, PROGRAM);
    let diags = c.diagnostics(untitled, Some(1));
    assert_eq!(codes(&diags), Vec::<String>::new(), "{diags:?}");
    let lenses = c.call(
        "textDocument/codeLens",
        json!({ "textDocument": { "uri": untitled } }),
    );
    let args: Vec<Value> = lenses
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|l| l["command"]["arguments"].as_array())
        .flatten()
        .cloned()
        .collect();
    assert!(!args.is_empty(), "no lens command: {lenses}");
    for a in &args {
        assert!(a.get("file").is_none(), "a made-up path in a lens: {a}");
        assert_eq!(a["uri"], untitled, "{a}");
    }
    // The project's mimic.toml applies: its rate.
    let tracks = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": [untitled] }),
    );
    let text = tracks["text"].as_str().unwrap_or_default();
    assert!(
        text.contains("\"rate\": 25") || text.contains("\"rate\":25"),
        "{}",
        &text[..text.len().min(200)]
    );
}

#[test]
fn project_file_errors_are_published_in_the_project_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let toml = dir.path().join("mimic.toml");
    std::fs::write(&toml, "rate = 30\nprofile = \"nope\"\n").expect("toml");
    let mut c = start(&[], Some(dir.path()), json!({}));
    let (a, b) = (
        file_uri(&dir.path().join("a.mimic")),
        file_uri(&dir.path().join("b.mimic")),
    );
    let text = "main { x <hold=1,value=1>; }\n";
    c.open(&a, "mimic", 1, text);
    c.open(&b, "mimic", 1, text);
    let on_a = c.diagnostics(&a, Some(1));
    assert!(
        !has(&on_a, "E0701"),
        "E0701 at 1:1 of the program: {on_a:?}"
    );
    let on_toml = wait_diagnostics(&mut c, &file_uri(&toml), |d| {
        d.iter().any(|d| {
            d["relatedInformation"]
                .as_array()
                .is_some_and(|r| r.len() == 2)
        })
    });
    assert_eq!(codes(&on_toml), ["1:1 E0701"]);
    let related: Vec<String> = on_toml[0]["relatedInformation"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|r| {
            format!(
                "{} {}",
                r["location"]["uri"].as_str().unwrap_or("-"),
                r["message"]
            )
        })
        .collect();
    assert_eq!(
        related,
        [
            format!("{a} \"`a.mimic` uses this project file\""),
            format!("{b} \"`b.mimic` uses this project file\""),
        ]
    );
    // Fixed on disk: the project file's error goes.
    std::fs::write(&toml, "rate = 30\n").expect("toml");
    let changed = json!({ "changes": [{ "uri": file_uri(&toml), "type": 2 }] });
    c.notify("workspace/didChangeWatchedFiles", changed);
    wait_diagnostics(&mut c, &file_uri(&toml), <[Value]>::is_empty);
}

/// A command request exactly as Helix's `:lsp-workspace-command` sends it.
fn command(c: &mut Client, name: &str, arguments: Option<Value>) -> Result<Value, Value> {
    let mut params = json!({ "command": name });
    if let Some(a) = arguments {
        params["arguments"] = a;
    }
    c.request("workspace/executeCommand", params)
}

#[test]
fn commands_without_arguments_act_on_the_recent_program() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = start(&[], Some(dir.path()), json!({}));
    let none = command(&mut c, "mimic.compile", None).map_err(|e| e["message"].clone());
    assert_eq!(
        none,
        Err(json!(
            "mimic.compile: no MIMIC program is open; open one, or pass its URI as the argument"
        ))
    );
    let (a, b) = (
        file_uri(&dir.path().join("a.mimic")),
        file_uri(&dir.path().join("b.mimic")),
    );
    c.open(&a, "mimic", 1, "main { jaw <in=1,value=1>; }\n");
    c.open(&b, "mimic", 1, "main { eyelid_left <in=2,value=1>; }\n");
    let tracks = |r: Result<Value, Value>| match r {
        Ok(v) => v["text"].as_str().map(str::to_owned).unwrap_or_default(),
        Err(e) => panic!("command failed: {e}"),
    };
    // b was opened last.
    let text = tracks(command(&mut c, "mimic.compile", None));
    assert!(
        text.contains("eyelid_left") && !text.contains("\"jaw\""),
        "{text}"
    );
    // Asking about a makes it the recent one.
    c.call(
        "textDocument/hover",
        json!({ "textDocument": { "uri": a }, "position": { "line": 0, "character": 8 } }),
    );
    let text = tracks(command(&mut c, "mimic.compile", Some(json!([null]))));
    assert!(text.contains("\"jaw\""), "{text}");
    // An edit of b makes it recent again; a bare URI names a document.
    c.edit(&b, 2, (0, 7), (0, 7), " ");
    let text = tracks(command(
        &mut c,
        "mimic.timeline",
        Some(json!([{ "format": "text" }])),
    ));
    assert!(text.contains("eyelid_left"), "{text}");
    let text = tracks(command(&mut c, "mimic.compile", Some(json!([a]))));
    assert!(text.contains("\"jaw\""), "{text}");
    let svg = command(&mut c, "mimic.plot", Some(json!([]))).map(|v| v["svg"].is_string());
    assert_eq!(svg, Ok(true));
    let url = command(&mut c, "mimic.preview", Some(json!([{ "quiet": true }])));
    assert!(url.as_ref().is_ok_and(|v| v["url"].is_string()), "{url:?}");
    let bad = command(&mut c, "mimic.compile", Some(json!([7]))).map_err(|e| e["message"].clone());
    let message = bad
        .err()
        .and_then(|m| m.as_str().map(str::to_owned))
        .unwrap_or_default();
    assert!(
        message.contains("the document's URI or an object"),
        "{message}"
    );
}

#[test]
fn a_repeated_version_is_logged_in_words() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = start(&[], Some(dir.path()), json!({}));
    let a = file_uri(&dir.path().join("a.mimic"));
    c.open(&a, "mimic", 59, "main { jaw <in=1,value=1>; }\n");
    c.edit(&a, 59, (0, 0), (0, 0), " ");
    let log = c.wait_for("window/logMessage", |p| {
        p["message"]
            .as_str()
            .is_some_and(|m| m.contains("version 59"))
    });
    let message = log["message"].as_str().unwrap_or_default().to_owned();
    assert!(
        !message.contains("Version {") && !message.contains("have:"),
        "{message}"
    );
    assert!(
        message.contains("the version the document already has"),
        "{message}"
    );
    c.edit("file:///never/opened.mimic", 3, (0, 0), (0, 0), "x");
    let log = c.wait_for("window/logMessage", |p| {
        p["message"]
            .as_str()
            .is_some_and(|m| m.contains("opened.mimic"))
    });
    let message = log["message"].as_str().unwrap_or_default().to_owned();
    assert!(
        !message.contains("NotOpen") && message.contains("is not open"),
        "{message}"
    );
}

const BIG: &str = "main { jaw <in=1,value=1>; eyelid_left <in=2,value=0.5>; }\n";

#[test]
fn slow_work_shows_progress_when_the_client_supports_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Every piece of work counts as slow.
    let env = [("MIMIC_LS_PROGRESS_AFTER_MS", "0")];
    let mut c = start(&env, Some(dir.path()), json!({ "workDoneProgress": true }));
    let a = file_uri(&dir.path().join("a.mimic"));
    c.open(&a, "mimic", 1, BIG);
    c.diagnostics(&a, Some(1));
    let created = c.server_request("window/workDoneProgress/create");
    let token = created["token"].clone();
    let begin = c.wait_for("$/progress", |p| p["value"]["kind"] == "begin");
    assert_eq!(begin["value"]["title"], "Analysing a.mimic");
    let t = token.clone();
    c.wait_for("$/progress", move |p| {
        p["token"] == t && p["value"]["kind"] == "end"
    });
    let done = command(&mut c, "mimic.compile", None);
    assert!(done.is_ok(), "{done:?}");
    let begin = c.wait_for("$/progress", |p| p["value"]["title"] == "Compiling a.mimic");
    let t = begin["token"].clone();
    assert_ne!(t, token);
    c.wait_for("$/progress", move |p| {
        p["token"] == t && p["value"]["kind"] == "end"
    });
    // The request's own token is used as it is.
    let params = json!({ "command": "mimic.plot", "arguments": [a], "workDoneToken": "mine" });
    assert!(c.request("workspace/executeCommand", params).is_ok());
    c.wait_for("$/progress", |p| {
        p["token"] == "mine" && p["value"]["kind"] == "end"
    });
}

#[test]
fn no_progress_without_the_capability() {
    let dir = tempfile::tempdir().expect("tempdir");
    let env = [("MIMIC_LS_PROGRESS_AFTER_MS", "0")];
    let mut c = start(&env, Some(dir.path()), json!({}));
    let a = file_uri(&dir.path().join("a.mimic"));
    c.open(&a, "mimic", 1, BIG);
    c.diagnostics(&a, Some(1));
    assert!(command(&mut c, "mimic.compile", Some(json!([a]))).is_ok());
    // The answer came after any progress would have been sent.
    let progress = c.wait_for_at("$/progress", Duration::from_millis(300), |_| true);
    assert!(progress.is_none(), "{progress:?}");
    assert!(
        !c.server_requests
            .iter()
            .any(|r| r["method"] == "window/workDoneProgress/create"),
        "{:?}",
        c.server_requests
    );
}
