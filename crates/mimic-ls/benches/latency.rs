//! Latency of the server over stdio on a generated 10,000-line program:
//! keystroke → `publishDiagnostics` over 500 single-character edits, hover
//! and completion request → response, and the server's peak RSS.
//!
//! `cargo bench -p mimic-ls --bench latency [-- --server PATH] [--lines N] [--edits N]`
//! (`scripts/bench-lsp` runs it on the release build). Not a timed test: it
//! prints the figures and the targets (p95 ≤ 20 ms diagnostics, ≤ 5 ms
//! hover/completion).

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use common::{Client, file_uri, position};
use serde_json::json;

/// A valid program of about `lines` lines: a sequence of parallels of
/// fades, oscillations, keyframes and macro uses.
fn program(lines: usize) -> String {
    let mut s = String::from(
        "// Generated for the latency benchmark.\n\
         def blink { eyelid_left <in=0.05,hold=0.05,out=0.05,value=1>; }\n\
         main {\n",
    );
    let mut i = 0;
    while s.lines().count() + 8 < lines {
        s.push_str(&format!(
            "  [ // block {i}\n    jaw <in=0.5,hold=1,out=0.5,value=0.3{d}>;\n    \
             eyelid_right <min=0.1,max=0.2,period=2>;\n    blink;\n    \
             head_rot_x ( 0 1 2;\n                 0 0.1 0; )\n  ]\n",
            d = i % 10
        ));
        i += 1;
    }
    s.push_str("}\n");
    s
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    if sorted.is_empty() {
        return Duration::ZERO;
    }
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn report(name: &str, mut samples: Vec<Duration>, target: Duration) {
    samples.sort();
    let (p50, p95) = (percentile(&samples, 0.5), percentile(&samples, 0.95));
    let max = samples.last().copied().unwrap_or_default();
    let verdict = if p95 <= target { "ok" } else { "OVER TARGET" };
    println!(
        "{name:<24} n={:<4} p50={:>7.2} ms  p95={:>7.2} ms  max={:>7.2} ms  (target p95 <= {} ms: {verdict})",
        samples.len(),
        p50.as_secs_f64() * 1e3,
        p95.as_secs_f64() * 1e3,
        max.as_secs_f64() * 1e3,
        target.as_millis()
    );
}

fn vm_hwm(pid: u32) -> String {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .map(|l| l.trim_start_matches("VmHWM:").trim().to_owned())
        .unwrap_or_else(|| "unknown".to_owned())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let server =
        arg("--server").map_or_else(|| common::server_binary().to_path_buf(), PathBuf::from);
    let lines: usize = arg("--lines")
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let edits: i64 = arg("--edits").and_then(|v| v.parse().ok()).unwrap_or(500);

    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bench.mimic");
    let mut text = program(lines);
    std::fs::write(&path, &text).expect("write");
    let uri = file_uri(&path);
    println!("server: {}", server.display());
    println!(
        "program: {} lines, {} bytes",
        text.lines().count(),
        text.len()
    );

    let mut c = Client::spawn(&server);
    c.initialize(false, json!({ "mimic": { "profile": "" } }));
    let opened = Instant::now();
    c.open(&uri, "mimic", 0, &text);
    let first = c.diagnostics(&uri, Some(0));
    println!(
        "open → first diagnostics: {:.1} ms ({} diagnostics)",
        opened.elapsed().as_secs_f64() * 1e3,
        first.len()
    );

    // Keystrokes: type a digit after `value=0.3` of some block, then delete it.
    let mut diag = Vec::new();
    let anchors: Vec<usize> = text
        .match_indices("value=0.3")
        .map(|(i, _)| i + 9)
        .collect();
    for version in 1..=edits {
        let at = anchors[(version as usize * 7919) % anchors.len()];
        let (line, col) = position(&text, at, true);
        let sent = if version % 2 == 1 {
            text.insert(at, '5');
            let t = Instant::now();
            c.edit(&uri, version, (line, col), (line, col), "5");
            t
        } else {
            // Delete what the previous edit typed (same anchor as before).
            let prev = anchors[((version - 1) as usize * 7919) % anchors.len()];
            let (l, c0) = position(&text, prev, true);
            text.remove(prev);
            let t = Instant::now();
            c.edit(&uri, version, (l, c0), (l, c0 + 1), "");
            t
        };
        let got = c.wait_for_at(
            "textDocument/publishDiagnostics",
            Duration::from_secs(30),
            |p| p["uri"] == uri.as_str() && p["version"] == version,
        );
        let (at, _) = got.unwrap_or_else(|| panic!("no diagnostics for version {version}"));
        diag.push(at.duration_since(sent));
    }

    // Hovers and completions at varied places.
    let mut hover = Vec::new();
    let mut completion = Vec::new();
    let targets: Vec<usize> = text.match_indices("jaw <").map(|(i, _)| i).collect();
    for k in 0..200usize {
        let at = targets[(k * 104_729) % targets.len()];
        let (line, col) = position(&text, at + 1, true);
        let params = json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": col } });
        let t = Instant::now();
        let id = c.send_request("textDocument/hover", params);
        let (done, r) = c.response_at(id, Duration::from_secs(30));
        assert!(r.is_ok(), "hover failed: {r:?}");
        hover.push(done.duration_since(t));
        let params = json!({ "textDocument": { "uri": uri }, "position": { "line": line, "character": col + 5 } });
        let t = Instant::now();
        let id = c.send_request("textDocument/completion", params);
        let (done, r) = c.response_at(id, Duration::from_secs(30));
        assert!(r.is_ok(), "completion failed: {r:?}");
        completion.push(done.duration_since(t));
    }

    report("keystroke→diagnostics", diag, Duration::from_millis(20));
    report("hover", hover, Duration::from_millis(5));
    report("completion", completion, Duration::from_millis(5));
    println!("peak RSS (VmHWM): {}", vm_hwm(c.pid()));
    assert!(c.shutdown().success());
}
