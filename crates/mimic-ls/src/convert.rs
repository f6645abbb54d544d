//! Conversions between mimic-ide's byte offsets and LSP positions, and between
//! mimic-ide's results and LSP types.
//!
//! Every position goes through a [`Rope`] of the text the analysis saw, in the
//! negotiated [`Encoding`]. Lines end at LF, CRLF or a lone CR (as LSP says);
//! a column past the end of its line is clamped to the line's end and a line
//! past the end of the text to the end of the text, so no client input can
//! produce an out-of-range offset.

mod extras;
mod features;
mod semantic;

pub use extras::*;
pub use features::*;
pub use semantic::{LEGEND_MODIFIERS, LEGEND_TYPES, legend, semantic_tokens};

use ropey::Rope;
use tower_lsp_server::ls_types::{Position, PositionEncodingKind, Range};

/// The position encoding negotiated with the client.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Encoding {
    /// Columns count bytes.
    Utf8,
    /// Columns count UTF-16 code units (the LSP default).
    #[default]
    Utf16,
}

impl Encoding {
    /// UTF-8 if the client offers it, else UTF-16 (which every client supports).
    pub fn negotiate(offered: Option<&[PositionEncodingKind]>) -> Encoding {
        match offered {
            Some(kinds) if kinds.contains(&PositionEncodingKind::UTF8) => Encoding::Utf8,
            _ => Encoding::Utf16,
        }
    }

    /// The LSP name of this encoding.
    pub fn kind(self) -> PositionEncodingKind {
        match self {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
        }
    }
}

/// The char index just after the last char of `line` that is not part of
/// its line break.
fn line_end_char(rope: &Rope, line: usize) -> usize {
    let start = rope.line_to_char(line);
    let slice = rope.line(line);
    let mut len = slice.len_chars();
    if len > 0 && slice.char(len - 1) == '\n' {
        len -= 1;
    }
    if len > 0 && slice.char(len - 1) == '\r' {
        len -= 1;
    }
    start + len
}

/// The char index of an LSP position, clamped into the text.
pub fn position_to_char(rope: &Rope, pos: Position, enc: Encoding) -> usize {
    let line = pos.line as usize;
    if line >= rope.len_lines() {
        return rope.len_chars();
    }
    let start = rope.line_to_char(line);
    let end = line_end_char(rope, line);
    let col = pos.character as usize;
    match enc {
        Encoding::Utf16 => {
            let start_cu = rope.char_to_utf16_cu(start);
            let end_cu = rope.char_to_utf16_cu(end);
            if start_cu + col >= end_cu {
                end
            } else {
                // Inside a surrogate pair: the char that holds it.
                rope.utf16_cu_to_char(start_cu + col)
            }
        }
        Encoding::Utf8 => {
            let start_b = rope.char_to_byte(start);
            let end_b = rope.char_to_byte(end);
            if start_b + col >= end_b {
                end
            } else {
                // Inside a multi-byte char: the char that holds it.
                rope.byte_to_char(start_b + col)
            }
        }
    }
}

/// The byte offset of an LSP position, clamped into the text.
pub fn position_to_offset(rope: &Rope, pos: Position, enc: Encoding) -> u32 {
    to_u32(rope.char_to_byte(position_to_char(rope, pos, enc)))
}

/// The LSP position of a byte offset (clamped into the text; an offset inside
/// a multi-byte char counts as the start of that char).
pub fn offset_to_position(rope: &Rope, offset: u32, enc: Encoding) -> Position {
    let byte = (offset as usize).min(rope.len_bytes());
    let ch = rope.byte_to_char(byte);
    char_to_position(rope, ch, enc)
}

/// The LSP position of a char index.
pub fn char_to_position(rope: &Rope, ch: usize, enc: Encoding) -> Position {
    let ch = ch.min(rope.len_chars());
    let line = rope.char_to_line(ch);
    let start = rope.line_to_char(line);
    let col = match enc {
        Encoding::Utf16 => rope.char_to_utf16_cu(ch) - rope.char_to_utf16_cu(start),
        Encoding::Utf8 => rope.char_to_byte(ch) - rope.char_to_byte(start),
    };
    Position::new(to_u32(line), to_u32(col))
}

/// The LSP range of a byte range `(start, end)`.
pub fn range(rope: &Rope, (start, end): (u32, u32), enc: Encoding) -> Range {
    let (start, end) = (start.min(end), start.max(end));
    Range::new(
        offset_to_position(rope, start, enc),
        offset_to_position(rope, end, enc),
    )
}

/// The byte range of an LSP range (ordered, clamped into the text).
pub fn offset_range(rope: &Rope, r: Range, enc: Encoding) -> (u32, u32) {
    let a = position_to_offset(rope, r.start, enc);
    let b = position_to_offset(rope, r.end, enc);
    (a.min(b), a.max(b))
}

/// The char range of an LSP range (ordered, clamped into the text).
pub fn char_range(rope: &Rope, r: Range, enc: Encoding) -> std::ops::Range<usize> {
    let a = position_to_char(rope, r.start, enc);
    let b = position_to_char(rope, r.end, enc);
    a.min(b)..a.max(b)
}

/// The length of the text `rope[from..to]` (char indices) in `enc` units.
pub fn units(rope: &Rope, from: usize, to: usize, enc: Encoding) -> usize {
    match enc {
        Encoding::Utf16 => rope.char_to_utf16_cu(to) - rope.char_to_utf16_cu(from),
        Encoding::Utf8 => rope.char_to_byte(to) - rope.char_to_byte(from),
    }
}

/// `usize` to `u32`, saturating (texts over 4 GiB are not supported anyway).
pub fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests;
