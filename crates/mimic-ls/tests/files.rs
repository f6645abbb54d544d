//! End-to-end tests of what the server may read (spec §4 "What may be
//! read"): a named pipe, `/dev/zero` and files outside the project never
//! hang it or show up in its answers; a stuck read is abandoned after 2 s
//! and delays only the documents that name the file; the `allowRead` and
//! `maxFileBytes` settings apply.
//!
//! `MIMIC_LS_TEST_BIN=/path/to/mimic-ls` runs them against another build
//! (the stuck-read test needs a build with the `test-hooks` feature).

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::{Client, file_uri, server_binary};
use serde_json::{Value, json};

fn binary() -> PathBuf {
    std::env::var_os("MIMIC_LS_TEST_BIN")
        .map_or_else(|| server_binary().to_path_buf(), PathBuf::from)
}

/// `initialize` with `root` as the workspace folder and `settings` as the
/// `mimic` section, then `initialized`.
fn start(env: &[(&str, &str)], root: &Path, settings: Value) -> Client {
    let mut c = Client::spawn_with_env(&binary(), env);
    let params = json!({
        "processId": std::process::id(),
        "rootUri": file_uri(root),
        "workspaceFolders": [{ "uri": file_uri(root), "name": "project" }],
        "capabilities": {},
        "initializationOptions": { "mimic": settings }
    });
    c.call("initialize", params);
    c.notify("initialized", json!({}));
    c
}

/// A canonical temporary folder.
fn folder() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = std::fs::canonicalize(dir.path()).expect("canonical");
    (dir, path)
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(status.success(), "mkfifo {}", path.display());
}

/// Opens `name` with `text` (written to disk too) in `dir`; its URI.
fn open(c: &mut Client, dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    let uri = file_uri(&path);
    c.open(&uri, "mimic", 1, text);
    uri
}

fn codes(diags: &[Value]) -> Vec<String> {
    diags
        .iter()
        .map(|d| d["code"].as_str().unwrap_or("-").to_owned())
        .collect()
}

/// The first publication of `uri` (with its arrival time).
fn first_diagnostics(c: &mut Client, uri: &str, timeout: Duration) -> (Instant, Vec<Value>) {
    let wanted = uri.to_owned();
    let found = c.wait_for_at("textDocument/publishDiagnostics", timeout, move |p| {
        p["uri"] == wanted.as_str()
    });
    let Some((at, p)) = found else {
        panic!("no diagnostics for {uri}; stderr:\n{}", c.stderr());
    };
    (at, p["diagnostics"].as_array().cloned().unwrap_or_default())
}

fn hover_answers(c: &mut Client, uri: &str) {
    let params =
        json!({ "textDocument": { "uri": uri }, "position": { "line": 0, "character": 8 } });
    let hover = c.call("textDocument/hover", params);
    assert!(
        hover["contents"]["value"]
            .as_str()
            .is_some_and(|v| !v.is_empty()),
        "{hover}"
    );
}

/// The message of a diagnostic without its help line.
fn first_line(d: &Value) -> &str {
    d["message"]
        .as_str()
        .and_then(|m| m.lines().next())
        .unwrap_or_default()
}

const OTHER: &str = "main { jaw <in=1,value=1>; }\n";

#[test]
fn a_fifo_expression_file_is_an_error_and_other_documents_are_answered() {
    let (_dir, root) = folder();
    mkfifo(&root.join("fifo.xpr"));
    mkfifo(&root.join("mimic.toml"));
    let mut c = start(&[], &root, json!({}));
    let program = "defxpr smile \"fifo.xpr\";\nmain { smile <in=1,value=1>; }\n";
    let piped = open(&mut c, &root, "piped.mimic", program);
    let other = open(&mut c, &root, "other.mimic", OTHER);
    let (_, diags) = first_diagnostics(&mut c, &piped, Duration::from_secs(20));
    let codes = codes(&diags);
    assert!(codes.contains(&"E0406".to_owned()), "{diags:?}");
    let at_path = diags
        .iter()
        .find(|d| d["code"] == "E0406" && first_line(d).contains("fifo.xpr"));
    let at_path = at_path.expect("E0406 at the defxpr");
    assert_eq!(at_path["range"]["start"]["character"], 13, "{at_path}");
    assert_eq!(
        first_line(at_path),
        "cannot read `fifo.xpr`: not a regular file (a named pipe (FIFO))"
    );
    // The named pipe as `mimic.toml` is reported too, never waited for.
    assert!(
        diags.iter().any(|d| d["code"] == "E0406"
            && d["message"]
                .as_str()
                .is_some_and(|m| m.contains("mimic.toml"))),
        "{diags:?}"
    );
    first_diagnostics(&mut c, &other, Duration::from_secs(20));
    hover_answers(&mut c, &other);
    hover_answers(&mut c, &piped);
    assert!(c.shutdown().success());
}

#[test]
fn files_outside_the_project_are_refused_without_being_read() {
    let (_dir, root) = folder();
    let mut c = start(&[], &root, json!({}));
    let program = "defxpr zero \"/dev/zero\";\ndefxpr secret \"/etc/passwd\";\n\
                   defxpr none \"/etc/no-such-file-here\";\n\
                   main { zero <in=1,value=1>; secret <in=1,value=1>; none <in=1,value=1>; }\n";
    let uri = open(&mut c, &root, "p.mimic", program);
    let (_, diags) = first_diagnostics(&mut c, &uri, Duration::from_secs(20));
    let outside: Vec<&Value> = diags.iter().filter(|d| d["code"] == "E0405").collect();
    assert_eq!(outside.len(), 3, "{diags:?}");
    let messages: Vec<String> = (outside.iter()).map(|d| first_line(d).to_owned()).collect();
    // The same words whether the file exists or not; nothing of it shown.
    assert_eq!(
        messages,
        [
            "cannot read `/dev/zero`: outside the project root",
            "cannot read `/etc/passwd`: outside the project root",
            "cannot read `/etc/no-such-file-here`: outside the project root",
        ]
    );
    let everything = serde_json::to_string(&diags).expect("json");
    assert!(!everything.contains("root:"), "{everything}");
    assert!(c.shutdown().success());
}

#[test]
fn the_read_settings_grant_folders_and_limit_sizes() {
    let (_dir, base) = folder();
    let project = base.join("project");
    let shared = base.join("shared");
    std::fs::create_dir_all(&project).expect("mkdir");
    std::fs::create_dir_all(&shared).expect("mkdir");
    std::fs::write(shared.join("smile.xpr"), "jaw 0.5\n").expect("write");
    std::fs::write(
        project.join("big.xpr"),
        "jaw 0.5\n# a comment that makes it longer\n",
    )
    .expect("write");
    let program = "defxpr smile \"../shared/smile.xpr\";\ndefxpr big \"big.xpr\";\n\
                   main { smile <in=1,value=1>; big <in=1,value=1>; }\n";
    // Without settings: the shared folder is outside, the big file is read.
    let mut c = start(&[], &project, json!({}));
    let uri = open(&mut c, &project, "p.mimic", program);
    let (_, diags) = first_diagnostics(&mut c, &uri, Duration::from_secs(20));
    assert_eq!(codes(&diags), ["E0405"], "{diags:?}");
    assert!(c.shutdown().success());
    // Granted (relative to the workspace folder), with a 16-byte limit.
    let settings = json!({ "allowRead": ["../shared"], "maxFileBytes": 16 });
    let mut c = start(&[], &project, settings);
    let uri = open(&mut c, &project, "p.mimic", program);
    let (_, diags) = first_diagnostics(&mut c, &uri, Duration::from_secs(20));
    assert_eq!(codes(&diags), ["E0407"], "{diags:?}");
    assert!(c.shutdown().success());
}

#[test]
fn a_stuck_read_times_out_and_delays_only_the_documents_that_name_it() {
    let (_dir, root) = folder();
    std::fs::write(root.join("slow.xpr"), "jaw 1\n").expect("write");
    let mut c = start(
        &[("MIMIC_LS_TEST_STUCK_READ", "slow.xpr")],
        &root,
        json!({}),
    );
    let program = "defxpr slow \"slow.xpr\";\nmain { slow <in=1,value=1>; }\n";
    let opened = Instant::now();
    let stuck = open(&mut c, &root, "stuck.mimic", program);
    let other = open(&mut c, &root, "other.mimic", OTHER);
    let (other_at, diags) = first_diagnostics(&mut c, &other, Duration::from_secs(20));
    assert!(diags.is_empty(), "{diags:?}");
    hover_answers(&mut c, &other);
    let answered = Instant::now();
    let (stuck_at, diags) = first_diagnostics(&mut c, &stuck, Duration::from_secs(20));
    // The other document did not wait for the read; this one did, and
    // then got the error at the path.
    assert!(other_at < stuck_at && answered < stuck_at);
    assert!(stuck_at - opened >= Duration::from_millis(1900));
    let timed_out: Vec<&Value> = diags.iter().filter(|d| d["code"] == "E0408").collect();
    assert_eq!(timed_out.len(), 1, "{diags:?}");
    assert_eq!(
        first_line(timed_out[0]),
        "cannot read `slow.xpr`: reading timed out after 2 s"
    );
    assert!(c.shutdown().success());
}

#[test]
fn a_profile_file_named_by_the_project_is_read_or_refused_in_the_project_file() {
    let (_dir, base) = folder();
    let root = base.join("project");
    std::fs::create_dir_all(root.join("faces")).expect("mkdir");
    std::fs::write(
        root.join("faces/studio.toml"),
        "[parameters.smile]\nmin = 0\nmax = 1\n",
    )
    .expect("write");
    std::fs::write(root.join("mimic.toml"), "profile = \"faces/studio.toml\"\n").expect("write");
    let mut c = start(&[], &root, json!({}));
    let program = "main { smile <in=1,value=0.5>; frown <in=1,value=1>; }\n";
    let uri = open(&mut c, &root, "p.mimic", program);
    let (_, diags) = first_diagnostics(&mut c, &uri, Duration::from_secs(20));
    assert_eq!(codes(&diags), ["E0101"], "{diags:?}");
    assert!(first_line(&diags[0]).contains("frown"), "{diags:?}");
    assert!(c.shutdown().success());
    // Outside the project: the error is the project file's, published there.
    std::fs::write(base.join("studio.toml"), "[parameters.frown]\n").expect("write");
    std::fs::write(root.join("mimic.toml"), "profile = \"../studio.toml\"\n").expect("write");
    let mut c = start(&[], &root, json!({}));
    let uri = open(&mut c, &root, "p.mimic", program);
    let toml = file_uri(&root.join("mimic.toml"));
    let (_, diags) = first_diagnostics(&mut c, &toml, Duration::from_secs(20));
    assert_eq!(codes(&diags), ["E0405"], "{diags:?}");
    let (_, diags) = first_diagnostics(&mut c, &uri, Duration::from_secs(20));
    assert!(codes(&diags).iter().all(|c| c != "E0405"), "{diags:?}");
    assert!(c.shutdown().success());
}
