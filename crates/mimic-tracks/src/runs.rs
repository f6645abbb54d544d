//! The values of one term of an interval's blend over a run of instants.
//!
//! Most shapes are evaluated at every instant by the formula of
//! `Term::at`. The cosine of the `sin` shape (of a ramp or a wave) and the
//! power `10^u` of the `exp` shape of a ramp instead follow from one
//! instant to the next by a recurrence: a rotation by the step's angle, or
//! a product by the step's factor, worked out once for each of the few
//! distinct steps between instants (frames are one of two lengths apart).
//! The recurrence starts from the direct formula at the first instant of
//! every run (so at every breakpoint), again after [`ANCHOR_EVERY`] steps
//! and wherever `u` leaves `[0, 1]`, so its rounding cannot build up: the
//! values stay within `10⁻¹²` of the direct formula, relative to the term's
//! scale (unit tests below, and `tests/equivalence.rs` on whole programs).

use std::f64::consts::PI;

use mimic_analysis::{Shape, Time};

use crate::interval::Phase;
use crate::shapes::{ForShape, ShapeFn};

/// The steps of a recurrence between two evaluations by the formula: each
/// adds a few units in the last place at most.
pub(crate) const ANCHOR_EVERY: u32 = 32;

/// What the last two distinct steps (in nanoseconds) contribute.
struct Steps<T> {
    keys: [i64; 2],
    values: [T; 2],
    next: usize,
}

impl<T: Copy> Steps<T> {
    fn new(empty: T) -> Self {
        Steps {
            keys: [i64::MIN; 2],
            values: [empty; 2],
            next: 0,
        }
    }

    /// The contribution of a step of `key` nanoseconds, made by `make`
    /// when it is not one of the last two.
    #[inline]
    fn get(&mut self, key: i64, make: impl FnOnce() -> T) -> T {
        if self.keys[0] == key {
            return self.values[0];
        }
        if self.keys[1] == key {
            return self.values[1];
        }
        let value = make();
        let slot = self.next;
        self.next ^= 1;
        self.keys[slot] = key;
        self.values[slot] = value;
        value
    }
}

/// `(c, s)` turned by the angle whose sine and cosine are `(sd, cd)`.
#[inline]
fn rotate((c, s): (f64, f64), (sd, cd): (f64, f64)) -> (f64, f64) {
    (c * cd - s * sd, s * cd + c * sd)
}

/// A run of `Term::Ramp` values, `x + dy·f(u)` with
/// `u = ((t ⊖ origin) − t0) / span` clamped to `[0, 1]`.
pub(crate) struct RampRun<'r, F> {
    pub(crate) x: f64,
    pub(crate) dy: f64,
    pub(crate) origin: Time,
    pub(crate) t0: i64,
    pub(crate) span: f64,
    pub(crate) times: &'r [Time],
    pub(crate) out: &'r mut [f64],
    pub(crate) put: F,
}

impl<F: Fn(&mut f64, f64)> ForShape for RampRun<'_, F> {
    type Output = ();

    #[inline]
    fn run<S: ShapeFn>(self) {
        match S::SHAPE {
            Shape::Sin => self.sin(),
            Shape::Exp => self.exp(),
            _ => self.direct::<S>(),
        }
    }
}

impl<F: Fn(&mut f64, f64)> RampRun<'_, F> {
    /// Puts `x + dy·f` at every instant, `f` made by `shape` from the
    /// instant's `rel − t0` and its quotient by `span` (not clamped).
    #[inline]
    fn fill(self, mut shape: impl FnMut(i64, f64) -> f64) {
        let RampRun {
            x,
            dy,
            origin,
            t0,
            span,
            times,
            out,
            put,
        } = self;
        for (o, &t) in out.iter_mut().zip(times) {
            let from = t.saturating_sub(origin).nanos() - t0;
            put(o, x + dy * shape(from, from as f64 / span));
        }
    }

    /// Every instant by the formula of `Term::at`.
    fn direct<S: ShapeFn>(self) {
        self.fill(|_, raw| S::apply(raw.clamp(0.0, 1.0)));
    }

    /// `(1 − cos πu) / 2`, with `(cos πu, sin πu)` turned from instant to
    /// instant.
    fn sin(self) {
        let span = self.span;
        let mut steps = Steps::new((0.0, 1.0));
        // The cosine and sine at the last instant and its `rel − t0`.
        let mut last: Option<((f64, f64), i64)> = None;
        let mut left = 0;
        self.fill(|from, raw| {
            let inside = (0.0..=1.0).contains(&raw);
            let cos = match last {
                Some((turn, at)) if left > 0 && inside && from > at => {
                    let step = from - at;
                    let by = steps.get(step, || (PI * (step as f64 / span)).sin_cos());
                    let turned = rotate(turn, by);
                    last = Some((turned, from));
                    left -= 1;
                    turned.0
                }
                _ => {
                    let angle = PI * raw.clamp(0.0, 1.0);
                    let cos = angle.cos();
                    last = inside.then(|| ((cos, angle.sin()), from));
                    left = ANCHOR_EVERY;
                    cos
                }
            };
            (1.0 - cos) / 2.0
        });
    }

    /// `(10^u − 1) / 9`, with `10^u` multiplied from instant to instant.
    fn exp(self) {
        let span = self.span;
        let mut steps = Steps::new(1.0);
        // `10^u` at the last instant and its `rel − t0`.
        let mut last: Option<(f64, i64)> = None;
        let mut left = 0;
        self.fill(|from, raw| {
            let inside = (0.0..=1.0).contains(&raw);
            let power = match last {
                Some((power, at)) if left > 0 && inside && from > at => {
                    let step = from - at;
                    let power = power * steps.get(step, || 10f64.powf(step as f64 / span));
                    last = Some((power, from));
                    left -= 1;
                    power
                }
                _ => {
                    let power = 10f64.powf(raw.clamp(0.0, 1.0));
                    last = inside.then_some((power, from));
                    left = ANCHOR_EVERY;
                    power
                }
            };
            (power - 1.0) / 9.0
        });
    }
}

/// A run of `Term::Wave` values, `min + range·w` with `w = f(2p)` for a
/// phase `p ≤ ½` and `f(2 − 2p)` after.
pub(crate) struct WaveRun<'r, F> {
    pub(crate) min: f64,
    pub(crate) range: f64,
    pub(crate) start: Time,
    pub(crate) phase: &'r mut Phase,
    pub(crate) times: &'r [Time],
    pub(crate) out: &'r mut [f64],
    pub(crate) put: F,
}

impl<F: Fn(&mut f64, f64)> ForShape for WaveRun<'_, F> {
    type Output = ();

    #[inline]
    fn run<S: ShapeFn>(self) {
        if S::SHAPE == Shape::Sin && self.phase.is_exact() {
            self.sin();
        } else {
            self.direct::<S>();
        }
    }
}

impl<F: Fn(&mut f64, f64)> WaveRun<'_, F> {
    /// Puts `min + range·w` at every instant, `w` made by `shape` from the
    /// instant's `τ`, its phase and the phase.
    #[inline]
    fn fill(self, mut shape: impl FnMut(Time, f64, &Phase) -> f64) {
        let WaveRun {
            min,
            range,
            start,
            phase,
            times,
            out,
            put,
        } = self;
        for (o, &t) in out.iter_mut().zip(times) {
            let tau = t.saturating_sub(start);
            let p = phase.at(tau);
            put(o, min + range * shape(tau, p, phase));
        }
    }

    /// Every instant by the formula of `Term::at`.
    fn direct<S: ShapeFn>(self) {
        self.fill(|_, p, _| {
            if p <= 0.5 {
                S::apply(2.0 * p)
            } else {
                S::apply(2.0 - 2.0 * p)
            }
        });
    }

    /// `(1 − cos 2πp) / 2` (both halves: `cos π(2 − 2p) = cos 2πp`), with
    /// `(cos 2πp, sin 2πp)` turned by the exact phase of each step.
    fn sin(self) {
        let mut steps = Steps::new(None);
        // The cosine and sine at the last instant, its `τ` and whether its
        // phase is past ½.
        let mut last: Option<((f64, f64), i64, bool)> = None;
        let mut left = 0;
        self.fill(|tau, p, phase| {
            let tau = tau.nanos();
            // Each half period starts anew, and its corner (an extreme the
            // output keeps) comes from the formula.
            let upper = p > 0.5;
            let turned = match last {
                Some((turn, at, half)) if left > 0 && tau > at && half == upper && p != 0.5 => {
                    let step = tau - at;
                    steps
                        .get(step, || phase.step(step).map(|f| (2.0 * PI * f).sin_cos()))
                        .map(|by| rotate(turn, by))
                }
                _ => None,
            };
            let cos = match turned {
                Some(turned) => {
                    last = Some((turned, tau, upper));
                    left -= 1;
                    turned.0
                }
                None => {
                    // As `Term::at`: the angle of the half the phase is in.
                    let angle = PI * if p <= 0.5 { 2.0 * p } else { 2.0 - 2.0 * p };
                    let (sin, cos) = angle.sin_cos();
                    let sin = if p <= 0.5 { sin } else { -sin };
                    last = Some(((cos, sin), tau, upper));
                    left = ANCHOR_EVERY;
                    cos
                }
            };
            (1.0 - cos) / 2.0
        });
    }
}

#[cfg(test)]
mod tests {
    use mimic_analysis::Ratio;
    use proptest::prelude::*;

    use super::*;
    use crate::shapes::{Exp, Sin};

    /// Instants from `t0` on: frames of `rate` per second, with now and
    /// then an instant in between (a half period) when `extra`.
    fn instants(first: i64, rate: u32, count: usize, extra: bool) -> Vec<Time> {
        let mut times = Vec::with_capacity(count);
        for k in 0..count as i64 {
            let t = first + (k * 1_000_000_000 + i64::from(rate) / 2) / i64::from(rate);
            times.push(Time::from_nanos(t));
            if extra && k % 37 == 5 {
                times.push(Time::from_nanos(
                    t + 1_234_567 % (1_000_000_000 / i64::from(rate)),
                ));
            }
        }
        times
    }

    /// The worst difference of `got` from `want`, relative to `scale`.
    fn worst(got: &[f64], want: &[f64], scale: f64) -> f64 {
        got.iter()
            .zip(want)
            .map(|(g, w)| (g - w).abs() / scale.max(1.0))
            .fold(0.0, f64::max)
    }

    fn ramp<'r>(
        (x, dy, t0, span): (f64, f64, i64, f64),
        times: &'r [Time],
        out: &'r mut [f64],
    ) -> RampRun<'r, impl Fn(&mut f64, f64)> {
        RampRun {
            x,
            dy,
            origin: Time::ZERO,
            t0,
            span,
            times,
            out,
            put: |o: &mut f64, v: f64| *o = v,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

        #[test]
        fn ramps_by_recurrence_stay_within_1e_12_of_the_formula(
            x in -5.0..5.0f64,
            dy in -1e3..1e3f64,
            t0 in 0i64..10_000_000_000,
            span in 1i64..30_000_000_000,
            rate in prop::sample::select(vec![24u32, 25, 30, 60, 120, 1000, 7]),
            extra in any::<bool>(),
            before in 0i64..100_000_000,
        ) {
            // Instants over the piece and a little around it (clamped).
            let count = ((span + 2 * before) / (1_000_000_000 / i64::from(rate)) + 2).min(5000);
            let times = instants(t0 - before, rate, count as usize, extra);
            let scale = x.abs() + dy.abs();
            let params = (x, dy, t0, span as f64);
            let (mut got, mut want) = (vec![0.0; times.len()], vec![0.0; times.len()]);
            ramp(params, &times, &mut got).run::<Sin>();
            ramp(params, &times, &mut want).direct::<Sin>();
            prop_assert!(worst(&got, &want, scale) <= 1e-12, "sin {}", worst(&got, &want, scale));
            ramp(params, &times, &mut got).run::<Exp>();
            ramp(params, &times, &mut want).direct::<Exp>();
            prop_assert!(worst(&got, &want, scale) <= 1e-12, "exp {}", worst(&got, &want, scale));
            // The first instant of the run is the formula's, to the bit.
            prop_assert_eq!(got[0].to_bits(), want[0].to_bits());
        }

        #[test]
        fn sin_waves_by_recurrence_stay_within_1e_12_of_the_formula(
            min in -2.0..2.0f64,
            range in -3.0..3.0f64,
            num in 1i128..5000,
            den in 1i128..2000,
            start in 0i64..5_000_000_000,
            rate in prop::sample::select(vec![24u32, 30, 60, 1000, 3]),
            extra in any::<bool>(),
        ) {
            let frequency = Ratio::new(num, den * 100).unwrap();
            let times = instants(start, rate, 3000, extra);
            let (mut got, mut want) = (vec![0.0; times.len()], vec![0.0; times.len()]);
            let run = |out: &mut [f64], by_formula: bool| {
                let mut phase = Phase::new(frequency);
                let run = WaveRun {
                    min,
                    range,
                    start: Time::from_nanos(start),
                    phase: &mut phase,
                    times: &times,
                    out,
                    put: |o: &mut f64, v: f64| *o = v,
                };
                if by_formula { run.direct::<Sin>() } else { run.run::<Sin>() }
            };
            run(&mut got, false);
            run(&mut want, true);
            let scale = min.abs() + range.abs();
            prop_assert!(worst(&got, &want, scale) <= 1e-12, "{}", worst(&got, &want, scale));
        }
    }
}
