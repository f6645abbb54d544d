//! Rendering of diagnostics rustc-style, with source snippets.
//!
//! Any layer's diagnostics (syntax now, semantic later) are converted to the
//! neutral [`Diagnostic`] and printed by [`render`] or [`emit`].

use std::io::{IsTerminal, Write};

use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::termcolor::{Buffer, ColorChoice, StandardStream, WriteColor};
use codespan_reporting::term::{self, Config};
use mimic_syntax::{Code, SyntaxError, TextRange};

/// How bad a diagnostic is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Severity {
    /// The program is rejected.
    Error,
    /// The program is accepted but probably wrong.
    Warning,
}

/// A diagnostic, independent of the layer that produced it.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Diagnostic {
    /// The stable code, written as text only here.
    pub code: Code,
    /// Error or warning.
    pub severity: Severity,
    /// What is wrong and what to do.
    pub message: String,
    /// The primary range in the source.
    pub range: TextRange,
    /// Other places that help explain it, each with a short message.
    pub related: Vec<(TextRange, String)>,
    /// An optional hint, printed as `help: ...`.
    pub help: Option<String>,
}

impl From<&SyntaxError> for Diagnostic {
    fn from(error: &SyntaxError) -> Diagnostic {
        Diagnostic {
            code: error.code,
            severity: Severity::Error,
            message: error.message.clone(),
            range: error.range,
            related: Vec::new(),
            help: error.help.clone(),
        }
    }
}

/// True if colour should be used on a stream: it is a terminal and `NO_COLOR`
/// is not set to a non-empty value.
pub fn use_color(stream_is_terminal: bool) -> bool {
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    stream_is_terminal && !no_color
}

/// A byte range clamped to the text and to char boundaries, for codespan.
fn clamp(source: &str, range: TextRange) -> std::ops::Range<usize> {
    let fix = |mut offset: usize| {
        offset = offset.min(source.len());
        while !source.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    };
    let start = fix(usize::from(range.start()));
    let end = fix(usize::from(range.end())).max(start);
    start..end
}

fn to_codespan(source: &str, diagnostic: &Diagnostic) -> CsDiagnostic<()> {
    let base = match diagnostic.severity {
        Severity::Error => CsDiagnostic::error(),
        Severity::Warning => CsDiagnostic::warning(),
    };
    let mut labels = vec![Label::primary((), clamp(source, diagnostic.range))];
    for (range, message) in &diagnostic.related {
        labels.push(Label::secondary((), clamp(source, *range)).with_message(message));
    }
    base.with_code(diagnostic.code.as_str())
        .with_message(diagnostic.message.clone())
        .with_labels(labels)
        .with_notes(
            diagnostic
                .help
                .iter()
                .map(|help| format!("help: {help}"))
                .collect(),
        )
}

/// Writes `diagnostics` about `source` (named `file_name`) to `writer`.
pub fn write_diagnostics(
    writer: &mut dyn WriteColor,
    file_name: &str,
    source: &str,
    diagnostics: &[Diagnostic],
) -> std::io::Result<()> {
    let file = SimpleFile::new(file_name, source);
    let config = Config::default();
    for diagnostic in diagnostics {
        term::emit_to_write_style(writer, &config, &file, &to_codespan(source, diagnostic))
            .map_err(std::io::Error::other)?;
    }
    Ok(())
}

/// Renders `diagnostics` to a string, with ANSI colours if `color`.
pub fn render(file_name: &str, source: &str, diagnostics: &[Diagnostic], color: bool) -> String {
    let mut buffer = if color {
        Buffer::ansi()
    } else {
        Buffer::no_color()
    };
    // Writing to memory cannot fail except through codespan's own checks,
    // which the clamped ranges satisfy.
    let _ = write_diagnostics(&mut buffer, file_name, source, diagnostics);
    String::from_utf8_lossy(buffer.as_slice()).into_owned()
}

/// Prints `diagnostics` to standard error, coloured when it is a terminal.
pub fn emit(file_name: &str, source: &str, diagnostics: &[Diagnostic]) -> std::io::Result<()> {
    let stream = stderr_stream();
    let mut lock = stream.lock();
    write_diagnostics(&mut lock, file_name, source, diagnostics)?;
    lock.flush()
}

/// Prints a one-line error (no source snippet) to standard error.
pub fn emit_plain_error(message: &str) {
    emit_error_line(None, message);
}

/// Prints a one-line error with its code (`error[E0406]: ...`), for a
/// diagnostic that has no place in a program.
pub fn emit_coded_error(code: mimic_syntax::Code, message: &str) {
    emit_error_line(Some(code), message);
}

/// Standard error, coloured when it is a terminal (see [`use_color`]).
fn stderr_stream() -> StandardStream {
    let choice = if use_color(std::io::stderr().is_terminal()) {
        ColorChoice::Auto
    } else {
        ColorChoice::Never
    };
    StandardStream::stderr(choice)
}

fn emit_error_line(code: Option<mimic_syntax::Code>, message: &str) {
    let stream = stderr_stream();
    let mut lock = stream.lock();
    let mut bold_red = codespan_reporting::term::termcolor::ColorSpec::new();
    bold_red
        .set_fg(Some(codespan_reporting::term::termcolor::Color::Red))
        .set_bold(true);
    let _ = lock.set_color(&bold_red);
    let _ = match code {
        Some(code) => write!(lock, "error[{code}]"),
        None => write!(lock, "error"),
    };
    let _ = lock.reset();
    let _ = writeln!(lock, ": {message}");
}

#[cfg(test)]
mod tests {
    use super::*;
    use mimic_syntax::TextSize;

    fn diagnostic(start: u32, end: u32) -> Diagnostic {
        Diagnostic {
            code: Code::UnusedDefinition,
            severity: Severity::Warning,
            message: "something".to_string(),
            range: TextRange::new(TextSize::new(start), TextSize::new(end)),
            related: vec![(
                TextRange::new(TextSize::new(0), TextSize::new(4)),
                "defined here".to_string(),
            )],
            help: Some("do this".to_string()),
        }
    }

    #[test]
    fn renders_header_snippet_related_and_help() {
        let text = render("a.mimic", "main { x; }\n", &[diagnostic(7, 8)], false);
        assert!(text.starts_with("warning[W0105]: something"), "{text}");
        assert!(text.contains("a.mimic:1:8"), "{text}");
        assert!(text.contains("defined here"), "{text}");
        assert!(text.contains("= help: do this"), "{text}");
    }

    #[test]
    fn out_of_range_and_mid_char_ranges_are_clamped() {
        let text = render("a.mimic", "é", &[diagnostic(1, 99)], false);
        assert!(text.contains("warning[W0105]"), "{text}");
    }

    #[test]
    fn colour_only_when_asked() {
        let plain = render("a.mimic", "main", &[diagnostic(0, 4)], false);
        assert!(!plain.contains('\u{1b}'));
        let coloured = render("a.mimic", "main", &[diagnostic(0, 4)], true);
        assert!(coloured.contains('\u{1b}'));
    }
}
