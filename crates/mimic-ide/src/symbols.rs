//! Document symbols: the definitions and `main`, with their nested groups
//! and resolved times.

use mimic_syntax::SyntaxKind::*;
use mimic_syntax::SyntaxNode;
use mimic_syntax::ast::{self, AstNode};

use crate::db::{FileKind, SourceFile, file_kind, parse};
use crate::index::TimelineIndex;
use crate::semantics::{ProgramAnalysis, analysis};
use crate::util::{node_range, secs, token_range};
use crate::{DocumentSymbol, SymbolKind};

/// The outline of a program.
pub(crate) fn document_symbols(db: &dyn salsa::Database, file: SourceFile) -> Vec<DocumentSymbol> {
    if file_kind(file.path(db)) != FileKind::Program {
        return Vec::new();
    }
    let analysis = analysis(db, file);
    let tree = parse(db, file).tree();
    let index = crate::index::timeline_index(db, file);
    let mut out = Vec::new();
    for item in tree.items() {
        match item {
            ast::Item::MacroDef(m) => {
                let Some(name) = m.name() else { continue };
                let range = node_range(m.syntax());
                let body = analysis
                    .def_with_range(range)
                    .and_then(|def| analysis.macro_body(def));
                let detail = match (body, analysis.program()) {
                    (Some(body), Some(p)) => index
                        .entries(body)
                        .first()
                        .map(|&i| &p.timeline[i])
                        .map(|e| format!("macro · {}", secs(e.end.saturating_sub(e.start)))),
                    _ => None,
                };
                out.push(DocumentSymbol {
                    name: name.text().to_string(),
                    detail: Some(detail.unwrap_or_else(|| "macro".to_string())),
                    kind: SymbolKind::Macro,
                    full_range: range,
                    focus_range: token_range(&name),
                    children: m
                        .group()
                        .map_or_else(Vec::new, |g| groups_in(&analysis, &index, g.syntax())),
                });
            }
            ast::Item::XprDef(x) => {
                let Some(name) = x.name() else { continue };
                out.push(DocumentSymbol {
                    name: name.text().to_string(),
                    detail: x.path().map(|p| format!("expression · {p}")),
                    kind: SymbolKind::Expression,
                    full_range: node_range(x.syntax()),
                    focus_range: token_range(&name),
                    children: Vec::new(),
                });
            }
            ast::Item::Main(main) => {
                let range = node_range(main.syntax());
                let focus = main.main_kw().map_or(range, |t| token_range(&t));
                let detail = analysis
                    .program()
                    .map(|p| format!("T = {}", secs(p.duration)));
                out.push(DocumentSymbol {
                    name: "main".to_string(),
                    detail,
                    kind: SymbolKind::Main,
                    full_range: range,
                    focus_range: focus,
                    children: main
                        .group()
                        .map_or_else(Vec::new, |g| groups_in(&analysis, &index, g.syntax())),
                });
            }
        }
    }
    out
}

/// The symbols of the groups nested in `group` (not `group` itself).
fn groups_in(
    analysis: &ProgramAnalysis,
    index: &TimelineIndex,
    group: &SyntaxNode,
) -> Vec<DocumentSymbol> {
    let mut out = Vec::new();
    for action in group.children().filter(|n| n.kind() == GROUP_ACTION) {
        let Some(inner) = action
            .children()
            .find(|n| matches!(n.kind(), SEQUENCE | PARALLEL))
        else {
            continue;
        };
        out.push(group_symbol(
            analysis,
            index,
            &action,
            &inner,
            groups_in(analysis, index, &inner),
        ));
    }
    out
}

/// The symbol of a nested group.
fn group_symbol(
    analysis: &ProgramAnalysis,
    index: &TimelineIndex,
    action: &SyntaxNode,
    group: &SyntaxNode,
    children: Vec<DocumentSymbol>,
) -> DocumentSymbol {
    let sequence = group.kind() == SEQUENCE;
    let opener = group
        .children_with_tokens()
        .filter_map(|e| e.into_token())
        .find(|t| matches!(t.kind(), L_BRACE | L_BRACK));
    let full_range = node_range(action);
    let detail = analysis.program().and_then(|p| {
        let entries = index.entries(analysis.node_of(action)?);
        let first = &p.timeline[*entries.first()?];
        let mut text = crate::util::span(first.start, first.end);
        if entries.len() > 1 {
            text.push_str(&format!(" (×{})", entries.len()));
        }
        Some(text)
    });
    DocumentSymbol {
        name: if sequence { "sequence" } else { "parallel" }.to_string(),
        detail,
        kind: if sequence {
            SymbolKind::Sequence
        } else {
            SymbolKind::Parallel
        },
        full_range,
        focus_range: opener.map_or(full_range, |t| token_range(&t)),
        children,
    }
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::DocumentSymbol;
    use crate::fixture::Fixture;

    fn render(out: &mut String, symbols: &[DocumentSymbol], depth: usize) {
        for s in symbols {
            out.push_str(&format!(
                "{}{:?} {} {} {:?} {:?}\n",
                "  ".repeat(depth),
                s.kind,
                s.name,
                s.detail.as_deref().unwrap_or("-"),
                s.full_range,
                s.focus_range
            ));
            render(out, &s.children, depth + 1);
        }
    }

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let mut out = String::new();
        render(&mut out, &f.snap().document_symbols(f.file).unwrap(), 0);
        expected.assert_eq(&out);
    }

    #[test]
    fn table2() {
        check(
            include_str!("../../../examples/paper-table2.mimic"),
            expect![[r#"
            Main main T = 262 s (0, 1325) (0, 4)
              Parallel parallel 0 s → 132 s (9, 752) (9, 10)
                Sequence sequence 0 s → 132 s (68, 748) (68, 69)
                  Parallel parallel 35 s → 72 s (212, 423) (212, 213)
                  Parallel parallel 97 s → 132 s (486, 742) (486, 487)
                    Sequence sequence 107 s → 132 s (553, 734) (563, 564)
              Parallel parallel 132 s → 152 s (755, 863) (755, 756)
              Parallel parallel 152 s → 262 s (866, 1323) (866, 867)
                Sequence sequence 152 s → 262 s (925, 1218) (925, 926)
        "#]],
        );
    }

    #[test]
    fn definitions() {
        check(
            "defxpr smile \"smile.xpr\"\ndef blink [ eyelid <in=0.1, value=1>; { jaw <in=1, value=1>; } ]\nmain { blink; blink; }",
            expect![[r#"
                Expression smile expression · smile.xpr (0, 24) (7, 12)
                Macro blink macro · 1 s (25, 89) (29, 34)
                  Sequence sequence 0 s → 1 s (×2) (63, 87) (63, 64)
                Main main T = 2 s (90, 112) (90, 94)
            "#]],
        );
    }
}

impl crate::Snapshot {
    /// `workspace/symbol`: the definitions and `main` of `files` whose name
    /// holds the characters of `query` in order, ignoring case (`bk`
    /// finds `blink`; an empty query finds all), in the order of `files`
    /// and then of the text; without their nested groups.
    pub fn workspace_symbols(
        &self,
        files: &[crate::FileId],
        query: &str,
    ) -> crate::Cancellable<Vec<(crate::FileId, DocumentSymbol)>> {
        let mut out = Vec::new();
        for &file in files {
            for mut symbol in self.document_symbols(file)? {
                if fuzzy_match(query, &symbol.name) {
                    symbol.children.clear();
                    out.push((file, symbol));
                }
            }
        }
        Ok(out)
    }
}

/// Whether the characters of `query` appear in `name` in order, ignoring case.
fn fuzzy_match(query: &str, name: &str) -> bool {
    let mut name = name.chars().flat_map(char::to_lowercase);
    query
        .chars()
        .flat_map(char::to_lowercase)
        .all(|q| name.any(|c| c == q))
}

#[cfg(test)]
mod workspace_tests {
    use std::sync::Arc;

    use crate::fixture::{Fixture, path};

    #[test]
    fn across_files_by_fuzzy_name() {
        let mut f = Fixture::new(
            "def blink { jaw <in=1, value=1>; }\ndef brow_up { brow <in=1, value=1>; }\nmain { blink; brow_up; }\n",
        );
        let other = f.host.set_file_text(
            &path("other.mimic"),
            Arc::from("defxpr smile \"smile.xpr\"\ndef Blank { jaw <in=1, value=0>; }\nmain { smile; Blank; }\n"),
        );
        let snap = f.snap();
        let names = |query: &str| -> Vec<String> {
            snap.workspace_symbols(&[f.file, other], query)
                .unwrap()
                .into_iter()
                .map(|(file, s)| format!("{}:{}", f.name(file), s.name))
                .collect()
        };
        assert_eq!(names("bk"), ["main.mimic:blink", "other.mimic:Blank"]);
        assert_eq!(names("BRUP"), ["main.mimic:brow_up"]);
        assert_eq!(names("").len(), 6);
        assert!(names("zz").is_empty());
        let all = snap.workspace_symbols(&[f.file], "").unwrap();
        assert!(all.iter().all(|(_, s)| s.children.is_empty()));
    }
}
