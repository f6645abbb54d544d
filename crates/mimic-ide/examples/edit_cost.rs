//! The cost of editing the generated 10,000-line program of the benchmarks,
//! for instruction counts under callgrind: opens the program, computes its
//! diagnostics, then applies `EDITS` edits of one kind (alternating with
//! the original text), each followed by diagnostics.
//!
//! ```text
//! cargo build --release -p mimic-ide --example edit_cost
//! valgrind --tool=callgrind target/release/examples/edit_cost main 0
//! valgrind --tool=callgrind target/release/examples/edit_cost main 20
//! ```
//!
//! The difference of the two totals divided by 20 is the cost of one edit.

use std::path::Path;
use std::sync::Arc;

#[path = "../benches/support/program.rs"]
mod program;

use program::Edit;

fn main() {
    let mut args = std::env::args().skip(1);
    let kind = args.next().unwrap_or_else(|| "main".to_string());
    let edits: usize = args.next().and_then(|n| n.parse().ok()).unwrap_or(20);
    let Some(edit) = Edit::ALL.into_iter().find(|e| e.name() == kind) else {
        eprintln!("usage: edit_cost def|main|whitespace [EDITS]");
        std::process::exit(2);
    };
    let text: Arc<str> = Arc::from(program::program(10_000));
    let edited: Arc<str> = Arc::from(edit.apply(&text));
    let mut host = mimic_ide::AnalysisHost::new();
    let path = Path::new("/mimic-bench/program.mimic");
    let file = host.set_file_text(path, Arc::clone(&text));
    let first = host.snapshot().diagnostics(file).map_or(0, |d| d.len());
    assert_eq!(first, 0, "the generated program has diagnostics");
    for i in 0..edits {
        let next = if i % 2 == 0 { &edited } else { &text };
        host.set_file_text(path, Arc::clone(next));
        let count = host.snapshot().diagnostics(file).map_or(0, |d| d.len());
        assert_eq!(count, 0);
    }
}
