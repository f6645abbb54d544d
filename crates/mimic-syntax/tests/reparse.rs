//! Incremental reparsing equals parsing from scratch: thousands of random,
//! chained edits of the conformance programs, the examples and the parser's
//! test data, each checked tree and errors against a full parse.
//!
//! The generator is seeded (`MIMIC_REPARSE_SEED=N` to try another seed,
//! `MIMIC_REPARSE_ROUNDS=N` for more rounds); a failure prints the seed, the
//! text and the edit.

use std::path::{Path, PathBuf};

use mimic_syntax::{Edit, Parse, Reparsed, SyntaxKind, TextRange, TextSize, parse};

/// A small deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The programs the edits start from.
fn corpus() -> Vec<String> {
    let root = workspace();
    let mut files = Vec::new();
    for dir in [
        root.join("tests/conformance/cases"),
        root.join("examples"),
        root.join("crates/mimic-syntax/test_data/ok"),
        root.join("crates/mimic-syntax/test_data/err"),
    ] {
        let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        for entry in entries {
            let path = entry.expect("directory entry").path();
            if path.extension().is_some_and(|e| e == "mimic") {
                files.push(path);
            }
        }
    }
    files.sort();
    let mut texts: Vec<String> = files
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("UTF-8 test program"))
        .collect();
    // CRLF versions of a few, so that edits split and join `\r\n`.
    let crlf: Vec<String> = texts
        .iter()
        .step_by(5)
        .map(|t| t.replace('\n', "\r\n"))
        .collect();
    texts.extend(crlf);
    assert!(texts.len() > 40, "corpus too small: {}", texts.len());
    texts
}

/// Texts an edit may insert: characters that open, close or extend tokens,
/// and small pieces of programs.
const SNIPPETS: &[&str] = &[
    "{",
    "}",
    "[",
    "]",
    "<",
    ">",
    "(",
    ")",
    ";",
    ",",
    "=",
    "/",
    "*",
    "\"",
    "\\",
    "\n",
    "\r",
    "\r\n",
    " ",
    "\t",
    "0",
    "7",
    ".",
    "e",
    "E",
    "+",
    "-",
    "a",
    "x",
    "_",
    "é",
    "𝄞",
    "main",
    "def",
    "defxpr",
    "jaw",
    "/*",
    "*/",
    "//",
    "// note\n",
    "1.5e3",
    "-0.5",
    "jaw;",
    "<in=1>",
    "<in=1, value=0.5>",
    "{ a; }",
    "[ b; c; ]",
    "( 0 1; 0 0.5; )",
    "\"s.xpr\"",
    "#",
    "def m { jaw; }\n",
    "main { x; }",
    "    ",
    "\n\n",
];

/// A random edit of `text`: at a random character boundary (or inside a
/// random token), delete a few bytes (sometimes many, across blocks) and
/// insert a snippet or a piece of the text itself.
fn random_edit(rng: &mut Rng, text: &str) -> Edit {
    let len = text.len();
    let mut start = if len > 0 && rng.chance(60) {
        // Inside a token: comments, numbers, strings and names get edited most.
        let tokens = mimic_syntax::lex(text);
        let (_, range) = tokens[rng.below(tokens.len())];
        let span = usize::from(range.len());
        usize::from(range.start()) + rng.below(span + 1)
    } else {
        rng.below(len + 1)
    };
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    let delete = match rng.below(10) {
        0..=3 => 0,
        4..=7 => 1 + rng.below(3),
        8 => rng.below(12),
        _ => rng.below(60),
    };
    let mut end = (start + delete).min(len);
    while !text.is_char_boundary(end) {
        end += 1;
    }
    let insert = match rng.below(10) {
        0..=1 => String::new(),
        2..=7 => SNIPPETS[rng.below(SNIPPETS.len())].to_string(),
        _ => {
            // Paste a piece of the text.
            let mut a = rng.below(len + 1);
            while !text.is_char_boundary(a) {
                a -= 1;
            }
            let mut b = (a + rng.below(40)).min(len);
            while !text.is_char_boundary(b) {
                b += 1;
            }
            text[a..b].to_string()
        }
    };
    Edit::new(
        TextRange::new(TextSize::new(start as u32), TextSize::new(end as u32)),
        insert,
    )
}

/// The number of results of each path.
#[derive(Default, Debug)]
struct Shares {
    token: usize,
    block: usize,
    elements: usize,
    full: usize,
}

impl Shares {
    fn total(&self) -> usize {
        self.token + self.block + self.elements + self.full
    }

    fn percent(&self, n: usize) -> f64 {
        100.0 * n as f64 / self.total().max(1) as f64
    }
}

fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Applies `rounds` chains of edits to every program of the corpus.
fn run(seed: u64, rounds: u64, chain: usize) -> Shares {
    let corpus = corpus();
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut shares = Shares::default();
    for round in 0..rounds {
        for original in &corpus {
            let mut text = original.clone();
            let mut current: Parse = parse(&text);
            for step in 0..chain {
                let edit = random_edit(&mut rng, &text);
                let new_text = edit.apply(&text).expect("edits fall on boundaries");
                let (incremental, path) = current.reparse(&edit, &new_text);
                let full = parse(&new_text);
                if incremental != full {
                    panic!(
                        "seed {seed}, round {round}, step {step}: reparse ({path:?}) differs from a \
                         full parse\nedit: {edit:?}\nold text: {text:?}\nnew text: {new_text:?}\n\
                         --- incremental\n{}\n--- full\n{}",
                        incremental.debug_tree(),
                        full.debug_tree()
                    );
                }
                match path {
                    Reparsed::Token => shares.token += 1,
                    Reparsed::Block(_) => shares.block += 1,
                    Reparsed::Elements(_) => shares.elements += 1,
                    Reparsed::Full => shares.full += 1,
                }
                text = new_text;
                current = incremental;
            }
        }
    }
    shares
}

#[test]
fn random_chained_edits_reparse_like_a_full_parse() {
    let seed = env_number("MIMIC_REPARSE_SEED", 0x5eed_2026);
    let rounds = env_number("MIMIC_REPARSE_ROUNDS", 2);
    let shares = run(seed, rounds, 40);
    eprintln!(
        "{} edits: token {:.1}%, block {:.1}%, elements {:.1}%, full {:.1}%",
        shares.total(),
        shares.percent(shares.token),
        shares.percent(shares.block),
        shares.percent(shares.elements),
        shares.percent(shares.full)
    );
    assert!(shares.total() >= 5_000, "{shares:?}");
    // The test must exercise the incremental paths, not only the fallback.
    assert!(shares.percent(shares.token) >= 15.0, "{shares:?}");
    assert!(shares.percent(shares.block) >= 15.0, "{shares:?}");
    assert!(shares.elements > 0, "{shares:?}");
}

/// Lines an editor adds, deletes and pastes in a long group: actions of
/// every kind, comments, and broken ones.
const LINES: [&str; 12] = [
    "  jaw <in=0.1, value=0.5>;\n",
    "  [ blink; brow <in=0.2, value=0.4>; ]\n",
    "  head ( 0 0.1; 1 0; )\n",
    "  { lid <min=0, max=1, period=2, duration=3>; }\n",
    "  // a note\n",
    "  /* a block */ smile <in=1, value=1>;\n",
    "\n",
    "  jaw <in=0.1, value=0.5>\n",
    "  [ blink;\n",
    "  ]\n",
    "  <left=1> [ jaw <in=1>; ]\n",
    "  nod;",
];

#[test]
fn random_line_edits_in_a_long_group_reparse_like_a_full_parse() {
    let mut rng = Rng(env_number("MIMIC_REPARSE_SEED", 0x5eed_2026) | 1);
    let mut shares = Shares::default();
    for _ in 0..20 {
        let mut text = String::from("main {\n");
        for i in 0..60 {
            text.push_str(LINES[i % 7]);
        }
        text.push_str("}\n");
        let mut current = parse(&text);
        for _ in 0..60 {
            let starts: Vec<usize> = std::iter::once(0)
                .chain(text.match_indices('\n').map(|(i, _)| i + 1))
                .filter(|&i| i < text.len())
                .collect();
            let a = starts[rng.below(starts.len())];
            let b = starts[rng.below(starts.len())];
            let (a, b) = (a.min(b), a.max(b));
            let edit = match rng.below(3) {
                // Delete whole lines.
                0 => Edit::new(
                    TextRange::new(TextSize::new(a as u32), TextSize::new(b as u32)),
                    "",
                ),
                // Paste a line of the pool.
                1 => Edit::new(
                    TextRange::empty(TextSize::new(a as u32)),
                    LINES[rng.below(LINES.len())],
                ),
                // Move lines: paste some of the text elsewhere.
                _ => Edit::new(TextRange::empty(TextSize::new(b as u32)), &text[a..b]),
            };
            let new_text = edit.apply(&text).expect("edits fall on boundaries");
            let (incremental, path) = current.reparse(&edit, &new_text);
            let full = parse(&new_text);
            assert!(
                incremental == full,
                "reparse ({path:?}) differs\nedit: {edit:?}\nold text: {text:?}\n--- incremental\n{}\n--- full\n{}",
                incremental.debug_tree(),
                full.debug_tree()
            );
            if let Reparsed::Elements(_) = path {
                shares.elements += 1;
            } else {
                shares.full += 1;
            }
            text = new_text;
            current = incremental;
        }
    }
    // Most such edits keep the run's neighbours free of errors.
    assert!(shares.percent(shares.elements) >= 10.0, "{shares:?}");
}

/// Checks one edit of `text` against a full parse and returns its path.
fn path_of(text: &str, at: &str, delete: usize, insert: &str) -> Reparsed {
    let start = text.find(at).expect("anchor in text");
    let edit = Edit::new(
        TextRange::new(
            TextSize::new(start as u32),
            TextSize::new((start + delete) as u32),
        ),
        insert,
    );
    let new_text = edit.apply(text).expect("valid edit");
    let (incremental, path) = parse(text).reparse(&edit, &new_text);
    assert_eq!(incremental, parse(&new_text), "{new_text:?}");
    path
}

const PROGRAM: &str = "def blink { eyelid <in=0.1, value=1>; }\n\
                       main {\n  blink; // twice\n  jaw <in=1, value=0.5>;\n  [ brow ( 0 1; 0 0.5; ) ]\n}\n";

#[test]
fn each_path_on_typical_edits() {
    use SyntaxKind::*;
    // Inside a number, a name, a comment, whitespace.
    assert_eq!(path_of(PROGRAM, "0.5>", 3, "0.75"), Reparsed::Token);
    assert_eq!(path_of(PROGRAM, "blink;", 0, "x"), Reparsed::Token);
    assert_eq!(path_of(PROGRAM, "twice", 5, "three times"), Reparsed::Token);
    assert_eq!(path_of(PROGRAM, " jaw", 1, "    "), Reparsed::Token);
    // A new parameter, a new action, new keyframes: the smallest block.
    assert_eq!(
        path_of(PROGRAM, ">;\n  [", 0, ", out=2"),
        Reparsed::Block(PARAM_LIST)
    );
    assert_eq!(
        path_of(PROGRAM, "eyelid", 0, "nod; "),
        Reparsed::Elements(SEQUENCE)
    );
    assert_eq!(path_of(PROGRAM, "0.5; )", 3, "0.25"), Reparsed::Token);
    assert_eq!(
        path_of(PROGRAM, "; ) ]", 0, " 2;"),
        Reparsed::Block(KEYFRAMES)
    );
    // Between the actions of a group: only the actions around the edit.
    assert_eq!(
        path_of(PROGRAM, " brow", 0, " lip;"),
        Reparsed::Elements(PARALLEL)
    );
    assert_eq!(
        path_of(PROGRAM, "  jaw <in=1", 25, ""),
        Reparsed::Elements(SEQUENCE)
    );
    assert_eq!(
        path_of(PROGRAM, "  [ brow", 0, "  jaw <in=2, value=1>;\n"),
        Reparsed::Elements(SEQUENCE)
    );
    assert_eq!(
        path_of(PROGRAM, "  [ brow", 27, ""),
        Reparsed::Elements(SEQUENCE)
    );
    // An error next to the run: the enclosing block instead.
    assert_ne!(
        path_of(PROGRAM, "  [ brow", 0, "  jaw <in=2, value=1>\n"),
        Reparsed::Elements(SEQUENCE)
    );
    // A name turned into a keyword, a number into a name: not one token.
    assert_ne!(path_of(PROGRAM, "blink;", 5, "main"), Reparsed::Token);
    assert_ne!(path_of(PROGRAM, "0.5>", 3, "x"), Reparsed::Token);
    // An opened comment swallows the rest: no block stays balanced.
    assert_eq!(path_of(PROGRAM, "jaw", 0, "/*"), Reparsed::Full);
    // A line break added to whitespace may change how the grammar recovers.
    assert_ne!(path_of(PROGRAM, " // twice", 1, "\n"), Reparsed::Token);
}

#[test]
fn an_edit_that_does_not_fit_parses_from_scratch() {
    let old = parse(PROGRAM);
    // A range past the end, lengths that do not add up.
    let edit = Edit::new(TextRange::new(1000.into(), 1001.into()), "x");
    assert_eq!(
        old.reparse(&edit, "main { a; }"),
        (parse("main { a; }"), Reparsed::Full)
    );
    let edit = Edit::new(TextRange::new(0.into(), 1.into()), "x");
    assert_eq!(
        old.reparse(&edit, "main { a; }"),
        (parse("main { a; }"), Reparsed::Full)
    );
    assert_eq!(edit.apply("é"), None, "not a character boundary");
}
