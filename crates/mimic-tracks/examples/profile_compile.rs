//! Compiles a generated program repeatedly, for profiling:
//! `cargo run --release -p mimic-tracks --example profile_compile -- ACTIONS PARAMETERS SECONDS`.

use std::time::Instant;

use mimic_analysis::{Config, NoFiles, analyze};
use mimic_tracks::generate::long_program;
use mimic_tracks::{Options, compile};

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (actions, parameters, seconds) = match args[..] {
        [a, p, s] => (a as usize, p as usize, s),
        _ => (10_000, 20, 3600.0),
    };
    let text = long_program(actions, parameters, seconds);
    let start = Instant::now();
    let parse = mimic_syntax::parse(&text);
    let parsed = start.elapsed();
    let analysis = analyze(&text, &parse, &Config::default(), &NoFiles);
    let analysed = start.elapsed();
    let Some(program) = analysis.program else {
        eprintln!("no program: {:?}", analysis.diagnostics.first());
        std::process::exit(1);
    };
    let tracks = compile(&program, &Options::default()).expect("tracks");
    let done = start.elapsed();
    let pairs: usize = tracks.tracks.values().map(Vec::len).sum();
    println!(
        "{} bytes, {actions} actions: parse {:?}, analysis {:?}, tracks {:?}, total {:?}; {pairs} pairs",
        text.len(),
        parsed,
        analysed - parsed,
        done - analysed,
        done
    );
}
