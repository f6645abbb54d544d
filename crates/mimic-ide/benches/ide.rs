//! Editor latency on a generated program of 10,000 lines: a one-character
//! edit followed by diagnostics, and hover and completion on a warm
//! database.

use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_ide::AnalysisHost;

#[path = "support/program.rs"]
mod program;

use program::Edit;

fn bench(c: &mut Criterion) {
    let text = program::program(10_000);
    assert!(mimic_syntax::parse(&text).errors().is_empty());
    let lines = text.lines().count();
    let middle = text.len() / 2;
    let text: Arc<str> = Arc::from(text.as_str());

    let mut host = AnalysisHost::new();
    let path = PathBuf::from("/mimic-bench/program.mimic");
    let file = host.set_file_text(&path, Arc::clone(&text));
    let initial = host.snapshot().diagnostics(file).unwrap();
    assert!(initial.is_empty(), "{:?}", &initial[..initial.len().min(3)]);

    let mut group = c.benchmark_group(format!("ide/{lines}-lines"));
    group.sample_size(30);
    let mut flip = false;
    // One edit (alternating with the original text) followed by the
    // diagnostics: inside a definition, inside `main`, and a space.
    for kind in Edit::ALL {
        let edited: Arc<str> = Arc::from(kind.apply(&text));
        assert!(host.snapshot().diagnostics(file).unwrap().is_empty());
        let name = match kind {
            Edit::InMain => "edit+diagnostics".to_string(),
            other => format!("edit-{}+diagnostics", other.name()),
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                flip = !flip;
                let next = if flip { &edited } else { &text };
                host.set_file_text(&path, Arc::clone(next));
                black_box(host.snapshot().diagnostics(file).unwrap())
            })
        });
    }
    let edited: Arc<str> = Arc::from(Edit::InMain.apply(&text));
    // The share of the edit: new input, parse (for the file's links).
    group.bench_function("edit-only", |b| {
        b.iter(|| {
            flip = !flip;
            let next = if flip { &edited } else { &text };
            black_box(host.set_file_text(&path, Arc::clone(next)))
        })
    });
    group.bench_function("parse-only", |b| {
        b.iter(|| black_box(mimic_syntax::parse(&text)))
    });
    let parse = mimic_syntax::parse(&text);
    let config = mimic_analysis::Config::default();
    group.bench_function("analyze-only", |b| {
        b.iter(|| {
            black_box(mimic_analysis::analyze(
                &text,
                &parse,
                &config,
                &mimic_analysis::NoFiles,
            ))
        })
    });
    host.set_file_text(&path, Arc::clone(&text));
    let snap = host.snapshot();
    snap.diagnostics(file).unwrap();
    let hover_at = (middle + text[middle..].find("jaw <left=15").unwrap() + 1) as u32;
    assert!(snap.hover(file, hover_at).unwrap().is_some());
    group.bench_function("hover", |b| {
        b.iter(|| black_box(snap.hover(file, hover_at).unwrap()))
    });
    let complete_at = (middle + text[middle..].find("hold=15").unwrap()) as u32;
    assert!(!snap.completions(file, complete_at).unwrap().is_empty());
    group.bench_function("completion", |b| {
        b.iter(|| black_box(snap.completions(file, complete_at).unwrap()))
    });
    group.bench_function("semantic_tokens", |b| {
        b.iter(|| black_box(snap.semantic_tokens(file).unwrap()))
    });
    group.bench_function("folding_ranges", |b| {
        b.iter(|| black_box(snap.folding_ranges(file).unwrap()))
    });
    group.bench_function("code_lenses", |b| {
        b.iter(|| black_box(snap.code_lenses(file).unwrap()))
    });
    group.bench_function("document_symbols", |b| {
        b.iter(|| black_box(snap.document_symbols(file).unwrap()))
    });
    group.bench_function("inlay_hints", |b| {
        b.iter(|| {
            black_box(
                snap.inlay_hints(file, (hover_at - 2000, hover_at + 2000))
                    .unwrap(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
