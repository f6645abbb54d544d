//! The formatter of expression files (`.xpr`, spec 4): one `NAME NUMBER`
//! a line, `#` and `//` comments, blank lines.
//!
//! # Layout
//! - In each block of lines without a blank line between them, the numbers
//!   stand in one column, one space after the block's longest name.
//! - Names, numbers and comments stay as written (`0.80` stays `0.80`); a
//!   comment on its own line starts the line, a comment after a level
//!   follows its number after one space.
//! - Runs of blank lines become one; none at the start or the end.
//! - The file ends with one line break (an empty file stays empty), has no
//!   trailing spaces, keeps a leading BOM, and a CRLF file keeps CRLF.
//!
//! A file with a line that is not `NAME NUMBER` is never formatted, as
//! `mimic check` reports it (E0401). Repeated or unknown names (E0402,
//! E0403) do not stop formatting: the layout does not depend on them.

use mimic_syntax::is_ident;
use mimic_syntax::number::Decimal;

use crate::Edit;

/// One line of an expression file, as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Line<'a> {
    /// Nothing but whitespace.
    Blank,
    /// A comment alone on its line (from `#` or `//`, trailing whitespace
    /// left out).
    Comment(&'a str),
    /// `NAME NUMBER`, with the comment after it.
    Level {
        name: &'a str,
        number: &'a str,
        comment: Option<&'a str>,
    },
}

/// The characters the layout changes; everything else stays as written.
const LAYOUT: [char; 4] = [' ', '\t', '\r', '\n'];

/// The byte offset where a comment starts on `line`, if any.
fn comment_start(line: &str) -> Option<usize> {
    match (line.find('#'), line.find("//")) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// Reads one line (without its line break); `None` when it is not blank,
/// a comment or `NAME NUMBER`.
fn read_line(line: &str) -> Option<Line<'_>> {
    let (content, comment) = match comment_start(line) {
        Some(at) => (&line[..at], Some(line[at..].trim_end_matches(LAYOUT))),
        None => (line, None),
    };
    // The separators the reader of expression files splits on.
    let mut words = content.split([' ', '\t', '\r']).filter(|w| !w.is_empty());
    match (words.next(), words.next(), words.next()) {
        (None, ..) => Some(comment.map_or(Line::Blank, Line::Comment)),
        (Some(name), Some(number), None) if is_ident(name) && Decimal::parse(number).is_some() => {
            Some(Line::Level {
                name,
                number,
                comment,
            })
        }
        _ => None,
    }
}

/// Reads every line of `text` (after its BOM); `None` if one is bad.
fn read(text: &str) -> Option<Vec<Line<'_>>> {
    text.split('\n').map(read_line).collect()
}

/// Formats an expression file; `None` when a line is not blank, a comment
/// or `NAME NUMBER`.
pub fn format_expression(text: &str) -> Option<String> {
    let (bom, body) = match text.strip_prefix('\u{feff}') {
        Some(rest) => ("\u{feff}", rest),
        None => ("", text),
    };
    let newline = match body.find('\n') {
        Some(i) if body[..i].ends_with('\r') => "\r\n",
        _ => "\n",
    };
    let lines = read(body)?;
    let mut out = String::from(bom);
    let mut blocks = lines.split(|l| *l == Line::Blank).filter(|b| !b.is_empty());
    let mut first = true;
    for block in blocks.by_ref() {
        if !first {
            out.push_str(newline);
        }
        first = false;
        let width = block
            .iter()
            .filter_map(|l| match l {
                Line::Level { name, .. } => Some(name.len()),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        for line in block {
            match line {
                Line::Blank => {}
                Line::Comment(comment) => out.push_str(comment),
                Line::Level {
                    name,
                    number,
                    comment,
                } => {
                    out.push_str(&format!("{name:width$} {number}"));
                    if let Some(comment) = comment {
                        out.push(' ');
                        out.push_str(comment);
                    }
                }
            }
            out.push_str(newline);
        }
    }
    // Never change meaning: the same names, numbers and comments.
    let again = read(out.strip_prefix(bom).unwrap_or(&out))?;
    (written(&again).eq(written(&lines))).then_some(out)
}

/// The runs of layout characters of `text` before each other character
/// and at the end: their ranges.
fn gaps(text: &str) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (at, c) in text.char_indices() {
        if !LAYOUT.contains(&c) {
            out.push((start as u32, at as u32));
            start = at + c.len_utf8();
        }
    }
    out.push((start as u32, text.len() as u32));
    out
}

/// The minimal edits, one per changed run of spaces, tabs and line breaks,
/// that turn the expression file `old` into `new`, its
/// [`format_expression`], in text order (one edit of the whole text if the
/// two differ in anything else).
pub fn expression_edits(old: &str, new: &str) -> Vec<Edit> {
    let kept = |text: &'_ str| {
        text.chars()
            .filter(|c| !LAYOUT.contains(c))
            .collect::<String>()
    };
    if kept(old) != kept(new) {
        return vec![Edit {
            range: (0, old.len() as u32),
            new_text: new.to_string(),
        }];
    }
    gaps(old)
        .into_iter()
        .zip(gaps(new))
        .filter_map(|((a, b), (c, d))| {
            let now = &new[c as usize..d as usize];
            (old[a as usize..b as usize] != *now).then(|| Edit {
                range: (a, b),
                new_text: now.to_string(),
            })
        })
        .collect()
}

/// The lines that are not blank.
fn written<'a, 'b>(lines: &'b [Line<'a>]) -> impl Iterator<Item = &'b Line<'a>> {
    lines.iter().filter(|l| **l != Line::Blank)
}

#[cfg(test)]
mod tests {
    use expect_test::expect;

    use super::{expression_edits, format_expression};

    #[test]
    fn numbers_are_aligned_in_each_block() {
        let text =
            "# a smile\n  zyg_l 0.8 // left\nzygomatic_r\t\t-0.8e0   \n\n\n\njaw 0.10\n  // end\n";
        let out = format_expression(text).unwrap();
        expect![[r#"
            # a smile
            zyg_l       0.8 // left
            zygomatic_r -0.8e0

            jaw 0.10
            // end
        "#]]
        .assert_eq(&out);
        assert_eq!(format_expression(&out).as_deref(), Some(out.as_str()));
    }

    #[test]
    fn blank_lines_at_the_ends_are_dropped_and_one_line_break_ends_the_file() {
        assert_eq!(format_expression("\n\n a 1").as_deref(), Some("a 1\n"));
        assert_eq!(format_expression("a 1\n\n\n").as_deref(), Some("a 1\n"));
        assert_eq!(format_expression("").as_deref(), Some(""));
        assert_eq!(format_expression(" \n\t\n").as_deref(), Some(""));
    }

    #[test]
    fn crlf_and_bom_are_kept() {
        let out = format_expression("\u{feff}a  1\r\nbb 2 # two\r\n\r\n\r\nc 3\r\n").unwrap();
        assert_eq!(out, "\u{feff}a  1\r\nbb 2 # two\r\n\r\nc 3\r\n");
        assert_eq!(format_expression(&out).as_deref(), Some(out.as_str()));
    }

    #[test]
    fn files_with_bad_lines_are_not_formatted() {
        for text in ["a\n", "a 1 2\n", "3 4\n", "a x\n", "a 1\nb\n", "a- 1\n"] {
            assert_eq!(format_expression(text), None, "{text:?}");
        }
    }

    #[test]
    fn edits_change_only_the_layout_between_words() {
        let old = "a 1\nlong_name\t2 # x\n\n\nb 3\n";
        let new = format_expression(old).unwrap();
        let edits = expression_edits(old, &new);
        let ranges: Vec<_> = edits
            .iter()
            .map(|e| (e.range, e.new_text.as_str()))
            .collect();
        assert_eq!(
            ranges,
            [((1, 2), "         "), ((13, 14), " "), ((19, 22), "\n\n")]
        );
        let mut applied = old.to_string();
        for e in edits.iter().rev() {
            applied.replace_range(e.range.0 as usize..e.range.1 as usize, &e.new_text);
        }
        assert_eq!(applied, new);
        // Anything else changed: one edit of the whole text.
        assert_eq!(expression_edits("a 1", "b 1").len(), 1);
    }

    #[test]
    fn repeated_names_are_formatted() {
        assert_eq!(
            format_expression("a 1\na   2\n").as_deref(),
            Some("a 1\na 2\n")
        );
    }
}
