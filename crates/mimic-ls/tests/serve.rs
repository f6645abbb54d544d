//! `mimic_ls::serve` in process: a session ends at the end of its input
//! (answering what was asked), and nothing of it stays behind — no thread,
//! no task holding the server's state — so one process can serve many
//! sessions (the fuzz target, tests).

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use mimic_ls::world::Shared;
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

fn message(value: &Value) -> Vec<u8> {
    let body = value.to_string();
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend_from_slice(body.as_bytes());
    out
}

/// `initialize`, offering `workspace/configuration` (which this client
/// never answers).
fn initialize() -> Vec<u8> {
    message(&json!({"jsonrpc": "2.0", "id": 1, "method": "initialize",
        "params": {"processId": null, "rootUri": null,
                   "capabilities": {"workspace": {"configuration": true}}}}))
}

/// What follows the answer to `initialize`: a document, some garbage, a
/// hover; then comes the end of input, without `shutdown`.
fn input() -> Vec<u8> {
    let uri = "file:///mimic-serve/blink.mimic";
    let mut out = message(&json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
    out.extend(message(
        &json!({"jsonrpc": "2.0", "method": "textDocument/didOpen",
        "params": {"textDocument": {"uri": uri, "languageId": "mimic", "version": 1,
            "text": "def blink { eyelid_left <in=0.1,value=1>; }\nmain { blink; }\n"}}}),
    ));
    out.extend(b"garbage between messages");
    out.extend(message(
        &json!({"jsonrpc": "2.0", "id": 2, "method": "textDocument/hover",
        "params": {"textDocument": {"uri": uri}, "position": {"line": 1, "character": 8}}}),
    ));
    out
}

/// Runs one session to the end of its input; its output and how it ended.
fn session(shared: Arc<Shared>) -> (String, mimic_ls::Ended, Vec<String>) {
    let (mut client_in, server_in) = tokio::io::duplex(1 << 16);
    let (server_out, mut client_out) = tokio::io::duplex(1 << 16);
    let log_lines = Arc::new(Mutex::new(Vec::new()));
    let sink = log_lines.clone();
    let log: mimic_ls::transport::Log =
        Arc::new(move |line| sink.lock().expect("log").push(line.to_owned()));
    let server = std::thread::spawn(move || mimic_ls::serve(server_in, server_out, shared, log));
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime");
    let output = runtime.block_on(async move {
        let (seen, mut output) = tokio::sync::watch::channel(String::new());
        let reader = tokio::spawn(async move {
            let mut all = Vec::new();
            let mut buf = vec![0; 1 << 16];
            while let Ok(n @ 1..) = client_out.read(&mut buf).await {
                all.extend_from_slice(&buf[..n]);
                let _ = seen.send(String::from_utf8_lossy(&all).into_owned());
            }
            all
        });
        let mut wait_for = async |what: &[&str]| {
            let wait = output.wait_for(|out| what.iter().all(|w| out.contains(w)));
            let _ = tokio::time::timeout(Duration::from_secs(30), wait).await;
        };
        client_in.write_all(&initialize()).await.expect("write");
        wait_for(&["\"id\":1}"]).await;
        client_in.write_all(&input()).await.expect("write");
        // The end of input comes while the server waits for the client.
        wait_for(&["\"id\":2}", "workspace/configuration"]).await;
        drop(client_in);
        tokio::time::timeout(Duration::from_secs(60), reader)
            .await
            .expect("the output ends")
            .expect("reader")
    });
    let ended = server.join().expect("serve");
    let log = log_lines.lock().expect("log").clone();
    (String::from_utf8_lossy(&output).into_owned(), ended, log)
}

/// The threads of this process.
fn threads() -> usize {
    let status = std::fs::read_to_string("/proc/self/status").expect("status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("Threads:"))
        .and_then(|n| n.trim().parse().ok())
        .expect("Threads")
}

/// Waits up to 20 s for `done`.
fn eventually(mut done: impl FnMut() -> bool) -> bool {
    let deadline = Instant::now() + Duration::from_secs(20);
    while Instant::now() < deadline {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    done()
}

#[test]
fn sessions_end_at_the_end_of_input_and_leave_nothing_behind() {
    // A first session starts what the process keeps anyway.
    let shared = Arc::new(Shared::default());
    let first = Arc::downgrade(&shared);
    let (output, ended, log) = session(shared);
    assert_eq!(ended, mimic_ls::Ended::EndOfInput);
    assert!(output.contains("{\"contents\":"), "{output}");
    assert!(output.contains("\"id\":2}"), "{output}");
    assert!(output.contains("workspace/configuration"), "{output}");
    assert!(
        log.iter().any(|l| l.starts_with("skipped 24 bytes")),
        "{log:?}"
    );
    assert!(
        eventually(|| first.upgrade().is_none()),
        "the first session's state is held"
    );
    std::thread::sleep(Duration::from_millis(500));
    let before = threads();

    let sessions = 12;
    let mut states = Vec::new();
    for _ in 0..sessions {
        let shared = Arc::new(Shared::default());
        states.push(Arc::downgrade(&shared));
        let (output, ended, _) = session(shared);
        assert_eq!(ended, mimic_ls::Ended::EndOfInput);
        assert!(output.contains("\"id\":2}"), "{output}");
    }
    // Every task that held a session's state (diagnostics, the request to a
    // client that never answered) is gone, and so is every thread.
    assert!(
        eventually(|| states.iter().all(|s| s.upgrade().is_none())),
        "{} of {sessions} sessions' state still held",
        states.iter().filter(|s| s.upgrade().is_some()).count()
    );
    assert!(
        eventually(|| threads() <= before),
        "{} threads after {sessions} sessions, {before} before",
        threads()
    );
}
