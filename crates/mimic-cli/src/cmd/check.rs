//! `mimic check FILE...`: report every problem — syntax, names, parameters,
//! timing, and what compiling would report (clamping, the sample limit).

use std::path::PathBuf;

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
    match loaded.compile_reporting() {
        Some(_) => Exit::Success,
        None => Exit::Errors,
    }
}
