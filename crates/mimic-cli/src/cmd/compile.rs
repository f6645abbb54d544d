//! `mimic compile FILE`: the parameter tracks (spec section 8).

use std::path::PathBuf;

use mimic_tracks::output::{Format, write_tracks_on};

use crate::Exit;
use crate::driver::{CompileArgs, emit_output, with_tracks};

/// The output formats of `mimic compile`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default)]
pub enum TracksFormat {
    /// `{"duration": T, "rate": R, "tracks": {...}}`
    #[default]
    Json,
    /// `parameter,time,value` rows.
    Csv,
    /// Per parameter its name, then `time value` lines.
    Text,
    /// A Live Link Face take: one row per frame, ARKit's 61 columns.
    Livelink,
    /// A glTF 2.0 morph-target animation (`.glb` when -o ends so).
    Gltf,
}

/// Compile a program to one time/value track per parameter.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The program.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Write the tracks here instead of standard output (a terminal gets a note for long tracks).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t)]
    pub format: TracksFormat,
    /// With --format gltf: add the animation to this model (.gltf or .glb).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<PathBuf>,
    /// Sampling and configuration options.
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Compiles; any error exits 1 with the diagnostics on stderr and writes
/// nothing.
pub fn run(args: &Args) -> Exit {
    with_tracks(&args.file, &args.compile, |loaded, _, tracks| {
        let format = match args.format {
            TracksFormat::Json => Format::Json,
            TracksFormat::Csv => Format::Csv,
            TracksFormat::Text => Format::Text,
            TracksFormat::Livelink | TracksFormat::Gltf => {
                return crate::pipelines::emit(args, loaded, &tracks);
            }
        };
        let jobs = loaded.options.jobs;
        let write = |out: &mut dyn std::io::Write| write_tracks_on(&tracks, format, jobs, out);
        if crate::terminal::compiles_to_terminal(args) {
            return crate::terminal::print_or_note(args, write);
        }
        emit_output(args.output.as_deref(), write)
    })
}
