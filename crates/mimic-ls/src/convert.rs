//! Conversions between mimic-ide's byte offsets and LSP positions, and between
//! mimic-ide's results and LSP types.
//!
//! Every position goes through the [`LineIndex`] (LSP line breaks: LF, CRLF
//! and a lone CR each end a line) of the very text the analysis saw, in the
//! negotiated [`Encoding`]. A column past the end of its line is clamped to
//! the line's end and a line past the end of the text to the end of the
//! text, so no client input can produce an out-of-range offset.

mod extras;
mod features;
mod semantic;

pub use extras::*;
pub use features::*;
pub use semantic::{LEGEND_MODIFIERS, LEGEND_TYPES, legend, semantic_tokens, tokens_delta};

use mimic_ide::{LineIndex, PositionEncoding};
use tower_lsp_server::ls_types::{Position, PositionEncodingKind, Range};

/// The position encoding negotiated with the client.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Encoding {
    /// Columns count bytes.
    Utf8,
    /// Columns count UTF-16 code units (the LSP default).
    #[default]
    Utf16,
    /// Columns count code points.
    Utf32,
}

impl Encoding {
    /// UTF-8 if the client offers it, else UTF-32 if it offers that (both
    /// are cheaper than UTF-16 to convert), else UTF-16 (which every client
    /// supports).
    pub fn negotiate(offered: Option<&[PositionEncodingKind]>) -> Encoding {
        match offered {
            Some(kinds) if kinds.contains(&PositionEncodingKind::UTF8) => Encoding::Utf8,
            Some(kinds) if kinds.contains(&PositionEncodingKind::UTF32) => Encoding::Utf32,
            _ => Encoding::Utf16,
        }
    }

    /// The LSP name of this encoding.
    pub fn kind(self) -> PositionEncodingKind {
        match self {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
            Encoding::Utf32 => PositionEncodingKind::UTF32,
        }
    }

    /// The line index's name of this encoding.
    pub fn ide(self) -> PositionEncoding {
        match self {
            Encoding::Utf8 => PositionEncoding::Utf8,
            Encoding::Utf16 => PositionEncoding::Utf16,
            Encoding::Utf32 => PositionEncoding::Utf32,
        }
    }
}

/// The byte offset of an LSP position, clamped into the text.
pub fn position_to_offset(index: &LineIndex, pos: Position, enc: Encoding) -> u32 {
    index
        .offset(pos.line, pos.character, enc.ide())
        .unwrap_or(index.len())
}

/// The LSP position of a byte offset (clamped into the text; an offset inside
/// a multi-byte char counts as the start of that char, one inside a CRLF as
/// the end of its line).
pub fn offset_to_position(index: &LineIndex, offset: u32, enc: Encoding) -> Position {
    let (line, col) = index.position(offset, enc.ide());
    Position::new(line, col)
}

/// The LSP range of a byte range `(start, end)`.
pub fn range(index: &LineIndex, (start, end): (u32, u32), enc: Encoding) -> Range {
    let (start, end) = (start.min(end), start.max(end));
    Range::new(
        offset_to_position(index, start, enc),
        offset_to_position(index, end, enc),
    )
}

/// The byte range of an LSP range (ordered, clamped into the text).
pub fn offset_range(index: &LineIndex, r: Range, enc: Encoding) -> (u32, u32) {
    let a = position_to_offset(index, r.start, enc);
    let b = position_to_offset(index, r.end, enc);
    (a.min(b), a.max(b))
}

/// `usize` to `u32`, saturating (texts over 4 GiB are not supported anyway).
pub fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests;
