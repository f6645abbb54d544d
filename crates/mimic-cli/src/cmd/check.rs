//! `mimic check FILE...`: report every problem — syntax, names, parameters,
//! timing, and what compiling would report (clamping, the sample limit).

use std::path::PathBuf;

use mimic_tracks::report::compile_with_diagnostics;

use crate::Exit;
use crate::driver::{CompileArgs, load};

/// Check MIMIC files and print their diagnostics.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The files to check.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Configuration options, as for `compile`.
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Checks every file; the exit code is the worst outcome over all files.
pub fn run(args: &Args) -> Exit {
    let mut exit = Exit::Success;
    for path in &args.files {
        exit = exit.max(check_file(path, &args.compile));
    }
    exit
}

fn check_file(path: &std::path::Path, args: &CompileArgs) -> Exit {
    let loaded = match load(path, args) {
        Ok(loaded) => loaded,
        Err(exit) => return exit,
    };
    // Compiling finds what only the tracks show: clamped values, the limit.
    let extra = match (&loaded.analysis.program, loaded.analysis.has_errors()) {
        (Some(program), false) => compile_with_diagnostics(program, &loaded.options).1,
        _ => Vec::new(),
    };
    if loaded.report(&extra) {
        Exit::Errors
    } else {
        Exit::Success
    }
}
