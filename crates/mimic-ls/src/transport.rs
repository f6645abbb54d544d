//! The server's input, read before tower-lsp-server sees it: LSP's base
//! protocol (`Content-Length` framing) with bounded reads, and JSON-RPC 2.0
//! validation of every message.
//!
//! tower-lsp-server's own codec ends the whole server at the first message
//! that is not valid JSON or not JSON-RPC. So [`crate::serve`] reads the
//! client's bytes here: [`FrameReader`] cuts them into message bodies
//! (skipping, with a log line, whatever is not a message), [`classify`]
//! decides for each body whether it goes on to tower-lsp-server, gets a
//! JSON-RPC error answer here (`-32700` Parse error, `-32600` Invalid
//! Request), or is dropped. Only messages tower-lsp-server accepts reach it.
//!
//! Memory is bounded: a header block is at most [`MAX_HEADER_BYTES`] and a
//! message at most [`MAX_MESSAGE_BYTES`]; a `Content-Length` above that ends
//! the input ([`Stop::TooLarge`]), since the stream cannot be trusted after it.

use std::sync::Arc;

use serde::Deserialize;
use serde::de::IgnoredAny;
use serde_json::{Value, json};
use tokio::io::{AsyncRead, AsyncReadExt};

/// The largest message body accepted: 64 MiB.
pub const MAX_MESSAGE_BYTES: u64 = 64 << 20;

/// The largest header block (all header lines of one message): 8 KiB.
pub const MAX_HEADER_BYTES: usize = 8 << 10;

/// How much is read from the input at a time.
const CHUNK: usize = 64 << 10;

/// The header that starts a message, searched for (in any case) to find the
/// next message after bytes that are not one.
const CONTENT_LENGTH: &[u8] = b"content-length";

/// The most bytes of skipped input quoted in the log line.
const SAMPLE: usize = 40;

/// Where the transport's log lines go (the server's stderr).
pub type Log = Arc<dyn Fn(&str) + Send + Sync>;

/// A log that writes `mimic-ls: LINE` to stderr.
pub fn stderr_log() -> Log {
    Arc::new(|line| eprintln!("mimic-ls: {line}"))
}

/// Why [`FrameReader::next`] gives no more messages.
#[derive(Debug)]
pub enum Stop {
    /// The input ended (possibly inside a message, which is logged).
    End,
    /// A `Content-Length` over [`MAX_MESSAGE_BYTES`] (the value as written).
    TooLarge(String),
    /// Reading failed.
    Io(std::io::Error),
}

/// Cuts a byte stream into message bodies (LSP's base protocol).
///
/// Header lines end in CRLF (a bare LF is accepted too); names are matched
/// in any case; `Content-Length` is required, other headers (such as
/// `Content-Type`) are ignored — bodies are always read as UTF-8, the only
/// encoding LSP has. Bytes that are not a header block are skipped up to
/// the next `Content-Length` and logged once per run; a header block with a
/// missing or invalid `Content-Length` is skipped and logged.
pub struct FrameReader<R> {
    input: R,
    buf: Vec<u8>,
    /// Start of what is not consumed in `buf`.
    pos: usize,
    eof: bool,
    /// Bytes skipped since the last message, not yet logged.
    skipped: usize,
    /// The first bytes of those.
    sample: Vec<u8>,
    log: Log,
}

/// What the header block at the read position is.
enum Header {
    /// A valid block announcing a body of this many bytes.
    Length(usize),
    /// Not a header block: skip to the next `Content-Length`.
    Garbage,
    /// A header block without a usable `Content-Length` (consumed); why.
    Invalid(String),
}

impl<R: AsyncRead + Unpin> FrameReader<R> {
    /// A reader of `input` that logs through `log`.
    pub fn new(input: R, log: Log) -> FrameReader<R> {
        FrameReader {
            input,
            buf: Vec::new(),
            pos: 0,
            eof: false,
            skipped: 0,
            sample: Vec::new(),
            log,
        }
    }

    /// The next message body.
    pub async fn next(&mut self) -> Result<Vec<u8>, Stop> {
        loop {
            match self.header().await? {
                Header::Length(length) => {
                    self.report_skipped();
                    return self.body(length).await;
                }
                Header::Invalid(why) => {
                    self.report_skipped();
                    (self.log)(&format!("{why}; the header is skipped"));
                }
                Header::Garbage => self.skip_garbage().await?,
            }
        }
    }

    /// Reads more input, at least `want` bytes of room; `false` at the end.
    async fn fill(&mut self, want: usize) -> Result<bool, Stop> {
        if self.eof {
            return Ok(false);
        }
        if self.pos > 0 {
            self.buf.drain(..self.pos);
            self.pos = 0;
        }
        let start = self.buf.len();
        self.buf.resize(start + want.max(CHUNK), 0);
        let read = self.input.read(&mut self.buf[start..]).await;
        match read {
            Ok(n) => {
                self.buf.truncate(start + n);
                self.eof = n == 0;
                Ok(n > 0)
            }
            Err(e) => {
                self.buf.truncate(start);
                Err(Stop::Io(e))
            }
        }
    }

    /// Reads the header block at the read position.
    async fn header(&mut self) -> Result<Header, Stop> {
        let mut cursor = self.pos;
        let mut length: Option<&'static str> = None;
        let mut value: Option<Vec<u8>> = None;
        let mut lines = 0;
        loop {
            let Some(newline) = self.buf[cursor..].iter().position(|&b| b == b'\n') else {
                if self.buf.len() - self.pos > MAX_HEADER_BYTES {
                    return Ok(Header::Garbage);
                }
                let offset = cursor - self.pos;
                if !self.fill(CHUNK).await? {
                    return self.end_inside();
                }
                cursor = self.pos + offset;
                continue;
            };
            let end = cursor + newline;
            if end - self.pos > MAX_HEADER_BYTES {
                return Ok(Header::Garbage);
            }
            let line = &self.buf[cursor..end];
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            if line.is_empty() {
                if lines == 0 {
                    // A blank line between messages.
                    self.pos = end + 1;
                    cursor = self.pos;
                    continue;
                }
                self.pos = end + 1;
                return Ok(match (length, value) {
                    (Some(problem), _) => Header::Invalid(problem.to_owned()),
                    (None, None) => {
                        Header::Invalid("a message header without Content-Length".into())
                    }
                    (None, Some(v)) => match parse_length(&v) {
                        Ok(n) => Header::Length(n),
                        Err(LengthError::TooLarge) => {
                            return Err(Stop::TooLarge(String::from_utf8_lossy(&v).into_owned()));
                        }
                        Err(LengthError::NotANumber) => Header::Invalid(format!(
                            "a Content-Length that is not a number of bytes: `{}`",
                            v.escape_ascii()
                        )),
                    },
                });
            }
            let Some(colon) = line.iter().position(|&b| b == b':') else {
                return Ok(Header::Garbage);
            };
            let (name, rest) = (&line[..colon], trim(&line[colon + 1..]));
            if name.is_empty() || !name.iter().all(|&b| is_token(b)) {
                return Ok(Header::Garbage);
            }
            // Bytes glued to the front of a header (`x-Content-Length: 5`,
            // `a: bContent-Length: 5`) are garbage before it, not a header of
            // their own: skip them and read the header.
            let inner = find_header(line).is_some_and(|at| at > 0) || find_header(rest).is_some();
            if inner {
                return Ok(Header::Garbage);
            }
            if name.eq_ignore_ascii_case(CONTENT_LENGTH) {
                match &value {
                    Some(old) if old != rest => {
                        length = Some("a message header with two different Content-Lengths");
                    }
                    _ => value = Some(rest.to_vec()),
                }
            }
            lines += 1;
            cursor = end + 1;
        }
    }

    /// Skips to the next `Content-Length` (searching from one byte past
    /// the read position, so that every call makes progress).
    async fn skip_garbage(&mut self) -> Result<(), Stop> {
        let mut from = self.pos + 1;
        loop {
            let start = from.min(self.buf.len());
            if let Some(at) = find_header(&self.buf[start..]) {
                self.note_skipped(start + at);
                return Ok(());
            }
            // Keep a tail that may be the start of a split `Content-Length`.
            let keep = self
                .buf
                .len()
                .saturating_sub(CONTENT_LENGTH.len() - 1)
                .max(self.pos);
            self.note_skipped(keep);
            let ahead = from.max(self.pos) - self.pos;
            if !self.fill(CHUNK).await? {
                self.note_skipped(self.buf.len());
                self.report_skipped();
                return Err(Stop::End);
            }
            from = self.pos + ahead;
        }
    }

    /// Counts `self.pos..to` as skipped and moves past it.
    fn note_skipped(&mut self, to: usize) {
        if to <= self.pos {
            return;
        }
        let room = SAMPLE.saturating_sub(self.sample.len());
        let take = room.min(to - self.pos);
        self.sample
            .extend_from_slice(&self.buf[self.pos..self.pos + take]);
        self.skipped += to - self.pos;
        self.pos = to;
    }

    /// Logs the skipped run, if any.
    fn report_skipped(&mut self) {
        if self.skipped == 0 {
            return;
        }
        let more = if self.skipped > self.sample.len() {
            "…"
        } else {
            ""
        };
        (self.log)(&format!(
            "skipped {} bytes of input that are not a message: `{}{more}`",
            self.skipped,
            self.sample.escape_ascii()
        ));
        self.skipped = 0;
        self.sample.clear();
    }

    /// The input ended inside a header block.
    fn end_inside(&mut self) -> Result<Header, Stop> {
        let rest = self.buf.len() - self.pos;
        if self.buf[self.pos..]
            .iter()
            .any(|b| !b.is_ascii_whitespace())
        {
            self.note_skipped(self.pos + rest);
        }
        self.report_skipped();
        Err(Stop::End)
    }

    /// Reads a body of `length` bytes.
    async fn body(&mut self, length: usize) -> Result<Vec<u8>, Stop> {
        while self.buf.len() - self.pos < length {
            let missing = length - (self.buf.len() - self.pos);
            if !self.fill(missing).await? {
                (self.log)(&format!(
                    "the input ended inside a message ({} of {length} bytes)",
                    self.buf.len() - self.pos
                ));
                return Err(Stop::End);
            }
        }
        let body = self.buf[self.pos..self.pos + length].to_vec();
        self.pos += length;
        if self.pos == self.buf.len() {
            self.buf.clear();
            self.pos = 0;
        }
        Ok(body)
    }
}

enum LengthError {
    NotANumber,
    TooLarge,
}

/// A `Content-Length` value: decimal digits, at most [`MAX_MESSAGE_BYTES`].
fn parse_length(value: &[u8]) -> Result<usize, LengthError> {
    if value.is_empty() || !value.iter().all(u8::is_ascii_digit) {
        return Err(LengthError::NotANumber);
    }
    let mut n: u64 = 0;
    for &digit in value {
        n = n
            .checked_mul(10)
            .and_then(|n| n.checked_add(u64::from(digit - b'0')))
            .ok_or(LengthError::TooLarge)?;
    }
    if n > MAX_MESSAGE_BYTES {
        return Err(LengthError::TooLarge);
    }
    usize::try_from(n).map_err(|_| LengthError::TooLarge)
}

/// `bytes` without leading and trailing spaces and tabs.
fn trim(bytes: &[u8]) -> &[u8] {
    let start = bytes.iter().position(|b| !matches!(b, b' ' | b'\t'));
    let Some(start) = start else {
        return &[];
    };
    let end = bytes.iter().rposition(|b| !matches!(b, b' ' | b'\t'));
    &bytes[start..=end.unwrap_or(start)]
}

/// A character of a header name (an HTTP token).
fn is_token(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b"!#$%&'*+-.^_`|~".contains(&b)
}

/// The offset of the first `content-length` (any case) in `bytes`.
fn find_header(bytes: &[u8]) -> Option<usize> {
    bytes
        .windows(CONTENT_LENGTH.len())
        .position(|w| w.eq_ignore_ascii_case(CONTENT_LENGTH))
}

/// What to do with one message body.
#[derive(Debug, PartialEq)]
pub enum Verdict {
    /// A JSON-RPC 2.0 request, notification or response: pass it on.
    Forward,
    /// Not valid: send this error answer (a JSON-RPC response body) and log
    /// the reason.
    Reply(Vec<u8>, String),
    /// A malformed response to one of the server's own requests: log the
    /// reason, answer nothing (an answer to an answer is never expected).
    Drop(String),
}

/// The members of a message that decide what it is. Unknown members are
/// ignored, as JSON-RPC allows; known ones given twice are an error. A
/// member given as `null` is present (`"id": null`, `"result": null`).
#[derive(Deserialize)]
struct Envelope {
    #[serde(default, deserialize_with = "present")]
    jsonrpc: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    id: Option<Value>,
    #[serde(default, deserialize_with = "present")]
    method: Option<Value>,
    #[serde(default, rename = "params", deserialize_with = "present")]
    _params: Option<IgnoredAny>,
    #[serde(default, deserialize_with = "present")]
    result: Option<IgnoredAny>,
    #[serde(default, deserialize_with = "present")]
    error: Option<IgnoredAny>,
}

/// `Some` for a member that is there, even as `null`.
fn present<'de, T: Deserialize<'de>, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(deserializer).map(Some)
}

/// JSON-RPC's Parse error.
pub const PARSE_ERROR: i64 = -32700;
/// JSON-RPC's Invalid Request.
pub const INVALID_REQUEST: i64 = -32600;

fn error_answer(code: i64, id: Value, message: String) -> Verdict {
    let body = json!({"jsonrpc": "2.0", "id": id, "error": {"code": code, "message": message}});
    Verdict::Reply(body.to_string().into_bytes(), message)
}

/// Whether `body` is a JSON-RPC 2.0 message tower-lsp-server accepts, and
/// the error answer if not (spec: JSON-RPC 2.0 §4.2, §5.1):
///
/// - not UTF-8, or not JSON: `-32700` Parse error, `id: null`;
/// - JSON, but not a request, notification or response object (an array —
///   LSP has no batches —, `jsonrpc` other than `"2.0"`, an `id` that is not
///   an integer, a string or `null`, a `method` that is not a string, a
///   request with `result` or `error`, an object with neither `method` nor
///   `result` nor `error`): `-32600` Invalid Request, with the message's
///   `id` when it is a valid one, else `id: null`;
/// - a response (no `method`, a `result` or an `error`) that is malformed:
///   dropped with a log line.
pub fn classify(body: &[u8]) -> Verdict {
    let text = match std::str::from_utf8(body) {
        Ok(text) => text,
        Err(e) => {
            let message = format!(
                "Parse error: the message is not UTF-8 (invalid byte at offset {})",
                e.valid_up_to()
            );
            return error_answer(PARSE_ERROR, Value::Null, message);
        }
    };
    let envelope = match serde_json::from_str::<Envelope>(text) {
        Ok(envelope) => envelope,
        Err(e) => {
            // The shape may be wrong before the text is found invalid: tell
            // the two apart on the whole text.
            if let Err(syntax) = serde_json::from_str::<IgnoredAny>(text) {
                return error_answer(PARSE_ERROR, Value::Null, format!("Parse error: {syntax}"));
            }
            let what = if text.trim_start().starts_with('[') {
                "a batch (an array); LSP messages are single objects".to_owned()
            } else if text.trim_start().starts_with('{') {
                e.to_string()
            } else {
                "not a JSON object".to_owned()
            };
            return error_answer(
                INVALID_REQUEST,
                Value::Null,
                format!("Invalid Request: {what}"),
            );
        }
    };
    let id = match &envelope.id {
        None => None,
        Some(v @ (Value::Null | Value::String(_))) => Some(v.clone()),
        Some(v @ Value::Number(n)) if n.as_i64().is_some() => Some(v.clone()),
        Some(_) => {
            return invalid(Value::Null, "`id` must be an integer, a string or null");
        }
    };
    let answer_id = id.clone().unwrap_or(Value::Null);
    if envelope.jsonrpc.as_ref().and_then(Value::as_str) != Some("2.0") {
        return invalid(answer_id, "`jsonrpc` must be \"2.0\"");
    }
    let is_answer = envelope.result.is_some() || envelope.error.is_some();
    match &envelope.method {
        Some(Value::String(_)) if is_answer => {
            invalid(answer_id, "a request cannot have `result` or `error`")
        }
        Some(Value::String(_)) => Verdict::Forward,
        Some(_) => invalid(answer_id, "`method` must be a string"),
        None if !is_answer => invalid(answer_id, "no `method`, `result` or `error`"),
        None if envelope.result.is_some() && envelope.error.is_some() => {
            Verdict::Drop("a response with both `result` and `error`; dropped".into())
        }
        None if id.is_none() => Verdict::Drop("a response without `id`; dropped".into()),
        None => match serde_json::from_str::<tower_lsp_server::jsonrpc::Response>(text) {
            Ok(_) => Verdict::Forward,
            Err(e) => Verdict::Drop(format!("a malformed response ({e}); dropped")),
        },
    }
}

fn invalid(id: Value, why: &str) -> Verdict {
    error_answer(INVALID_REQUEST, id, format!("Invalid Request: {why}"))
}

#[cfg(test)]
#[path = "transport_tests.rs"]
mod tests;
