//! Fuzzes the language server's JSON-RPC input in process (`mimic_ls::serve`
//! on in-memory streams, one session per input): a session opens with `initialize` and a document,
//! then comes a random mix of valid messages (edits, every request at random
//! and out-of-range positions, requests on closed documents, cancellations,
//! configuration changes, unknown methods) and broken ones (bad headers,
//! garbage between messages, bodies that are not UTF-8 or not JSON, JSON
//! that is not JSON-RPC, a `Content-Length` over the cap), and ends with a
//! `hover`. The server must not panic or hang, must write only well-framed
//! JSON, must never answer with an internal error (a caught panic), and must
//! answer the final `hover` unless the input ended at an oversized header.

#![no_main]

use std::sync::Arc;
use std::time::Duration;

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

const FINAL_HOVER: u64 = 777_777;
const SHUTDOWN: u64 = 777_778;

const TEXTS: [&str; 4] = [
    "def blink { eyelid_left <in=0.1,out=0.1,value=1>; }\nmain { blink; jaw <in=1,value=0.5>; }\n",
    "defxpr smile \"smile.xpr\"\nmain [ smile <in=1,value=1>; jaw (0 1; 0 1;) ]\n",
    "main { jaw <in=1,value=>; [ unknown; }\n",
    "",
];

const METHODS: [&str; 20] = [
    "textDocument/hover",
    "textDocument/completion",
    "textDocument/definition",
    "textDocument/references",
    "textDocument/documentHighlight",
    "textDocument/documentSymbol",
    "textDocument/semanticTokens/full",
    "textDocument/semanticTokens/range",
    "textDocument/foldingRange",
    "textDocument/selectionRange",
    "textDocument/formatting",
    "textDocument/rangeFormatting",
    "textDocument/codeLens",
    "textDocument/inlayHint",
    "textDocument/codeAction",
    "textDocument/prepareRename",
    "textDocument/rename",
    "workspace/executeCommand",
    "textDocument/diagnostic",
    "workspace/symbol",
];

/// A position, often out of range.
#[derive(Arbitrary, Debug, Clone, Copy)]
struct Pos(u8, u8, bool);

impl Pos {
    fn json(self) -> Value {
        if self.2 && self.0 > 250 {
            json!({"line": u32::MAX, "character": u32::MAX})
        } else {
            json!({"line": self.0 % 12, "character": self.1 % 80})
        }
    }
}

/// One thing the client sends.
#[derive(Arbitrary, Debug)]
enum Piece {
    Open(u8, u8),
    Change(u8, Pos, Pos, String),
    FullChange(u8, String),
    Close(u8),
    Request(u8, u8, Pos, Pos),
    Cancel(u8),
    Config(u8),
    UnknownMethod(String, bool),
    NotJsonRpc(u8),
    BadParams(u8, u8),
    InvalidJson(Vec<u8>),
    InvalidUtf8(Vec<u8>),
    Garbage(Vec<u8>),
    BadHeader(u8, u8),
    OversizedHeader,
}

fn uri(doc: u8) -> String {
    format!("file:///mimic-fuzz/doc{}.mimic", doc % 4)
}

/// `bytes` without any `content-length` (in any case), so that garbage can
/// never frame the messages after it.
fn defang(bytes: &[u8]) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let needle = b"content-length";
    let mut i = 0;
    while i + needle.len() <= out.len() {
        if out[i..i + needle.len()].eq_ignore_ascii_case(needle) {
            out[i] = b'X';
        }
        i += 1;
    }
    out
}

fn frame(body: &[u8]) -> Vec<u8> {
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend_from_slice(body);
    out
}

fn message(value: Value) -> Vec<u8> {
    frame(value.to_string().as_bytes())
}

fn params(method: &str, doc: u8, a: Pos, b: Pos) -> Value {
    let document = json!({"uri": uri(doc)});
    let range = json!({"start": a.json(), "end": b.json()});
    match method {
        "textDocument/documentSymbol"
        | "textDocument/semanticTokens/full"
        | "textDocument/foldingRange"
        | "textDocument/codeLens"
        | "textDocument/diagnostic" => json!({"textDocument": document}),
        "textDocument/formatting" => {
            json!({"textDocument": document, "options": {"tabSize": 2, "insertSpaces": true}})
        }
        "textDocument/rangeFormatting" => json!({"textDocument": document, "range": range,
            "options": {"tabSize": 2, "insertSpaces": true}}),
        "textDocument/semanticTokens/range" | "textDocument/inlayHint" => {
            json!({"textDocument": document, "range": range})
        }
        "textDocument/codeAction" => {
            json!({"textDocument": document, "range": range, "context": {"diagnostics": []}})
        }
        "textDocument/selectionRange" => {
            json!({"textDocument": document, "positions": [a.json(), b.json()]})
        }
        "textDocument/references" => json!({"textDocument": document, "position": a.json(),
            "context": {"includeDeclaration": true}}),
        "textDocument/rename" => {
            json!({"textDocument": document, "position": a.json(), "newName": "renamed"})
        }
        "workspace/executeCommand" => {
            let command = ["mimic.compile", "mimic.timeline", "mimic.plot", "mimic.nope"]
                [usize::from(doc % 4)];
            json!({"command": command, "arguments": [{"uri": uri(doc)}]})
        }
        "workspace/symbol" => json!({"query": "b"}),
        _ => json!({"textDocument": document, "position": a.json()}),
    }
}

/// The bytes of a session, and whether it ends at an oversized header.
fn session(pieces: &[Piece]) -> (Vec<u8>, bool) {
    let mut out = message(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize",
        "params": {"processId": null, "rootUri": "file:///mimic-fuzz",
                   "capabilities": {"workspace": {"configuration": false}}}}));
    out.extend(message(
        json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}),
    ));
    out.extend(message(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen",
        "params": {"textDocument": {"uri": uri(0), "languageId": "mimic", "version": 1,
                                    "text": TEXTS[0]}}})));
    let mut version = 2;
    let mut id = 2u64;
    for piece in pieces.iter().take(64) {
        match piece {
            Piece::Open(doc, text) => out.extend(message(json!({"jsonrpc": "2.0",
                "method": "textDocument/didOpen", "params": {"textDocument": {"uri": uri(*doc),
                "languageId": "mimic", "version": 1,
                "text": TEXTS[usize::from(*text) % TEXTS.len()]}}}))),
            Piece::Change(doc, a, b, text) => {
                version += 1;
                out.extend(message(json!({"jsonrpc": "2.0", "method": "textDocument/didChange",
                    "params": {"textDocument": {"uri": uri(*doc), "version": version},
                    "contentChanges": [{"range": {"start": a.json(), "end": b.json()},
                                        "text": text}]}})));
            }
            Piece::FullChange(doc, text) => {
                version += 1;
                out.extend(message(json!({"jsonrpc": "2.0", "method": "textDocument/didChange",
                    "params": {"textDocument": {"uri": uri(*doc), "version": version},
                    "contentChanges": [{"text": text}]}})));
            }
            Piece::Close(doc) => out.extend(message(json!({"jsonrpc": "2.0",
                "method": "textDocument/didClose", "params": {"textDocument": {"uri": uri(*doc)}}}))),
            Piece::Request(method, doc, a, b) => {
                id += 1;
                let method = METHODS[usize::from(*method) % METHODS.len()];
                out.extend(message(json!({"jsonrpc": "2.0", "id": id, "method": method,
                    "params": params(method, *doc, *a, *b)})));
            }
            Piece::Cancel(back) => out.extend(message(json!({"jsonrpc": "2.0",
                "method": "$/cancelRequest", "params": {"id": id.saturating_sub(u64::from(*back % 4))}}))),
            Piece::Config(k) => {
                let settings = [
                    json!({"mimic": {"profile": "paper"}}),
                    json!({"mimic": {"profile": "nope", "rate": -1}}),
                    json!({"mimic": {"rate": "29.97", "maxSamples": 10}}),
                    json!(null),
                    json!({"mimic": 5}),
                ][usize::from(*k % 5)]
                .clone();
                out.extend(message(json!({"jsonrpc": "2.0",
                    "method": "workspace/didChangeConfiguration", "params": {"settings": settings}})));
            }
            Piece::UnknownMethod(method, request) => {
                let mut value = json!({"jsonrpc": "2.0", "method": method, "params": {}});
                if *request {
                    id += 1;
                    value["id"] = json!(id);
                }
                out.extend(message(value));
            }
            Piece::NotJsonRpc(k) => {
                let value = [
                    json!([]),
                    json!(42),
                    json!("hover"),
                    json!(null),
                    json!({}),
                    json!({"jsonrpc": "1.0", "id": 5, "method": "textDocument/hover"}),
                    json!({"jsonrpc": "2.0", "id": {"x": 1}, "method": "textDocument/hover"}),
                    json!({"jsonrpc": "2.0", "method": 5}),
                    json!({"jsonrpc": "2.0", "id": 9}),
                    json!({"jsonrpc": "2.0", "id": 9, "result": 1, "error": {}}),
                    json!([{"jsonrpc": "2.0", "method": "initialized"}]),
                    json!({"jsonrpc": "2.0", "id": null, "method": "textDocument/hover"}),
                ][usize::from(*k % 12)]
                .clone();
                out.extend(message(value));
            }
            Piece::BadParams(method, k) => {
                id += 1;
                let method = METHODS[usize::from(*method) % METHODS.len()];
                let bad = [json!("x"), json!([1, 2]), json!({"textDocument": 5}), json!(null),
                           json!({"textDocument": {"uri": "not a uri"}, "position": {"line": -1}})]
                    [usize::from(*k % 5)]
                .clone();
                out.extend(message(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": bad})));
            }
            Piece::InvalidJson(bytes) => {
                let mut body = defang(bytes);
                body.insert(0, b'{');
                out.extend(frame(&body));
            }
            Piece::InvalidUtf8(bytes) => {
                let mut body = b"{\"jsonrpc\":\"2.0\",\"method\":\"x\xff\xfe".to_vec();
                body.extend(defang(bytes));
                out.extend(frame(&body));
            }
            Piece::Garbage(bytes) => out.extend(defang(bytes)),
            Piece::BadHeader(k, n) => {
                let body = json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}).to_string();
                let header = match k % 7 {
                    0 => "Content-Length: abc\r\n\r\n".to_string(),
                    1 => "Content-Type: application/vscode-jsonrpc\r\n\r\n".to_string(),
                    2 => format!("Content-Length: {}\r\nContent-Type: x\r\n\r\n", body.len()),
                    3 => format!("content-length: {}\r\n\r\n", body.len()),
                    4 => format!("Content-Length: {}\r\n\r\n", body.len().saturating_sub(usize::from(*n % 16) + 1)),
                    5 => format!("Content-Length:{}\n\n", body.len()),
                    _ => format!("Content-Length: -{}\r\n\r\n", n),
                };
                out.extend(header.into_bytes());
                out.extend(body.into_bytes());
            }
            Piece::OversizedHeader => {
                out.extend(b"Content-Length: 99999999999\r\n\r\n{}");
                return (out, true);
            }
        }
    }
    out.extend(message(json!({"jsonrpc": "2.0", "id": FINAL_HOVER, "method": "textDocument/hover",
        "params": {"textDocument": {"uri": uri(0)}, "position": {"line": 1, "character": 8}}})));
    (out, false)
}

/// Splits the server's output into JSON messages; panics on a bad frame.
fn messages(mut output: &[u8]) -> Vec<Value> {
    let mut out = Vec::new();
    while !output.is_empty() {
        let end = output
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .expect("an output header ends with CRLF CRLF");
        let header = std::str::from_utf8(&output[..end]).expect("an ASCII header");
        let length: usize = header
            .lines()
            .find_map(|l| l.strip_prefix("Content-Length: "))
            .expect("a Content-Length")
            .parse()
            .expect("a length");
        let body = &output[end + 4..end + 4 + length];
        out.push(serde_json::from_slice(body).expect("the server writes JSON"));
        output = &output[end + 4 + length..];
    }
    out
}

fuzz_target!(|pieces: Vec<Piece>| {
    let (input, oversized) = session(&pieces);
    let (mut client_in, server_in) = tokio::io::duplex(1 << 16);
    let (server_out, mut client_out) = tokio::io::duplex(1 << 16);
    let shared = Arc::new(mimic_ls::world::Shared::default());
    let quiet: mimic_ls::transport::Log = Arc::new(|_| {});
    // The server runs on its own runtime (and threads); it must stop on its own.
    let (done, ended) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = done.send(mimic_ls::serve(server_in, server_out, shared, quiet));
    });
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a runtime");
    let output = runtime.block_on(async move {
        let (seen, mut seen_rx) = tokio::sync::watch::channel(false);
        let reader = tokio::spawn(async move {
            let mut all = Vec::new();
            let mut buf = vec![0; 1 << 16];
            let marker = format!("\"id\":{FINAL_HOVER}");
            loop {
                match client_out.read(&mut buf).await {
                    Ok(0) | Err(_) => break,
                    Ok(n) => {
                        all.extend_from_slice(&buf[..n]);
                        if all.windows(marker.len()).any(|w| w == marker.as_bytes()) {
                            let _ = seen.send(true);
                        }
                    }
                }
            }
            all
        });
        let _ = client_in.write_all(&input).await;
        if !oversized {
            // Wait for the hover's answer before shutting down.
            let wait = seen_rx.wait_for(|seen| *seen);
            let answered = tokio::time::timeout(Duration::from_secs(20), wait).await;
            assert!(answered.is_ok(), "the final hover was not answered within 20 s");
            let _ = client_in
                .write_all(&message(json!({"jsonrpc": "2.0", "id": SHUTDOWN, "method": "shutdown"})))
                .await;
            let _ = client_in
                .write_all(&message(json!({"jsonrpc": "2.0", "method": "exit"})))
                .await;
        }
        drop(client_in);
        let output = tokio::time::timeout(Duration::from_secs(20), reader).await;
        output.expect("the server's output ends").expect("the reader")
    });
    runtime.shutdown_background();
    let ended = ended.recv_timeout(Duration::from_secs(20));
    assert!(ended.is_ok(), "the server did not stop within 20 s of the end of its input");
    for reply in messages(&output) {
        if let Some(error) = reply.get("error") {
            assert_ne!(
                error.get("code"),
                Some(&json!(-32603)),
                "an internal error (a panic): {reply}"
            );
        }
    }
});
