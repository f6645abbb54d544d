//! `mimic fmt FILE... [--check]`: rewrite programs in the canonical layout,
//! with the options of the `[format]` table of each file's `mimic.toml`,
//! and expression files (`.xpr`) in theirs, which has no options.

use std::path::{Path, PathBuf};

use mimic_analysis::config::{Config, DiscoverError};
use mimic_analysis::{Code, Overrides, parse_expression_file};
use mimic_fmt::FormatOptions;

use crate::Exit;
use crate::driver::{convert, program_folder, report_config_error};
use crate::render::{self, Diagnostic};
use crate::source::read_source;

/// Format MIMIC files in place (comments kept, meaning unchanged), with the
/// options of the `[format]` table of mimic.toml; `.xpr` expression files
/// get their own layout.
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

/// The options of the program at `path`: the `[format]` table of its
/// project file (found as `mimic check` finds it), else the defaults. An
/// invalid project file is reported and formats nothing.
fn options_for(path: &Path) -> Result<FormatOptions, Exit> {
    match Config::discover(&program_folder(path), &Overrides::default(), None) {
        Ok(project) => Ok(project.config.format.resolve()),
        Err(DiscoverError::Project(error)) => {
            report_config_error(&error, mimic_files::DEFAULT_MAX_FILE_BYTES);
            Err(Exit::Errors)
        }
        Err(error @ DiscoverError::Setting(_)) => {
            render::emit_plain_error(&error.to_string());
            Err(Exit::Failure)
        }
    }
}

/// Reports the errors that keep the file at `path` from being formatted.
fn refuse(path: &Path, source: &str, diagnostics: &[Diagnostic], what: &str) -> Exit {
    let name = path.display().to_string();
    let _ = render::emit(&name, source, diagnostics);
    render::emit_plain_error(&format!("`{name}` has {what}; it was not formatted"));
    Exit::Errors
}

fn format_file(path: &Path, check: bool) -> Exit {
    let source = match read_source(path) {
        Ok(source) => source,
        Err(message) => {
            render::emit_plain_error(&message);
            return Exit::Failure;
        }
    };
    let formatted = if path.extension().is_some_and(|e| e == "xpr") {
        let Some(formatted) = mimic_fmt::format_expression(&source) else {
            // Only bad lines stop formatting; whether a name is a parameter
            // does not matter here.
            let diagnostics: Vec<Diagnostic> = parse_expression_file(&source, &|_| true)
                .diagnostics
                .iter()
                .filter(|d| d.code == Code::XprBadLine)
                .map(convert)
                .collect();
            return refuse(
                path,
                &source,
                &diagnostics,
                "lines that are not `NAME NUMBER`",
            );
        };
        formatted
    } else {
        let options = match options_for(path) {
            Ok(options) => options,
            Err(exit) => return exit,
        };
        let Some(formatted) = mimic_fmt::format_with(&source, &options) else {
            let parse = mimic_syntax::parse(&source);
            let diagnostics: Vec<Diagnostic> =
                parse.errors().iter().map(Diagnostic::from).collect();
            return refuse(path, &source, &diagnostics, "syntax errors");
        };
        formatted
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
