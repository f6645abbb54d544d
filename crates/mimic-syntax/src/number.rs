//! Exact decimal reading of NUMBER tokens.
//!
//! Times in MIMIC are exact (whole nanoseconds) and the checks `≥ 0`, `> 0`
//! and "non-decreasing" apply to numbers as written, so numbers are kept as
//! decimals: digits and a power of ten, never rounded through `f64`.

use std::cmp::Ordering;

/// Exponents are clamped to ±this; beyond it no value has any meaning and
/// the clamp keeps all arithmetic on exponents free of overflow.
const EXPONENT_LIMIT: i64 = 4_000_000_000_000_000_000;

/// A NUMBER token as written. Parses `[+-]?digits[.digits][e[+-]digits]`.
///
/// The form is canonical: `digits` has no leading and no trailing zeros, so
/// two `Decimal`s are equal exactly when their values are. Zero is
/// `digits == ""`, `exponent == 0`, `negative == false` (also for `-0`).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Decimal {
    /// True if the value is below zero.
    pub negative: bool,
    /// Significant digits without the dot, leading (and trailing) zeros stripped.
    pub digits: String,
    /// The value is `digits × 10^exponent` (clamped to ±4·10¹⁸).
    pub exponent: i64,
}

impl Decimal {
    /// Parses `[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?`, the
    /// whole text; `None` for anything else.
    pub fn parse(text: &str) -> Option<Decimal> {
        let bytes = text.as_bytes();
        let mut i = 0;
        let negative = match bytes.first() {
            Some(b'-') => {
                i = 1;
                true
            }
            Some(b'+') => {
                i = 1;
                false
            }
            _ => false,
        };
        let int_start = i;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
        let int_part = &text[int_start..i];
        let mut frac_part = "";
        if bytes.get(i) == Some(&b'.') {
            i += 1;
            let frac_start = i;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            frac_part = &text[frac_start..i];
        }
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        let mut written_exponent: i64 = 0;
        if matches!(bytes.get(i), Some(b'e' | b'E')) {
            i += 1;
            let exp_negative = match bytes.get(i) {
                Some(b'-') => {
                    i += 1;
                    true
                }
                Some(b'+') => {
                    i += 1;
                    false
                }
                _ => false,
            };
            let exp_start = i;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                // Saturate: the clamp below makes the exact value irrelevant.
                written_exponent = written_exponent
                    .saturating_mul(10)
                    .saturating_add(i64::from(bytes[i] - b'0'))
                    .min(EXPONENT_LIMIT);
                i += 1;
            }
            if i == exp_start {
                return None;
            }
            if exp_negative {
                written_exponent = -written_exponent;
            }
        }
        if i != bytes.len() {
            return None;
        }
        // digits = int_part ++ frac_part, value = digits × 10^(exp − len(frac)).
        let all = int_part.len() + frac_part.len();
        let lead = int_part
            .bytes()
            .chain(frac_part.bytes())
            .take_while(|&b| b == b'0')
            .count();
        if lead == all {
            return Some(Decimal::zero());
        }
        let trail = frac_part
            .bytes()
            .rev()
            .chain(int_part.bytes().rev())
            .take_while(|&b| b == b'0')
            .count();
        let mut digits = String::with_capacity(all - lead - trail);
        for (k, c) in int_part.chars().chain(frac_part.chars()).enumerate() {
            if k >= lead && k < all - trail {
                digits.push(c);
            }
        }
        // Lengths are below 2^32, far from the clamp: no overflow.
        let shift = trail as i64 - frac_part.len() as i64;
        let exponent = (written_exponent + shift).clamp(-EXPONENT_LIMIT, EXPONENT_LIMIT);
        Some(Decimal {
            negative,
            digits,
            exponent,
        })
    }

    /// The value zero.
    pub fn zero() -> Decimal {
        Decimal {
            negative: false,
            digits: String::new(),
            exponent: 0,
        }
    }

    /// The nearest `f64` (correctly rounded; ±infinity or ±0 beyond range).
    pub fn to_f64(&self) -> f64 {
        if self.is_zero() {
            return 0.0;
        }
        // Clinger's fast path: with at most 15 digits and a power of ten up
        // to 10^22, both are exact binary64s and one operation rounds once.
        if self.digits.len() <= 15
            && (-22..=22).contains(&self.exponent)
            && let Ok(mantissa) = self.digits.parse::<u64>()
        {
            let power = 10f64.powi(self.exponent.unsigned_abs() as i32);
            let magnitude = if self.exponent >= 0 {
                mantissa as f64 * power
            } else {
                mantissa as f64 / power
            };
            return if self.negative { -magnitude } else { magnitude };
        }
        let sign = if self.negative { "-" } else { "" };
        format!("{sign}{}e{}", self.digits, self.exponent)
            .parse()
            .unwrap_or(f64::NAN)
    }

    /// True if the value is strictly below zero.
    pub fn is_negative(&self) -> bool {
        self.negative && !self.is_zero()
    }

    /// True if the value is zero.
    pub fn is_zero(&self) -> bool {
        self.digits.is_empty()
    }

    /// The value × 10⁹ rounded to the nearest integer, halves away from zero
    /// (exact, no `f64`); `None` if the result is outside `i64`.
    pub fn to_nanos(&self) -> Option<i64> {
        if self.is_zero() {
            return Some(0);
        }
        let len = self.digits.len() as i64;
        let e = self.exponent + 9;
        // Magnitude of the integer part: digits[..len + e] followed by e zeros when e > 0.
        let int_len = len + e;
        if int_len > 20 {
            return None;
        }
        let magnitude: u128 = if e >= 0 {
            let mut m = parse_u128(&self.digits)?;
            for _ in 0..e {
                m *= 10;
            }
            m
        } else if int_len <= 0 {
            // Below one nanosecond: rounds to 1 only if the first dropped digit
            // (the first digit when int_len == 0) is ≥ 5.
            u128::from(int_len == 0 && self.digits.as_bytes()[0] >= b'5')
        } else {
            let cut = int_len as usize;
            let m = parse_u128(&self.digits[..cut])?;
            m + u128::from(self.digits.as_bytes()[cut] >= b'5')
        };
        let signed = if self.negative {
            -(magnitude as i128)
        } else {
            magnitude as i128
        };
        i64::try_from(signed).ok()
    }

    /// The exact value as `(numerator, denominator)`, the denominator a power
    /// of ten (1 for integers), when both fit in `i128`; `None` otherwise.
    pub fn to_ratio(&self) -> Option<(i128, i128)> {
        if self.is_zero() {
            return Some((0, 1));
        }
        // 10^38 < i128::MAX < 10^39.
        if self.digits.len() > 38 {
            return None;
        }
        let digits = i128::try_from(parse_u128(&self.digits)?).ok()?;
        let (numerator, denominator) = if self.exponent >= 0 {
            if self.exponent > 38 {
                return None;
            }
            (digits.checked_mul(pow10(self.exponent as u32)?)?, 1)
        } else {
            if self.exponent < -38 {
                return None;
            }
            (digits, pow10((-self.exponent) as u32)?)
        };
        Some((
            if self.negative { -numerator } else { numerator },
            denominator,
        ))
    }

    /// Exact comparison of the written values.
    pub fn cmp_value(&self, other: &Decimal) -> Ordering {
        let sign = |d: &Decimal| -> i8 {
            if d.is_zero() {
                0
            } else if d.negative {
                -1
            } else {
                1
            }
        };
        match sign(self).cmp(&sign(other)) {
            Ordering::Equal => {}
            unequal => return unequal,
        }
        if self.is_zero() {
            return Ordering::Equal;
        }
        let magnitude = cmp_magnitude(self, other);
        if self.negative {
            magnitude.reverse()
        } else {
            magnitude
        }
    }
}

/// Compares the absolute values of two non-zero canonical decimals.
fn cmp_magnitude(a: &Decimal, b: &Decimal) -> Ordering {
    // The position of the leading digit: value ∈ [10^(p−1), 10^p).
    let pa = a.digits.len() as i128 + i128::from(a.exponent);
    let pb = b.digits.len() as i128 + i128::from(b.exponent);
    match pa.cmp(&pb) {
        Ordering::Equal => {}
        unequal => return unequal,
    }
    // Same leading position: compare digit strings; with no trailing zeros
    // a longer string with an equal prefix is larger.
    a.digits.as_bytes().cmp(b.digits.as_bytes())
}

fn parse_u128(digits: &str) -> Option<u128> {
    if digits.len() > 38 {
        return None;
    }
    digits.parse().ok()
}

fn pow10(n: u32) -> Option<i128> {
    10i128.checked_pow(n)
}

impl PartialOrd for Decimal {
    fn partial_cmp(&self, other: &Decimal) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Decimal {
    /// Orders by value (see [`Decimal::cmp_value`]).
    fn cmp(&self, other: &Decimal) -> Ordering {
        self.cmp_value(other)
    }
}

impl std::fmt::Display for Decimal {
    /// Scientific form `[-]D.DDDeN` (or `0`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_zero() {
            return f.write_str("0");
        }
        if self.negative {
            f.write_str("-")?;
        }
        let (first, rest) = self.digits.split_at(1);
        let exponent = i128::from(self.exponent) + rest.len() as i128;
        if rest.is_empty() {
            write!(f, "{first}e{exponent}")
        } else {
            write!(f, "{first}.{rest}e{exponent}")
        }
    }
}
