//! Lexing and parsing throughput on generated programs of 10 KB, 1 MB and
//! 10 MB (`scripts/bench-parse` runs this and prints the figures).

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

#[path = "support/program.rs"]
mod program;
use program::program;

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
