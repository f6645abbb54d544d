//! Output formats of `mimic compile` and `mimic timeline` (spec 8).
//!
//! Times are written exactly, as the decimal seconds of their nanoseconds;
//! values as the shortest decimal that reads back to the same binary64.

use std::fmt::Write as _;
use std::io::{self, Write};

use mimic_analysis::ResolvedProgram;

use crate::Tracks;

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

/// A value as the shortest decimal that reads back to it (`1.0`, `0.25`, `1e-7`).
fn value_text(v: f64) -> String {
    format!("{v:?}")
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

/// Writes `tracks` in `format`.
pub fn write_tracks(tracks: &Tracks, format: Format, out: &mut dyn Write) -> io::Result<()> {
    let mut out = io::BufWriter::new(out);
    match format {
        Format::Json => {
            write!(
                out,
                "{{\"duration\": {}, \"rate\": {}, \"tracks\": {{",
                tracks.duration, tracks.rate_text
            )?;
            for (i, (name, pairs)) in tracks.tracks.iter().enumerate() {
                if i > 0 {
                    out.write_all(b", ")?;
                }
                write!(out, "{}: [", json_string(name))?;
                for (j, (t, v)) in pairs.iter().enumerate() {
                    if j > 0 {
                        out.write_all(b", ")?;
                    }
                    write!(out, "[{t}, {}]", value_text(*v))?;
                }
                out.write_all(b"]")?;
            }
            out.write_all(b"}}\n")?;
        }
        Format::Csv => {
            writeln!(out, "parameter,time,value")?;
            for (name, pairs) in &tracks.tracks {
                for (t, v) in pairs {
                    writeln!(out, "{name},{t},{}", value_text(*v))?;
                }
            }
        }
        Format::Text => {
            for (name, pairs) in &tracks.tracks {
                writeln!(out, "{name}")?;
                for (t, v) in pairs {
                    writeln!(out, "{t} {}", value_text(*v))?;
                }
            }
        }
    }
    out.flush()
}

/// Writes the timeline as JSON: one object per action and group in pre-order
/// of the expanded program.
pub fn write_timeline_json(program: &ResolvedProgram, out: &mut dyn Write) -> io::Result<()> {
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
        write!(
            out,
            "\n  {{\"kind\": \"{}\", \"parameter\": {parameter}, \"line_start\": {}, \
             \"line_end\": {}, \"start\": {}, \"end\": {}}}",
            entry.kind.as_str(),
            entry.line_start,
            entry.line_end,
            entry.start,
            entry.end
        )?;
    }
    out.write_all(b"\n]\n")?;
    out.flush()
}

/// Writes the timeline as an indented tree: one line per entry with its
/// kind, parameter, lines and times.
pub fn write_timeline_text(program: &ResolvedProgram, out: &mut dyn Write) -> io::Result<()> {
    let mut out = io::BufWriter::new(out);
    writeln!(out, "program: 0 s → {} s", program.duration.short())?;
    for entry in &program.timeline {
        let indent = "  ".repeat(entry.depth as usize + 1);
        let lines = if entry.line_start == entry.line_end {
            format!("line {}", entry.line_start)
        } else {
            format!("lines {}–{}", entry.line_start, entry.line_end)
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
