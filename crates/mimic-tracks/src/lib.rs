//! Evaluation of a resolved MIMIC program into one time/value track per
//! parameter: per-action curves (spec 6), blending (7), sampling and thinning
//! (8), and the output formats.
//!
//! The entry point is [`compile`]. It never panics on a resolved program and
//! refuses, with a [`TracksError`], outputs that would exceed the sample
//! limit or values that overflow binary64.

pub mod curve;
pub mod generate;
pub mod instants;
pub mod output;
pub mod plot;
pub mod report;
pub mod thin;

mod blend;

use std::collections::BTreeMap;
use std::fmt;

use mimic_analysis::{AtomicAction, Name, Ratio, ResolvedProgram, Time};

pub use blend::Sweep;
use instants::{InstantKind, Instants};
use thin::{Sample, thin};

/// The default `--max-samples`.
pub const DEFAULT_MAX_SAMPLES: u64 = 10_000_000;

/// How to sample and thin.
#[derive(Clone, Debug)]
pub struct Options {
    /// Frames per second, exact.
    pub rate: Ratio,
    /// The rate as written, for the output.
    pub rate_text: String,
    /// Thinning tolerance `ε`; negative keeps every sample.
    pub tolerance: f64,
    /// The most distinct sample instants, summed over tracks.
    pub max_samples: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rate: Ratio::Exact { num: 60, den: 1 },
            rate_text: "60".to_string(),
            tolerance: 1e-6,
            max_samples: DEFAULT_MAX_SAMPLES,
        }
    }
}

/// The output of a compilation: one track per used parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Tracks {
    /// The program's length `T`.
    pub duration: Time,
    /// The rate as written.
    pub rate_text: String,
    /// Per parameter, sorted by name: time/value pairs covering `[0, T]`;
    /// two pairs at one time are a jump (left limit first).
    pub tracks: BTreeMap<Name, Vec<(Time, f64)>>,
    /// Maximal runs of samples clamped to the profile's range.
    pub clamped: Vec<ClampedRun>,
}

/// A maximal run of samples of one track that were clamped to its range.
#[derive(Clone, Debug, PartialEq)]
pub struct ClampedRun {
    /// The parameter.
    pub parameter: Name,
    /// The first clamped sample.
    pub from: Time,
    /// The last clamped sample.
    pub to: Time,
    /// The unclamped value farthest outside the range.
    pub extreme: f64,
    /// The bound it was clamped to.
    pub bound: f64,
    /// An action active at the extreme (index into the program's actions).
    pub action: Option<usize>,
}

/// Why no tracks were produced.
#[derive(Clone, Debug, PartialEq)]
pub enum TracksError {
    /// More distinct sample instants than the limit.
    TooManySamples {
        /// The number of samples needed (exact when `exact`).
        count: f64,
        /// Whether `count` is exact or a lower estimate.
        exact: bool,
        /// The limit in force.
        limit: u64,
    },
    /// A blended value is not a finite binary64.
    NotFinite {
        /// The parameter.
        parameter: Name,
        /// Where it happens.
        time: Time,
    },
}

impl fmt::Display for TracksError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TracksError::TooManySamples {
                count,
                exact,
                limit,
            } => {
                let about = if *exact { "" } else { "about " };
                let count = if *count < 1e15 {
                    format!("{count:.0}")
                } else {
                    format!("{count:.1e}")
                };
                write!(
                    f,
                    "the output needs {about}{count} samples, more than the limit of {limit}; \
                     lower the rate or the frequencies, or raise the limit with --max-samples"
                )
            }
            TracksError::NotFinite { parameter, time } => write!(
                f,
                "the value of `{parameter}` at {} s is not a finite number; \
                 use smaller values",
                time.short()
            ),
        }
    }
}

impl std::error::Error for TracksError {}

/// Samples that exact streaming counting may walk before giving up and
/// reporting an estimate.
const COUNT_WALK_LIMIT: f64 = 200_000_000.0;

/// Evaluates, blends, samples and thins every track of `program`.
pub fn compile(program: &ResolvedProgram, options: &Options) -> Result<Tracks, TracksError> {
    let duration = program.duration;
    let mut members: BTreeMap<&Name, Vec<usize>> = BTreeMap::new();
    for (i, action) in program.actions.iter().enumerate() {
        members.entry(&action.parameter).or_default().push(i);
    }
    let track_actions: Vec<Vec<&AtomicAction>> = members
        .values()
        .map(|ids| ids.iter().map(|&i| &program.actions[i]).collect())
        .collect();
    let bound: f64 = track_actions
        .iter()
        .map(|actions| instants::upper_bound(actions, duration, options.rate))
        .sum();
    if bound > options.max_samples as f64 {
        let lazy: Vec<Instants> = track_actions
            .iter()
            .map(|actions| Instants::new(actions.iter().copied(), duration, options.rate))
            .collect();
        check_sample_count(&lazy, options.max_samples)?;
    }
    let frames = instants::frames(duration, options.rate);

    let mut tracks = BTreeMap::new();
    let mut clamped = Vec::new();
    for ((name, ids), actions) in members.into_iter().zip(track_actions) {
        let info = program.parameters.get(name).copied().unwrap_or_default();
        // Clamping bends a linear blend, so ranged parameters keep every
        // frame; so does a negative tolerance ("no thinning").
        let skippable = info.min.is_none() && info.max.is_none() && options.tolerance >= 0.0;
        let mut sweep = Sweep::new(&program.actions, &ids, info.rest);
        let mut clamp = Clamp::new(name, info.min, info.max);
        let mut samples = Vec::new();
        for (t, kind) in instants::sample_instants(&actions, duration, &frames) {
            // Between breakpoints and wave corners a blend of linear pieces
            // is linear, so its frames would all be thinned away: skipping
            // them leaves the output within the tolerance at every frame.
            if kind == InstantKind::Frame && skippable && sweep.is_linear_at(t) {
                continue;
            }
            let (value, left) = sweep.at(t, kind == InstantKind::Break);
            for v in [value, left] {
                if !v.is_finite() {
                    return Err(TracksError::NotFinite {
                        parameter: name.clone(),
                        time: t,
                    });
                }
            }
            let (value, left) = clamp.apply(t, value, left, || active_action(program, &ids, t));
            push_samples(&mut samples, t, duration, value, left, options.tolerance);
        }
        clamp.finish(&mut clamped);
        tracks.insert(name.clone(), thin(&samples, options.tolerance));
    }
    Ok(Tracks {
        duration,
        rate_text: options.rate_text.clone(),
        tracks,
        clamped,
    })
}

/// Refuses outputs with more distinct sample instants than `limit`.
fn check_sample_count(instants: &[Instants], limit: u64) -> Result<(), TracksError> {
    let estimate: f64 = instants.iter().map(Instants::estimate).sum();
    if estimate <= limit as f64 {
        return Ok(());
    }
    if estimate > COUNT_WALK_LIMIT {
        return Err(TracksError::TooManySamples {
            count: estimate,
            exact: false,
            limit,
        });
    }
    let count: usize = instants.iter().map(|i| i.clone().count()).sum();
    if count as u64 > limit {
        return Err(TracksError::TooManySamples {
            count: count as f64,
            exact: true,
            limit,
        });
    }
    Ok(())
}

/// Appends the output pairs of instant `t`: `[0, value]` first, `[T, left]`
/// last, and both pairs of a jump in between.
fn push_samples(
    samples: &mut Vec<Sample>,
    t: Time,
    duration: Time,
    value: f64,
    left: f64,
    tolerance: f64,
) {
    // `+ 0.0` writes negative zero as zero.
    let sample = |value: f64, fixed| Sample {
        time: t,
        value: value + 0.0,
        fixed,
    };
    if t == Time::ZERO {
        samples.push(sample(value, true));
    } else if t == duration {
        samples.push(sample(left, true));
    } else if (value - left).abs() > tolerance.max(0.0) {
        samples.push(sample(left, true));
        samples.push(sample(value, true));
    } else {
        samples.push(sample(value, false));
    }
}

/// The first action of `ids` active at `t`, for locating a warning.
fn active_action(program: &ResolvedProgram, ids: &[usize], t: Time) -> Option<usize> {
    ids.iter().copied().find(|&i| {
        program.actions[i]
            .active
            .is_some_and(|(act, end)| act <= t && t <= end)
    })
}

/// Clamping of one track to its profile range, collecting clamped runs.
struct Clamp<'a> {
    parameter: &'a Name,
    min: Option<f64>,
    max: Option<f64>,
    run: Option<ClampedRun>,
    done: Vec<ClampedRun>,
}

impl<'a> Clamp<'a> {
    fn new(parameter: &'a Name, min: Option<f64>, max: Option<f64>) -> Clamp<'a> {
        Clamp {
            parameter,
            min,
            max,
            run: None,
            done: Vec::new(),
        }
    }

    /// How far `v` lies outside the range, and the bound it is clamped to.
    fn excess(&self, v: f64) -> Option<(f64, f64)> {
        match (self.min, self.max) {
            (Some(min), _) if v < min => Some((min - v, min)),
            (_, Some(max)) if v > max => Some((v - max, max)),
            _ => None,
        }
    }

    fn apply(
        &mut self,
        t: Time,
        value: f64,
        left: f64,
        locate: impl FnOnce() -> Option<usize>,
    ) -> (f64, f64) {
        let worst = [value, left]
            .into_iter()
            .filter_map(|v| self.excess(v).map(|(e, b)| (e, b, v)))
            .max_by(|x, y| x.0.total_cmp(&y.0));
        match worst {
            Some((excess, bound, v)) => match &mut self.run {
                Some(run) => {
                    run.to = t;
                    if excess > (run.extreme - run.bound).abs() {
                        run.extreme = v;
                        run.bound = bound;
                        run.action = locate().or(run.action);
                    }
                }
                None => {
                    self.run = Some(ClampedRun {
                        parameter: self.parameter.clone(),
                        from: t,
                        to: t,
                        extreme: v,
                        bound,
                        action: locate(),
                    })
                }
            },
            None => self.done.extend(self.run.take()),
        }
        let clamp = |v: f64| {
            let v = self.min.map_or(v, |min| v.max(min));
            self.max.map_or(v, |max| v.min(max))
        };
        (clamp(value), clamp(left))
    }

    fn finish(mut self, out: &mut Vec<ClampedRun>) {
        self.done.extend(self.run.take());
        out.append(&mut self.done);
    }
}
