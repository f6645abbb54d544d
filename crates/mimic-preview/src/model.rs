//! The page's data, built from a program's analysis and tracks.
//!
//! This is the only module that reads the types of `mimic_analysis`,
//! `mimic_tracks` and `mimic_ide`; everything else in the crate works on the
//! plain data defined here, so a change of the analysis types is adapted to
//! here alone.

use std::sync::Arc;

use mimic_analysis::lines::PositionEncoding;
use mimic_analysis::{AtomicAction, Curve, EntryKind, LineIndex, ResolvedProgram, Time};
use mimic_ide::{Code, ProgramView};
use mimic_tracks::curve::{Side, evaluate};
use mimic_tracks::report::error_diagnostic;
use serde::Serialize;

use crate::decimate;
use crate::face::{self, Choice, Drive};
use crate::layout::{self, Arrange};

/// At most this many samples over all tracks are sent whole with the page;
/// longer programs get reduced curves and ask for detail when zoomed in.
pub const FULL_DETAIL_LIMIT: usize = 200_000;

/// Buckets of the reduced overview of a long track.
pub const OVERVIEW_BUCKETS: usize = 1200;

/// One action or group of the expanded program, as the page draws it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Entry {
    /// `sequence`, `parallel`, `fade`, `oscillation`, `keyframes`, `macro`
    /// or `expression`.
    pub kind: &'static str,
    /// The animation parameter of an atomic action.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameter: Option<String>,
    /// First and last source line (1-based).
    pub lines: (u32, u32),
    /// Byte range in the program's text.
    pub range: (u32, u32),
    /// Resolved start, in seconds.
    pub start: f64,
    /// Resolved end, in seconds.
    pub end: f64,
    /// Nesting depth; `main`'s group is 0.
    pub depth: u32,
    /// First lane of the timeline.
    pub row: u32,
    /// Lanes spanned, the group's header included.
    pub rows: u32,
    /// The enclosing entry.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parent: Option<usize>,
    /// The index of its atomic action (for per-action curves).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub action: Option<usize>,
    /// The `def` whose body the entry's text is in.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub definition: Option<String>,
    /// For the use of a `def` or `defxpr`: the name used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uses: Option<String>,
}

/// One parameter's track and how to plot it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Parameter {
    /// Its name.
    pub name: String,
    /// The profile's lower bound.
    pub min: Option<f64>,
    /// The profile's upper bound.
    pub max: Option<f64>,
    /// The rest value.
    pub rest: f64,
    /// The y-range of its plot: the profile's range where it has both bounds,
    /// else the values' range with the rest value.
    pub y: (f64, f64),
    /// Whether the face table moves anything with it.
    pub on_face: bool,
    /// Samples in the full track.
    pub samples: usize,
    /// Whether `track` holds every sample (else it is reduced for the overview).
    pub full: bool,
    /// `[t0, v0, t1, v1, ...]`, seconds and values.
    pub track: Vec<f64>,
}

/// The face table in use.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Face {
    /// The table's name.
    pub table: String,
    /// Why it was chosen.
    pub choice: Choice,
    /// Its rows for the program's parameters.
    pub drive: Vec<Drive>,
}

/// Everything the page draws of one good analysis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Page {
    /// The program's length `T` in seconds.
    pub duration: f64,
    /// The program's length, written exactly.
    pub duration_text: String,
    /// Frames per second of the settings.
    pub rate: f64,
    /// The rate as written.
    pub rate_text: String,
    /// The profile, if any.
    pub profile: Option<String>,
    /// Every action and group in pre-order.
    pub entries: Vec<Entry>,
    /// Counts: atomic actions and groups.
    pub actions: usize,
    /// Sequences and parallels.
    pub groups: usize,
    /// Lanes of the timeline.
    pub rows: u32,
    /// The parameters, sorted by name.
    pub parameters: Vec<Parameter>,
    /// The face mapping.
    pub face: Option<Face>,
}

/// The first error of a program, for the page's banner.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ProgramError {
    /// 1-based line.
    pub line: u32,
    /// 1-based column (in characters).
    pub column: u32,
    /// The stable code, e.g. `E0212`.
    pub code: String,
    /// The message.
    pub message: String,
    /// How many errors there are.
    pub count: usize,
}

/// The result of one analysis: always the text, and either a model or the
/// first error.
#[derive(Clone, Debug)]
pub struct Build {
    /// The program's text.
    pub source: Arc<str>,
    /// The model, when the program has no errors.
    pub model: Result<Arc<Model>, ProgramError>,
}

/// The page's data of one good analysis, with what detail requests need.
#[derive(Debug)]
pub struct Model {
    page: Page,
    tracks: Vec<Vec<(f64, f64)>>,
    program: ResolvedProgram,
    macros: Vec<(String, (u32, u32))>,
}

/// A time in seconds.
fn secs(t: Time) -> f64 {
    t.as_secs_f64()
}

/// The first error of a program as the banner shows it.
fn first_error(text: &str, code: &str, message: &str, offset: u32, count: usize) -> ProgramError {
    let lines = LineIndex::new(text);
    let offset = offset.min(text.len() as u32);
    let (line, column) = lines.position(offset, PositionEncoding::Utf32);
    ProgramError {
        line: line + 1,
        column: column + 1,
        code: code.to_string(),
        message: message.to_string(),
        count,
    }
}

/// The identifier at the start of `text` (the name of a macro use).
fn leading_name(text: &str) -> Option<String> {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    (end > 0).then(|| text[..end].to_string())
}

/// How the timeline lays out an entry's children.
fn arrange(kind: EntryKind) -> Arrange {
    match kind {
        EntryKind::Fade | EntryKind::Oscillation | EntryKind::Keyframes => Arrange::Leaf,
        EntryKind::Sequence | EntryKind::Macro => Arrange::Across,
        EntryKind::Parallel | EntryKind::Expression => Arrange::Down,
    }
}

/// Builds the page's data from a program view.
pub fn build(view: &ProgramView) -> Build {
    let source = view.text.clone();
    let text = &*view.text;
    if let Some(first) = view.errors.first() {
        return Build {
            source: source.clone(),
            model: Err(first_error(
                text,
                first.code.as_str(),
                &first.message,
                first.range.0,
                view.errors.len(),
            )),
        };
    }
    let Some(program) = &view.program else {
        return Build {
            source: source.clone(),
            model: Err(first_error(
                text,
                Code::NoProgram.as_str(),
                "this file has no `main` to preview",
                0,
                1,
            )),
        };
    };
    let tracks = match mimic_tracks::compile(program, &view.options) {
        Ok(tracks) => tracks,
        Err(error) => {
            let d = error_diagnostic(program, &error);
            let at = view.entry_ranges.first().map_or(0, |r| r.0);
            return Build {
                source: source.clone(),
                model: Err(first_error(text, d.code.as_str(), &d.message, at, 1)),
            };
        }
    };
    let macros: Vec<(String, (u32, u32))> = view
        .macros
        .iter()
        .map(|(name, range)| (name.to_string(), *range))
        .collect();
    let places = layout::lay_out(
        &program
            .timeline
            .iter()
            .map(|e| (arrange(e.kind), e.depth))
            .collect::<Vec<_>>(),
    );
    let entries: Vec<Entry> = program
        .timeline
        .iter()
        .zip(&places)
        .enumerate()
        .map(|(i, (e, place))| {
            let range = view.entry_ranges.get(i).copied().unwrap_or_default();
            let uses = matches!(e.kind, EntryKind::Macro | EntryKind::Expression)
                .then(|| text.get(range.0 as usize..range.1 as usize))
                .flatten()
                .and_then(leading_name);
            Entry {
                kind: e.kind.as_str(),
                parameter: e.parameter.as_deref().map(str::to_string),
                lines: view.entry_lines.get(i).copied().unwrap_or_default(),
                range,
                start: secs(e.start),
                end: secs(e.end),
                depth: e.depth,
                row: place.row,
                rows: place.rows,
                parent: place.parent,
                action: e.action,
                definition: macros
                    .iter()
                    .find(|(_, r)| r.0 <= range.0 && range.1 <= r.1)
                    .map(|(name, _)| name.clone()),
                uses,
            }
        })
        .collect();
    let total: usize = tracks.tracks.values().map(Vec::len).sum();
    let full = total <= FULL_DETAIL_LIMIT;
    let names: Vec<&str> = tracks.tracks.keys().map(|n| &**n).collect();
    let chosen = face::choose(face::builtin(), view.profile.as_deref(), &names);
    let duration = secs(tracks.duration);
    let mut all = Vec::with_capacity(tracks.tracks.len());
    let mut parameters = Vec::with_capacity(tracks.tracks.len());
    for (name, pairs) in &tracks.tracks {
        let pairs: Vec<(f64, f64)> = pairs.iter().map(|(t, v)| (secs(*t), *v)).collect();
        let info = program
            .parameters
            .get(name)
            .copied()
            .or_else(|| view.parameters.get(name).copied())
            .unwrap_or_default();
        let shown = if full {
            pairs.clone()
        } else {
            decimate::window(&pairs, 0.0, duration, OVERVIEW_BUCKETS)
        };
        parameters.push(Parameter {
            name: name.to_string(),
            min: info.min,
            max: info.max,
            rest: info.rest,
            y: y_range(&pairs, info.rest, info.min, info.max),
            on_face: chosen.as_ref().is_some_and(|(t, _)| t.drives(name)),
            samples: pairs.len(),
            full,
            // A reduced overview is only drawn: microseconds and six
            // decimals make it a third smaller to send and to parse.
            track: if full {
                shown.iter().flat_map(|&(t, v)| [t, v]).collect()
            } else {
                shown
                    .iter()
                    .flat_map(|&(t, v)| [round6(t), round6(v)])
                    .collect()
            },
        });
        all.push(pairs);
    }
    let face = chosen.map(|(table, choice)| Face {
        table: table.name.clone(),
        choice,
        drive: table
            .drive
            .iter()
            .filter(|d| names.contains(&d.parameter.as_str()))
            .cloned()
            .collect(),
    });
    let actions = entries.iter().filter(|e| e.action.is_some()).count();
    let groups = program
        .timeline
        .iter()
        .filter(|e| e.kind.is_group())
        .count();
    let page = Page {
        duration,
        duration_text: tracks.duration.short(),
        rate: view.options.rate.to_f64(),
        rate_text: view.options.rate_text.clone(),
        profile: view.profile.clone(),
        rows: places.iter().map(|p| p.row + p.rows).max().unwrap_or(0),
        entries,
        actions,
        groups,
        parameters,
        face,
    };
    Build {
        source,
        model: Ok(Arc::new(Model {
            page,
            tracks: all,
            program: program.clone(),
            macros,
        })),
    }
}

/// `x` to six decimals.
fn round6(x: f64) -> f64 {
    let r = (x * 1e6).round() / 1e6;
    if r.is_finite() { r } else { x }
}

/// The y-range of a plot: the profile's bounds where both are known, else
/// the values' range (with the rest value), padded so a flat curve shows.
fn y_range(pairs: &[(f64, f64)], rest: f64, min: Option<f64>, max: Option<f64>) -> (f64, f64) {
    if let (Some(lo), Some(hi)) = (min, max)
        && lo < hi
    {
        return (lo, hi);
    }
    let (mut lo, mut hi) = (rest, rest);
    for &(_, v) in pairs {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let pad = if hi > lo { (hi - lo) * 0.08 } else { 0.5 };
    let lo = min.unwrap_or(lo - pad);
    let hi = max.unwrap_or(hi + pad);
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

/// One action's own curve, before blending.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ActionCurve {
    /// Its timeline entry.
    pub entry: usize,
    /// Its parameter.
    pub parameter: String,
    /// Its first source line.
    pub line: u32,
    /// `[t0, v0, t1, v1, ...]`.
    pub points: Vec<f64>,
}

/// Samples per action curve at most.
const CURVE_SAMPLES: usize = 400;

impl Model {
    /// The page's data.
    pub fn page(&self) -> &Page {
        &self.page
    }

    /// Every track's samples within `[from, to]`, reduced to `buckets`
    /// (0: all of them), as `{"name": [t0, v0, ...]}` entries in order.
    pub fn tracks_window(&self, from: f64, to: f64, buckets: usize) -> Vec<(String, Vec<f64>)> {
        self.page
            .parameters
            .iter()
            .zip(&self.tracks)
            .map(|(p, pairs)| {
                let w = decimate::window(pairs, from, to, buckets);
                (
                    p.name.clone(),
                    w.iter().flat_map(|&(t, v)| [t, v]).collect(),
                )
            })
            .collect()
    }

    /// The curves of at most `limit` actions active within `[from, to]`
    /// (those of `entries` only, when given), clipped to the window.
    pub fn action_curves(
        &self,
        from: f64,
        to: f64,
        limit: usize,
        entries: Option<&[usize]>,
    ) -> Vec<ActionCurve> {
        let wanted = |entry: usize| entries.is_none_or(|list| list.contains(&entry));
        self.program
            .actions
            .iter()
            .filter(|a| wanted(a.entry))
            .filter_map(|a| {
                let (act, end) = a.active?;
                let lo = secs(act).max(from).max(0.0);
                let hi = secs(end).min(to).min(self.page.duration);
                (lo < hi).then(|| ActionCurve {
                    entry: a.entry,
                    parameter: a.parameter.to_string(),
                    line: self.page.entries.get(a.entry).map_or(0, |e| e.lines.0),
                    points: sample_action(a, lo, hi),
                })
            })
            .take(limit)
            .collect()
    }

    /// The entries the editor's cursor at byte `offset` is on: the innermost
    /// action or group whose text holds it, with every expansion of that
    /// text (a `def` body is expanded once per use); on a `def`'s name, the
    /// uses of that `def`.
    pub fn entries_at(&self, offset: u32) -> Vec<usize> {
        let entries = &self.page.entries;
        let holds = |e: &Entry| e.range.0 <= offset && offset <= e.range.1;
        let innermost = entries
            .iter()
            .filter(|e| holds(e))
            .map(|e| e.range)
            .min_by_key(|r| r.1 - r.0);
        if let Some(range) = innermost {
            return (0..entries.len())
                .filter(|&i| entries[i].range == range)
                .collect();
        }
        let Some((name, _)) = self
            .macros
            .iter()
            .find(|(_, r)| r.0 <= offset && offset <= r.1)
        else {
            return Vec::new();
        };
        (0..entries.len())
            .filter(|&i| entries[i].kind == "macro" && entries[i].uses.as_deref() == Some(name))
            .collect()
    }
}

/// The breakpoints of an action's curve (phase edges, keys) in seconds.
fn breakpoints(action: &AtomicAction) -> Vec<f64> {
    let a = action.start;
    match &action.curve {
        Curve::Fade { .. } => action
            .fade_edges()
            .map_or_else(Vec::new, |edges| edges.map(secs).to_vec()),
        Curve::Keyframes { times, .. } => {
            times.iter().map(|t| secs(a.saturating_add(*t))).collect()
        }
        Curve::Oscillation { .. } => Vec::new(),
    }
}

/// Samples of an action's curve over `[lo, hi]` (inside its active interval).
fn sample_action(action: &AtomicAction, lo: f64, hi: f64) -> Vec<f64> {
    // Sixteen samples per period keep an oscillation's shape.
    let n = match &action.curve {
        Curve::Oscillation { frequency, .. } => {
            ((hi - lo) * frequency.to_f64() * 16.0).clamp(CURVE_SAMPLES as f64, 4000.0) as usize
        }
        _ => CURVE_SAMPLES,
    };
    let mut times: Vec<f64> = (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / n as f64)
        .collect();
    times.extend(
        breakpoints(action)
            .into_iter()
            .filter(|t| lo <= *t && *t < hi),
    );
    times.sort_by(f64::total_cmp);
    times.dedup();
    let at = |t: f64| Time::from_nanos((t * 1e9).round() as i64);
    let mut out = Vec::with_capacity(2 * times.len() + 2);
    for t in times {
        out.extend([t, evaluate(action, at(t), Side::At)]);
    }
    out.extend([hi, evaluate(action, at(hi), Side::Before)]);
    out
}

#[cfg(test)]
mod tests;
