//! Problems found while producing tracks, as diagnostics of the program.

use mimic_analysis::Decimal;
use mimic_analysis::config::Config;
use mimic_analysis::{Code, NodeDiagnostic, Ratio, ResolvedProgram, SourceRef};

use crate::{ClampedRun, Options, Tracks, TracksError, compile};

/// A diagnostic of producing tracks, placed at a node of the program (its
/// main group for whole-output problems; `None` for a program without
/// timeline); `mimic_analysis::SourceMap::place_at` gives its range.
pub type TrackDiagnostic = NodeDiagnostic<Option<SourceRef>>;

/// The program's main group, where whole-output problems are reported.
fn main_node(program: &ResolvedProgram) -> Option<SourceRef> {
    program.timeline.first().map(|e| e.source)
}

/// The diagnostic of a clamped run.
pub fn clamped_diagnostic(program: &ResolvedProgram, run: &ClampedRun) -> TrackDiagnostic {
    let at = run
        .action
        .and_then(|i| program.actions.get(i))
        .and_then(|a| program.timeline.get(a.entry))
        .map_or_else(|| main_node(program), |e| Some(e.source));
    let side = if run.extreme > run.bound {
        "maximum"
    } else {
        "minimum"
    };
    let span = if run.from == run.to {
        format!("at {} s", run.from.short())
    } else {
        format!("from {} s to {} s", run.from.short(), run.to.short())
    };
    NodeDiagnostic::new(
        Code::Clamped,
        at,
        format!(
            "`{}` is clamped to its {side} {} {span} (the blended value reaches {})",
            run.parameter, run.bound, run.extreme
        ),
    )
    .with_help(
        "lower the values or the number of overlapping actions, or widen the range in mimic.toml",
    )
}

/// The diagnostic of a failed compilation.
pub fn error_diagnostic(program: &ResolvedProgram, error: &TracksError) -> TrackDiagnostic {
    let code = match error {
        TracksError::TooManySamples { .. } => Code::TooManySamples,
        TracksError::NotFinite { .. } => Code::NotFinite,
    };
    NodeDiagnostic::new(code, main_node(program), error.to_string())
}

/// Compiles `program` and returns the tracks (when there is no error) with
/// the diagnostics of the compilation.
pub fn compile_with_diagnostics(
    program: &ResolvedProgram,
    options: &Options,
) -> (Option<Tracks>, Vec<TrackDiagnostic>) {
    match compile(program, options) {
        Ok(tracks) => {
            let diagnostics = tracks
                .clamped
                .iter()
                .map(|run| clamped_diagnostic(program, run))
                .collect();
            (Some(tracks), diagnostics)
        }
        Err(error) => (None, vec![error_diagnostic(program, &error)]),
    }
}

/// A frame rate as written: exact when it is a plain decimal.
pub fn rate_of(decimal: &Decimal) -> Option<(Ratio, String)> {
    if decimal.is_negative() || decimal.is_zero() {
        return None;
    }
    let ratio = match decimal.to_ratio() {
        Some((num, den)) => Ratio::new(num, den)?,
        None => {
            let v = decimal.to_f64();
            if !(v.is_finite() && v > 0.0) {
                return None;
            }
            Ratio::Approx(v)
        }
    };
    // Written as the JSON number it is: `60`, `29.97`.
    let shown = match ratio {
        Ratio::Exact { num, den: 1 } => num.to_string(),
        _ => format!("{:?}", ratio.to_f64()),
    };
    Some((ratio, shown))
}

impl Options {
    /// The options a project configuration asks for (defaults elsewhere).
    pub fn from_config(config: &Config) -> Options {
        let mut options = Options::default();
        if let Some(rate) = &config.rate
            && let Some((ratio, text)) = rate_of(rate)
        {
            options.rate = ratio;
            options.rate_text = text;
        }
        if let Some(tolerance) = config.tolerance {
            options.tolerance = tolerance;
        }
        if let Some(max_samples) = config.max_samples {
            options.max_samples = max_samples;
        }
        options
    }
}
