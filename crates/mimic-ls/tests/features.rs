//! End-to-end tests of the editor features and commands over JSON-RPC.

mod common;

use common::fixtures::*;
use common::{Client, file_uri, server_binary};
use serde_json::{Value, json};

#[test]
fn compile_writes_output_and_reports_errors() {
    let dir = project();
    let mut c = start(true);
    let (uri, _) = open(&mut c, dir.path(), "paper-table2.mimic");
    let out = dir.path().join("out/tracks.csv");
    std::fs::create_dir_all(out.parent().expect("parent")).expect("mkdir");
    let args = json!([{ "uri": uri, "format": "csv", "output": out.display().to_string() }]);
    let r = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": args }),
    );
    assert_eq!(r["written"], out.display().to_string());
    let csv = std::fs::read_to_string(&out).expect("written");
    assert!(
        csv.contains("jaw,") && csv.contains("eyelid_right,"),
        "{csv}"
    );

    let timeline = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.timeline", "arguments": [{ "uri": uri }] }),
    );
    assert!(
        timeline["text"]
            .as_str()
            .is_some_and(|t| t.contains("parallel")),
        "{timeline}"
    );
    let plot = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.plot", "arguments": [{ "uri": uri }] }),
    );
    let svg = plot["svg"].as_str().unwrap_or_default();
    assert!(svg.contains("<svg") && svg.contains("jaw"), "{plot}");

    let bad = open_text(
        &mut c,
        dir.path(),
        "bad.mimic",
        "main { jaw <in=1,value=1>; nope <min=1>; }\n",
    );
    let err = c
        .request(
            "workspace/executeCommand",
            json!({ "command": "mimic.compile", "arguments": [{ "uri": bad }] }),
        )
        .expect_err("a program with errors does not compile");
    assert_eq!(err["code"], -32803);
    assert!(
        err["message"]
            .as_str()
            .is_some_and(|m| m.contains("bad.mimic:1:")),
        "{err}"
    );
    // Without an argument: the program used last, the broken one.
    let recent = c.request(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": [] }),
    );
    let err = recent.expect_err("the recent program has errors");
    assert_eq!(err["code"], -32803);
    assert!(
        err["message"]
            .as_str()
            .is_some_and(|m| m.contains("bad.mimic:1:")),
        "{err}"
    );
    assert!(c.shutdown().success());
}

#[test]
fn rename_macro_updates_every_use() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = start(false);
    let text = "def blink { eyelid_left <in=0.1,out=0.1,value=1>; }\nmain {\n  blink;\n  jaw <in=1,value=0.5>;\n  blink;\n}\n";
    let uri = open_text(&mut c, dir.path(), "blink.mimic", text);
    let prep = c.call("textDocument/prepareRename", at(&uri, (2, 3)));
    assert_eq!(
        prep["start"],
        json!({ "line": 2, "character": 2 }),
        "{prep}"
    );
    let mut params = at(&uri, (2, 3));
    params["newName"] = json!("wink");
    let edit = c.call("textDocument/rename", params);
    let edits = edit["changes"][&uri]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert_eq!(edits.len(), 3, "{edit}");
    let renamed = apply_edits(text, &edits);
    assert_eq!(renamed, text.replace("blink", "wink"));
    // Not a renamable name: an error with a message.
    let mut params = at(&uri, (1, 1));
    params["newName"] = json!("x");
    let err = c
        .request("textDocument/rename", params)
        .expect_err("main is not renamable");
    assert!(
        err["message"].as_str().is_some_and(|m| !m.is_empty()),
        "{err}"
    );

    // Definition, references, highlights on the use.
    let def = c.call("textDocument/definition", at(&uri, (4, 3)));
    assert_eq!(
        def[0]["range"]["start"],
        json!({ "line": 0, "character": 4 }),
        "{def}"
    );
    let mut params = at(&uri, (4, 3));
    params["context"] = json!({ "includeDeclaration": true });
    let refs = c.call("textDocument/references", params);
    assert_eq!(refs.as_array().map_or(0, Vec::len), 3, "{refs}");
    let hl = c.call("textDocument/documentHighlight", at(&uri, (4, 3)));
    assert_eq!(hl.as_array().map_or(0, Vec::len), 3, "{hl}");
    assert!(c.shutdown().success());
}

#[test]
fn formatting_symbols_folds_and_more() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = start(false);
    let text = "def  b {eyelid_left<in=1,value=1>;}\nmain{\nb;\n   jaw <in=1,value=0.5>;\n}\n";
    let uri = open_text(&mut c, dir.path(), "fmt.mimic", text);
    let doc = json!({ "textDocument": { "uri": uri } });
    let mut params = doc.clone();
    params["options"] = json!({ "tabSize": 2, "insertSpaces": true });
    let edits = c.call("textDocument/formatting", params.clone());
    assert!(edits.as_array().is_some_and(|e| !e.is_empty()), "{edits}");
    params["range"] =
        json!({ "start": { "line": 1, "character": 0 }, "end": { "line": 4, "character": 1 } });
    c.call("textDocument/rangeFormatting", params);

    let symbols = c.call("textDocument/documentSymbol", doc.clone());
    let names = symbols.to_string();
    assert!(
        names.contains("\"b\"") && names.contains("main"),
        "{symbols}"
    );
    let folds = c.call("textDocument/foldingRange", doc.clone());
    assert!(
        folds
            .as_array()
            .is_some_and(|f| f.iter().any(|f| f["startLine"] == 1)),
        "{folds}"
    );
    let sel = c.call(
        "textDocument/selectionRange",
        json!({ "textDocument": { "uri": uri }, "positions": [{ "line": 3, "character": 4 }] }),
    );
    assert!(sel[0]["parent"].is_object(), "{sel}");
    let range =
        json!({ "start": { "line": 0, "character": 0 }, "end": { "line": 5, "character": 0 } });
    let hints = c.call(
        "textDocument/inlayHint",
        json!({ "textDocument": { "uri": uri }, "range": range }),
    );
    assert!(hints.is_array(), "{hints}");
    let tokens = c.call(
        "textDocument/semanticTokens/range",
        json!({ "textDocument": { "uri": uri }, "range": range }),
    );
    assert!(tokens["data"].is_array(), "{tokens}");
    assert!(c.shutdown().success());
}

#[test]
fn quick_fix_for_unknown_name() {
    let dir = project();
    // Under a profile, `blnk` is no parameter (the project file chooses it).
    std::fs::write(dir.path().join("mimic.toml"), "profile = \"paper\"\n").expect("mimic.toml");
    let mut c = start(false);
    let text = "def blink { eyelid_left <in=0.1,value=1>; }\nmain { blnk; }\n";
    let uri = open_text(&mut c, dir.path(), "fix.mimic", text);
    let diags = c.diagnostics(&uri, Some(1));
    let err = errors(&diags)
        .first()
        .map(|d| (*d).clone())
        .expect("unknown name error");
    let params = json!({ "textDocument": { "uri": uri }, "range": err["range"], "context": { "diagnostics": [err] } });
    let actions = c.call("textDocument/codeAction", params);
    let fix = actions
        .as_array()
        .into_iter()
        .flatten()
        .find(|a| a["kind"] == "quickfix");
    let fix = fix.expect("a quick fix");
    assert_eq!(fix["diagnostics"][0]["code"], err["code"], "{fix}");
    let edits = fix["edit"]["changes"][&uri]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert!(
        apply_edits(text, &edits).contains("main { blink; }"),
        "{fix}"
    );
    // Both "Change to `blink`" and "Define `blnk` as a macro" are offered;
    // exactly one is preferred, the suggestion, so that a client may
    // apply it without asking.
    let preferred: Vec<&Value> = actions
        .as_array()
        .into_iter()
        .flatten()
        .filter(|a| a["isPreferred"] == true)
        .collect();
    assert_eq!(actions.as_array().map(Vec::len), Some(2), "{actions}");
    assert_eq!(preferred.len(), 1, "{actions}");
    assert_eq!(preferred[0]["title"], "Change to `blink`", "{actions}");
    assert!(c.shutdown().success());
}

/// Starts a server whose `method` queries panic (`MIMIC_LS_TEST_PANIC`),
/// asks it `method` on a small program and checks the answer and the log
/// line; the server goes on.
fn panicking_request_is_answered_and_logged(method: &str, what: &str, params: fn(&str) -> Value) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = Client::spawn_with_env(server_binary(), &[("MIMIC_LS_TEST_PANIC", what)]);
    c.initialize(false, Value::Null);
    let uri = open_text(
        &mut c,
        dir.path(),
        "p.mimic",
        "main { [ jaw <in=1,value=1>; ] }\n",
    );
    let err = c
        .request(method, params(&uri))
        .expect_err("the query panics");
    assert_eq!(err["code"], -32603, "{err}");
    assert!(
        err["message"].as_str().is_some_and(|m| m.contains(what)),
        "{err}"
    );
    let panicked = format!("{what} panicked");
    c.wait_for("window/logMessage", |p| {
        p["type"] == 1
            && p["message"]
                .as_str()
                .is_some_and(|m| m.contains(&panicked) && m.contains("MIMIC_LS_TEST_PANIC"))
    });
    // The server goes on: other requests and diagnostics still work.
    let items = c.call("textDocument/completion", at(&uri, (0, 11)));
    assert!(items.is_array(), "{items}");
    assert!(errors(&c.diagnostics(&uri, Some(1))).is_empty());
    assert!(c.shutdown().success());
}

#[test]
fn a_panicking_request_is_answered_and_logged() {
    panicking_request_is_answered_and_logged("textDocument/hover", "hover", |uri| at(uri, (0, 10)));
}

/// The code lenses are answered past tower-lsp-server (`mimic_ls::direct`),
/// with the same answer and log line.
#[test]
fn a_panicking_code_lens_request_is_answered_and_logged() {
    panicking_request_is_answered_and_logged(
        "textDocument/codeLens",
        "codeLens",
        |uri| json!({ "textDocument": { "uri": uri } }),
    );
}

#[test]
fn compile_exports_live_link_and_gltf() {
    let dir = project();
    let mut c = start(true);
    let (uri, _) = open(&mut c, dir.path(), "paper-table2.mimic");
    let take = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": [{ "uri": uri, "format": "livelink" }] }),
    );
    let text = take["text"].as_str().unwrap_or_default();
    assert!(
        text.starts_with("Timecode,BlendShapeCount,EyeBlinkLeft,"),
        "{take}"
    );
    let gltf = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": [{ "uri": uri, "format": "gltf" }] }),
    );
    let doc: Value = serde_json::from_str(gltf["text"].as_str().unwrap_or_default()).expect("JSON");
    assert_eq!(doc["animations"][0]["name"], "paper-table2");
    let out = dir.path().join("face.glb");
    let r = c.call(
        "workspace/executeCommand",
        json!({ "command": "mimic.compile", "arguments": [{ "uri": uri, "format": "gltf", "output": "face.glb" }] }),
    );
    assert_eq!(r["written"], out.display().to_string());
    let bytes = std::fs::read(&out).expect("written");
    assert!(bytes.starts_with(b"glTF"), "a binary .glb");
    assert!(c.shutdown().success());
}

/// The edits that format the document at `uri` with the editor's options.
fn format_edits(c: &mut Client, uri: &str, tab_size: u32, insert_spaces: bool) -> Value {
    c.call(
        "textDocument/formatting",
        json!({
            "textDocument": { "uri": uri },
            "options": { "tabSize": tab_size, "insertSpaces": insert_spaces },
        }),
    )
}

#[test]
fn formatting_follows_the_editor_below_the_format_table() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = start(false);
    let uri = open_text(
        &mut c,
        dir.path(),
        "fmt.mimic",
        "main {\njaw <in=1, value=1>;\n}\n",
    );
    // Only the indentation of line 2 changes (the edit replaces the line
    // break and the indentation after it), as the editor asks.
    let indent = |edits: &Value| -> Vec<String> {
        let list = edits.as_array().cloned().unwrap_or_default();
        list.iter()
            .map(|e| e["newText"].as_str().unwrap_or("?").to_string())
            .collect()
    };
    assert_eq!(indent(&format_edits(&mut c, &uri, 4, true)), ["\n    "]);
    assert_eq!(indent(&format_edits(&mut c, &uri, 2, false)), ["\n\t"]);
    assert!(c.shutdown().success());

    // A project's [format] wins over the editor.
    std::fs::write(
        dir.path().join("mimic.toml"),
        "[format]\nindent_width = 3\n",
    )
    .expect("write");
    let mut c = start(false);
    let uri = open_text(
        &mut c,
        dir.path(),
        "fmt.mimic",
        "main {\njaw <in=1, value=1>;\n}\n",
    );
    assert_eq!(indent(&format_edits(&mut c, &uri, 8, true)), ["\n   "]);
    assert!(c.shutdown().success());
}

#[test]
fn signature_help_links_workspace_symbols_and_code_links() {
    let dir = project();
    let mut c = Client::spawn(server_binary());
    let caps = c.initialize(
        false,
        json!({ "mimic": { "profile": "", "docsUrl": "https://example.org/mimic/{code}.html" } }),
    );
    let caps = &caps["capabilities"];
    assert_eq!(caps["workspaceSymbolProvider"], true, "{caps}");
    assert_eq!(
        caps["documentLinkProvider"]["resolveProvider"], false,
        "{caps}"
    );
    assert!(
        caps["signatureHelpProvider"]["triggerCharacters"]
            .to_string()
            .contains('<')
    );

    let text = "defxpr smile \"smile.xpr\"\ndef blink { eyelid_left <in=0.1,value=1>; }\nmain { smile; blink; jaw <in=1, value=0.5>; jaw <in=1, right, value=1>; }\n";
    let uri = open_text(&mut c, dir.path(), "links.mimic", text);
    let other = open_text(
        &mut c,
        dir.path(),
        "other.mimic",
        "def blank { jaw <in=1,value=0>; }\nmain { blank; }\n",
    );

    // The value of a fade's `< >`: the fade's parameters, `value=` active.
    let col = text
        .lines()
        .nth(2)
        .and_then(|l| l.find("0.5"))
        .expect("0.5") as u32
        + 1;
    let help = c.call("textDocument/signatureHelp", at(&uri, (2, col)));
    let signature = &help["signatures"][0];
    let label = signature["label"].as_str().unwrap_or_default();
    assert!(label.starts_with("jaw: a fade <"), "{help}");
    let active = help["activeParameter"].as_u64().expect("active") as usize;
    let offsets = &signature["parameters"][active]["label"];
    let (a, b) = (
        offsets[0].as_u64().unwrap_or(0) as usize,
        offsets[1].as_u64().unwrap_or(0) as usize,
    );
    assert_eq!(&label[a..b], "value=", "{help}");
    let outside = c.call("textDocument/signatureHelp", at(&uri, (2, 8)));
    assert!(outside.is_null(), "{outside}");

    // The `defxpr` file name links to the file beside the program.
    let links = c.call(
        "textDocument/documentLink",
        json!({ "textDocument": { "uri": uri } }),
    );
    assert_eq!(
        links[0]["range"]["start"],
        json!({ "line": 0, "character": 14 }),
        "{links}"
    );
    assert_eq!(
        links[0]["target"],
        file_uri(&dir.path().join("smile.xpr")),
        "{links}"
    );

    // Symbols of every open program, by fuzzy name.
    let found = c.call("workspace/symbol", json!({ "query": "bl" }));
    let mut names: Vec<(String, String)> = found
        .as_array()
        .into_iter()
        .flatten()
        .map(|s| {
            (
                s["name"].as_str().unwrap_or_default().to_owned(),
                s["location"]["uri"].as_str().unwrap_or_default().to_owned(),
            )
        })
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ("blank".to_owned(), other.clone()),
            ("blink".to_owned(), uri.clone())
        ],
        "{found}"
    );

    // Diagnostics link to the documentation of their code.
    let diags = c.diagnostics(&uri, Some(1));
    let right = diags
        .iter()
        .find(|d| d["code"] == "E0208")
        .expect("E0208 on right");
    assert_eq!(
        right["codeDescription"]["href"], "https://example.org/mimic/E0208.html",
        "{right}"
    );
    assert!(c.shutdown().success());
}

/// Code lenses are written past tower-lsp-server for open documents
/// (`mimic_ls::direct`); every other case keeps the protocol's answers.
#[test]
fn code_lens_answers_in_every_state() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = Client::spawn(server_binary());
    let lens_of = |uri: &str| json!({ "textDocument": { "uri": uri } });
    let early = c
        .request("textDocument/codeLens", lens_of("file:///nowhere.mimic"))
        .expect_err("not initialised");
    assert_eq!(early["code"], -32002, "{early}");
    c.initialize(false, Value::Null);
    let text = "def b [ jaw <in=1, value=1>; ]\nmain {\n  b;\n  [ jaw <in=2, value=0.5>; ]\n}\n";
    let uri = open_text(&mut c, dir.path(), "p.mimic", text);
    let lenses = c.call("textDocument/codeLens", lens_of(&uri));
    assert_eq!(
        lens_titles(&lenses),
        [
            "def b · 1 use · parallel · 0 s → 1 s (1 s)",
            "main · 3 s · ▶ preview",
            "parallel · 1 s → 3 s (2 s)"
        ],
        "{lenses}"
    );
    assert_eq!(
        lenses[1]["range"]["start"],
        json!({ "line": 1, "character": 0 })
    );
    // A document that is not open has none.
    let closed = c.call(
        "textDocument/codeLens",
        lens_of(&file_uri(&dir.path().join("other.mimic"))),
    );
    assert_eq!(closed, Value::Null);
    // Parameters that are not a CodeLensParams: tower-lsp-server's error.
    let bad = c
        .request("textDocument/codeLens", json!({ "textDocument": 7 }))
        .expect_err("invalid params");
    assert_eq!(bad["code"], -32602, "{bad}");
    c.call("shutdown", Value::Null);
    let late = c
        .request("textDocument/codeLens", lens_of(&uri))
        .expect_err("after shutdown");
    assert_eq!(late["code"], -32600, "{late}");
    c.notify("exit", Value::Null);
}
