//! The formatter of MIMIC programs (`mimic fmt` and the editor's "format
//! document"), on the syntax tree alone: it links no analysis and no
//! database.
//!
//! # Canonical layout
//! - Only whitespace changes: every token, comments included, stays as
//!   written and in its order (checked before any output is given).
//! - One definition, `main` or action a line; one indentation per group
//!   level (2 spaces unless [`FormatOptions`] say otherwise); `{`/`[` end their line, `}`/`]` stand on their own line.
//! - Blank lines between items (definitions, actions, comments on their own
//!   line) are kept, collapsed to one; none after an opening bracket or
//!   before a closing one.
//! - Parameters: `jaw <in=1, hold=2, value=0.5>;` — no spaces inside `< >`
//!   or around `=`, a space after each comma, a space between the name and
//!   `<`. A list that would pass column 100 (`max_width`) wraps after a comma, aligned
//!   after the `<`.
//! - Keyframes: `jaw ( 0 1 2; 0 0.5 0; )` on one line when they were
//!   written on one line and fit in 80 columns; else, as in the paper, the
//!   times over the values on two rows, in aligned columns (the values
//!   under the times, each column as wide as its widest number). A line
//!   break anywhere between `(` and `)` asks for the two rows.
//! - `def NAME {`, `defxpr NAME "file"` (a `;` after it is kept), `main <...> {`.
//! - Comments stay where they are: on their own line (re-indented to the
//!   level of what follows), at the end of the line after the token they
//!   follow, or, for a block comment that starts a line, before the
//!   definition or action that follows it on that line (`/* ... */ blink;`). A break forced inside an action by a comment continues the
//!   action on the next line, aligned after `<` or `(`, or indented.
//! - The file ends with one line break; CRLF files keep CRLF.
//!
//! Files with syntax errors are never formatted.
//!
//! Expression files (`.xpr`) have a formatter of their own,
//! [`format_expression`] (see [`expression`] for their layout).

use mimic_syntax::SyntaxKind::{self, WHITESPACE};

pub mod expression;
mod options;
mod printer;

pub use expression::{expression_edits, format_expression};
pub use options::{FormatOptions, FormatSettings};

/// Formats a program with the default options; `None` when it has syntax
/// errors.
pub fn format_text(text: &str) -> Option<String> {
    format_with(text, &FormatOptions::DEFAULT)
}

/// Formats a program with `options`; `None` when it has syntax errors.
pub fn format_with(text: &str, options: &FormatOptions) -> Option<String> {
    let parse = mimic_syntax::parse(text);
    if !parse.errors().is_empty() {
        return None;
    }
    let root = parse.syntax_node();
    let out = printer::Printer::new(text, &root, options).print(&root);
    // Never change meaning: the same tokens, and still no syntax errors.
    let same_tokens = significant(text).eq(significant(&out));
    (same_tokens && mimic_syntax::parse(&out).errors().is_empty()).then_some(out)
}

/// The non-whitespace tokens of `text` (kinds and texts).
fn significant(text: &str) -> impl Iterator<Item = (SyntaxKind, &str)> {
    mimic_syntax::lex(text)
        .into_iter()
        .filter(|(kind, _)| *kind != WHITESPACE)
        .map(move |(kind, r)| (kind, &text[usize::from(r.start())..usize::from(r.end())]))
}

/// A replacement of the byte range `range` of a text by `new_text`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edit {
    /// Start and end byte offsets in the old text.
    pub range: (u32, u32),
    /// What replaces them.
    pub new_text: String,
}

/// The whitespace runs of `text` before each non-whitespace token and at
/// the end: their ranges.
fn gaps(text: &str) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut start = 0u32;
    let mut end = 0u32;
    for (kind, r) in mimic_syntax::lex(text) {
        if kind == WHITESPACE {
            end = r.end().into();
        } else {
            out.push((start, end));
            start = r.end().into();
            end = start;
        }
    }
    out.push((start, text.len() as u32));
    out
}

/// The minimal edits, one per changed run of whitespace, that turn `old`
/// into `new`, two texts with the same non-whitespace tokens (a text and
/// its [`format_text`]), in text order.
pub fn whitespace_edits(old: &str, new: &str) -> Vec<Edit> {
    let old_gaps = gaps(old);
    let new_gaps = gaps(new);
    old_gaps
        .iter()
        .zip(&new_gaps)
        .filter_map(|(&(a, b), &(c, d))| {
            let was = &old[a as usize..b as usize];
            let now = &new[c as usize..d as usize];
            (was != now).then(|| Edit {
                range: (a, b),
                new_text: now.to_string(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests;
