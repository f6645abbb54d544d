//! `mimic check FILE...`: report every problem — syntax, names, parameters,
//! timing, and what compiling would report (clamping, the sample limit).

use std::path::PathBuf;

use crate::Exit;
use crate::driver::{CompileArgs, with_tracks};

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
    // Compiling finds what only the tracks show: clamped values, the limit.
    with_tracks(path, args, |_, _, _| Exit::Success)
}
