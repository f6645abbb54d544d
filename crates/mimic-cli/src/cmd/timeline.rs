//! `mimic timeline FILE`: every action and group with its resolved times.

use std::path::PathBuf;

use mimic_tracks::output::{write_timeline_json, write_timeline_text};

use crate::Exit;
use crate::driver::{CompileArgs, emit_output, with_loaded};

/// The output formats of `mimic timeline`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default)]
pub enum TimelineFormat {
    /// A JSON array of entries in pre-order of the expanded program.
    #[default]
    Json,
    /// An indented tree with times.
    Text,
}

/// Print the resolved start and end of every action and group.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The program.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: TimelineFormat,
    /// Configuration options.
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Prints the timeline; exits 1 on any error in the program.
pub fn run(args: &Args) -> Exit {
    with_loaded(&args.file, &args.compile, |loaded| {
        let has_errors = loaded.report(&[]);
        let Some(program) = loaded.analysis.program.as_ref().filter(|_| !has_errors) else {
            return Exit::Errors;
        };
        let lines = loaded.entry_lines();
        emit_output(None, |out| match args.format {
            TimelineFormat::Json => write_timeline_json(program, &lines, out),
            TimelineFormat::Text => write_timeline_text(program, &lines, out),
        })
    })
}
