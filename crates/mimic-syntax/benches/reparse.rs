//! Incremental reparse against a full parse, on generated programs of
//! 10,000 and 100,000 lines (`scripts/bench-parse reparse` runs this).
//!
//! Each case is one edit of the program: a leaf number in the middle of
//! `main`, a new action inside a definition, a new line inside one scene of
//! `main`, and a new line directly in `main`'s group (whose smallest block is
//! the whole group). `MIMIC_REPARSE_ONCE=LINES/CASE` (e.g. `10000/number`,
//! `100000/full`) runs one reparse (or one full parse) instead, for
//! `valgrind --tool=callgrind --toggle-collect='*run_once*'`.

use criterion::{BenchmarkId, Criterion, criterion_group};
use mimic_syntax::{Edit, Parse, Reparsed, SyntaxKind, TextRange, TextSize, parse};
use std::hint::black_box;

/// A valid program of about `lines` lines: one definition per 100 lines,
/// then a `main` sequence of scenes (parallels of fades, keyframes,
/// oscillation-like keyframe runs and macro uses), six lines each.
fn program(lines: usize) -> String {
    let defs = (lines / 100).max(1);
    let mut text = String::with_capacity(lines * 48);
    text.push_str("defxpr smile \"smile.xpr\";\n");
    for d in 0..defs {
        text.push_str(&format!(
            "def gesture_{d} {{\n  jaw <in=0.{}, hold=0, out=0.1, value=0.3>;\n  brow ( 0 0.5 1; 0 0.4 0; )\n}}\n",
            d % 9 + 1
        ));
    }
    text.push_str("main {\n");
    let mut scene = 0usize;
    let mut written = 2 + 4 * defs;
    while written < lines {
        scene += 1;
        written += 6;
        text.push_str(&format!(
            "  [ // scene {scene}\n    jaw <in=0.5, hold=1, out=0.5, value=0.{}>;\n    lip_corner ( 0 0.25 0.5 0.75 1; 0 0.2 0 0.2 0; )\n    {{ gesture_{}; smile <in=1, hold=2, out=1>; }}\n    eyelid_left <left={}.5, in=0.1, out=0.1, value=1>;\n  ]\n",
            scene % 9 + 1,
            scene % defs,
            scene % 7
        ));
    }
    text.push_str("}\n");
    text
}

/// One edit of `text`, `skip` bytes after the first occurrence of `anchor`
/// from `from` on (the middle of the program, or of the definitions).
fn edit_at(
    text: &str,
    (anchor, skip): (&str, usize),
    from: usize,
    delete: usize,
    insert: &str,
) -> Edit {
    let at = text[from..].find(anchor).map_or(0, |i| from + i + skip);
    Edit::new(
        TextRange::new(
            TextSize::new(at as u32),
            TextSize::new((at + delete) as u32),
        ),
        insert,
    )
}

/// The cases: a name, the edit and the path it must take.
fn cases(text: &str) -> Vec<(&'static str, Edit, Reparsed)> {
    let middle = text.len() / 2;
    let main = text.find("main {").unwrap_or(0);
    let defs_middle = main / 2;
    vec![
        (
            "number",
            edit_at(text, ("value=0.", 6), middle, 3, "0.25"),
            Reparsed::Token,
        ),
        (
            "in_def",
            edit_at(
                text,
                ("  brow", 0),
                defs_middle,
                0,
                "  nod <in=1, value=0.5>;\n",
            ),
            Reparsed::Elements(SyntaxKind::SEQUENCE),
        ),
        (
            "line_in_scene",
            edit_at(
                text,
                ("    eyelid_left", 0),
                middle,
                0,
                "    nose <in=1, value=0.2>;\n",
            ),
            Reparsed::Elements(SyntaxKind::PARALLEL),
        ),
        (
            "line_in_main",
            edit_at(
                text,
                ("  [ // scene", 0),
                middle,
                0,
                "  nose <in=1, value=0.2>;\n",
            ),
            Reparsed::Elements(SyntaxKind::SEQUENCE),
        ),
    ]
}

/// One reparse (or, for `full`, one full parse) of `new_text`.
#[inline(never)]
fn run_once(old: &Parse, edit: Option<&Edit>, new_text: &str) -> Parse {
    match edit {
        Some(edit) => old.reparse(edit, new_text).0,
        None => parse(new_text),
    }
}

fn bench(c: &mut Criterion) {
    for lines in [10_000, 100_000] {
        let text = program(lines);
        let old = parse(&text);
        assert!(old.errors().is_empty(), "{:?}", old.errors().first());
        let mut group = c.benchmark_group(format!("reparse/{lines}"));
        group.sample_size(if lines > 10_000 { 10 } else { 30 });
        for (name, edit, expected) in cases(&text) {
            let new_text = edit.apply(&text).expect("valid edit");
            let (reparsed, path) = old.reparse(&edit, &new_text);
            assert_eq!(path, expected, "{name}");
            assert_eq!(reparsed, parse(&new_text), "{name}");
            group.bench_with_input(BenchmarkId::new("reparse", name), &new_text, |b, t| {
                b.iter_with_large_drop(|| run_once(&old, Some(&edit), black_box(t)))
            });
        }
        group.bench_with_input(BenchmarkId::new("full", "parse"), &text, |b, t| {
            b.iter_with_large_drop(|| run_once(&old, None, black_box(t)))
        });
        group.finish();
    }
}

criterion_group!(benches, bench);

fn main() {
    if let Ok(once) = std::env::var("MIMIC_REPARSE_ONCE") {
        let (lines, case) = once.split_once('/').unwrap_or((&once, "full"));
        let text = program(lines.parse().unwrap_or(10_000));
        let old = parse(&text);
        let edit = cases(&text)
            .into_iter()
            .find(|(name, _, _)| *name == case)
            .map(|(_, edit, _)| edit);
        let new_text = edit
            .as_ref()
            .and_then(|e| e.apply(&text))
            .unwrap_or_else(|| text.clone());
        let result = run_once(&old, edit.as_ref(), &new_text);
        println!(
            "{once}: {} bytes, {} lines, {} errors",
            new_text.len(),
            new_text.lines().count(),
            result.errors().len()
        );
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
