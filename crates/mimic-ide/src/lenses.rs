//! Code lenses: one line above `main`, each definition and each nested
//! group — never above an atomic action, whose times are inlay hints.
//!
//! | lens | title | click |
//! | --- | --- | --- |
//! | `main` | `main · 262 s · ▶ preview` | `mimic.preview` of the document |
//! | `def NAME` | `def blink · 2 uses · parallel · 0 s → 0.2 s · 1.2 s → 1.4 s` | — |
//! | `defxpr NAME` | `defxpr smile · 1 use` | — |
//! | a nested group | `parallel · 35 s → 72 s (37 s)` | — |
//!
//! A group or macro expanded more than once lists at most
//! [`crate::index::SPANS`] spans, then `+N more` — the rule of the inlay
//! hints. A group written as a macro's body is described by the macro's
//! lens rather than by a lens of its own.

use std::collections::{HashMap, HashSet};

use mimic_analysis::item::ItemKind;
use mimic_analysis::{EntryKind, SourceRef};
use mimic_syntax::ast::AstNode;
use serde_json::json;

use crate::db::{SourceFile, parse};
use crate::index::TextEntries;
use crate::semantics::analysis;
use crate::util::{node_range, secs, span_with_duration, token_range};
use crate::{CodeLens, LensCommand};

/// The command of the lens on `main`: the live preview (a client may show
/// it in the editor; any other gets its URL as a message).
pub const PREVIEW_COMMAND: &str = "mimic.preview";

/// The lenses of a program, in source order of their items.
pub(crate) fn code_lenses(db: &dyn salsa::Database, file: SourceFile) -> Vec<CodeLens> {
    let analysis = analysis(db, file);
    let Some(program) = analysis.program() else {
        return Vec::new();
    };
    let errors = crate::diagnostics::diagnostics(db, file)
        .iter()
        .filter(|d| d.severity == crate::Severity::Error)
        .count();
    // With errors the length is that of a partly resolved program: the
    // lens on `main` counts the errors instead.
    let main = match errors {
        0 => secs(program.duration),
        1 => "1 error".to_string(),
        n => format!("{n} errors"),
    };
    let index = crate::index::timeline_index(db, file);
    let mut lenses = Vec::new();
    let mut bodies = HashSet::new();
    // Counted and looked up once, not once per definition.
    let mut use_counts = HashMap::new();
    for u in &analysis.uses.uses {
        *use_counts.entry(u.def).or_insert(0usize) += 1;
    }
    let mut text_of = HashMap::new();
    for text in index.texts() {
        text_of.entry(text.source).or_insert(text);
    }
    for (def, d) in analysis.definitions.list.iter() {
        let uses = use_counts.get(&def).copied().unwrap_or(0);
        let uses = match uses {
            0 => "no uses".to_string(),
            1 => "1 use".to_string(),
            n => format!("{n} uses"),
        };
        let mut title = match d.kind {
            ItemKind::Expression => format!("defxpr {} · {uses}", d.name),
            _ => format!("def {} · {uses}", d.name),
        };
        if let Some(body) = analysis.macro_body(def) {
            bodies.insert(body);
            if let Some(text) = text_of.get(&body) {
                title.push_str(&format!(" · {}", group_title(program, text)));
            }
        }
        lenses.push(CodeLens {
            range: analysis.def_range(def),
            title,
            command: None,
        });
    }
    lenses.extend(main_lens(db, file, &main));
    lenses.extend(
        index
            .texts()
            .iter()
            .filter(|t| t.kind.is_group() && !is_body(&bodies, t.source))
            .map(|text| CodeLens {
                range: analysis.source_map.node_range(text.source),
                title: group_title(program, text),
                command: None,
            }),
    );
    lenses.sort_by_key(|l| l.range.0);
    lenses
}

/// The lens on `main`: `main · LENGTH · ▶ preview`, a click opens the preview.
fn main_lens(db: &dyn salsa::Database, file: SourceFile, what: &str) -> Option<CodeLens> {
    let main = parse(db, file).tree().main()?;
    let range = main
        .main_kw()
        .map_or_else(|| node_range(main.syntax()), |t| token_range(&t));
    Some(CodeLens {
        range,
        title: format!("main · {what} · ▶ preview"),
        command: Some(LensCommand {
            name: PREVIEW_COMMAND.to_string(),
            arguments: json!([{ "uri": null }]),
        }),
    })
}

/// Whether `source` is the body group of a macro.
fn is_body(bodies: &HashSet<SourceRef>, source: SourceRef) -> bool {
    bodies.contains(&source)
}

/// `parallel · 35 s → 72 s (37 s)`, or the spans of every expansion.
fn group_title(program: &mimic_analysis::ResolvedProgram, text: &TextEntries) -> String {
    let kind = match text.kind {
        EntryKind::Sequence => "sequence",
        _ => "parallel",
    };
    match text.entries.as_slice() {
        [one] => {
            let e = &program.timeline[*one];
            format!("{kind} · {}", span_with_duration(e.start, e.end))
        }
        _ => format!("{kind} · {}", text.spans),
    }
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::Fixture;

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let lenses = f.snap().code_lenses(f.file).unwrap();
        let index = f.snap().line_index(f.file).unwrap();
        let mut out = String::new();
        for lens in lenses {
            let (line, _) = index.position(lens.range.0, crate::PositionEncoding::Utf8);
            out.push_str(&format!("line {}: {}", line + 1, lens.title));
            if let Some(command) = lens.command {
                out.push_str(&format!(" [{} {}]", command.name, command.arguments));
            }
            out.push('\n');
        }
        expected.assert_eq(&out);
    }

    /// The paper's example: `main` and its eight groups, nothing on actions.
    #[test]
    fn table2() {
        check(
            include_str!("../../../examples/paper-table2.mimic"),
            expect![[r#"
                line 1: main · 262 s · ▶ preview [mimic.preview [{"uri":null}]]
                line 2: parallel · 0 s → 132 s (132 s)
                line 4: sequence · 0 s → 132 s (132 s)
                line 8: parallel · 35 s → 72 s (37 s)
                line 16: parallel · 97 s → 132 s (35 s)
                line 18: sequence · 107 s → 132 s (25 s)
                line 27: parallel · 132 s → 152 s (20 s)
                line 32: parallel · 152 s → 262 s (110 s)
                line 34: sequence · 152 s → 262 s (110 s)
            "#]],
        );
    }

    #[test]
    fn macros_and_expressions() {
        check(
            "//- /smile.xpr\nmouth 1\ncheek 1\n//- /main.mimic\ndefxpr smile \"smile.xpr\"\ndef blink [ eyelid <in=0.1, out=0.1, value=1>; ]\ndef unused { jaw <in=1, value=1>; }\nmain {\n  blink;\n  smile <in=1>;\n  blink;\n}\n",
            expect![[r#"
                line 1: defxpr smile · 1 use
                line 2: def blink · 2 uses · parallel · 0 s → 0.2 s · 1.2 s → 1.4 s
                line 3: def unused · no uses
                line 4: main · 1.4 s · ▶ preview [mimic.preview [{"uri":null}]]
            "#]],
        );
    }

    /// Every expansion past the second is counted, as in the inlay hints.
    #[test]
    fn same_truncation_as_hints() {
        let spec = "def b { [ jaw <in=1, value=1>; ] }\nmain { b; b; b; b; }\n";
        check(
            spec,
            expect![[r#"
                line 1: def b · 4 uses · sequence · 0 s → 1 s · 1 s → 2 s · +2 more
                line 1: parallel · 0 s → 1 s · 1 s → 2 s · +2 more
                line 2: main · 4 s · ▶ preview [mimic.preview [{"uri":null}]]
            "#]],
        );
        let f = Fixture::new(spec);
        let hints = f.snap().inlay_hints(f.file, (0, 34)).unwrap();
        assert_eq!(hints.len(), 1);
        assert!(hints[0].label.ends_with("· +2 more⟩"), "{hints:?}");
    }

    /// With errors, `main` counts them; what resolved keeps its times.
    #[test]
    fn errors_counted_on_main() {
        check(
            "def broken { jaw <in=1, value=0.5, min=0>; }\nmain { [ jaw <in=1, value=1>; ] }",
            expect![[r#"
                line 1: def broken · no uses
                line 2: main · 1 error · ▶ preview [mimic.preview [{"uri":null}]]
                line 2: parallel · 0 s → 1 s (1 s)
            "#]],
        );
    }
}
