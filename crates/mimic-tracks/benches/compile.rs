//! Compile-time benchmarks: the paper's example, and 10,000 atomic actions
//! over one hour on 20 parameters at 60 frames per second.

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_analysis::{Config, NoFiles, analyze};
use mimic_tracks::generate::long_program;
use mimic_tracks::{Options, compile};

fn compile_text(text: &str) -> usize {
    let parse = mimic_syntax::parse(text);
    let analysis = analyze(text, &parse, &Config::default(), &NoFiles);
    let program = analysis.program.expect("program");
    let tracks = compile(&program, &Options::default()).expect("tracks");
    tracks.tracks.values().map(Vec::len).sum()
}

fn benches(c: &mut Criterion) {
    let paper = include_str!("../../../examples/paper-table2.mimic");
    c.bench_function("compile paper-table2", |b| b.iter(|| compile_text(paper)));
    let long = long_program(10_000, 20, 3600.0);
    let mut group = c.benchmark_group("compile 10k actions, 1 h, 20 parameters");
    group.sample_size(10);
    group.bench_function("parse+analyze+tracks", |b| b.iter(|| compile_text(&long)));
    group.finish();
}

criterion_group!(compile_benches, benches);
criterion_main!(compile_benches);
