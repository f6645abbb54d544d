//! Inlay hints: ` ⟨0 s → 30 s⟩` at the end of every atomic action, macro
//! use and expression use (every expansion of it, up to a few).

use crate::InlayHint;
use crate::db::{SourceFile, Workspace};
use crate::semantics::analysis;

/// The hints of the actions whose text ends within `range` (found by
/// binary search: the cost is that of the hints shown).
pub(crate) fn inlay_hints(
    db: &dyn salsa::Database,
    file: SourceFile,
    range: (u32, u32),
) -> Vec<InlayHint> {
    if !Workspace::get(db).settings(db).inlay_hints {
        return Vec::new();
    }
    let analysis = analysis(db, file);
    if analysis.program().is_none() {
        return Vec::new();
    }
    let index = crate::index::timeline_index(db, file);
    index
        .leaves_ending_in(&analysis.source_map, range)
        .map(|(text, end)| InlayHint {
            offset: end,
            label: text.hint.clone(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::Settings;
    use crate::fixture::{Fixture, apply_edits};

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let hints = f.snap().inlay_hints(f.file, f.range()).unwrap();
        let edits: Vec<crate::TextEdit> = hints
            .into_iter()
            .map(|h| crate::TextEdit {
                range: (h.offset, h.offset),
                new_text: h.label,
            })
            .collect();
        expected.assert_eq(&apply_edits(&f.text, &edits));
    }

    #[test]
    fn atomic_actions_and_uses() {
        check(
            "def blink { eyelid <in=0.1, out=0.1, value=1>; }\nmain {\n  jaw <in=1, hold=2, value=0.5>;\n  [ blink; brow <min=0, max=1, period=2>; ]\n  jaw ( 0 1 2; 0 1 0; )\n  blink;\n}\n",
            expect![[r#"
                def blink { eyelid <in=0.1, out=0.1, value=1>; ⟨3 s → 3.2 s · 5.2 s → 5.4 s⟩ }
                main {
                  jaw <in=1, hold=2, value=0.5>; ⟨0 s → 3 s⟩
                  [ blink; ⟨3 s → 3.2 s⟩ brow <min=0, max=1, period=2>; ⟨3 s → 3.2 s⟩ ]
                  jaw ( 0 1 2; 0 1 0; ) ⟨3.2 s → 5.2 s⟩
                  blink; ⟨5.2 s → 5.4 s⟩
                }
            "#]],
        );
    }

    #[test]
    fn only_in_range() {
        check(
            "main {\n  $0jaw <in=1, value=0.5>;$0\n  jaw <in=1, value=0.5>;\n}\n",
            expect![[r#"
            main {
              jaw <in=1, value=0.5>; ⟨0 s → 1 s⟩
              jaw <in=1, value=0.5>;
            }
        "#]],
        );
    }

    #[test]
    fn disabled_by_settings() {
        let mut f = Fixture::new("main { jaw <in=1, value=0.5>; }");
        f.host.set_settings(Settings {
            inlay_hints: false,
            ..Settings::default()
        });
        assert!(f.snap().inlay_hints(f.file, (0, 100)).unwrap().is_empty());
    }
}
