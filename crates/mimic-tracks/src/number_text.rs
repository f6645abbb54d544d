//! The text of times and values in the outputs, written straight into a
//! byte buffer.
//!
//! Times are exact: the decimal seconds of their nanoseconds, with at least
//! one fraction digit (`12.5`, `0.000000001`, `-3.0`), exactly as `Time`'s
//! `Display`. Values are the shortest decimal that reads back to the same
//! binary64, exactly as Rust's `{:?}` writes them (`1.0`, `0.25`, `1e-7`).
//! `zmij` finds the same shortest digits several times faster, but the
//! two break a tie between two shortest candidates differently (Rust rounds
//! the half up), and `zmij` writes exponents its own way; so `{:?}` itself
//! writes the values it would write with an exponent (below 10⁻⁴ or from
//! 10¹⁶ on, and non-finite ones) and those where a tie is possible at all
//! (see [`may_tie`]), a vanishing share of the values a track holds.

use std::io::Write as _;

use mimic_analysis::Time;

const NANOS_PER_SECOND: u64 = 1_000_000_000;

/// The room [`write_time`] needs: at most 21 bytes of text (a sign, 10
/// digits of seconds, the point and 9 fraction digits), and the bytes it
/// may write past them.
pub const TIME_ROOM: usize = 32;

/// The eight decimal digits of `n < 10⁸` as byte values 0–9, the first
/// digit in the lowest byte, worked out in the lanes of one integer
/// (`x/100` as `x·10486 >> 20` for `x < 10⁴`, `y/10` as `y·103 >> 10` for
/// `y < 100`, both exact there).
fn eight_digits(n: u32) -> u64 {
    let x = u64::from(n / 10_000) | (u64::from(n % 10_000) << 32);
    let hundreds = ((x * 10_486) >> 20) & 0x0000_007F_0000_007F;
    let y = hundreds | ((x - hundreds * 100) << 16);
    let tens = ((y * 103) >> 10) & 0x000F_000F_000F_000F;
    tens | ((y - tens * 10) << 8)
}

/// Byte values 0–9 to ASCII digits.
const ASCII_ZEROS: u64 = 0x3030_3030_3030_3030;

/// Appends the exact decimal seconds of `t`.
pub fn push_time(out: &mut Vec<u8>, t: Time) {
    let mut text = [0u8; TIME_ROOM];
    let len = write_time(&mut text, t);
    // A copy of fixed size, shortened again, is cheaper than one of `len`.
    let keep = out.len() + len;
    out.extend_from_slice(&text);
    out.truncate(keep);
}

/// Writes the exact decimal seconds of `t` at the start of `text` and
/// returns their length; the bytes after them are left undefined.
pub fn write_time(text: &mut [u8; TIME_ROOM], t: Time) -> usize {
    TimeWriter::default().write(text, t)
}

/// Writes times one after another, keeping the text of the last whole
/// seconds (the sign, the digits and the point): the times of a track
/// share them 60 at a time at 60 fps.
#[derive(Clone, Debug, Default)]
pub struct TimeWriter {
    /// The sign and whole seconds whose text `head` holds.
    key: Option<(bool, u64)>,
    head: [u8; 16],
    head_len: usize,
}

impl TimeWriter {
    /// [`write_time`], with the whole seconds' text kept from the last
    /// time when they are the same.
    #[inline]
    pub fn write(&mut self, text: &mut [u8; TIME_ROOM], t: Time) -> usize {
        let nanos = t.nanos();
        let abs = nanos.unsigned_abs();
        let secs = abs / NANOS_PER_SECOND;
        let key = (nanos < 0, secs);
        if self.key != Some(key) {
            self.key = Some(key);
            self.head_len = whole_seconds(&mut self.head, key);
        }
        text[..16].copy_from_slice(&self.head);
        let n = self.head_len;
        let fraction = (abs % NANOS_PER_SECOND) as u32;
        if fraction == 0 {
            text[n] = b'0';
            return n + 1;
        }
        // All nine digits, and the trailing zeros (of the last eight: the
        // fraction is not zero) left out of the length.
        text[n] = b'0' + (fraction / 100_000_000) as u8;
        let digits = eight_digits(fraction % 100_000_000);
        text[n + 1..n + 9].copy_from_slice(&(digits + ASCII_ZEROS).to_le_bytes());
        n + 9 - (digits.leading_zeros() / 8) as usize
    }
}

/// Writes the sign (when `negative`), the digits of `secs` and the point
/// (at most 12 bytes) at the start of `text` and returns their length.
fn whole_seconds(text: &mut [u8; 16], (negative, secs): (bool, u64)) -> usize {
    text[0] = b'-';
    let mut n = usize::from(negative);
    if secs < 100_000_000 {
        // Eight digits at once, shifted so that the leading zeros fall
        // off (all but the last); the bytes written past the digits are
        // overwritten by the point and the fraction.
        let digits = eight_digits(secs as u32);
        let leading = (digits.trailing_zeros() / 8).min(7);
        let text8 = (digits + ASCII_ZEROS) >> (8 * leading);
        text[n..n + 8].copy_from_slice(&text8.to_le_bytes());
        n += 8 - leading as usize;
    } else {
        let mut buffer = itoa::Buffer::new();
        let digits = buffer.format(secs).as_bytes();
        text[n..n + digits.len()].copy_from_slice(digits);
        n += digits.len();
    }
    text[n] = b'.';
    n + 1
}

/// Appends `v` as `{:?}` writes it.
pub fn push_value(out: &mut Vec<u8>, v: f64) {
    if is_fast(v) {
        out.extend_from_slice(zmij::Buffer::new().format_finite(v).as_bytes());
    } else {
        // Writing into a `Vec` cannot fail.
        let _ = write!(out, "{v:?}");
    }
}

/// The room [`write_value`] needs: the longest text it writes (23 bytes,
/// as in `-0.00012345678901234567`) and the bytes it may write past it.
pub const VALUE_ROOM: usize = 32;

/// Writes `v` as `{:?}` writes it at the start of `text` and returns the
/// length, for the values that `zmij` writes the same way (nearly all a
/// track holds); `None` for the others, which [`push_value`] writes. The
/// bytes after the text are left undefined.
pub fn write_value(text: &mut [u8; VALUE_ROOM], v: f64) -> Option<usize> {
    if !is_fast(v) {
        return None;
    }
    let mut buffer = zmij::Buffer::new();
    let digits = buffer.format_finite(v).as_bytes();
    let n = digits.len();
    // Two copies of a fixed size that overlap in the middle instead of
    // one of `n` bytes (a call).
    if (16..=VALUE_ROOM).contains(&n) {
        text[..16].copy_from_slice(&digits[..16]);
        text[n - 16..n].copy_from_slice(&digits[n - 16..]);
    } else if (8..16).contains(&n) {
        text[..8].copy_from_slice(&digits[..8]);
        text[n - 8..n].copy_from_slice(&digits[n - 8..]);
    } else {
        text.get_mut(..n)?.copy_from_slice(digits);
    }
    Some(n)
}

/// Whether `zmij` writes `v` as `{:?}` does: without an exponent and where
/// no tie between two shortest candidates is possible.
#[inline]
fn is_fast(v: f64) -> bool {
    let abs = v.abs();
    ((1e-4..1e16).contains(&abs) && !may_tie(abs)) || v == 0.0
}

/// Whether the exact value of the positive finite `v` could lie halfway
/// between two shortest decimal candidates. A tie point of candidates of
/// `n ≤ 17` digits has `n + 1 ≤ 18` significant digits; `v = m·2⁻ᵏ` with
/// `m` odd is `m·5ᵏ / 10ᵏ`, whose significant digits are those of `m·5ᵏ`
/// (odd, so without trailing zeros). Integers below 10¹⁶ are exact with at
/// most 16 digits and never tie.
fn may_tie(v: f64) -> bool {
    let bits = v.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, power) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), exponent - 1075)
    };
    if mantissa == 0 {
        return false;
    }
    let zeros = mantissa.trailing_zeros();
    let odd = mantissa >> zeros;
    let k = -(power + zeros as i32);
    if k <= 0 || k > 25 {
        // An integer, or `m·5ᵏ ≥ 5²⁶ > 10¹⁸`.
        return false;
    }
    (odd as u128) * POWERS_OF_FIVE[k as usize] < 10u128.pow(18)
}

/// `5ᵏ` for `k ≤ 25`.
const POWERS_OF_FIVE: [u128; 26] = {
    let mut powers = [1u128; 26];
    let mut k = 1;
    while k < 26 {
        powers[k] = powers[k - 1] * 5;
        k += 1;
    }
    powers
};

#[cfg(test)]
mod tests {
    use super::*;

    fn time_text(nanos: i64) -> String {
        let mut out = Vec::new();
        push_time(&mut out, Time::from_nanos(nanos));
        String::from_utf8(out).unwrap()
    }

    fn value_text(v: f64) -> String {
        let mut out = Vec::new();
        push_value(&mut out, v);
        let mut text = [0u8; VALUE_ROOM];
        if let Some(n) = write_value(&mut text, v) {
            assert_eq!(&text[..n], &out[..], "{v:?}");
        }
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn eight_digits_are_the_decimal_digits() {
        let mut n = 0u32;
        while n < 100_000_000 {
            let digits = (eight_digits(n) + ASCII_ZEROS).to_le_bytes();
            assert_eq!(&digits, format!("{n:08}").as_bytes(), "{n}");
            n += if n % 10_000 < 200 { 1 } else { 997 };
        }
    }

    #[test]
    fn a_time_writer_writes_each_time_as_time_displays_it() {
        // Runs of times sharing their whole seconds, the sign changing,
        // and jumps back, through one writer.
        let mut writer = TimeWriter::default();
        let mut text = [0u8; TIME_ROOM];
        let frames = (-130..400).map(|k| k * 16_666_667 - 1_000_000_000);
        let jumps = [
            5_000_000_000,
            -2,
            0,
            7,
            100_000_000_000_000_000,
            7,
            i64::MIN,
        ];
        for nanos in frames.chain(jumps) {
            let len = writer.write(&mut text, Time::from_nanos(nanos));
            assert_eq!(
                std::str::from_utf8(&text[..len]).unwrap(),
                Time::from_nanos(nanos).to_string()
            );
        }
    }

    #[test]
    fn times_are_written_as_time_displays_them() {
        let edges = [
            0,
            1,
            -1,
            10,
            999_999_999,
            1_000_000_000,
            -1_500_000_000,
            20_267_857_383,
            262_000_000_000,
            16_666_667,
            i64::MAX,
            i64::MIN,
        ];
        for nanos in edges {
            assert_eq!(time_text(nanos), Time::from_nanos(nanos).to_string());
        }
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // Every magnitude, and many round fractions.
            let nanos = (x >> (x % 64)) as i64 * if x & 1 == 0 { 1 } else { -1 };
            let nanos = if x.is_multiple_of(5) {
                nanos / 1000 * 1000
            } else {
                nanos
            };
            assert_eq!(time_text(nanos), Time::from_nanos(nanos).to_string());
        }
    }

    #[test]
    fn values_are_written_as_debug_writes_them() {
        let edges = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.25,
            1e-4,
            1e-4 * (1.0 - f64::EPSILON),
            1e-5,
            1e-7,
            f64::from_bits(1e16f64.to_bits() - 1),
            1e16,
            1e15,
            123456789012345.6,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.30000000000000004,
            2.0f64.powi(53),
            // Ties between two shortest candidates.
            1658206780088562.2,
            1.0 + 3.0 * 2.0f64.powi(-17),
            0.125,
            0.375,
        ];
        for v in edges {
            assert_eq!(value_text(v), format!("{v:?}"));
        }
        // Random bit patterns cover every exponent; random values in
        // [-2, 2] the values tracks hold.
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..300_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let bits = f64::from_bits(x);
            let unit = (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0;
            for v in [bits, unit, (unit * 1e6).round() / 1e6] {
                assert_eq!(value_text(v), format!("{v:?}"));
            }
        }
    }

    #[test]
    fn values_with_short_binary_fractions_are_written_as_debug_writes_them() {
        // `m·2⁻ᵏ` around the limit of `may_tie`, on both sides, at every
        // scale of the fast range.
        for k in 1..=60 {
            let limit = 10u128.pow(18) / 5u128.pow(k.min(26));
            for delta in [0u128, 1, 2, 3, 5, 9, 17, 1001] {
                for base in [limit.saturating_sub(delta), limit + delta, delta] {
                    let m = (base | 1).min((1u128 << 53) - 1) as f64;
                    for scale in [1.0, 2.0f64.powi(-10), 2.0f64.powi(20), 2.0f64.powi(-30)] {
                        let v = m * 2.0f64.powi(-(k as i32)) * scale;
                        assert_eq!(value_text(v), format!("{v:?}"), "{m} 2^-{k}");
                        assert_eq!(value_text(-v), format!("{:?}", -v));
                    }
                }
            }
        }
    }
}
