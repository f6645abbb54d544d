//! The curve of one atomic action at an instant (spec 6).

use mimic_analysis::{AtomicAction, Curve, Shape, Time};

/// Which value of a curve at an instant: the value at `t` or the left limit
/// just before `t`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Side {
    /// The value at `t` (for `act ≤ t < b`).
    At,
    /// The left limit at `t` (for `act < t ≤ b`).
    Before,
}

/// Moving from `x` to `y` over `[t0, t1]`, evaluated at `t` in that closed
/// interval (`t0 < t1`).
fn ramp(shape: Shape, x: f64, y: f64, t0: Time, t1: Time, t: Time) -> f64 {
    let span = (t1.nanos() - t0.nanos()) as f64;
    let u = ((t.nanos() - t0.nanos()) as f64 / span).clamp(0.0, 1.0);
    x + (y - x) * shape.apply(u)
}

/// Whether `t` lies in the piece `[lo, hi)` (side `At`) or `(lo, hi]` (side
/// `Before`); empty pieces contain nothing.
fn in_piece(lo: Time, hi: Time, t: Time, side: Side) -> bool {
    match side {
        Side::At => lo <= t && t < hi,
        Side::Before => lo < t && t <= hi,
    }
}

/// The value (or left limit) of `action` at `t`.
///
/// The caller guarantees that `t` is inside the action's active interval for
/// that side; outside the pieces the last level is returned.
pub fn evaluate(action: &AtomicAction, t: Time, side: Side) -> f64 {
    let a = action.start;
    match &action.curve {
        Curve::Fade {
            from, value, to, ..
        } => {
            let [p1, p2, p3] = action.fade_edges().unwrap_or([a; 3]);
            if in_piece(a, p1, t, side) {
                ramp(action.shape, *from, *value, a, p1, t)
            } else if in_piece(p1, p2, t, side) {
                *value
            } else if in_piece(p2, p3, t, side) {
                ramp(action.shape, *value, *to, p2, p3, t)
            } else {
                *to
            }
        }
        Curve::Oscillation {
            min,
            max,
            frequency,
        } => {
            // The wave is continuous, so the left limit is the value.
            let p = frequency.phase(t.saturating_sub(a));
            let w = if p <= 0.5 {
                action.shape.apply(2.0 * p)
            } else {
                action.shape.apply(2.0 - 2.0 * p)
            };
            min + (max - min) * w
        }
        Curve::Keyframes { times, values } => keyframe_value(action, times, values, t, side),
    }
}

fn keyframe_value(
    action: &AtomicAction,
    times: &[Time],
    values: &[f64],
    t: Time,
    side: Side,
) -> f64 {
    let rel = t.saturating_sub(action.start);
    // j: the last key at or before `rel` (At) or strictly before it (Before).
    let after = match side {
        Side::At => times.partition_point(|&k| k <= rel),
        Side::Before => times.partition_point(|&k| k < rel),
    };
    let Some(j) = after.checked_sub(1) else {
        return values.first().copied().unwrap_or(0.0);
    };
    match (times.get(j + 1), values.get(j), values.get(j + 1)) {
        (Some(&t1), Some(&v0), Some(&v1)) if times[j] < t1 => {
            ramp(action.shape, v0, v1, times[j], t1, rel)
        }
        _ => values.get(j).copied().unwrap_or(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mimic_analysis::{Blend, Ratio};

    fn action(curve: Curve, start: i64, end: i64, shape: Shape) -> AtomicAction {
        AtomicAction {
            parameter: "jaw".into(),
            entry: 0,
            start: Time::from_secs(start),
            end: Time::from_secs(end),
            shape,
            blend: Blend::Add,
            curve,
            active: Some((Time::from_secs(start), Time::from_secs(end))),
        }
    }

    fn secs(s: f64) -> Time {
        Time::from_nanos((s * 1e9).round() as i64)
    }

    #[test]
    fn fade_phases_and_limits() {
        let fade = action(
            Curve::Fade {
                from: 0.0,
                value: 1.0,
                to: 0.5,
                fade_in: Time::from_secs(2),
                hold: Time::from_secs(1),
                fade_out: Time::from_secs(2),
                connect: false,
                next: None,
            },
            0,
            5,
            Shape::Linear,
        );
        assert_eq!(evaluate(&fade, secs(1.0), Side::At), 0.5);
        assert_eq!(evaluate(&fade, secs(2.0), Side::Before), 1.0);
        assert_eq!(evaluate(&fade, secs(2.5), Side::At), 1.0);
        assert_eq!(evaluate(&fade, secs(4.0), Side::At), 0.75);
        assert_eq!(evaluate(&fade, secs(5.0), Side::Before), 0.5);
    }

    #[test]
    fn zero_fade_in_is_a_jump() {
        let fade = action(
            Curve::Fade {
                from: 0.0,
                value: 1.0,
                to: 0.0,
                fade_in: Time::ZERO,
                hold: Time::from_secs(1),
                fade_out: Time::ZERO,
                connect: false,
                next: None,
            },
            0,
            1,
            Shape::Linear,
        );
        assert_eq!(evaluate(&fade, secs(0.0), Side::At), 1.0);
        assert_eq!(evaluate(&fade, secs(1.0), Side::Before), 1.0);
    }

    #[test]
    fn oscillation_shapes() {
        let freq = Ratio::new(1, 4).unwrap(); // period 4 s
        let mut osc = action(
            Curve::Oscillation {
                min: 0.1,
                max: 0.3,
                frequency: freq,
            },
            10,
            20,
            Shape::Linear,
        );
        assert_eq!(evaluate(&osc, secs(10.0), Side::At), 0.1);
        assert!((evaluate(&osc, secs(11.0), Side::At) - 0.2).abs() < 1e-15);
        assert!((evaluate(&osc, secs(12.0), Side::At) - 0.3).abs() < 1e-15);

        assert!((evaluate(&osc, secs(13.0), Side::At) - 0.2).abs() < 1e-15);
        osc.shape = Shape::Sin;
        assert!((evaluate(&osc, secs(11.0), Side::At) - 0.2).abs() < 1e-15);
        assert!((evaluate(&osc, secs(14.0), Side::Before) - 0.1).abs() < 1e-15);
    }

    #[test]
    fn keyframes_with_jumps() {
        let keys = action(
            Curve::Keyframes {
                times: vec![Time::from_secs(1), Time::from_secs(1), Time::from_secs(3)].into(),
                values: vec![0.0, 1.0, 0.0].into(),
            },
            10,
            13,
            Shape::Linear,
        );
        assert_eq!(evaluate(&keys, secs(11.0), Side::At), 1.0);
        assert_eq!(evaluate(&keys, secs(12.0), Side::At), 0.5);
        assert_eq!(evaluate(&keys, secs(13.0), Side::Before), 0.0);
        assert_eq!(evaluate(&keys, secs(12.0), Side::Before), 0.5);
    }
}
