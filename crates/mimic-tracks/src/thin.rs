//! Thinning (spec 8): drop every sample that the linear interpolation of the
//! remaining output reproduces within the tolerance.
//!
//! The output is built greedily, segment by segment: from the last kept
//! sample, the segment is extended to the farthest sample such that every
//! sample it skips lies within `ε` of it. Each skipped sample is checked
//! against the segment that is actually emitted, so errors never pile up.
//! The admissible slopes form a cone that narrows as samples are added,
//! which makes the pass linear in the usual case.

use mimic_analysis::Time;

/// One output pair and whether it must be kept (the ends of the track and
/// both pairs of a jump).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Sample {
    /// Instant.
    pub time: Time,
    /// Value.
    pub value: f64,
    /// Whether thinning must keep it.
    pub fixed: bool,
}

/// The thinned pairs of `samples` (sorted by time; equal times only in
/// jumps, which are fixed).
pub fn thin(samples: &[Sample], tolerance: f64) -> Vec<(Time, f64)> {
    // At most every sample is kept; the pages never written cost nothing
    // and are returned by the final shrink.
    let mut out = Vec::with_capacity(samples.len());
    let Some(first) = samples.first() else {
        return out;
    };
    out.push((first.time, first.value));
    // `stops_at_next` needs a tolerance that is a number, at least 0.
    let shortcut = tolerance >= 0.0;
    let mut anchor = 0;
    while anchor + 1 < samples.len() {
        if shortcut {
            // The anchors whose segment surely ends at the next sample, one
            // after another (each window: the anchor and the next two).
            for window in samples[anchor..].windows(3) {
                let [a, s1, s2] = window else { break };
                if !stops_between(a, s1, s2, tolerance) {
                    break;
                }
                out.push((s1.time, s1.value));
                anchor += 1;
            }
            if anchor + 1 >= samples.len() {
                break;
            }
        }
        let end = farthest_reach(samples, anchor, tolerance);
        out.push((samples[end].time, samples[end].value));
        anchor = end;
    }
    out.shrink_to_fit();
    out
}

/// [`stops_between`] for the anchor at `anchor`, any tolerance: whether
/// [`farthest_reach`] from it surely returns the next sample.
#[cfg(test)]
fn stops_at_next(samples: &[Sample], anchor: usize, tolerance: f64) -> bool {
    let (Some(a), Some(s1), Some(s2)) = (
        samples.get(anchor),
        samples.get(anchor + 1),
        samples.get(anchor + 2),
    ) else {
        return false;
    };
    tolerance >= 0.0 && stops_between(a, s1, s2, tolerance)
}

/// Whether [`farthest_reach`] from the anchor `a` surely returns the next
/// sample `s1`, shown without its divisions: on a curved track, where
/// every sample is kept, this is the answer at almost every anchor.
///
/// With the next two samples `s1` and `s2` (neither fixed) and a tolerance
/// `ε ≥ 0`, `farthest_reach` stops at `s1` exactly when the cone after `s2`
/// is empty, that is when the lower bound of `s2` exceeds the upper bound
/// of `s1` or the upper bound of `s2` is below the lower bound of `s1`
/// (each sample's bounds enclose its own slope, as rounding is monotone,
/// so `s2` is then outside the cone of `s1` as well). The bounds are
/// quotients `n/d` with the same numerators `n` as there; `n₂/d₂ > n₁/d₁`
/// is tested as `n₂·d₁ > n₁·d₂`, and only when the products differ by far
/// more than their rounding (a relative `10⁻¹²` against at most `2⁻⁵²`), so
/// the rounded quotients are ordered the same way. Anything closer, and
/// any infinity, NaN or tiny product, answers `false`: the caller then
/// takes the exact path.
#[inline]
fn stops_between(a: &Sample, s1: &Sample, s2: &Sample, tolerance: f64) -> bool {
    if s1.fixed || s2.fixed || s1.time <= a.time || s2.time <= s1.time {
        return false;
    }
    let d1 = (s1.time.nanos() - a.time.nanos()) as f64;
    let d2 = (s2.time.nanos() - a.time.nanos()) as f64;
    // The numerators exactly as `farthest_reach` rounds them.
    let (below1, above1) = (
        s1.value - tolerance - a.value,
        s1.value + tolerance - a.value,
    );
    let (below2, above2) = (
        s2.value - tolerance - a.value,
        s2.value + tolerance - a.value,
    );
    surely_greater(below2 * d1, above1 * d2) || surely_greater(below1 * d2, above2 * d1)
}

/// Whether `x > y` holds for the exact products that `x` and `y` round, by
/// a margin that survives rounding them and dividing them back.
#[inline]
fn surely_greater(x: f64, y: f64) -> bool {
    let scale = x.abs() + y.abs();
    // NaN and infinities fail both tests.
    x - y > 1e-12 * scale && scale > 1e-250 && scale < 1e300
}

/// The farthest sample after `anchor` that a straight segment from `anchor`
/// can reach while staying within `tolerance` of every sample in between,
/// never passing a fixed sample.
fn farthest_reach(samples: &[Sample], anchor: usize, tolerance: f64) -> usize {
    let a = samples[anchor];
    let slope_to = |s: &Sample| {
        let dt = (s.time.nanos() - a.time.nanos()) as f64;
        (s.value - a.value) / dt
    };
    let mut best = anchor + 1;
    let mut low = f64::NEG_INFINITY;
    let mut high = f64::INFINITY;
    for (j, s) in samples.iter().enumerate().skip(anchor + 1) {
        if s.time == a.time {
            // The second pair of a jump: a segment of its own.
            return j;
        }
        let slope = slope_to(s);
        if low <= slope && slope <= high {
            best = j;
        }
        if s.fixed {
            break;
        }
        let dt = (s.time.nanos() - a.time.nanos()) as f64;
        // `max` and `min` without their NaN handling: a NaN bound is
        // ignored either way.
        let (below, above) = (
            (s.value - tolerance - a.value) / dt,
            (s.value + tolerance - a.value) / dt,
        );
        if below > low {
            low = below;
        }
        if above < high {
            high = above;
        }
        if low > high {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(points: &[(i64, f64)]) -> Vec<Sample> {
        let last = points.len() - 1;
        points
            .iter()
            .enumerate()
            .map(|(i, &(t, v))| Sample {
                time: Time::from_nanos(t),
                value: v,
                fixed: i == 0 || i == last,
            })
            .collect()
    }

    /// `thin` by [`farthest_reach`] alone.
    fn thin_by_reach(samples: &[Sample], tolerance: f64) -> Vec<(Time, f64)> {
        let mut out = vec![(samples[0].time, samples[0].value)];
        let mut anchor = 0;
        while anchor + 1 < samples.len() {
            anchor = farthest_reach(samples, anchor, tolerance);
            out.push((samples[anchor].time, samples[anchor].value));
        }
        out
    }

    #[test]
    fn the_shortcut_makes_the_same_decisions() {
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut random = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut shortcuts = 0;
        for case in 0..3000 {
            let tolerance: f64 = [1e-6, 1e-3, 0.0, -1.0, 1e-9][case % 5];
            let n = 2 + (random() * 300.0) as usize;
            // Curves whose second difference is near the tolerance, so
            // that many anchors sit at the edge of a decision; some with
            // values on a coarse grid (exact ties), irregular steps, or a
            // huge or tiny scale.
            let curvature = tolerance.abs().max(1e-7) * (0.5 + 8.0 * random());
            let scale = [1.0, 1.0, 1e-200, 1e200, 1.0][(case / 5) % 5];
            let mut t = 0i64;
            let points: Vec<(i64, f64)> = (0..n)
                .map(|k| {
                    t += if case % 3 == 0 {
                        1 + (random() * 3e7) as i64
                    } else {
                        16_666_667
                    };
                    let x = k as f64;
                    let mut v = curvature * x * x / 2.0 + random() * curvature * 0.01;
                    if case % 7 == 0 {
                        v = (v / curvature * 4.0).round() * curvature / 4.0;
                    }
                    (t, v * scale)
                })
                .collect();
            let input = samples(&points);
            let reference = thin_by_reach(&input, tolerance);
            assert_eq!(thin(&input, tolerance), reference, "case {case}");
            shortcuts += (0..n)
                .filter(|&a| stops_at_next(&input, a, tolerance))
                .count();
        }
        // The shortcut is taken, not only refused.
        assert!(shortcuts > 10_000, "{shortcuts}");
        // Next samples whose bounds all but tie: the third sample's lower
        // bound against the second's upper bound, or the reverse, apart by
        // a relative 10⁻¹⁶ to 10⁻⁸.
        let mut random = {
            let mut seed = 0x9E37_79B9_7F4A_7C15u64;
            move || {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64
            }
        };
        for case in 0..200_000 {
            let tolerance = [1e-6, 1e-3, 0.25][case % 3];
            let va = random() - 0.5;
            let v1 = va + random() - 0.5;
            let (d1, d2) = (1 + (random() * 3e7) as i64, 2 + (random() * 3e7) as i64);
            let d2 = d1 + d2;
            let delta = (random() - 0.5) * 10f64.powf(-8.0 - 8.0 * random());
            let ratio = d2 as f64 / d1 as f64;
            let v2 = if case % 2 == 0 {
                va + tolerance + (v1 + tolerance - va) * ratio * (1.0 + delta)
            } else {
                va - tolerance + (v1 - tolerance - va) * ratio * (1.0 + delta)
            };
            let input = samples(&[(0, va), (d1, v1), (d2, v2), (d2 + 1, 0.0)]);
            assert_eq!(
                thin(&input, tolerance),
                thin_by_reach(&input, tolerance),
                "near tie {case}"
            );
        }
    }

    #[test]
    fn keeps_corners_only() {
        let pts: Vec<(i64, f64)> = (0..=30)
            .map(|k| {
                let t = k as f64 / 10.0;
                let v = if t <= 1.0 {
                    t
                } else if t <= 2.0 {
                    1.0
                } else {
                    3.0 - t
                };
                (k * 100_000_000, v)
            })
            .collect();
        let thinned = thin(&samples(&pts), 1e-6);
        let times: Vec<i64> = thinned
            .iter()
            .map(|(t, _)| t.nanos() / 100_000_000)
            .collect();
        assert_eq!(times, vec![0, 10, 20, 30]);
    }

    #[test]
    fn constant_track_is_two_pairs() {
        let pts: Vec<(i64, f64)> = (0..100).map(|k| (k, 0.25)).collect();
        assert_eq!(thin(&samples(&pts), 1e-6).len(), 2);
    }

    #[test]
    fn removed_samples_stay_within_tolerance() {
        let pts: Vec<(i64, f64)> = (0..2000)
            .map(|k| (k * 1_000_000, (k as f64 / 50.0).sin()))
            .collect();
        let input = samples(&pts);
        let eps = 1e-3;
        let thinned = thin(&input, eps);
        assert!(thinned.len() < pts.len() / 4);
        for s in &input {
            let i = thinned.partition_point(|(t, _)| *t <= s.time);
            let (t1, v1) = thinned[i.min(thinned.len() - 1)];
            let (t0, v0) = thinned[i.saturating_sub(1)];
            let v = if t1 == t0 {
                v0
            } else {
                v0 + (v1 - v0) * (s.time.nanos() - t0.nanos()) as f64
                    / (t1.nanos() - t0.nanos()) as f64
            };
            assert!((v - s.value).abs() <= eps * 1.000001, "at {:?}", s.time);
        }
    }

    #[test]
    fn keeps_both_pairs_of_a_jump() {
        let mut input = samples(&[(0, 0.0), (1, 0.0), (2, 0.0), (3, 0.0)]);
        input[2] = Sample {
            time: Time::from_nanos(1),
            value: 1.0,
            fixed: true,
        };
        input[1].fixed = true;
        input.push(Sample {
            time: Time::from_nanos(4),
            value: 1.0,
            fixed: true,
        });
        input[3] = Sample {
            time: Time::from_nanos(3),
            value: 1.0,
            fixed: false,
        };
        let thinned: Vec<(i64, f64)> = thin(&input, 1e-6)
            .into_iter()
            .map(|(t, v)| (t.nanos(), v))
            .collect();
        assert_eq!(thinned, vec![(0, 0.0), (1, 0.0), (1, 1.0), (4, 1.0)]);
    }
}
