//! MIMIC's lex + parse against taplo's TOML parser (lexing included) on
//! generated inputs of the same size, in one run, so the ratio means the
//! same on any machine (`scripts/bench-parse taplo` runs this).
//!
//! Criterion measures each parser (bytes and tokens per second); then both
//! are parsed alternately `MIMIC_VS_TAPLO_ROUNDS` times (default 20) and the
//! fastest parse of each gives the printed figures and the ratio.
//! `MIMIC_VS_TAPLO_ONCE=mimic` (or `taplo`) parses once instead, for
//! `valgrind --tool=callgrind --toggle-collect='*run_once*'` (the count
//! leaves out dropping the tree, as the timings do).

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput};
use mimic_parse_bench::{Measured, best_of_alternating, mimic_program, mimic_tokens, ratio};
use std::hint::black_box;

/// The size of both inputs.
const SIZE: usize = 1_000_000;

fn taplo_tokens(parse: taplo::parser::Parse) -> usize {
    parse
        .into_syntax()
        .descendants_with_tokens()
        .filter(|element| element.as_token().is_some())
        .count()
}

struct Inputs {
    mimic: String,
    toml: String,
}

fn inputs() -> Inputs {
    let mimic = mimic_program(SIZE);
    // The TOML document is as long as the program, give or take a service.
    let toml = mimic_parse_bench::toml_document(mimic.len());
    Inputs { mimic, toml }
}

/// One MIMIC parse (the function callgrind's `--toggle-collect` counts;
/// the tree is dropped after it returns).
#[inline(never)]
fn run_once_mimic(text: &str) -> mimic_syntax::Parse {
    mimic_syntax::parse(black_box(text))
}

/// One taplo parse, like [`run_once_mimic`].
#[inline(never)]
fn run_once_taplo(text: &str) -> taplo::parser::Parse {
    taplo::parser::parse(black_box(text))
}

fn main() {
    let inputs = inputs();
    if let Ok(which) = std::env::var("MIMIC_VS_TAPLO_ONCE") {
        match which.as_str() {
            "mimic" => drop(black_box(run_once_mimic(&inputs.mimic))),
            "taplo" => drop(black_box(run_once_taplo(&inputs.toml))),
            other => panic!("MIMIC_VS_TAPLO_ONCE is `mimic` or `taplo`, not `{other}`"),
        }
        return;
    }
    let mimic = mimic_syntax::parse(&inputs.mimic);
    assert!(mimic.errors().is_empty());
    let mimic_count = mimic_tokens(&mimic);
    let toml = taplo::parser::parse(&inputs.toml);
    assert!(toml.errors.is_empty());
    let toml_count = taplo_tokens(toml);

    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("vs-taplo");
    group.sample_size(20);
    for (name, text, tokens) in [
        ("mimic", &inputs.mimic, mimic_count),
        ("taplo", &inputs.toml, toml_count),
    ] {
        group.throughput(Throughput::ElementsAndBytes {
            elements: tokens as u64,
            bytes: text.len() as u64,
        });
        group.bench_with_input(BenchmarkId::new(name, "1MB"), text, |b, text| {
            // One parse per batch: its tree is dropped outside the timing.
            b.iter_batched(
                || (),
                |()| match name {
                    "mimic" => drop(black_box(mimic_syntax::parse(black_box(text)))),
                    _ => drop(black_box(taplo::parser::parse(black_box(text)))),
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
    c.final_summary();

    let rounds = std::env::var("MIMIC_VS_TAPLO_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(20);
    let (mimic_best, taplo_best) = best_of_alternating(
        rounds,
        || mimic_syntax::parse(black_box(&inputs.mimic)),
        || taplo::parser::parse(black_box(&inputs.toml)),
    );
    let ours = Measured {
        bytes: inputs.mimic.len(),
        tokens: mimic_count,
        best: mimic_best,
    };
    let theirs = Measured {
        bytes: inputs.toml.len(),
        tokens: toml_count,
        best: taplo_best,
    };
    let (bytes, tokens) = ratio(&ours, &theirs);
    println!("best of {rounds}, alternating:");
    println!("{}", ours.line("mimic"));
    println!("{}", theirs.line("taplo"));
    println!("ratio mimic/taplo: {bytes:.2}x bytes/s, {tokens:.2}x tokens/s");
}
