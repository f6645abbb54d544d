//! The server's input against `mimic-ls --stdio`: broken messages get
//! JSON-RPC error answers (or are skipped with a line on stderr) and the
//! server carries on and answers a final `hover`; a `Content-Length` over
//! the limit ends it at once with a message.

mod common;

use std::time::Duration;

use common::fixtures::{at, start};
use common::{Client, server_binary};
use serde_json::{Value, json};

const PROGRAM: &str = "def blink { eyelid_left <in=0.1,out=0.1,value=1>; }\nmain { blink; }\n";
const URI: &str = "file:///mimic-transport/blink.mimic";

fn frame(body: &[u8]) -> Vec<u8> {
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend_from_slice(body);
    out
}

/// A started server with `PROGRAM` open, and the hover on `blink` in `main`.
fn server_with_document() -> (Client, Value) {
    let mut c = start(false);
    c.open(URI, "mimic", 1, PROGRAM);
    let hover = c.call("textDocument/hover", at(URI, (1, 8)));
    assert!(hover["contents"].to_string().contains("blink"), "{hover}");
    (c, hover)
}

/// The final check of every test: the server still answers hover as before.
fn still_answers(c: &mut Client, expected: &Value) {
    assert_eq!(&c.call("textDocument/hover", at(URI, (1, 8))), expected);
}

#[test]
fn invalid_json_and_utf8_get_parse_errors_and_the_server_carries_on() {
    let (mut c, hover) = server_with_document();
    c.send_raw(&frame(b"{\"jsonrpc\": \"2.0\", \"id\": 3, \"method\": "));
    c.send_raw(&frame(b"{\"jsonrpc\":\"2.0\",\"method\":\"x\xff\xfe\"}"));
    c.send_raw(&frame(b""));
    let answers = c.wait_unmatched(3, Duration::from_secs(20));
    for answer in &answers {
        assert_eq!(answer["jsonrpc"], "2.0");
        assert_eq!(answer["id"], Value::Null);
        assert_eq!(answer["error"]["code"], -32700, "{answer}");
    }
    assert!(
        answers[1]["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("not UTF-8")),
        "{answers:?}"
    );
    still_answers(&mut c, &hover);
    assert!(
        c.stderr().contains("refused a message: Parse error"),
        "{}",
        c.stderr()
    );
    assert!(c.shutdown().success());
}

#[test]
fn json_that_is_not_json_rpc_gets_invalid_request_and_the_server_carries_on() {
    let (mut c, hover) = server_with_document();
    let bodies = [
        json!([]),
        json!(42),
        json!({}),
        json!([{"jsonrpc": "2.0", "method": "initialized"}]),
        json!({"jsonrpc": "2.0", "id": {"x": 1}, "method": "textDocument/hover"}),
        json!({"jsonrpc": "2.0", "method": 5}),
    ];
    for body in &bodies {
        c.send_raw(&frame(body.to_string().as_bytes()));
    }
    // With an id that can be read, the answer carries it.
    c.send_raw(&frame(
        br#"{"jsonrpc":"1.0","id":9001,"method":"textDocument/hover"}"#,
    ));
    c.send_raw(&frame(br#"{"jsonrpc":"2.0","id":9002}"#));
    // A malformed answer to one of the server's requests is dropped.
    c.send_raw(&frame(
        br#"{"jsonrpc":"2.0","id":77,"result":1,"error":{}}"#,
    ));
    for answer in c.wait_unmatched(bodies.len(), Duration::from_secs(20)) {
        assert_eq!(answer["error"]["code"], -32600, "{answer}");
    }
    for id in [9001, 9002] {
        let error = c.response(id).expect_err("invalid request");
        assert_eq!(error["code"], -32600, "{error}");
    }
    still_answers(&mut c, &hover);
    assert_eq!(c.unmatched.len(), bodies.len(), "{:?}", c.unmatched);
    assert!(
        c.stderr().contains("both `result` and `error`; dropped"),
        "{}",
        c.stderr()
    );
    assert!(c.shutdown().success());
}

#[test]
fn garbage_and_bad_headers_are_skipped_and_the_server_carries_on() {
    let (mut c, hover) = server_with_document();
    let initialized = json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}).to_string();
    c.send_raw(format!("Content-Type: x\r\n\r\n{initialized}").as_bytes());
    c.send_raw(b"this is not a header\r\n\r\n\x00\x01garbage");
    c.send_raw(format!("Content-Length: abc\r\n\r\n{initialized}").as_bytes());
    c.send_raw(format!("Content-Length: -3\r\n\r\n{initialized}").as_bytes());
    // Too short: the first bytes are not JSON (answered), the rest is skipped.
    c.send_raw(format!("Content-Length: 5\r\n\r\n{initialized}").as_bytes());
    // Accepted: names in any case, a bare LF, other headers.
    let id = 4242;
    let hover_request = json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/hover",
                               "params": at(URI, (1, 8))})
    .to_string();
    c.send_raw(
        format!(
            "content-type: application/vscode-jsonrpc; charset=utf-8\ncontent-length:{}\n\n{hover_request}",
            hover_request.len()
        )
        .as_bytes(),
    );
    assert_eq!(c.response(i64::from(id)).as_ref(), Ok(&hover));
    still_answers(&mut c, &hover);
    assert_eq!(
        c.wait_unmatched(1, Duration::from_secs(5))[0]["error"]["code"],
        -32700
    );
    let stderr = c.stderr();
    for expected in [
        "bytes of input that are not a message: `{\\\"jsonrpc\\\":",
        "a Content-Length that is not a number of bytes: `abc`; the header is skipped",
        "a message header without Content-Length",
        "a Content-Length that is not a number of bytes: `-3`",
    ] {
        assert!(stderr.contains(expected), "{expected}:\n{stderr}");
    }
    assert!(c.shutdown().success());
}

#[test]
fn unknown_methods_bad_positions_and_closed_documents_are_answered() {
    let (mut c, hover) = server_with_document();
    let error = c
        .request("mimic/noSuchMethod", json!({}))
        .expect_err("unknown");
    assert_eq!(error["code"], -32601, "{error}");
    c.notify("mimic/noSuchNotification", json!({"x": 1}));
    let far = json!({"textDocument": {"uri": URI},
                     "position": {"line": u32::MAX, "character": u32::MAX}});
    assert!(c.request("textDocument/hover", far).is_ok());
    let error = c
        .request("textDocument/hover", json!({"textDocument": 5}))
        .expect_err("bad params");
    assert_eq!(error["code"], -32602, "{error}");
    let closed = "file:///mimic-transport/closed.mimic";
    c.open(closed, "mimic", 1, PROGRAM);
    c.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": closed}}),
    );
    assert_eq!(
        c.call("textDocument/hover", at(closed, (1, 8))),
        Value::Null
    );
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": closed, "version": 2},
               "contentChanges": [{"text": "main { }"}]}),
    );
    still_answers(&mut c, &hover);
    assert!(c.shutdown().success());
}

#[test]
fn a_content_length_over_the_limit_ends_the_server_with_a_message() {
    for length in ["67108865", "99999999999999999999999"] {
        let mut c = Client::spawn(server_binary());
        c.initialize(false, Value::Null);
        // The input stays open: the server must stop on its own.
        c.send_raw(format!("Content-Length: {length}\r\n\r\n{{}}").as_bytes());
        let status = c
            .wait_exit(Duration::from_secs(20))
            .expect("the server exits");
        assert_eq!(status.code(), Some(1), "{length}");
        let stderr = c.stderr();
        assert!(
            stderr.contains(&format!(
                "a message announces Content-Length: {length}, more than the limit of 64 MiB"
            )),
            "{stderr}"
        );
    }
}

/// The server's peak resident memory in KiB.
fn peak_kib(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).expect("status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmHWM")
}

#[test]
fn megabytes_of_input_without_a_message_stay_bounded() {
    let (mut c, hover) = server_with_document();
    let before = peak_kib(c.pid());
    // 32 MiB without a line break, then 32 MiB of short lines.
    let chunk = vec![b'x'; 1 << 20];
    for _ in 0..32 {
        c.send_raw(&chunk);
    }
    let lines = b"not: a message\r\n".repeat(1 << 16);
    for _ in 0..32 {
        c.send_raw(&lines);
    }
    still_answers(&mut c, &hover);
    let growth = peak_kib(c.pid()).saturating_sub(before);
    assert!(growth < 16 << 10, "peak memory grew by {growth} KiB");
    assert!(
        c.stderr().contains("skipped 67108864 bytes"),
        "{}",
        c.stderr()
    );
    assert!(c.shutdown().success());
}

#[test]
fn the_end_of_input_after_shutdown_is_a_clean_exit() {
    let (mut c, _) = server_with_document();
    c.call("shutdown", Value::Null);
    c.close_stdin();
    let status = c.wait_exit(Duration::from_secs(20)).expect("exits");
    assert_eq!(status.code(), Some(0));
}
