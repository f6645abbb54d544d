//! Latency of the server over stdio on generated programs (10,000 and
//! 100,000 lines by default): first open → diagnostics; keystroke →
//! `publishDiagnostics` for seven kinds of edit; hover, completion,
//! inlayHint and semanticTokens/range for a 100-line viewport; codeLens
//! for the whole file; the server's memory after 2,000 edits.
//!
//! `cargo bench -p mimic-ls --bench latency -- [--server PATH] [--old PATH]
//! [--lines 10000,100000] [--edits 200] [--runs 3] [--old-edits N]
//! [--old-runs N] [--lens-requests 20]` (`scripts/bench-lsp` runs it on the
//! release build). `--old` measures a second server (the code before a
//! change) in the same run. Each figure is the p95 of its samples in one
//! run, and the best of the runs. Not a timed test: it prints the figures
//! and the targets.

#[path = "../tests/common/mod.rs"]
mod common;

#[path = "support/program.rs"]
mod program;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::{Client, file_uri, position};
use serde_json::{Value, json};

const WAIT: Duration = Duration::from_secs(120);

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    if sorted.is_empty() {
        return Duration::ZERO;
    }
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// One run's figures: name → (p50, p95, n) in ms, and single values.
#[derive(Default)]
struct Figures {
    rows: Vec<(String, f64, f64, usize)>,
}

impl Figures {
    fn samples(&mut self, name: &str, mut s: Vec<Duration>) {
        s.sort();
        let (p50, p95) = (ms(percentile(&s, 0.5)), ms(percentile(&s, 0.95)));
        println!(
            "    {name:<34} n={:<4} p50={p50:>8.2} ms  p95={p95:>8.2} ms  max={:>8.2} ms",
            s.len(),
            ms(s.last().copied().unwrap_or_default())
        );
        self.rows.push((name.to_owned(), p50, p95, s.len()));
    }

    fn value(&mut self, name: &str, v: f64, unit: &str) {
        println!("    {name:<34} {v:.1} {unit}");
        self.rows.push((name.to_owned(), v, v, 1));
    }
}

fn status_kb(pid: u32, key: &str) -> f64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0.0)
}

/// Sends one edit (byte range of `text` replaced) and applies it to
/// `text`; the instant it was sent (after the client's own work).
fn send_edit(
    c: &mut Client,
    uri: &str,
    version: i64,
    text: &mut String,
    at: (usize, usize),
    new: &str,
) -> Instant {
    let (p, q) = (position(text, at.0, true), position(text, at.1, true));
    text.replace_range(at.0..at.1, new);
    let sent = Instant::now();
    c.edit(uri, version, p, q, new);
    sent
}

fn wait_diagnostics(c: &mut Client, uri: &str, version: i64) -> Instant {
    c.wait_for_at("textDocument/publishDiagnostics", WAIT, |p| {
        p["uri"] == uri && p["version"] == version
    })
    .unwrap_or_else(|| panic!("no diagnostics for version {version}"))
    .0
}

fn request(c: &mut Client, method: &str, params: Value) -> Duration {
    let t = Instant::now();
    let id = c.send_request(method, params);
    let (done, r) = c.response_at(id, WAIT);
    assert!(r.is_ok(), "{method} failed: {r:?}");
    done.duration_since(t)
}

/// One server, one program: every figure.
fn run(
    server: &Path,
    dir: &Path,
    text0: &str,
    edits: usize,
    lens_requests: usize,
    total: usize,
) -> Figures {
    let mut f = Figures::default();
    let path = dir.join("bench.mimic");
    std::fs::write(&path, text0).expect("write");
    let uri = file_uri(&path);
    let mut text = text0.to_owned();
    let mut c = Client::spawn(server);
    c.initialize(false, json!({ "mimic": { "profile": "" } }));
    let opened = Instant::now();
    c.open(&uri, "mimic", 0, &text);
    let first = c.diagnostics(&uri, Some(0));
    assert!(first.is_empty(), "the program is valid: {first:?}");
    f.value("open → first diagnostics", ms(opened.elapsed()), "ms");

    let mut version = 0i64;
    for kind in program::EDITS {
        let mut samples = Vec::with_capacity(edits);
        for i in 0..edits {
            let (range, new) = kind.edit(&text, i % 2 == 1);
            version += 1;
            let sent = send_edit(&mut c, &uri, version, &mut text, range, &new);
            samples.push(wait_diagnostics(&mut c, &uri, version).duration_since(sent));
        }
        if edits % 2 == 1 {
            // Leave the text as it was for the next kind.
            let (range, new) = kind.edit(&text, true);
            version += 1;
            send_edit(&mut c, &uri, version, &mut text, range, &new);
            wait_diagnostics(&mut c, &uri, version);
        }
        f.samples(&format!("keystroke→diagnostics: {}", kind.name), samples);
    }
    let timed_edits = version;

    let lines = text.lines().count();
    let doc = json!({ "uri": uri });
    let jaws: Vec<usize> = text.match_indices("jaw <").map(|(i, _)| i).collect();
    let (mut hover, mut completion, mut hints, mut tokens) = (vec![], vec![], vec![], vec![]);
    for k in 0..200usize {
        let at = jaws[(k * 104_729) % jaws.len()];
        let (line, col) = position(&text, at + 1, true);
        let pos = json!({ "line": line, "character": col });
        let params = json!({ "textDocument": doc, "position": pos });
        hover.push(request(&mut c, "textDocument/hover", params));
        let pos = json!({ "line": line, "character": col + 5 });
        let params = json!({ "textDocument": doc, "position": pos });
        completion.push(request(&mut c, "textDocument/completion", params));
        let top = (k * 7_919) % lines.saturating_sub(100).max(1);
        let viewport = json!({ "start": { "line": top, "character": 0 },
                               "end": { "line": top + 100, "character": 0 } });
        let params = json!({ "textDocument": doc, "range": viewport });
        hints.push(request(&mut c, "textDocument/inlayHint", params.clone()));
        tokens.push(request(&mut c, "textDocument/semanticTokens/range", params));
    }
    f.samples("hover", hover);
    f.samples("completion", completion);
    f.samples("inlayHint, 100 lines", hints);
    f.samples("semanticTokens/range, 100 lines", tokens);
    let mut lenses = Vec::new();
    for _ in 0..lens_requests {
        let params = json!({ "textDocument": doc });
        lenses.push(request(&mut c, "textDocument/codeLens", params));
    }
    f.samples("codeLens, whole file", lenses);

    // Up to `total` edits in all: the rest typed without waiting.
    let kind = &program::EDITS[0];
    let rest = total.saturating_sub(timed_edits as usize);
    for i in 0..rest {
        let (range, new) = kind.edit(&text, i % 2 == 1);
        version += 1;
        send_edit(&mut c, &uri, version, &mut text, range, &new);
    }
    if rest > 0 {
        wait_diagnostics(&mut c, &uri, version);
    }
    let pid = c.pid();
    f.value(
        &format!("RSS after {version} edits"),
        status_kb(pid, "VmRSS:") / 1024.0,
        "MB",
    );
    f.value("peak RSS (VmHWM)", status_kb(pid, "VmHWM:") / 1024.0, "MB");
    assert!(c.shutdown().success());
    f
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let num =
        |name: &str, default: usize| arg(name).and_then(|v| v.parse().ok()).unwrap_or(default);
    let server =
        arg("--server").map_or_else(|| common::server_binary().to_path_buf(), PathBuf::from);
    let old = arg("--old").map(PathBuf::from);
    let sizes: Vec<usize> = arg("--lines")
        .unwrap_or_else(|| "10000,100000".to_owned())
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let edits = num("--edits", 200);
    let runs = num("--runs", 3);
    let old_edits = num("--old-edits", edits);
    let old_runs = num("--old-runs", runs);
    let lens_requests = num("--lens-requests", 20);
    let total = num("--total-edits", 2000);
    let old_total = num("--old-total-edits", total);

    let dir = tempfile::tempdir().expect("tempdir");
    let mut table = Vec::new();
    for &lines in &sizes {
        let text = program::generate(lines);
        println!(
            "program: {} lines, {} bytes, {} uses of `nod`",
            text.lines().count(),
            text.len(),
            text.matches("nod;").count()
        );
        let mut servers = vec![("after", server.clone(), edits, runs, total)];
        if let Some(old) = &old {
            servers.push(("before", old.clone(), old_edits, old_runs, old_total));
        }
        for (label, path, edits, runs, total) in servers {
            let mut best: Vec<(String, f64, f64, usize)> = Vec::new();
            for r in 0..runs {
                println!("  {label} ({}), run {}:", path.display(), r + 1);
                let f = run(&path, dir.path(), &text, edits, lens_requests, total);
                for row in f.rows {
                    match best.iter_mut().find(|b| b.0 == row.0) {
                        Some(b) if row.2 < b.2 => *b = row,
                        Some(_) => {}
                        None => best.push(row),
                    }
                }
            }
            for (name, p50, p95, n) in best {
                table.push((lines, label, name, p50, p95, n, runs));
            }
        }
    }
    println!("\nbest of the runs (p95; single values as measured):");
    for (lines, label, name, p50, p95, n, runs) in table {
        println!(
            "  {lines:>6} lines  {label:<6}  {name:<34}  p50={p50:>9.2}  p95={p95:>9.2}  (n={n}, runs={runs})"
        );
    }
}
