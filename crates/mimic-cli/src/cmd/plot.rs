//! `mimic plot FILE -o curves.svg`: an SVG plot of the tracks.

use std::path::PathBuf;

use mimic_tracks::plot::render_svg;

use crate::Exit;
use crate::driver::{CompileArgs, emit_output, with_tracks};
use crate::render;

/// Plot the tracks as SVG, like the paper's Figure 1.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The program.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The SVG file to write.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Also draw every action's own curve before blending, labelled by its line.
    #[arg(long)]
    pub contributions: bool,
    /// Sampling and configuration options.
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Compiles and plots; any error exits 1 and writes nothing.
pub fn run(args: &Args) -> Exit {
    with_tracks(&args.file, &args.compile, |loaded, program, tracks| {
        let lines = loaded.entry_lines();
        match render_svg(program, &tracks, args.contributions, &|e| lines(e).0) {
            Ok(svg) => emit_output(Some(&args.output), |out| out.write_all(svg.as_bytes())),
            Err(message) => {
                render::emit_plain_error(&format!("cannot draw the plot: {message}"));
                Exit::Failure
            }
        }
    })
}
