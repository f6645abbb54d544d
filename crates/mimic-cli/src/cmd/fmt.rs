//! `mimic fmt FILE... [--check]`: rewrite programs in the canonical layout.

use std::path::PathBuf;

use crate::Exit;
use crate::render::{self, Diagnostic};
use crate::source::read_source;

/// Format MIMIC files in place (comments kept, meaning unchanged).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The files to format.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Change nothing; exit 1 if a file is not formatted.
    #[arg(long)]
    pub check: bool,
}

/// Formats every file; files with syntax errors are reported and left alone.
pub fn run(args: &Args) -> Exit {
    let mut exit = Exit::Success;
    for path in &args.files {
        exit = exit.max(format_file(path, args.check));
    }
    exit
}

fn format_file(path: &std::path::Path, check: bool) -> Exit {
    let source = match read_source(path) {
        Ok(source) => source,
        Err(message) => {
            render::emit_plain_error(&message);
            return Exit::Failure;
        }
    };
    let Some(formatted) = mimic_fmt::format_text(&source) else {
        let parse = mimic_syntax::parse(&source);
        let diagnostics: Vec<Diagnostic> = parse.errors().iter().map(Diagnostic::from).collect();
        let name = path.display().to_string();
        let _ = render::emit(&name, &source, &diagnostics);
        render::emit_plain_error(&format!("`{name}` has syntax errors; it was not formatted"));
        return Exit::Errors;
    };
    if formatted == source {
        return Exit::Success;
    }
    if check {
        eprintln!(
            "{} is not formatted; run `mimic fmt {}`",
            path.display(),
            path.display()
        );
        return Exit::Errors;
    }
    match mimic_files::write_atomically(path, |w| w.write_all(formatted.as_bytes())) {
        Ok(()) => Exit::Success,
        Err(error) => {
            render::emit_plain_error(&error.to_string());
            Exit::Failure
        }
    }
}
