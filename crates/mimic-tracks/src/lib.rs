//! Evaluation of a resolved MIMIC program into one time/value track per
//! parameter: per-action curves (spec 6), blending (7), sampling and thinning
//! (8), and the output formats.
//!
//! The entry point is [`compile`]. It never panics on a resolved program and
//! refuses, with a [`TracksError`], outputs that would exceed the sample
//! limit or values that overflow binary64.

pub mod bound;
pub mod curve;
pub mod generate;
pub mod instants;
pub mod number_text;
pub mod output;
pub mod plot;
pub mod report;
pub mod thin;

mod blend;
mod clamp;
mod interval;
mod parallel;
mod runs;
mod shapes;
mod track;

use std::collections::BTreeMap;
use std::fmt;

use mimic_analysis::{AtomicAction, Name, Ratio, ResolvedProgram, Time};

pub use blend::Sweep;
use instants::Instants;
use parallel::Workers;
use track::{TrackPlan, compile_track};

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
    /// Threads that compile tracks side by side: 0 for one per core (the
    /// calling thread alone for small programs), 1 to compile on the
    /// calling thread alone (no thread is started). The output is the same
    /// for every value.
    pub jobs: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rate: Ratio::Exact { num: 60, den: 1 },
            rate_text: "60".to_string(),
            tolerance: 1e-6,
            max_samples: DEFAULT_MAX_SAMPLES,
            jobs: 0,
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

/// A maximal run of samples of one track that were clamped to its range,
/// with the span where the blended curve lies outside the range.
#[derive(Clone, Debug, PartialEq)]
pub struct ClampedRun {
    /// The parameter.
    pub parameter: Name,
    /// Where the curve leaves the range: the first nanosecond outside it
    /// after the last sample inside (the first clamped sample when it jumps
    /// out there or is the track's first).
    pub from: Time,
    /// Where the curve comes back: the last nanosecond outside the range
    /// before the next sample inside (the last clamped sample when it jumps
    /// back there or is the track's last).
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

/// Frames times tracks below which `jobs = 0` compiles on the calling
/// thread: about 0.4 ms of curved frames (the paper's example, 2 tracks of
/// 15,000 frames, takes 1.2 ms on one thread), well above what handing
/// work to another thread costs.
const PARALLEL_WORK: usize = 10_000;

/// The threads asked of the workers for `jobs` and `work` frames times
/// tracks: below [`PARALLEL_WORK`], one per core means one.
fn threads_for(jobs: usize, work: usize) -> usize {
    match jobs {
        0 if work < PARALLEL_WORK => 1,
        jobs => jobs,
    }
}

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
        .map(|actions| instants::upper_bound(actions.iter().copied(), duration, options.rate))
        .sum();
    if bound > options.max_samples as f64 {
        let lazy: Vec<Instants> = track_actions
            .iter()
            .map(|actions| Instants::new(actions.iter().copied(), duration, options.rate))
            .collect();
        check_sample_count(&lazy, options.max_samples)?;
    }
    let frames = instants::frames(duration, options.rate);
    let plans: Vec<TrackPlan> = members
        .into_iter()
        .map(|(name, ids)| TrackPlan {
            name,
            ids,
            info: program.parameters.get(name).copied().unwrap_or_default(),
        })
        .collect();
    // Below a fraction of a millisecond of work, starting threads costs
    // more than it saves: one thread per core then means one.
    let jobs = threads_for(options.jobs, frames.len().saturating_mul(plans.len()));
    let outputs = Workers::new(jobs.min(plans.len().max(1))).map(&plans, |plan| {
        compile_track(program, plan, &frames, options)
    });
    let mut tracks = BTreeMap::new();
    let mut clamped = Vec::new();
    // The first error in parameter order, as a one-by-one compilation finds it.
    for (plan, output) in plans.iter().zip(outputs) {
        let mut output = output?;
        tracks.insert(plan.name.clone(), output.pairs);
        clamped.append(&mut output.clamped);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn programs_of_a_millisecond_run_on_every_core() {
        // The paper's example: two tracks of about 15,000 frames.
        assert_eq!(threads_for(0, 2 * 15_000), 0);
        assert_eq!(threads_for(0, 2 * 600), 1);
        assert_eq!(threads_for(1, 2 * 15_000), 1);
        assert_eq!(threads_for(3, 10), 3);
    }
}
