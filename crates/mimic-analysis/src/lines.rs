//! The one converter between byte offsets and lines and columns, for every
//! layer: the analysis' messages, `mimic timeline`, the IDE and the
//! language server.
//!
//! A [`LineIndex`] has one of two explicit modes of line breaks
//! ([`LineBreaks`]):
//!
//! - [`LineBreaks::Spec`], spec §8: LF ends a line (CRLF counts once, its CR
//!   is not part of the line's columns) and a lone CR is whitespace inside
//!   its line. The line numbers `mimic timeline` and the messages print.
//! - [`LineBreaks::Lsp`], the Language Server Protocol: LF, CRLF and a lone
//!   CR each end a line.
//!
//! Columns count UTF-8 bytes, UTF-16 code units or UTF-32 code points
//! ([`PositionEncoding`]). An index can follow edits of its text
//! ([`LineIndex::edit`]), re-reading only the lines around the edit.

/// Which characters end a line.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum LineBreaks {
    /// Spec §8: LF (and CRLF) only; a lone CR is an ordinary character.
    Spec,
    /// LSP: LF, CRLF and a lone CR.
    Lsp,
}

/// How columns are counted.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum PositionEncoding {
    /// UTF-8 bytes.
    Utf8,
    /// UTF-16 code units (the LSP default).
    Utf16,
    /// Code points (characters).
    Utf32,
}

/// A character wider than one byte: its offset and UTF-8 length.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
struct Wide {
    offset: u32,
    len: u8,
}

impl Wide {
    /// Its width in `enc` units.
    fn units(self, enc: PositionEncoding) -> u32 {
        match enc {
            PositionEncoding::Utf8 => u32::from(self.len),
            PositionEncoding::Utf16 if self.len == 4 => 2,
            PositionEncoding::Utf16 | PositionEncoding::Utf32 => 1,
        }
    }

    fn end(self) -> u32 {
        self.offset + u32::from(self.len)
    }
}

/// Line starts, line ends and the wide characters of one text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineIndex {
    breaks: LineBreaks,
    /// The start offset of every line.
    starts: Vec<u32>,
    /// The end of every line's content (before its line break).
    ends: Vec<u32>,
    /// Every non-ASCII character, by offset.
    wide: Vec<Wide>,
    len: u32,
}

impl Default for LineIndex {
    fn default() -> Self {
        LineIndex::new("")
    }
}

/// Reads `text[from..to]`, where `from` starts a line: for every line break,
/// the end of its line's content goes to `ends` and the start of the next
/// line to `starts`; every non-ASCII character goes to `wide`.
fn scan(
    text: &[u8],
    (from, to): (usize, usize),
    breaks: LineBreaks,
    starts: &mut Vec<u32>,
    ends: &mut Vec<u32>,
    wide: &mut Vec<Wide>,
) {
    let mut line_start = from;
    let mut i = from;
    while i < to {
        let b = text[i];
        if b >= 0x80 {
            let len = match b {
                0xC0..=0xDF => 2,
                0xE0..=0xEF => 3,
                _ => 4,
            };
            wide.push(Wide {
                offset: i as u32,
                len,
            });
            i += usize::from(len);
            continue;
        }
        let next = match (b, breaks) {
            (b'\n', LineBreaks::Spec) => {
                let cr = i > line_start && text[i - 1] == b'\r';
                ends.push(if cr { i - 1 } else { i } as u32);
                i + 1
            }
            (b'\n', LineBreaks::Lsp) => {
                ends.push(i as u32);
                i + 1
            }
            (b'\r', LineBreaks::Lsp) => {
                ends.push(i as u32);
                if text.get(i + 1) == Some(&b'\n') {
                    i + 2
                } else {
                    i + 1
                }
            }
            _ => {
                i += 1;
                continue;
            }
        };
        starts.push(next as u32);
        line_start = next;
        i = next;
    }
}

/// `n` moved by `delta` (an edit's change of length; results stay in the text).
fn shift(n: u32, delta: i64) -> u32 {
    (i64::from(n) + delta).clamp(0, i64::from(u32::MAX)) as u32
}

impl LineIndex {
    /// Indexes `text` with spec §8 line breaks (LF only).
    pub fn new(text: &str) -> LineIndex {
        LineIndex::with_breaks(text, LineBreaks::Spec)
    }

    /// Indexes `text` with LSP line breaks (LF, CRLF, lone CR).
    pub fn lsp(text: &str) -> LineIndex {
        LineIndex::with_breaks(text, LineBreaks::Lsp)
    }

    /// Indexes `text` with the given line breaks.
    pub fn with_breaks(text: &str, breaks: LineBreaks) -> LineIndex {
        let mut starts = vec![0];
        let mut ends = Vec::new();
        let mut wide = Vec::new();
        let bytes = text.as_bytes();
        scan(
            bytes,
            (0, bytes.len()),
            breaks,
            &mut starts,
            &mut ends,
            &mut wide,
        );
        ends.push(text.len() as u32);
        LineIndex {
            breaks,
            starts,
            ends,
            wide,
            len: text.len() as u32,
        }
    }

    /// Which characters end a line in this index.
    pub fn breaks(&self) -> LineBreaks {
        self.breaks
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

    /// The 0-based line of byte `offset` (clamped to the text).
    pub fn line(&self, offset: u32) -> u32 {
        let offset = offset.min(self.len);
        self.starts
            .partition_point(|&s| s <= offset)
            .saturating_sub(1) as u32
    }

    /// The 1-based line number of byte `offset`, as messages print it.
    pub fn line_number(&self, offset: u32) -> u32 {
        self.line(offset) + 1
    }

    /// The 0-based line and the byte column of `offset`.
    pub fn line_col(&self, offset: u32) -> (u32, u32) {
        self.position(offset, PositionEncoding::Utf8)
    }

    /// The byte offset of the start of 0-based `line`, if it exists.
    pub fn line_start(&self, line: u32) -> Option<u32> {
        self.starts.get(line as usize).copied()
    }

    /// The byte offset of the end of 0-based `line`'s content (before its
    /// line break), if it exists.
    pub fn line_end(&self, line: u32) -> Option<u32> {
        self.ends.get(line as usize).copied()
    }

    /// The wide characters of `[from, to)`.
    fn wide_in(&self, from: u32, to: u32) -> &[Wide] {
        let lo = self.wide.partition_point(|w| w.offset < from);
        let hi = self.wide.partition_point(|w| w.offset < to);
        &self.wide[lo..hi.max(lo)]
    }

    /// The 0-based line of `offset` and its column in `enc` units. Offsets
    /// past the end are clamped to it; an offset inside a character or
    /// inside a line break is moved back to the character's start or the
    /// line's end.
    pub fn position(&self, offset: u32, enc: PositionEncoding) -> (u32, u32) {
        let line = self.line(offset);
        let start = self.starts[line as usize];
        let offset = offset.min(self.ends[line as usize]);
        let mut wide = self.wide_in(start, offset);
        let mut col = offset - start;
        if let Some((last, before)) = wide.split_last()
            && last.end() > offset
        {
            // Inside a character: its start.
            col = last.offset - start;
            wide = before;
        }
        if enc == PositionEncoding::Utf8 {
            return (line, col);
        }
        let narrower: u32 = wide.iter().map(|w| u32::from(w.len) - w.units(enc)).sum();
        (line, col - narrower)
    }

    /// The byte offset of `col` (in `enc` units) on 0-based `line`; a column
    /// past the end of the line is its end, one inside a character is the
    /// character's start. `None` when the line does not exist.
    pub fn offset(&self, line: u32, col: u32, enc: PositionEncoding) -> Option<u32> {
        let start = self.line_start(line)?;
        let end = self.ends[line as usize];
        let mut at = start;
        let mut units = 0u32;
        for w in self.wide_in(start, end) {
            let ascii = w.offset - at;
            if units + ascii >= col {
                return Some(at + (col - units));
            }
            units += ascii;
            at = w.offset;
            let width = w.units(enc);
            if units + width > col {
                return Some(at);
            }
            units += width;
            at = w.end();
        }
        Some(u32::try_from(u64::from(at) + u64::from(col - units)).map_or(end, |o| o.min(end)))
    }

    /// The length in `enc` units of `[from, to)`, two offsets on one line
    /// (each moved back to its character's start).
    pub fn units(&self, from: u32, to: u32, enc: PositionEncoding) -> u32 {
        let (_, a) = self.position(from, enc);
        let (_, b) = self.position(to, enc);
        b.saturating_sub(a)
    }

    /// Follows an edit of the text: `range` (byte offsets in the old text)
    /// was replaced, and `text` is the whole new text. Only the lines
    /// around the edit are read again; the rest is moved.
    pub fn edit(&mut self, range: (u32, u32), text: &str) {
        let a = range.0.min(range.1).min(self.len);
        let b = range.0.max(range.1).min(self.len);
        let delta = text.len() as i64 - i64::from(self.len);
        let last_line = self.starts.len() - 1;
        // One line more on each side: a CR before the edit may meet an LF
        // it inserts, and the edit's last line may end in a changed break.
        let la = (self.line(a) as usize).saturating_sub(1);
        let lb = (self.line(b) as usize + 1).min(last_line);
        let to_end = lb == last_line;
        let r0 = self.starts[la];
        let r1 = if to_end {
            self.len
        } else {
            self.starts[lb + 1]
        };
        let new_r1 = if to_end {
            text.len()
        } else {
            shift(r1, delta) as usize
        };
        let mut starts = Vec::new();
        let mut ends = Vec::new();
        let mut wide = Vec::new();
        scan(
            text.as_bytes(),
            (r0 as usize, new_r1),
            self.breaks,
            &mut starts,
            &mut ends,
            &mut wide,
        );
        if to_end {
            ends.push(text.len() as u32);
        } else if starts.pop() != Some(new_r1 as u32) {
            // Cannot happen (the line after the region is untouched); be safe.
            *self = LineIndex::with_breaks(text, self.breaks);
            return;
        }
        for s in &mut self.starts[lb + 1..] {
            *s = shift(*s, delta);
        }
        for e in &mut self.ends[lb + 1..] {
            *e = shift(*e, delta);
        }
        self.starts.splice(la + 1..lb + 1, starts);
        self.ends.splice(la..=lb, ends);
        let w0 = self.wide.partition_point(|w| w.offset < r0);
        let w1 = self.wide.partition_point(|w| w.offset < r1);
        for w in &mut self.wide[w1..] {
            w.offset = shift(w.offset, delta);
        }
        self.wide.splice(w0..w1, wide);
        self.len = text.len() as u32;
    }
}

#[cfg(test)]
mod tests;
