//! SVG plots of the tracks, like the paper's Figure 1: one coloured curve per
//! parameter over time, with axes, ticks and a legend; optionally a second
//! panel above with every atomic action's own curve before blending,
//! labelled by its source line.

use plotters::prelude::*;

use mimic_analysis::{AtomicAction, ResolvedProgram, Time, TimelineEntry};

use crate::Tracks;
use crate::curve::{Side, evaluate};

/// Width of the picture in pixels.
const WIDTH: u32 = 1200;
/// Height of one panel in pixels.
const PANEL_HEIGHT: u32 = 420;
/// Samples drawn per contribution curve (plus its breakpoints).
const CURVE_SAMPLES: i64 = 400;

type Series = Vec<(f64, f64)>;

fn secs(t: Time) -> f64 {
    t.as_secs_f64()
}

/// The curve of one action over its active interval, for drawing.
fn contribution(action: &AtomicAction, duration: Time) -> Series {
    let Some((act, end)) = action.active else {
        return Vec::new();
    };
    let (from, to) = (act.max(Time::ZERO), end.min(duration));
    if from >= to {
        return Vec::new();
    }
    let span = to.nanos() - from.nanos();
    let mut points: Series = (0..CURVE_SAMPLES)
        .map(|k| {
            let t = Time::from_nanos(
                from.nanos() + (span as i128 * k as i128 / CURVE_SAMPLES as i128) as i64,
            );
            (secs(t), evaluate(action, t, Side::At))
        })
        .collect();
    points.push((secs(to), evaluate(action, to, Side::Before)));
    points
}

/// The range of values over several series, padded so flat curves show.
fn value_range<'a>(series: impl Iterator<Item = &'a Series>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, v) in series.flatten() {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-3);
    (lo - pad, hi + pad)
}

/// How a panel names its curves.
#[derive(Copy, Clone, PartialEq, Eq)]
enum Labels {
    /// A legend box.
    Legend,
    /// The label written at each curve's highest point.
    AtPeak,
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    duration: f64,
    curves: &[(String, usize, Series)],
    labels: Labels,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = value_range(curves.iter().map(|(_, _, s)| s));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..duration.max(1e-9), lo..hi)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("value")
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| e.to_string())?;
    for (label, colour, series) in curves {
        let style = Palette99::pick(*colour).stroke_width(2);
        let drawn = chart
            .draw_series(LineSeries::new(series.iter().copied(), style))
            .map_err(|e| e.to_string())?;
        match labels {
            Labels::Legend => {
                drawn
                    .label(label.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
            }
            Labels::AtPeak => {
                if let Some(&peak) = series.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
                    let font = ("sans-serif", 13)
                        .into_font()
                        .color(&Palette99::pick(*colour));
                    chart
                        .draw_series(std::iter::once(Text::new(label.clone(), peak, font)))
                        .map_err(|e| e.to_string())?;
                }
            }
        }
    }
    if labels == Labels::AtPeak {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

/// Renders `tracks` of `program` as an SVG document; with `contributions`, a
/// panel of the per-action curves before blending is drawn above, each
/// labelled by its source line (`line_of`).
pub fn render_svg(
    program: &ResolvedProgram,
    tracks: &Tracks,
    contributions: bool,
    line_of: &dyn Fn(&TimelineEntry) -> u32,
) -> Result<String, String> {
    let duration = secs(tracks.duration);
    let colour_of = |name: &str| tracks.tracks.keys().position(|k| &**k == name).unwrap_or(0);
    let blended: Vec<(String, usize, Series)> = tracks
        .tracks
        .iter()
        .map(|(name, pairs)| {
            let series = pairs.iter().map(|(t, v)| (secs(*t), *v)).collect();
            (name.to_string(), colour_of(name), series)
        })
        .collect();
    let panels = if contributions { 2 } else { 1 };
    let mut svg = String::new();
    {
        let root =
            SVGBackend::with_string(&mut svg, (WIDTH, PANEL_HEIGHT * panels)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let areas = root.split_evenly((panels as usize, 1));
        if contributions {
            let curves: Vec<(String, usize, Series)> = program
                .actions
                .iter()
                .enumerate()
                .map(|(i, action)| {
                    let line = program.timeline.get(action.entry).map_or(0, line_of);
                    (line.to_string(), i, contribution(action, tracks.duration))
                })
                .filter(|(_, _, s)| !s.is_empty())
                .collect();
            draw_panel(
                &areas[0],
                "actions before blending (labels are source lines)",
                duration,
                &curves,
                Labels::AtPeak,
            )?;
        }
        draw_panel(
            &areas[panels as usize - 1],
            "blended tracks",
            duration,
            &blended,
            Labels::Legend,
        )?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
