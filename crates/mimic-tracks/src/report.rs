//! Problems found while producing tracks, as diagnostics of the program.

use mimic_analysis::Decimal;
use mimic_analysis::config::Config;
use mimic_analysis::time::div_round_half_away;
use mimic_analysis::{Code, NodeDiagnostic, Ratio, ResolvedProgram, SourceRef, Time};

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
    let (from, to) = (to_the_millisecond(run.from), to_the_millisecond(run.to));
    let span = if from == to {
        format!("at {from} s")
    } else {
        format!("from {from} s to {to} s")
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

/// Seconds for people: rounded to the nearest millisecond (halves away
/// from zero), without trailing zeros (`0.714`, `2`).
pub fn to_the_millisecond(t: Time) -> String {
    let millis = div_round_half_away(i128::from(t.nanos()), 1_000_000);
    let sign = if millis < 0 { "-" } else { "" };
    let (whole, frac) = (millis.abs() / 1000, millis.abs() % 1000);
    let frac = format!("{frac:03}");
    match frac.trim_end_matches('0') {
        "" => format!("{sign}{whole}"),
        digits => format!("{sign}{whole}.{digits}"),
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_shown_to_the_millisecond() {
        let shown = |nanos: i64| to_the_millisecond(Time::from_nanos(nanos));
        assert_eq!(shown(714_285_715), "0.714");
        assert_eq!(shown(2_000_000_000), "2");
        assert_eq!(shown(2_285_714_285), "2.286");
        assert_eq!(shown(1_999_600_000), "2");
        assert_eq!(shown(500_000), "0.001");
        assert_eq!(shown(499_999), "0");
        assert_eq!(shown(-1_250_000_000), "-1.25");
        assert_eq!(shown(i64::MAX), "9223372036.855");
    }
}
