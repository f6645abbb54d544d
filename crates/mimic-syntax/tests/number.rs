//! Exact decimals: examples from the spec and the brief, and properties
//! checked against big-integer arithmetic.

use std::cmp::Ordering;

use mimic_syntax::number::Decimal;
use num_bigint::BigInt;
use proptest::prelude::*;

fn d(text: &str) -> Decimal {
    Decimal::parse(text).unwrap_or_else(|| panic!("{text} is a NUMBER"))
}

#[test]
fn parse_is_canonical() {
    let cases: &[(&str, bool, &str, i64)] = &[
        ("0", false, "", 0),
        ("-0", false, "", 0),
        ("+0.000e5", false, "", 0),
        ("007", false, "7", 0),
        ("1.50", false, "15", -1),
        ("100", false, "1", 2),
        ("-0.25", true, "25", -2),
        (".5", false, "5", -1),
        ("5.", false, "5", 0),
        ("1.e2", false, "1", 2),
        ("+1E+3", false, "1", 3),
        ("2.5e-2", false, "25", -3),
        ("0.0000000005", false, "5", -10),
        ("120.0340", false, "120034", -3),
    ];
    for &(text, negative, digits, exponent) in cases {
        let value = d(text);
        assert_eq!(
            (value.negative, value.digits.as_str(), value.exponent),
            (negative, digits, exponent),
            "{text}"
        );
    }
}

#[test]
fn parse_rejects_what_the_lexer_rejects() {
    for text in [
        "", "+", "-", ".", "1e", "1e+", "e5", "1.2.3", "1 ", " 1", "0x10", "1_000", "--1", "١",
    ] {
        assert_eq!(Decimal::parse(text), None, "{text:?}");
    }
}

#[test]
fn nanos_examples() {
    let cases: &[(&str, Option<i64>)] = &[
        ("0.0000000005", Some(1)),
        ("-0.0000000005", Some(-1)),
        ("0.00000000049999", Some(0)),
        ("-0.00000000049999", Some(0)),
        ("0.0000000015", Some(2)),
        ("0.0000000025", Some(3)),
        ("1e-9", Some(1)),
        ("1e-10", Some(0)),
        ("5e-10", Some(1)),
        ("1", Some(1_000_000_000)),
        ("262", Some(262_000_000_000)),
        ("2.3378573834", Some(2_337_857_383)),
        ("-1.73", Some(-1_730_000_000)),
        ("9.2233720368547758e9", Some(9_223_372_036_854_775_800)),
        ("9.223372036854775807e9", Some(i64::MAX)),
        ("9.223372036854775808e9", None),
        ("-9.223372036854775808e9", Some(i64::MIN)),
        ("-9.223372036854775809e9", None),
        ("9.2233720368547758074e9", Some(i64::MAX)),
        ("9.2233720368547758075e9", None),
        ("1e10", None),
        ("1e999999999999", None),
        ("1e-999999999999", Some(0)),
        ("1e99999999999999999999999999", None),
        ("0e99999999999999999999999999", Some(0)),
        ("0", Some(0)),
    ];
    for &(text, nanos) in cases {
        assert_eq!(d(text).to_nanos(), nanos, "{text}");
    }
}

#[test]
fn ratio_examples() {
    assert_eq!(d("0.5").to_ratio(), Some((5, 10)));
    assert_eq!(d("-2.50").to_ratio(), Some((-25, 10)));
    assert_eq!(d("1e3").to_ratio(), Some((1000, 1)));
    assert_eq!(d("0").to_ratio(), Some((0, 1)));
    assert_eq!(d("1e-38").to_ratio(), Some((1, 10i128.pow(38))));
    assert_eq!(d("1e-39").to_ratio(), None);
    assert_eq!(d("1e38").to_ratio(), Some((10i128.pow(38), 1)));
    assert_eq!(d("1e39").to_ratio(), None);
    assert_eq!(d("1e999999999999").to_ratio(), None);
}

#[test]
fn f64_examples() {
    assert_eq!(d("0.1").to_f64(), 0.1);
    assert_eq!(d("-2.5e-3").to_f64(), -0.0025);
    assert_eq!(d("1e999999999999").to_f64(), f64::INFINITY);
    assert_eq!(d("-1e999999999999").to_f64(), f64::NEG_INFINITY);
    assert_eq!(d("1e-999999999999").to_f64(), 0.0);
    assert_eq!(d("-0").to_f64(), 0.0);
    assert!(d("-0").to_f64().is_sign_positive());
}

#[test]
fn sign_and_zero() {
    assert!(d("-0.1").is_negative());
    assert!(!d("-0").is_negative());
    assert!(!d("-0.000").is_negative());
    assert!(d("-0.000").is_zero());
    assert!(!d("0.1").is_zero());
}

#[test]
fn comparison_examples() {
    assert_eq!(d("1.0").cmp_value(&d("1")), Ordering::Equal);
    assert_eq!(d("-0").cmp_value(&d("0")), Ordering::Equal);
    assert_eq!(
        d("0.1").cmp_value(&d("0.09999999999999999999999")),
        Ordering::Greater
    );
    assert_eq!(d("-0.1").cmp_value(&d("-0.09")), Ordering::Less);
    assert_eq!(d("1e5").cmp_value(&d("99999")), Ordering::Greater);
    assert_eq!(
        d("1e999999999999").cmp_value(&d("1e999999999998")),
        Ordering::Greater
    );
    assert_eq!(d("1.25").cmp_value(&d("1.2")), Ordering::Greater);
    assert_eq!(d("-5").cmp_value(&d("3")), Ordering::Less);
}

#[test]
fn huge_inputs_are_fast() {
    let digits = "7".repeat(1 << 20);
    let value = d(&format!("0.{digits}e99999999999999999999"));
    assert_eq!(value.to_nanos(), None);
    assert_eq!(value.to_ratio(), None);
    assert_eq!(value.to_f64(), f64::INFINITY);
    assert_eq!(value.cmp_value(&value.clone()), Ordering::Equal);
}

/// The exact value as `numerator / 10^k`.
fn exact(text: &str) -> (BigInt, u32) {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (
            &text[..i],
            text[i + 1..].parse::<i64>().expect("small exponent"),
        ),
        None => (text, 0),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let negative = int.starts_with('-');
    let int = int.trim_start_matches(['+', '-']);
    let all = format!("{int}{frac}");
    let mut numerator: BigInt = if all.is_empty() {
        0.into()
    } else {
        all.parse().expect("digits")
    };
    let mut scale = frac.len() as i64 - exponent;
    if scale < 0 {
        numerator *= BigInt::from(10).pow((-scale) as u32);
        scale = 0;
    }
    if negative {
        numerator = -numerator;
    }
    (numerator, scale as u32)
}

fn number_text() -> impl Strategy<Value = String> {
    "[+-]?([0-9]{1,24}(\\.[0-9]{0,24})?|\\.[0-9]{1,24})([eE][+-]?[0-9]{1,2})?"
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn nanos_match_big_integers(text in number_text()) {
        let (numerator, k) = exact(&text);
        // round(numerator · 10^9 / 10^k), halves away from zero.
        let scaled = numerator * BigInt::from(10).pow(9);
        let denominator = BigInt::from(10).pow(k);
        let magnitude = (scaled.magnitude() * 2u32 + denominator.magnitude()) / (denominator.magnitude() * 2u32);
        let rounded = if scaled.sign() == num_bigint::Sign::Minus {
            -BigInt::from(magnitude)
        } else {
            BigInt::from(magnitude)
        };
        let expected = i64::try_from(rounded).ok();
        prop_assert_eq!(d(&text).to_nanos(), expected);
    }

    #[test]
    fn ratio_matches_big_integers(text in number_text()) {
        let (numerator, k) = exact(&text);
        if let Some((n, q)) = d(&text).to_ratio() {
            prop_assert_eq!(BigInt::from(n) * BigInt::from(10).pow(k), numerator * BigInt::from(q));
            prop_assert!(q > 0 && q.to_string().trim_start_matches('1').chars().all(|c| c == '0'));
        }
    }

    #[test]
    fn comparison_matches_big_integers(a in number_text(), b in number_text()) {
        let (na, ka) = exact(&a);
        let (nb, kb) = exact(&b);
        let expected = (na * BigInt::from(10).pow(kb)).cmp(&(nb * BigInt::from(10).pow(ka)));
        prop_assert_eq!(d(&a).cmp_value(&d(&b)), expected);
        prop_assert_eq!(d(&a) == d(&b), expected == Ordering::Equal);
    }

    #[test]
    fn f64_matches_std(text in number_text()) {
        let expected: f64 = text.parse().expect("Rust parses NUMBERs");
        let got = d(&text).to_f64();
        prop_assert!(got == expected || (got == 0.0 && expected == 0.0), "{} {} {}", text, got, expected);
    }

    #[test]
    fn lexer_and_parse_agree(text in "[-+.0-9eE]{1,8}") {
        let tokens = mimic_syntax::lex(&text);
        let one_number = tokens.len() == 1 && tokens[0].0 == mimic_syntax::SyntaxKind::NUMBER;
        prop_assert_eq!(one_number, Decimal::parse(&text).is_some(), "{:?}", tokens);
    }
}

proptest::proptest! {
    /// `to_f64` (with its fast path) reads exactly what the standard parser reads.
    #[test]
    fn to_f64_matches_the_standard_parser(
        mantissa in 0u64..10_000_000_000_000_000,
        point in 0usize..20,
        exponent in -30i32..30,
        negative in proptest::bool::ANY,
    ) {
        let digits = mantissa.to_string();
        let point = point.min(digits.len());
        let text = format!(
            "{}{}.{}e{exponent}",
            if negative { "-" } else { "" },
            &digits[..digits.len() - point],
            &digits[digits.len() - point..]
        );
        let text = text.replacen("-.", "-0.", 1);
        let text = if text.starts_with('.') { format!("0{text}") } else { text };
        let expected: f64 = text.parse().unwrap();
        proptest::prop_assert_eq!(d(&text).to_f64(), expected, "{}", text);
    }
}
