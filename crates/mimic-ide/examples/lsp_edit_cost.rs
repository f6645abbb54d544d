//! The cost of the latency benchmark's edits in the IDE layer, without a
//! server: opens the generated program of `scripts/bench-lsp`, computes
//! its diagnostics, then applies `EDITS` edits of one kind through
//! `AnalysisHost::edit_file` (as the server does: typed, then undone),
//! each followed by diagnostics, and prints the mean time of one.
//!
//! ```text
//! cargo build --release -p mimic-ide --example lsp_edit_cost
//! target/release/examples/lsp_edit_cost 100000 "middle (a level)" 200
//! perf record -g target/release/examples/lsp_edit_cost 100000 "middle (a level)" 200
//! ```

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

#[path = "../../mimic-ls/benches/support/program.rs"]
mod program;

fn main() {
    let mut args = std::env::args().skip(1);
    let lines: usize = args.next().and_then(|n| n.parse().ok()).unwrap_or(100_000);
    let kind = args
        .next()
        .unwrap_or_else(|| "middle (a level)".to_string());
    let edits: usize = args.next().and_then(|n| n.parse().ok()).unwrap_or(100);
    let Some(edit) = program::EDITS.iter().find(|e| e.name.starts_with(&kind)) else {
        let names: Vec<&str> = program::EDITS.iter().map(|e| e.name).collect();
        eprintln!("usage: lsp_edit_cost LINES KIND [EDITS]; KIND one of {names:?}");
        std::process::exit(2);
    };
    let mut text = program::generate(lines);
    let mut host = mimic_ide::AnalysisHost::new();
    let path = Path::new("/mimic-bench/program.mimic");
    let started = Instant::now();
    let file = host.set_file_text(path, Arc::from(text.as_str()));
    let first = host.snapshot().diagnostics(file).map_or(0, |d| d.len());
    assert_eq!(first, 0, "the generated program has diagnostics");
    eprintln!("open: {:.1} ms", started.elapsed().as_secs_f64() * 1e3);
    let mut times = Vec::with_capacity(edits);
    for i in 0..edits {
        let ((start, end), new_text) = edit.edit(&text, i % 2 == 1);
        text.replace_range(start..end, &new_text);
        let started = Instant::now();
        host.edit_file(
            path,
            &[mimic_ide::TextEdit {
                range: (start as u32, end as u32),
                new_text,
            }],
        );
        let count = host.snapshot().diagnostics(file).map_or(0, |d| d.len());
        times.push(started.elapsed().as_secs_f64() * 1e3);
        std::hint::black_box(count);
    }
    times.sort_by(f64::total_cmp);
    let p = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
    eprintln!(
        "{}: p50 {:.2} ms, p95 {:.2} ms over {} edits",
        edit.name,
        p(0.5),
        p(0.95),
        times.len()
    );
}
