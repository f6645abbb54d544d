//! A small LSP test client: spawns `mimic-ls --stdio`, frames JSON-RPC with
//! `Content-Length`, matches responses to request ids, keeps notifications
//! until they are asked for, and answers the server's own requests
//! (`client/registerCapability`, `workspace/configuration`, refreshes).
#![allow(dead_code)]

pub mod fixtures;

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// A running server and the client's side of the conversation.
pub struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    rx: Receiver<(Instant, Value)>,
    next_id: i64,
    responses: HashMap<i64, (Instant, Value)>,
    /// Notifications received and not yet taken, with their arrival time.
    pub notifications: Vec<(Instant, Value)>,
    /// Requests the server sent to the client (already answered).
    pub server_requests: Vec<Value>,
    /// Responses whose `id` is not an integer (`null` for a message the
    /// server could not read), in arrival order.
    pub unmatched: Vec<Value>,
    /// What `workspace/configuration` answers for the `mimic` section.
    pub config: Value,
    /// The server's stderr, collected by a thread.
    pub stderr: Arc<Mutex<String>>,
}

/// Reads one `Content-Length` framed message: the instant its last byte
/// arrived (so that a latency is the server's, not this client's JSON
/// parse), and the message.
fn read_message(r: &mut impl BufRead) -> Option<(Instant, Value)> {
    let mut len = None;
    loop {
        let mut line = String::new();
        if r.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length:") {
            len = v.trim().parse::<usize>().ok();
        }
    }
    let mut body = vec![0; len?];
    r.read_exact(&mut body).ok()?;
    let arrived = Instant::now();
    Some((arrived, serde_json::from_slice(&body).ok()?))
}

/// The server binary of this build.
pub fn server_binary() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_mimic-ls"))
}

/// A `file://` URI of an absolute path.
pub fn file_uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

impl Client {
    /// Spawns `binary --stdio`.
    pub fn spawn(binary: &Path) -> Client {
        Client::spawn_with_env(binary, &[])
    }

    /// Spawns `binary --stdio` with extra environment variables.
    pub fn spawn_with_env(binary: &Path, env: &[(&str, &str)]) -> Client {
        let mut child = Command::new(binary)
            .arg("--stdio")
            .envs(env.iter().copied())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn mimic-ls");
        let stdout = child.stdout.take().expect("stdout");
        let stderr_pipe = child.stderr.take().expect("stderr");
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            while let Some((arrived, msg)) = read_message(&mut r) {
                if tx.send((arrived, msg)).is_err() {
                    break;
                }
            }
        });
        let stderr = Arc::new(Mutex::new(String::new()));
        let sink = stderr.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            let mut r = BufReader::new(stderr_pipe);
            while r.read_line(&mut text).unwrap_or(0) > 0 {
                sink.lock().expect("stderr").push_str(&text);
                text.clear();
            }
        });
        Client {
            stdin: child.stdin.take(),
            child,
            rx,
            next_id: 1,
            responses: HashMap::new(),
            notifications: Vec::new(),
            server_requests: Vec::new(),
            unmatched: Vec::new(),
            config: json!({}),
            stderr,
        }
    }

    /// Sends one message.
    pub fn send(&mut self, msg: &Value) {
        let body = serde_json::to_string(msg).expect("json");
        let stdin = self.stdin.as_mut().expect("stdin open");
        write!(stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        stdin.flush().expect("flush");
    }

    /// Sends bytes as they are (for broken input).
    pub fn send_raw(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("stdin open");
        stdin.write_all(bytes).expect("write");
        stdin.flush().expect("flush");
    }

    /// Waits until `n` responses with a non-integer `id` have arrived.
    pub fn wait_unmatched(&mut self, n: usize, timeout: Duration) -> Vec<Value> {
        let deadline = Instant::now() + timeout;
        while self.unmatched.len() < n {
            if !self.pump(deadline) && Instant::now() >= deadline {
                panic!(
                    "{} of {n} answers with id null; stderr:\n{}",
                    self.unmatched.len(),
                    self.stderr()
                );
            }
        }
        self.unmatched.clone()
    }

    /// Closes the server's stdin.
    pub fn close_stdin(&mut self) {
        self.stdin = None;
    }

    /// Sends a notification.
    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({ "jsonrpc": "2.0", "method": method, "params": params }));
    }

    /// Sends a request and returns its id without waiting.
    pub fn send_request(&mut self, method: &str, params: Value) -> i64 {
        let id = self.next_id;
        self.next_id += 1;
        self.send(&json!({ "jsonrpc": "2.0", "id": id, "method": method, "params": params }));
        id
    }

    /// Receives one message (until `deadline`) and files it. False on timeout.
    fn pump(&mut self, deadline: Instant) -> bool {
        let wait = deadline.saturating_duration_since(Instant::now());
        let (at, msg) = match self.rx.recv_timeout(wait) {
            Ok(m) => m,
            Err(RecvTimeoutError::Timeout) => return false,
            Err(RecvTimeoutError::Disconnected) => {
                // Do not spin: the server's output is closed.
                std::thread::sleep(wait.min(Duration::from_millis(20)));
                return false;
            }
        };
        let has_method = msg.get("method").is_some();
        match msg.get("id").cloned() {
            Some(id) if has_method => self.answer_server_request(id, msg),
            Some(id) => match id.as_i64() {
                Some(n) => {
                    self.responses.insert(n, (at, msg));
                }
                None => self.unmatched.push(msg),
            },
            None => self.notifications.push((at, msg)),
        }
        true
    }

    fn answer_server_request(&mut self, id: Value, msg: Value) {
        let result = match msg["method"].as_str() {
            Some("workspace/configuration") => {
                let items = msg["params"]["items"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default();
                Value::Array(items.iter().map(|_| self.config.clone()).collect())
            }
            _ => Value::Null,
        };
        self.server_requests.push(msg);
        self.send(&json!({ "jsonrpc": "2.0", "id": id, "result": result }));
    }

    /// Waits for the response to `id`: `Ok(result)` or `Err(error)`, with
    /// the time it arrived.
    pub fn response_at(&mut self, id: i64, timeout: Duration) -> (Instant, Result<Value, Value>) {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some((at, msg)) = self.responses.remove(&id) {
                return match msg.get("error") {
                    Some(e) => (at, Err(e.clone())),
                    None => (at, Ok(msg.get("result").cloned().unwrap_or(Value::Null))),
                };
            }
            if !self.pump(deadline) && Instant::now() >= deadline {
                panic!(
                    "no response to request {id} within {timeout:?}; stderr:\n{}",
                    self.stderr()
                );
            }
        }
    }

    /// Waits for the response to `id`.
    pub fn response(&mut self, id: i64) -> Result<Value, Value> {
        self.response_at(id, Duration::from_secs(20)).1
    }

    /// Sends a request and waits for its answer.
    pub fn request(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        let id = self.send_request(method, params);
        self.response(id)
    }

    /// Sends a request that must succeed.
    pub fn call(&mut self, method: &str, params: Value) -> Value {
        match self.request(method, params.clone()) {
            Ok(v) => v,
            Err(e) => panic!("{method} {params} failed: {e}"),
        }
    }

    /// Takes the first notification `method` for which `pred` holds (waiting
    /// up to `timeout`), with its arrival time.
    pub fn wait_for_at(
        &mut self,
        method: &str,
        timeout: Duration,
        pred: impl Fn(&Value) -> bool,
    ) -> Option<(Instant, Value)> {
        let deadline = Instant::now() + timeout;
        loop {
            let found = self
                .notifications
                .iter()
                .position(|(_, n)| n["method"] == method && pred(&n["params"]));
            if let Some(i) = found {
                let (at, n) = self.notifications.remove(i);
                return Some((at, n["params"].clone()));
            }
            if !self.pump(deadline) && Instant::now() >= deadline {
                return None;
            }
        }
    }

    /// Takes the first notification `method` for which `pred` holds.
    pub fn wait_for(&mut self, method: &str, pred: impl Fn(&Value) -> bool) -> Value {
        match self.wait_for_at(method, Duration::from_secs(20), pred) {
            Some((_, v)) => v,
            None => panic!("no {method} notification; stderr:\n{}", self.stderr()),
        }
    }

    /// Waits for a request `method` from the server (already answered) and
    /// returns its params.
    pub fn server_request(&mut self, method: &str) -> Value {
        let deadline = Instant::now() + Duration::from_secs(20);
        loop {
            if let Some(r) = self.server_requests.iter().find(|r| r["method"] == method) {
                return r["params"].clone();
            }
            if !self.pump(deadline) && Instant::now() >= deadline {
                panic!(
                    "no {method} request from the server; stderr:\n{}",
                    self.stderr()
                );
            }
        }
    }

    /// Waits for the diagnostics of `uri` at `version` (any version if `None`).
    pub fn diagnostics(&mut self, uri: &str, version: Option<i64>) -> Vec<Value> {
        let uri = uri.to_owned();
        let p = self.wait_for("textDocument/publishDiagnostics", move |p| {
            p["uri"] == uri.as_str() && version.is_none_or(|v| p["version"] == v)
        });
        p["diagnostics"].as_array().cloned().unwrap_or_default()
    }

    /// `initialize` (offering UTF-8 too if `utf8`) and `initialized`.
    pub fn initialize(&mut self, utf8: bool, options: Value) -> Value {
        let encodings = if utf8 {
            json!(["utf-8", "utf-16"])
        } else {
            json!(["utf-16"])
        };
        let caps = json!({
            "general": { "positionEncodings": encodings },
            "workspace": {
                "configuration": true,
                "didChangeWatchedFiles": { "dynamicRegistration": true },
                "inlayHint": { "refreshSupport": true },
                "codeLens": { "refreshSupport": true }
            },
            "textDocument": {
                "completion": { "completionItem": { "snippetSupport": true } },
                "foldingRange": { "lineFoldingOnly": true },
                "documentSymbol": { "hierarchicalDocumentSymbolSupport": true }
            }
        });
        let params = json!({
            "processId": std::process::id(),
            "rootUri": null,
            "capabilities": caps,
            "initializationOptions": options
        });
        let result = self.call("initialize", params);
        self.notify("initialized", json!({}));
        result
    }

    /// `textDocument/didOpen`.
    pub fn open(&mut self, uri: &str, language: &str, version: i64, text: &str) {
        let doc = json!({ "uri": uri, "languageId": language, "version": version, "text": text });
        self.notify("textDocument/didOpen", json!({ "textDocument": doc }));
    }

    /// `textDocument/didChange` with one range edit.
    pub fn edit(
        &mut self,
        uri: &str,
        version: i64,
        start: (u32, u32),
        end: (u32, u32),
        text: &str,
    ) {
        let change = json!({
            "range": { "start": { "line": start.0, "character": start.1 },
                       "end": { "line": end.0, "character": end.1 } },
            "text": text
        });
        let params = json!({ "textDocument": { "uri": uri, "version": version }, "contentChanges": [change] });
        self.notify("textDocument/didChange", params);
    }

    /// The server's stderr so far.
    pub fn stderr(&self) -> String {
        self.stderr.lock().map(|s| s.clone()).unwrap_or_default()
    }

    /// The server's process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Whether the server is still running.
    pub fn alive(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }

    /// Waits (up to `timeout`) for the server to exit.
    pub fn wait_exit(&mut self, timeout: Duration) -> Option<ExitStatus> {
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        None
    }

    /// `shutdown` then `exit`; the exit status.
    pub fn shutdown(mut self) -> ExitStatus {
        self.call("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        self.stdin = None;
        self.wait_exit(Duration::from_secs(10))
            .expect("server exits after exit")
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// Position (line, UTF-16 or UTF-8 column) of byte offset `at` in `text`,
/// with LSP's line breaks (LF, CRLF, CR).
pub fn position(text: &str, at: usize, utf16: bool) -> (u32, u32) {
    let (mut line, mut col) = (0u32, 0u32);
    let mut chars = text[..at].chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\n' || (c == '\r' && chars.peek() != Some(&'\n')) {
            line += 1;
            col = 0;
        } else if c != '\r' {
            col += if utf16 { c.len_utf16() } else { c.len_utf8() } as u32;
        }
    }
    (line, col)
}

/// xorshift64*: a deterministic, dependency-free random source for the
/// generated edit sessions.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number below `n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}
