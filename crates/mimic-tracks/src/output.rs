//! Output formats of `mimic compile` and `mimic timeline` (spec 8).
//!
//! Times are written exactly, as the decimal seconds of their nanoseconds;
//! values as the shortest decimal that reads back to the same binary64.

use std::fmt::Write as _;
use std::io::{self, Write};

use mimic_analysis::{ResolvedProgram, Time, TimelineEntry};

use crate::number_text::TimeWriter;
use crate::parallel::Workers;
use crate::{Tracks, number_text};

/// A track output format.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Format {
    /// `{"duration": T, "rate": R, "tracks": {...}}`
    Json,
    /// `parameter,time,value` rows.
    Csv,
    /// Per parameter its name, then `time value` lines.
    Text,
}

/// A string as a JSON string literal.
fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Writes `tracks` in `format`, streaming on the calling thread: the text
/// goes to `out` in pieces of about [`CHUNK`] bytes as it is made, never
/// the whole document at once.
pub fn write_tracks(tracks: &Tracks, format: Format, out: &mut dyn Write) -> io::Result<()> {
    write_tracks_on(tracks, format, 1, out)
}

/// Writes `tracks` in `format` like [`write_tracks`], with the text of
/// blocks of [`BLOCK`] pairs made side by side on `jobs` threads (0: one
/// per core; 1: the calling thread, starting none) and written in order.
/// The bytes are the same for every `jobs`; a couple of blocks per thread
/// are held at a time.
pub fn write_tracks_on(
    tracks: &Tracks,
    format: Format,
    jobs: usize,
    out: &mut dyn Write,
) -> io::Result<()> {
    let workers = Workers::new(jobs);
    let mut out = Chunks::new(out);
    let mut times = TimeWriter::default();
    head(format, tracks, &mut out.buffer);
    for (i, (name, pairs)) in tracks.tracks.iter().enumerate() {
        track_head(format, i, name, &mut out.buffer);
        if workers.threads() <= 1 || pairs.len() <= BLOCK {
            for (j, &(t, v)) in pairs.iter().enumerate() {
                pair(format, name, j, (t, v), &mut times, &mut out.buffer);
                out.pass()?;
            }
        } else {
            let blocks: Vec<(usize, &[(Time, f64)])> = pairs
                .chunks(BLOCK)
                .enumerate()
                .map(|(b, block)| (b * BLOCK, block))
                .collect();
            for window in blocks.chunks(2 * workers.threads()) {
                let texts = workers.map(window, |&(first, block)| {
                    let mut text = Vec::with_capacity(block.len() * 40);
                    let mut times = TimeWriter::default();
                    for (k, &pair_k) in block.iter().enumerate() {
                        pair(format, name, first + k, pair_k, &mut times, &mut text);
                    }
                    text
                });
                for text in &texts {
                    out.bytes(text)?;
                }
            }
        }
        track_tail(format, &mut out.buffer);
    }
    tail(format, &mut out.buffer);
    out.finish()
}

/// The pairs per block of text made on one thread by [`write_tracks_on`].
pub const BLOCK: usize = 8192;

/// What comes before the first track.
fn head(format: Format, tracks: &Tracks, out: &mut Vec<u8>) {
    match format {
        Format::Json => {
            out.extend_from_slice(b"{\"duration\": ");
            number_text::push_time(out, tracks.duration);
            out.extend_from_slice(b", \"rate\": ");
            out.extend_from_slice(tracks.rate_text.as_bytes());
            out.extend_from_slice(b", \"tracks\": {");
        }
        Format::Csv => out.extend_from_slice(b"parameter,time,value\n"),
        Format::Text => {}
    }
}

/// What comes before the pairs of track number `index`.
fn track_head(format: Format, index: usize, name: &str, out: &mut Vec<u8>) {
    match format {
        Format::Json => {
            if index > 0 {
                out.extend_from_slice(b", ");
            }
            out.extend_from_slice(json_string(name).as_bytes());
            out.extend_from_slice(b": [");
        }
        Format::Csv => {}
        Format::Text => {
            out.extend_from_slice(name.as_bytes());
            out.push(b'\n');
        }
    }
}

/// Pair number `index` of the track of `name`.
fn pair(
    format: Format,
    name: &str,
    index: usize,
    (t, v): (Time, f64),
    times: &mut TimeWriter,
    out: &mut Vec<u8>,
) {
    match format {
        Format::Json if index > 0 => {
            // `, [`, the time, `, `, the value and `]` in one copy of fixed
            // size, shortened again: most of the bytes of a pair at the
            // cost of one.
            let mut value = [0u8; number_text::VALUE_ROOM];
            let Some(value_len) = number_text::write_value(&mut value, v) else {
                out.extend_from_slice(b", [");
                time_and_value(out, times, t, b", ", v);
                out.push(b']');
                return;
            };
            let mut time = [0u8; number_text::TIME_ROOM];
            let len = times.write(&mut time, t);
            let mut text = [0u8; 3 + number_text::TIME_ROOM + 2 + number_text::VALUE_ROOM];
            text[..3].copy_from_slice(b", [");
            text[3..3 + number_text::TIME_ROOM].copy_from_slice(&time);
            text[3 + len..5 + len].copy_from_slice(b", ");
            let at = 5 + len;
            text[at..at + number_text::VALUE_ROOM].copy_from_slice(&value);
            text[at + value_len] = b']';
            let keep = out.len() + at + value_len + 1;
            out.extend_from_slice(&text);
            out.truncate(keep);
        }
        Format::Json => {
            out.push(b'[');
            time_and_value(out, times, t, b", ", v);
            out.push(b']');
        }
        Format::Csv => {
            out.extend_from_slice(name.as_bytes());
            out.push(b',');
            time_and_value(out, times, t, b",", v);
            out.push(b'\n');
        }
        Format::Text => {
            time_and_value(out, times, t, b" ", v);
            out.push(b'\n');
        }
    }
}

/// `t`, `separator`, `v`.
fn time_and_value(out: &mut Vec<u8>, times: &mut TimeWriter, t: Time, separator: &[u8], v: f64) {
    let mut time = [0u8; number_text::TIME_ROOM];
    let len = times.write(&mut time, t);
    let keep = out.len() + len;
    out.extend_from_slice(&time);
    out.truncate(keep);
    out.extend_from_slice(separator);
    number_text::push_value(out, v);
}

/// What comes after the pairs of a track.
fn track_tail(format: Format, out: &mut Vec<u8>) {
    if format == Format::Json {
        out.push(b']');
    }
}

/// What comes after the last track.
fn tail(format: Format, out: &mut Vec<u8>) {
    if format == Format::Json {
        out.extend_from_slice(b"}}\n");
    }
}

/// The size of the pieces the track writers hand to their writer.
pub const CHUNK: usize = 64 * 1024;

/// Text built in a buffer of about [`CHUNK`] bytes and handed to the writer
/// whenever it fills.
struct Chunks<'a> {
    buffer: Vec<u8>,
    out: &'a mut dyn Write,
}

impl<'a> Chunks<'a> {
    fn new(out: &'a mut dyn Write) -> Chunks<'a> {
        Chunks {
            buffer: Vec::with_capacity(CHUNK + 256),
            out,
        }
    }

    /// Hands the buffer to the writer once it holds a chunk.
    fn pass(&mut self) -> io::Result<()> {
        if self.buffer.len() >= CHUNK {
            self.out.write_all(&self.buffer)?;
            self.buffer.clear();
        }
        Ok(())
    }

    /// Hands the buffer, then `text`, to the writer.
    fn bytes(&mut self, text: &[u8]) -> io::Result<()> {
        if !self.buffer.is_empty() {
            self.out.write_all(&self.buffer)?;
            self.buffer.clear();
        }
        self.out.write_all(text)
    }

    /// Hands over the rest and flushes the writer.
    fn finish(mut self) -> io::Result<()> {
        self.out.write_all(&self.buffer)?;
        self.buffer.clear();
        self.out.flush()
    }
}

/// The first and last source lines of a timeline entry (the entries are
/// position-free: `mimic_analysis::SourceMap::entry_lines` gives them).
pub type EntryLines<'a> = &'a dyn Fn(&TimelineEntry) -> (u32, u32);

/// Writes the timeline as JSON: one object per action and group in pre-order
/// of the expanded program, with its source lines from `lines`.
pub fn write_timeline_json(
    program: &ResolvedProgram,
    lines: EntryLines<'_>,
    out: &mut dyn Write,
) -> io::Result<()> {
    let mut out = io::BufWriter::new(out);
    out.write_all(b"[")?;
    for (i, entry) in program.timeline.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        let parameter = entry
            .parameter
            .as_deref()
            .map_or_else(|| "null".to_string(), json_string);
        let (line_start, line_end) = lines(entry);
        write!(
            out,
            "\n  {{\"kind\": \"{}\", \"parameter\": {parameter}, \"line_start\": {}, \
             \"line_end\": {}, \"start\": {}, \"end\": {}}}",
            entry.kind.as_str(),
            line_start,
            line_end,
            entry.start,
            entry.end
        )?;
    }
    out.write_all(b"\n]\n")?;
    out.flush()
}

/// Writes the timeline as an indented tree: one line per entry with its
/// kind, parameter, lines (from `lines`) and times.
pub fn write_timeline_text(
    program: &ResolvedProgram,
    lines: EntryLines<'_>,
    out: &mut dyn Write,
) -> io::Result<()> {
    let mut out = io::BufWriter::new(out);
    writeln!(out, "program: 0 s → {} s", program.duration.short())?;
    for entry in &program.timeline {
        let indent = "  ".repeat(entry.depth as usize + 1);
        let (line_start, line_end) = lines(entry);
        let lines = if line_start == line_end {
            format!("line {line_start}")
        } else {
            format!("lines {line_start}–{line_end}")
        };
        let what = match &entry.parameter {
            Some(p) => format!("{} {p}", entry.kind.as_str()),
            None => entry.kind.as_str().to_string(),
        };
        writeln!(
            out,
            "{indent}{what} ({lines}): {} s → {} s ({} s)",
            entry.start.short(),
            entry.end.short(),
            entry.end.saturating_sub(entry.start).short()
        )?;
    }
    out.flush()
}
