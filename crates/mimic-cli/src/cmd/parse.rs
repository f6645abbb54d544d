//! `mimic parse FILE`: print the syntax tree and the syntax errors.

use std::io::Write;
use std::path::PathBuf;

use crate::Exit;
use crate::render;
use crate::source::read_source;

/// Print the lossless syntax tree of a MIMIC file, then its syntax errors.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The file to parse.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
}

/// Prints the tree to standard output; exits 1 if there are syntax errors.
pub fn run(args: &Args) -> Exit {
    let source = match read_source(&args.file) {
        Ok(source) => source,
        Err(message) => {
            render::emit_plain_error(&message);
            return Exit::Failure;
        }
    };
    let parse = mimic_syntax::parse(&source);
    let mut stdout = std::io::stdout().lock();
    if stdout.write_all(parse.debug_tree().as_bytes()).is_err() || stdout.flush().is_err() {
        return Exit::Failure;
    }
    if parse.errors().is_empty() {
        Exit::Success
    } else {
        Exit::Errors
    }
}
