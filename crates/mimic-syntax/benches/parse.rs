//! Lexing and parsing throughput on generated programs of 10 KB, 1 MB and
//! 10 MB (`scripts/bench-parse` runs this and prints the figures).

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

/// The paper's Table 2 program, the unit the generated programs repeat.
const TABLE2: &str = include_str!("../../../examples/paper-table2.mimic");

/// A valid program of at least `size` bytes: definitions, then a `main`
/// whose parallel holds copies of Table 2's group with comments.
fn program(size: usize) -> String {
    let body = TABLE2
        .split_once("main")
        .map_or(TABLE2, |(_, body)| body)
        .trim();
    let mut text = String::with_capacity(size + TABLE2.len());
    text.push_str("defxpr smile \"smile.xpr\";\ndef blink { eyelid_left <in=0.1,hold=0,out=0.1,value=1>; }\nmain [\n");
    let mut copy = 0u32;
    while text.len() < size {
        copy += 1;
        text.push_str("  // copy ");
        text.push_str(&copy.to_string());
        text.push_str("\n  <left=");
        text.push_str(&(copy % 7).to_string());
        text.push_str(".5> ");
        text.push_str(body);
        text.push_str("\n  blink; smile <in=1,hold=2,out=1>;\n");
    }
    text.push_str("]\n");
    text
}

fn bench(c: &mut Criterion) {
    for (label, size) in [("10KB", 10_000), ("1MB", 1_000_000), ("10MB", 10_000_000)] {
        let text = program(size);
        assert!(mimic_syntax::parse(&text).errors().is_empty());
        let mut group = c.benchmark_group(label);
        group.throughput(Throughput::Bytes(text.len() as u64));
        if size >= 1_000_000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::new("lex", label), &text, |b, text| {
            b.iter(|| mimic_syntax::lex(black_box(text)))
        });
        group.bench_with_input(BenchmarkId::new("lex+parse", label), &text, |b, text| {
            // One parse per batch: its tree is dropped outside the timing and
            // its memory reused by the next parse, as in an editor.
            b.iter_batched(
                || (),
                |()| mimic_syntax::parse(black_box(text)),
                BatchSize::PerIteration,
            )
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
