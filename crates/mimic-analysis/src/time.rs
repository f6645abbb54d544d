//! Exact time: every instant is a whole number of nanoseconds.

use std::fmt;

/// Nanoseconds in one second.
pub const NANOS_PER_SECOND: i64 = 1_000_000_000;

/// An instant or a duration in whole nanoseconds.
///
/// All timing is exact integer arithmetic on this type; only output converts
/// it to seconds.
#[derive(Copy, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Time(i64);

impl Time {
    /// Time zero, the start of every program.
    pub const ZERO: Time = Time(0);
    /// The latest representable instant.
    pub const MAX: Time = Time(i64::MAX);
    /// The earliest representable instant.
    pub const MIN: Time = Time(i64::MIN);

    /// A time of `nanos` nanoseconds.
    pub const fn from_nanos(nanos: i64) -> Time {
        Time(nanos)
    }

    /// A time of whole seconds (panics on overflow; for tests and constants).
    pub const fn from_secs(secs: i64) -> Time {
        Time(secs * NANOS_PER_SECOND)
    }

    /// The number of nanoseconds.
    pub const fn nanos(self) -> i64 {
        self.0
    }

    /// `self + other`, or `None` when the result leaves the range of `i64`.
    pub fn checked_add(self, other: Time) -> Option<Time> {
        self.0.checked_add(other.0).map(Time)
    }

    /// `self - other`, or `None` when the result leaves the range of `i64`.
    pub fn checked_sub(self, other: Time) -> Option<Time> {
        self.0.checked_sub(other.0).map(Time)
    }

    /// `self + other`, clamped to the representable range.
    pub fn saturating_add(self, other: Time) -> Time {
        Time(self.0.saturating_add(other.0))
    }

    /// `self - other`, clamped to the representable range.
    pub fn saturating_sub(self, other: Time) -> Time {
        Time(self.0.saturating_sub(other.0))
    }

    /// The time in seconds as the nearest binary64.
    pub fn as_secs_f64(self) -> f64 {
        // The exact decimal, correctly rounded once by the parser.
        self.to_string()
            .parse()
            .unwrap_or(self.0 as f64 / NANOS_PER_SECOND as f64)
    }
}

impl Time {
    /// Seconds for people: like [`Display`](fmt::Display) but without a
    /// trailing `.0` (`132`, `2.5`, `-0.25`).
    pub fn short(self) -> String {
        let text = self.to_string();
        match text.strip_suffix(".0") {
            Some(whole) => whole.to_string(),
            None => text,
        }
    }
}

impl fmt::Debug for Time {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self}s")
    }
}

/// Seconds, exactly: `12.5`, `0.000000001`, `-3.0`; at least one decimal.
impl fmt::Display for Time {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sign = if self.0 < 0 { "-" } else { "" };
        let abs = self.0.unsigned_abs();
        let secs = abs / NANOS_PER_SECOND as u64;
        let nanos = abs % NANOS_PER_SECOND as u64;
        let mut frac = format!("{nanos:09}");
        while frac.len() > 1 && frac.ends_with('0') {
            frac.pop();
        }
        write!(f, "{sign}{secs}.{frac}")
    }
}

/// Divides `num` by `den` (`den > 0`) rounding to the nearest integer, halves
/// away from zero.
pub fn div_round_half_away(num: i128, den: i128) -> i128 {
    debug_assert!(den > 0);
    let q = num / den;
    let r = num % den;
    if 2 * r.abs() >= den {
        if num < 0 { q - 1 } else { q + 1 }
    } else {
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displays_exact_seconds() {
        assert_eq!(Time::ZERO.to_string(), "0.0");
        assert_eq!(Time::from_secs(262).to_string(), "262.0");
        assert_eq!(Time::from_nanos(20_267_857_383).to_string(), "20.267857383");
        assert_eq!(Time::from_nanos(1).to_string(), "0.000000001");
        assert_eq!(Time::from_nanos(-1_500_000_000).to_string(), "-1.5");
        assert_eq!(Time::MIN.to_string(), "-9223372036.854775808");
    }

    #[test]
    fn short_form_drops_the_zero_fraction() {
        assert_eq!(Time::from_secs(132).short(), "132");
        assert_eq!(Time::from_nanos(2_500_000_000).short(), "2.5");
        assert_eq!(Time::ZERO.short(), "0");
    }

    #[test]
    fn converts_to_f64() {
        assert_eq!(Time::from_nanos(3_516_666_667).as_secs_f64(), 3.516666667);
        assert_eq!(Time::from_nanos(-1).as_secs_f64(), -1e-9);
    }

    #[test]
    fn rounds_halves_away_from_zero() {
        assert_eq!(div_round_half_away(5, 10), 1);
        assert_eq!(div_round_half_away(-5, 10), -1);
        assert_eq!(div_round_half_away(4, 10), 0);
        assert_eq!(div_round_half_away(-4, 10), 0);
        assert_eq!(div_round_half_away(15, 10), 2);
        assert_eq!(div_round_half_away(1_000_000_000, 60), 16_666_667);
    }
}
