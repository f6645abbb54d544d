use std::sync::Mutex;

use super::*;

/// Reads every message of `input`, with the log lines and how it stopped.
fn read_all(input: &[u8]) -> (Vec<String>, Vec<String>, String) {
    let lines = Arc::new(Mutex::new(Vec::new()));
    let sink = lines.clone();
    let log: Log = Arc::new(move |line| sink.lock().expect("log").push(line.to_owned()));
    let runtime = tokio::runtime::Builder::new_current_thread()
        .build()
        .expect("runtime");
    let (bodies, stop) = runtime.block_on(async {
        let mut reader = FrameReader::new(input, log);
        let mut bodies = Vec::new();
        loop {
            match reader.next().await {
                Ok(body) => bodies.push(String::from_utf8_lossy(&body).into_owned()),
                Err(stop) => return (bodies, format!("{stop:?}")),
            }
        }
    });
    let lines = lines.lock().expect("log").clone();
    (bodies, lines, stop)
}

fn frame(body: &str) -> String {
    format!("Content-Length: {}\r\n\r\n{body}", body.len())
}

#[test]
fn messages_are_cut_at_their_length() {
    let input = format!("{}{}", frame("{\"a\":1}"), frame("[]"));
    let (bodies, log, stop) = read_all(input.as_bytes());
    assert_eq!(bodies, ["{\"a\":1}", "[]"]);
    assert!(log.is_empty(), "{log:?}");
    assert_eq!(stop, "End");
}

#[test]
fn headers_in_any_case_with_bare_line_feeds_and_other_headers() {
    let input = "content-length: 2\r\n\r\n{}\
                 Content-Length:2\n\n[]\
                 Content-Type: application/vscode-jsonrpc; charset=utf-8\r\nCONTENT-LENGTH: 1\r\n\r\n1\
                 \r\n\r\nContent-Length: 0\r\n\r\n";
    let (bodies, log, _) = read_all(input.as_bytes());
    assert_eq!(bodies, ["{}", "[]", "1", ""]);
    assert!(log.is_empty(), "{log:?}");
}

#[test]
fn garbage_between_messages_is_skipped_and_logged_once() {
    let mut input =
        format!("{}garbage\r\n\r\nmore: {}\x00", frame("1"), "x".repeat(100)).into_bytes();
    input.push(0xff);
    input.extend_from_slice(frame("2").as_bytes());
    let (bodies, log, _) = read_all(&input);
    assert_eq!(bodies, ["1", "2"]);
    assert_eq!(log.len(), 1, "{log:?}");
    assert!(
        log[0].starts_with(
            "skipped 119 bytes of input that are not a message: `garbage\\r\\n\\r\\nmore:"
        ),
        "{log:?}"
    );
}

#[test]
fn bad_headers_are_skipped_and_the_next_message_is_read() {
    let body = "{\"jsonrpc\":\"2.0\"}";
    let input = format!(
        "Content-Type: text/plain\r\n\r\n{body}\
         Content-Length: abc\r\n\r\n{body}\
         Content-Length: -5\r\n\r\n{body}\
         Content-Length: 2\r\nContent-Length: 3\r\n\r\n{body}\
         Content-Length 5\r\n\r\n{body}\
         {}",
        frame("ok")
    );
    let (bodies, log, stop) = read_all(input.as_bytes());
    assert_eq!(bodies, ["ok"]);
    assert_eq!(stop, "End");
    let joined = log.join("\n");
    for expected in [
        "a Content-Length that is not a number of bytes: `abc`; the header is skipped",
        "a message header without Content-Length; the header is skipped",
        "a Content-Length that is not a number of bytes: `-5`",
        "two different Content-Lengths",
        "skipped",
    ] {
        assert!(joined.contains(expected), "{expected}: {joined}");
    }
}

#[test]
fn a_garbage_header_split_across_reads_is_found() {
    // More than one read's worth of garbage without a line break, then a
    // message whose header straddles the end of a read.
    let mut input = vec![b'x'; CHUNK - 5];
    input.extend_from_slice(frame("{}").as_bytes());
    let (bodies, log, _) = read_all(&input);
    assert_eq!(bodies, ["{}"]);
    assert!(
        log[0].starts_with(&format!("skipped {} bytes", CHUNK - 5)),
        "{log:?}"
    );
}

#[test]
fn lengths_over_the_limit_stop_the_input() {
    for length in ["67108865", "99999999999", "184467440737095516160000"] {
        let input = format!("Content-Length: {length}\r\n\r\n{{}}{}", frame("{}"));
        let (bodies, _, stop) = read_all(input.as_bytes());
        assert!(bodies.is_empty());
        assert_eq!(stop, format!("TooLarge({length:?})"));
    }
    let at_limit = format!("Content-Length: {MAX_MESSAGE_BYTES}\r\n\r\n{{}}");
    let (_, log, stop) = read_all(at_limit.as_bytes());
    assert_eq!(stop, "End");
    assert!(
        log[0].contains("ended inside a message (2 of 67108864 bytes)"),
        "{log:?}"
    );
}

#[test]
fn an_endless_header_is_garbage_not_memory() {
    let mut input = b"Content-Length: 2\r\nX-Long: ".to_vec();
    input.extend(std::iter::repeat_n(b'a', 3 * CHUNK));
    input.extend_from_slice(frame("{}").as_bytes());
    let (bodies, log, _) = read_all(&input);
    assert_eq!(bodies, ["{}"]);
    assert!(log[0].starts_with("skipped"), "{log:?}");
}

#[test]
fn input_ending_inside_a_header_is_logged() {
    let (bodies, log, stop) = read_all(b"Content-Len");
    assert!(bodies.is_empty());
    assert_eq!(stop, "End");
    assert_eq!(
        log,
        ["skipped 11 bytes of input that are not a message: `Content-Len`"]
    );
    let (_, log, _) = read_all(b"\r\n\r\n");
    assert!(log.is_empty(), "{log:?}");
}

fn reply(body: &str) -> Value {
    match classify(body.as_bytes()) {
        Verdict::Reply(answer, _) => serde_json::from_slice(&answer).expect("json"),
        other => panic!("{body}: {other:?}"),
    }
}

#[test]
fn invalid_json_and_utf8_are_parse_errors() {
    for body in ["{", "", "{\"jsonrpc\":\"2.0\",}", "[1, 2", "nul", "{} {}"] {
        let answer = reply(body);
        assert_eq!(answer["error"]["code"], PARSE_ERROR, "{body}");
        assert_eq!(answer["id"], Value::Null, "{body}");
        assert_eq!(answer["jsonrpc"], "2.0");
    }
    let Verdict::Reply(answer, why) = classify(b"{\"method\":\"\xff\"}") else {
        panic!("not UTF-8");
    };
    let answer: Value = serde_json::from_slice(&answer).expect("json");
    assert_eq!(answer["error"]["code"], PARSE_ERROR);
    assert!(why.contains("offset 11"), "{why}");
}

#[test]
fn json_that_is_not_json_rpc_is_an_invalid_request() {
    let cases = [
        ("[]", Value::Null),
        (
            "[{\"jsonrpc\":\"2.0\",\"method\":\"initialized\"}]",
            Value::Null,
        ),
        ("42", Value::Null),
        ("\"hover\"", Value::Null),
        ("null", Value::Null),
        ("{}", Value::Null),
        ("{\"jsonrpc\":\"1.0\",\"id\":5,\"method\":\"x\"}", json!(5)),
        ("{\"id\":\"a\",\"method\":\"x\"}", json!("a")),
        (
            "{\"jsonrpc\":\"2.0\",\"id\":{\"x\":1},\"method\":\"x\"}",
            Value::Null,
        ),
        (
            "{\"jsonrpc\":\"2.0\",\"id\":1.5,\"method\":\"x\"}",
            Value::Null,
        ),
        (
            "{\"jsonrpc\":\"2.0\",\"id\":18446744073709551615,\"method\":\"x\"}",
            Value::Null,
        ),
        ("{\"jsonrpc\":\"2.0\",\"method\":5}", Value::Null),
        ("{\"jsonrpc\":\"2.0\",\"id\":9}", json!(9)),
        (
            "{\"jsonrpc\":\"2.0\",\"id\":3,\"method\":\"x\",\"result\":1}",
            json!(3),
        ),
        (
            "{\"jsonrpc\":\"2.0\",\"id\":3,\"id\":4,\"method\":\"x\"}",
            Value::Null,
        ),
        (
            "{\"jsonrpc\":\"2.0\",\"method\":\"x\",\"method\":\"y\"}",
            Value::Null,
        ),
    ];
    for (body, id) in cases {
        let answer = reply(body);
        assert_eq!(answer["error"]["code"], INVALID_REQUEST, "{body}");
        assert_eq!(answer["id"], id, "{body}");
    }
}

#[test]
fn valid_messages_go_on_and_tower_lsp_server_reads_them() {
    for body in [
        "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"initialize\",\"params\":{}}",
        "{\"jsonrpc\":\"2.0\",\"method\":\"initialized\"}",
        "{\"jsonrpc\":\"2.0\",\"id\":null,\"method\":\"x\"}",
        "{\"jsonrpc\":\"2.0\",\"id\":\"s\",\"method\":\"x\",\"params\":\"odd\",\"extra\":[1]}",
        "{\"jsonrpc\":\"2.0\",\"id\":-9223372036854775808,\"method\":\"x\"}",
        "{\"jsonrpc\":\"2.0\",\"id\":7,\"result\":null}",
        "{\"jsonrpc\":\"2.0\",\"id\":7,\"error\":{\"code\":-1,\"message\":\"no\"}}",
    ] {
        assert_eq!(classify(body.as_bytes()), Verdict::Forward, "{body}");
        let request = serde_json::from_str::<tower_lsp_server::jsonrpc::Request>(body);
        let response = serde_json::from_str::<tower_lsp_server::jsonrpc::Response>(body);
        assert!(request.is_ok() || response.is_ok(), "{body}");
    }
}

#[test]
fn malformed_responses_are_dropped_without_an_answer() {
    for body in [
        "{\"jsonrpc\":\"2.0\",\"id\":9,\"result\":1,\"error\":{}}",
        "{\"jsonrpc\":\"2.0\",\"result\":1}",
        "{\"jsonrpc\":\"2.0\",\"id\":9,\"error\":{}}",
        "{\"jsonrpc\":\"2.0\",\"id\":9,\"error\":{\"code\":\"x\",\"message\":1}}",
    ] {
        assert!(
            matches!(classify(body.as_bytes()), Verdict::Drop(_)),
            "{body}"
        );
    }
}

#[test]
fn garbage_glued_to_a_header_is_skipped_and_the_header_read() {
    for garbage in ["-", "x", "a: b", "Content-Length: x"] {
        let input = format!("{}{garbage}{}", frame("1"), frame("2"));
        let (bodies, log, _) = read_all(input.as_bytes());
        assert_eq!(bodies, ["1", "2"], "{garbage}");
        assert_eq!(
            log,
            [format!(
                "skipped {} bytes of input that are not a message: `{garbage}`",
                garbage.len()
            )],
            "{garbage}"
        );
    }
}
