//! The inputs and the arithmetic of the parse benchmark against taplo's
//! TOML parser (`benches/vs_taplo.rs`, run by `scripts/bench-parse taplo`):
//! a generated MIMIC program (the one of `mimic-syntax`'s parse benchmark),
//! a generated TOML document of the same size, and the figures and ratio
//! printed from the fastest parse of each.

#![warn(missing_docs)]

use std::time::{Duration, Instant};

#[path = "../../mimic-syntax/benches/support/program.rs"]
mod program;

pub mod toml;

pub use toml::document as toml_document;

/// The generated MIMIC program of at least `size` bytes that
/// `mimic-syntax`'s parse benchmark measures (copies of the paper's Table 2
/// group with comments inside one `main`).
pub fn mimic_program(size: usize) -> String {
    program::program(size)
}

/// The number of tokens (trivia included) of a MIMIC parse tree.
pub fn mimic_tokens(parse: &mimic_syntax::Parse) -> usize {
    parse
        .syntax_node()
        .descendants_with_tokens()
        .filter(|element| element.as_token().is_some())
        .count()
}

/// One parser's measurement: input size, tokens of its tree, fastest parse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// Bytes of the input.
    pub bytes: usize,
    /// Tokens of the tree built from it (trivia included).
    pub tokens: usize,
    /// The fastest lex + parse of the input.
    pub best: Duration,
}

impl Measured {
    /// Throughput in MB/s (10^6 bytes per second).
    pub fn mb_per_s(&self) -> f64 {
        self.bytes as f64 / 1e6 / self.best.as_secs_f64()
    }

    /// Throughput in millions of tokens per second.
    pub fn mtokens_per_s(&self) -> f64 {
        self.tokens as f64 / 1e6 / self.best.as_secs_f64()
    }

    /// One line: size, tokens, time, MB/s and tokens/s.
    pub fn line(&self, name: &str) -> String {
        format!(
            "{name:<6} {:>6.2} MB {:>9} tokens  best {:>8.3} ms  {:>7.1} MB/s  {:>6.2} M tokens/s",
            self.bytes as f64 / 1e6,
            self.tokens,
            self.best.as_secs_f64() * 1e3,
            self.mb_per_s(),
            self.mtokens_per_s(),
        )
    }
}

/// How many times faster `ours` is than `theirs`: (bytes per second, tokens per second).
pub fn ratio(ours: &Measured, theirs: &Measured) -> (f64, f64) {
    (
        ours.mb_per_s() / theirs.mb_per_s(),
        ours.mtokens_per_s() / theirs.mtokens_per_s(),
    )
}

/// The fastest of `rounds` runs of each of `a` and `b`, taken alternately
/// (a, b, a, b, ...) so that a change of the machine's load hits both.
/// Each result is dropped outside the timing.
pub fn best_of_alternating<A, B>(
    rounds: usize,
    mut a: impl FnMut() -> A,
    mut b: impl FnMut() -> B,
) -> (Duration, Duration) {
    let mut best = (Duration::MAX, Duration::MAX);
    for _ in 0..rounds {
        let (time, result) = timed(&mut a);
        best.0 = best.0.min(time);
        drop(result);
        let (time, result) = timed(&mut b);
        best.1 = best.1.min(time);
        drop(result);
    }
    best
}

fn timed<T>(f: &mut impl FnMut() -> T) -> (Duration, T) {
    let start = Instant::now();
    let result = f();
    (start.elapsed(), result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_program_is_valid_and_large_enough() {
        let text = mimic_program(20_000);
        assert!(text.len() >= 20_000);
        let parse = mimic_syntax::parse(&text);
        assert!(parse.errors().is_empty());
        assert_eq!(parse.syntax_node().to_string(), text);
    }

    #[test]
    fn tokens_of_the_tree_are_the_lexers_tokens() {
        let text = mimic_program(5_000);
        let parse = mimic_syntax::parse(&text);
        assert_eq!(mimic_tokens(&parse), mimic_syntax::lex(&text).len());
    }

    #[test]
    fn figures_and_ratio() {
        let ours = Measured {
            bytes: 2_000_000,
            tokens: 600_000,
            best: Duration::from_millis(20),
        };
        let theirs = Measured {
            bytes: 2_000_000,
            tokens: 400_000,
            best: Duration::from_millis(80),
        };
        assert_eq!(ours.mb_per_s(), 100.0);
        assert_eq!(ours.mtokens_per_s(), 30.0);
        assert_eq!(theirs.mtokens_per_s(), 5.0);
        assert_eq!(ratio(&ours, &theirs), (4.0, 6.0));
        let line = ours.line("mimic");
        assert!(line.contains("100.0 MB/s"), "{line}");
        assert!(line.contains("30.00 M tokens/s"), "{line}");
    }

    #[test]
    fn alternating_runs_each_closure_once_a_round() {
        let log = std::cell::RefCell::new(String::new());
        let (best_a, best_b) = best_of_alternating(
            3,
            || log.borrow_mut().push('a'),
            || log.borrow_mut().push('b'),
        );
        assert_eq!(log.into_inner(), "ababab");
        assert!(best_a < Duration::MAX && best_b < Duration::MAX);
    }
}
