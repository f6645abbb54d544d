//! Exact positive rationals for frequencies and frame rates.
//!
//! `freq`, `period` and `--rate` are exact decimals: a half period or a frame
//! instant is computed as an exact fraction of nanoseconds and then rounded
//! once. Only when a decimal does not fit in 128 bits does the arithmetic
//! fall back to binary64.

use crate::time::{NANOS_PER_SECOND, Time, div_round_half_away};

/// A strictly positive rational number `num / den`, or its binary64
/// approximation when the exact form does not fit.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Ratio {
    /// `num / den` in lowest terms, both > 0.
    Exact {
        /// Numerator.
        num: i128,
        /// Denominator.
        den: i128,
    },
    /// A value too large or too fine for the exact form.
    Approx(f64),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a.abs()
}

impl Ratio {
    /// `num / den` reduced; `None` unless both are > 0.
    pub fn new(num: i128, den: i128) -> Option<Ratio> {
        if num <= 0 || den <= 0 {
            return None;
        }
        let g = gcd(num, den);
        Some(Ratio::Exact {
            num: num / g,
            den: den / g,
        })
    }

    /// The reciprocal `1 / self`.
    pub fn recip(self) -> Ratio {
        match self {
            Ratio::Exact { num, den } => Ratio::Exact { num: den, den: num },
            Ratio::Approx(x) => Ratio::Approx(1.0 / x),
        }
    }

    /// The value as binary64.
    pub fn to_f64(self) -> f64 {
        match self {
            Ratio::Exact { num, den } => num as f64 / den as f64,
            Ratio::Approx(x) => x,
        }
    }

    /// `round(m · 10⁹ / (k · self))` nanoseconds, halves away from zero; `None`
    /// when the instant is not representable.
    ///
    /// Frames use `k = 1` (`self` is the rate), oscillation half periods
    /// `k = 2` (`self` is the frequency).
    pub fn nth_step(self, m: i64, k: i64) -> Option<Time> {
        if let Ratio::Exact { num, den } = self {
            // The common case in 64 bits: much faster than 128-bit division.
            if let (Ok(num), Ok(den)) = (i64::try_from(num), i64::try_from(den))
                && let Some(scaled) = m
                    .checked_mul(NANOS_PER_SECOND)
                    .and_then(|x| x.checked_mul(den))
                && let Some(divisor) = num.checked_mul(k)
            {
                let (q, r) = (scaled / divisor, scaled % divisor);
                let away = if scaled < 0 { -1 } else { 1 };
                let rounded = if 2 * (r as i128).abs() >= divisor as i128 {
                    q + away
                } else {
                    q
                };
                return Some(Time::from_nanos(rounded));
            }
            let scaled = (m as i128)
                .checked_mul(NANOS_PER_SECOND as i128)
                .and_then(|x| x.checked_mul(den));
            let divisor = num.checked_mul(k as i128);
            if let (Some(scaled), Some(divisor)) = (scaled, divisor) {
                let nanos = div_round_half_away(scaled, divisor);
                return i64::try_from(nanos).ok().map(Time::from_nanos);
            }
        }
        let nanos = (m as f64 * NANOS_PER_SECOND as f64 / (k as f64 * self.to_f64())).round();
        (nanos.is_finite() && nanos.abs() < 9.2e18).then(|| Time::from_nanos(nanos as i64))
    }

    /// The number of whole steps of `1 / (k · self)` seconds that fit in
    /// `span` (≥ 0), i.e. the largest `m` with `nth_step(m, k) ≤ span`, as an
    /// `f64` so that absurd counts stay representable.
    pub fn steps_within(self, span: Time, k: i64) -> f64 {
        (span.nanos() as f64 / NANOS_PER_SECOND as f64 * k as f64 * self.to_f64()).floor()
    }

    /// The fractional part of `self · τ` for `τ ≥ 0` nanoseconds: the phase of
    /// a wave of frequency `self` at `τ` after its start, in `[0, 1)`.
    pub fn phase(self, tau: Time) -> f64 {
        if let Ratio::Exact { num, den } = self {
            if let (Ok(num), Ok(den)) = (i64::try_from(num), i64::try_from(den))
                && let Some(scaled) = tau.nanos().checked_mul(num)
                && let Some(divisor) = den.checked_mul(NANOS_PER_SECOND)
            {
                return scaled.rem_euclid(divisor) as f64 / divisor as f64;
            }
            let scaled = (tau.nanos() as i128).checked_mul(num);
            let divisor = den.checked_mul(NANOS_PER_SECOND as i128);
            if let (Some(scaled), Some(divisor)) = (scaled, divisor) {
                let rem = scaled.rem_euclid(divisor);
                return rem as f64 / divisor as f64;
            }
        }
        let cycles = self.to_f64() * tau.nanos() as f64 / NANOS_PER_SECOND as f64;
        let p = cycles - cycles.floor();
        if p.is_finite() { p } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_periods_are_exact() {
        // freq = 0.4 Hz: half period 1.25 s.
        let freq = Ratio::new(4, 10).unwrap();
        assert_eq!(freq.nth_step(1, 2), Some(Time::from_nanos(1_250_000_000)));
        assert_eq!(freq.nth_step(3, 2), Some(Time::from_nanos(3_750_000_000)));
        // period = 3 s: frequency 1/3, half period 1.5 s.
        let freq = Ratio::new(3, 1).unwrap().recip();
        assert_eq!(freq.nth_step(1, 2), Some(Time::from_nanos(1_500_000_000)));
    }

    #[test]
    fn frames_round_half_away() {
        let rate = Ratio::new(60, 1).unwrap();
        assert_eq!(rate.nth_step(1, 1), Some(Time::from_nanos(16_666_667)));
        assert_eq!(rate.nth_step(2, 1), Some(Time::from_nanos(33_333_333)));
        let rate = Ratio::new(2997, 100).unwrap();
        assert_eq!(rate.nth_step(1, 1), Some(Time::from_nanos(33_366_700)));
    }

    #[test]
    fn phase_is_exact_at_half_periods() {
        let freq = Ratio::new(4, 10).unwrap();
        assert_eq!(freq.phase(Time::from_nanos(1_250_000_000)), 0.5);
        assert_eq!(freq.phase(Time::from_nanos(2_500_000_000)), 0.0);
        assert_eq!(freq.phase(Time::from_nanos(625_000_000)), 0.25);
    }

    #[test]
    fn wide_and_narrow_arithmetic_agree() {
        // A denominator beyond 64 bits takes the 128-bit path.
        let wide = Ratio::Exact {
            num: 4 * 10i128.pow(20),
            den: 10i128.pow(21),
        };
        let narrow = Ratio::new(4, 10).unwrap();
        for m in [-7, 0, 1, 3, 1001] {
            assert_eq!(wide.nth_step(m, 2), narrow.nth_step(m, 2), "m = {m}");
        }
        let tau = Time::from_nanos(3_125_000_001);
        assert!((wide.phase(tau) - narrow.phase(tau)).abs() < 1e-15);
        assert_eq!(
            narrow.nth_step(-1, 2),
            Some(Time::from_nanos(-1_250_000_000))
        );
        let third = Ratio::new(3, 1).unwrap();
        assert_eq!(third.nth_step(-1, 1), Some(Time::from_nanos(-333_333_333)));
        assert_eq!(third.nth_step(-2, 1), Some(Time::from_nanos(-666_666_667)));
    }

    #[test]
    fn falls_back_when_too_large() {
        let freq = Ratio::Approx(1e-40);
        assert_eq!(freq.nth_step(1, 2), None);
        assert!(Ratio::Approx(1e40).phase(Time::from_secs(1)) < 1.0);
    }
}
