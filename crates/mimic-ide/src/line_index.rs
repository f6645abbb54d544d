//! Conversions between byte offsets and (line, column) positions in UTF-8
//! bytes or UTF-16 code units.
//!
//! A line ends at LF; a CR before the LF is not part of the line's columns
//! (so CRLF files behave like LF files), and a lone CR is an ordinary
//! character, as in the language (spec 1).

/// How columns are counted.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum PositionEncoding {
    /// Bytes.
    Utf8,
    /// UTF-16 code units (the LSP default).
    Utf16,
}

/// A character wider than one byte: its offset in the line, UTF-8 and
/// UTF-16 lengths.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
struct Wide {
    offset: u32,
    utf8: u8,
    utf16: u8,
}

/// Line starts and the wide characters of each line of one text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineIndex {
    /// The start offset of every line.
    starts: Vec<u32>,
    /// The end of the content of every line (before `\r\n` or `\n`).
    ends: Vec<u32>,
    /// Per line, its non-ASCII characters (line-relative offsets).
    wide: Vec<Vec<Wide>>,
    len: u32,
}

impl LineIndex {
    /// Indexes `text`.
    pub fn new(text: &str) -> Self {
        let bytes = text.as_bytes();
        let mut starts = vec![0u32];
        let mut ends = Vec::new();
        let mut wide = vec![Vec::new()];
        let mut line_start = 0usize;
        for (i, c) in text.char_indices() {
            if c == '\n' {
                let end = if i > line_start && bytes[i - 1] == b'\r' {
                    i - 1
                } else {
                    i
                };
                ends.push(end as u32);
                starts.push(i as u32 + 1);
                wide.push(Vec::new());
                line_start = i + 1;
            } else if !c.is_ascii()
                && let Some(line) = wide.last_mut()
            {
                line.push(Wide {
                    offset: (i - line_start) as u32,
                    utf8: c.len_utf8() as u8,
                    utf16: c.len_utf16() as u8,
                });
            }
        }
        ends.push(text.len() as u32);
        LineIndex {
            starts,
            ends,
            wide,
            len: text.len() as u32,
        }
    }

    /// The length of the text in bytes.
    pub fn len(&self) -> u32 {
        self.len
    }

    /// Whether the text is empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The number of lines (at least 1).
    pub fn line_count(&self) -> u32 {
        self.starts.len() as u32
    }

    /// The 0-based line of `offset` and its column in `enc` units. Offsets
    /// past the end are clamped to it; an offset inside a character or
    /// inside a line break is moved back to the character's start or the
    /// line's end.
    pub fn position(&self, offset: u32, enc: PositionEncoding) -> (u32, u32) {
        let offset = offset.min(self.len);
        let line = self
            .starts
            .partition_point(|&s| s <= offset)
            .saturating_sub(1);
        let start = self.starts[line];
        let offset = offset.min(self.ends[line]);
        let mut col = offset - start;
        let wide = &self.wide[line];
        if let Some(w) = wide
            .iter()
            .find(|w| w.offset < col && col < w.offset + u32::from(w.utf8))
        {
            col = w.offset;
        }
        match enc {
            PositionEncoding::Utf8 => (line as u32, col),
            PositionEncoding::Utf16 => {
                let narrower: u32 = wide
                    .iter()
                    .take_while(|w| w.offset < col)
                    .map(|w| u32::from(w.utf8 - w.utf16))
                    .sum();
                (line as u32, col - narrower)
            }
        }
    }

    /// The byte offset of `col` (in `enc` units) on 0-based `line`; a column
    /// past the end of the line is its end, one inside a character is the
    /// character's start. `None` when the line does not exist.
    pub fn offset(&self, line: u32, col: u32, enc: PositionEncoding) -> Option<u32> {
        let line = line as usize;
        let start = *self.starts.get(line)?;
        let end = self.ends[line];
        let mut byte_col = match enc {
            PositionEncoding::Utf8 => col,
            PositionEncoding::Utf16 => {
                let mut units = 0u32;
                let mut bytes = 0u32;
                let mut result = None;
                for w in &self.wide[line] {
                    let ascii = w.offset - bytes;
                    if units + ascii >= col {
                        result = Some(bytes + (col - units));
                        break;
                    }
                    units += ascii;
                    bytes = w.offset;
                    if units + u32::from(w.utf16) > col {
                        result = Some(bytes);
                        break;
                    }
                    units += u32::from(w.utf16);
                    bytes += u32::from(w.utf8);
                }
                result.unwrap_or_else(|| bytes.saturating_add(col - units))
            }
        };
        for w in &self.wide[line] {
            if w.offset < byte_col && byte_col < w.offset + u32::from(w.utf8) {
                byte_col = w.offset;
            }
        }
        Some(start.saturating_add(byte_col).min(end))
    }

    /// The byte offset of the start of 0-based `line`.
    pub fn line_start(&self, line: u32) -> Option<u32> {
        self.starts.get(line as usize).copied()
    }

    /// The 0-based line of `offset`.
    pub fn line(&self, offset: u32) -> u32 {
        self.position(offset, PositionEncoding::Utf8).0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use PositionEncoding::*;

    #[test]
    fn ascii_and_crlf() {
        let index = LineIndex::new("ab\r\ncd\nef");
        assert_eq!(index.position(0, Utf8), (0, 0));
        assert_eq!(index.position(2, Utf8), (0, 2));
        assert_eq!(index.position(3, Utf8), (0, 2)); // between CR and LF
        assert_eq!(index.position(4, Utf16), (1, 0));
        assert_eq!(index.position(9, Utf16), (2, 2));
        assert_eq!(index.position(100, Utf16), (2, 2));
        assert_eq!(index.offset(0, 10, Utf8), Some(2));
        assert_eq!(index.offset(1, 1, Utf16), Some(5));
        assert_eq!(index.offset(3, 0, Utf16), None);
        assert_eq!(index.line_count(), 3);
    }

    #[test]
    fn wide_characters() {
        // é is 2 bytes / 1 unit, 😀 is 4 bytes / 2 units.
        let text = "aé😀b\n😀";
        let index = LineIndex::new(text);
        assert_eq!(index.position(1, Utf16), (0, 1));
        assert_eq!(index.position(3, Utf16), (0, 2));
        assert_eq!(index.position(7, Utf16), (0, 4));
        assert_eq!(index.position(8, Utf16), (0, 5));
        assert_eq!(index.position(2, Utf8), (0, 1)); // inside é
        assert_eq!(index.position(5, Utf16), (0, 2)); // inside 😀
        assert_eq!(index.offset(0, 4, Utf16), Some(7));
        assert_eq!(index.offset(0, 3, Utf16), Some(3)); // inside the pair
        assert_eq!(index.offset(0, 5, Utf16), Some(8));
        assert_eq!(index.offset(0, 2, Utf8), Some(1));
        assert_eq!(index.offset(1, 2, Utf16), Some(13));
        for offset in 0..=text.len() as u32 {
            for enc in [Utf8, Utf16] {
                let (line, col) = index.position(offset, enc);
                let back = index.offset(line, col, enc).unwrap();
                assert!(text.is_char_boundary(back as usize));
                assert!(back <= offset);
            }
        }
    }
}
