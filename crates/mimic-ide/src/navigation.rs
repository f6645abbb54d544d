//! Go to definition, references and highlights of macros and expressions;
//! go to the expression file of a `defxpr` and to the project file's entry
//! of a constant.

use mimic_syntax::SyntaxKind::*;
use mimic_syntax::ast;

use mimic_analysis::DefId;

use crate::db::{FileKind, SourceFile, file_kind, parse, text_of};
use crate::semantics::{ProgramAnalysis, analysis};
use crate::util::{token_at, token_range};
use crate::{FileRange, Highlight, NavigationTarget};

/// The definition named at `offset`, from its name or a use.
pub(crate) fn def_at(
    analysis: &ProgramAnalysis,
    root: &mimic_syntax::SyntaxNode,
    offset: u32,
) -> Option<DefId> {
    let token = token_at(root, offset)?;
    if token.kind() != IDENT {
        return None;
    }
    let range = token_range(&token);
    let item = analysis.items.at_offset(range.0)?;
    if let Some(def) = analysis.definitions.of_item(item)
        && analysis.source_map.name_range(item) == Some(range)
    {
        // A duplicate definition stands for the first one of its name.
        let name = &analysis.definitions.list[def].name;
        return analysis.def(name).map(|(first, _)| first).or(Some(def));
    }
    let action = analysis.node_of(&token.parent()?)?;
    analysis
        .uses
        .uses
        .iter()
        .find(|u| u.at == action)
        .map(|u| u.def)
}

/// The definition at `offset`, the `defxpr` file, or the constant's entry.
pub(crate) fn goto_definition(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
) -> Vec<NavigationTarget> {
    if file_kind(file.path(db)) != FileKind::Program {
        return Vec::new();
    }
    let root = parse(db, file).syntax_node();
    let analysis = analysis(db, file);
    if let Some(id) = def_at(&analysis, &root, offset) {
        return vec![NavigationTarget {
            file: file.id(db),
            full_range: analysis.def_range(id),
            focus_range: analysis.def_name_range(id),
        }];
    }
    let Some(token) = token_at(&root, offset) else {
        return Vec::new();
    };
    let parent = token.parent().map(|p| p.kind());
    match (token.kind(), parent) {
        (STRING, Some(XPR_DEF)) => {
            let written = ast::unescape_string(token.text());
            match file.links(db).xprs.get(&written) {
                Some(target) => vec![NavigationTarget {
                    file: target.id(db),
                    full_range: (0, 0),
                    focus_range: (0, 0),
                }],
                None => Vec::new(),
            }
        }
        (IDENT, Some(PARAM)) => constant_definition(db, &analysis, token.text()),
        _ => Vec::new(),
    }
}

/// The line `NAME = ...` under `[constants]` of the project file.
fn constant_definition(
    db: &dyn salsa::Database,
    analysis: &ProgramAnalysis,
    name: &str,
) -> Vec<NavigationTarget> {
    let Some(toml) = analysis.config.project else {
        return Vec::new();
    };
    let text = text_of(db, toml);
    let mut table = "";
    let mut offset = 0u32;
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            table = trimmed;
        } else if table == "[constants]"
            && let Some(rest) = trimmed.strip_prefix(name)
            && rest.trim_start().starts_with('=')
        {
            let start = offset + (line.len() - line.trim_start().len()) as u32;
            let end = offset + line.trim_end().len() as u32;
            return vec![NavigationTarget {
                file: toml.id(db),
                full_range: (start, end),
                focus_range: (start, start + name.len() as u32),
            }];
        }
        offset += line.len() as u32;
    }
    Vec::new()
}

/// The occurrences of definition `id`: `(range, is the definition)`.
pub(crate) fn occurrences(analysis: &ProgramAnalysis, id: DefId) -> Vec<((u32, u32), bool)> {
    let name = &analysis.definitions.list[id].name;
    let mut out: Vec<((u32, u32), bool)> = analysis
        .definitions
        .list
        .iter()
        .filter(|(_, d)| d.name == *name)
        .map(|(def, _)| (analysis.def_name_range(def), true))
        .collect();
    out.extend(
        analysis
            .uses
            .uses
            .iter()
            .filter(|u| u.def == id)
            .map(|u| (analysis.use_range(u), false)),
    );
    out.sort();
    out
}

/// Every use of the definition at `offset`.
pub(crate) fn references(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
    include_declaration: bool,
) -> Vec<FileRange> {
    let root = parse(db, file).syntax_node();
    let analysis = analysis(db, file);
    let Some(id) = def_at(&analysis, &root, offset) else {
        return Vec::new();
    };
    occurrences(&analysis, id)
        .into_iter()
        .filter(|(_, decl)| include_declaration || !decl)
        .map(|(range, _)| FileRange {
            file: file.id(db),
            range,
        })
        .collect()
}

/// The occurrences of the name at `offset` in its file.
pub(crate) fn document_highlights(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
) -> Vec<Highlight> {
    let root = parse(db, file).syntax_node();
    let analysis = analysis(db, file);
    let Some(id) = def_at(&analysis, &root, offset) else {
        return Vec::new();
    };
    occurrences(&analysis, id)
        .into_iter()
        .map(|(range, write)| Highlight { range, write })
        .collect()
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::{Fixture, mark_ranges};

    fn goto(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let targets = f.snap().goto_definition(f.file, f.offset()).unwrap();
        let out: String = targets
            .iter()
            .map(|t| {
                format!(
                    "{} {:?} {:?}\n",
                    f.name(t.file),
                    t.full_range,
                    t.focus_range
                )
            })
            .collect();
        expected.assert_eq(&out);
    }

    fn highlights(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let hs = f.snap().document_highlights(f.file, f.offset()).unwrap();
        let refs = f.snap().references(f.file, f.offset(), false).unwrap();
        let ranges: Vec<(u32, u32)> = hs.iter().map(|h| h.range).collect();
        let writes: Vec<bool> = hs.iter().map(|h| h.write).collect();
        expected.assert_eq(&format!(
            "{}\nwrites {writes:?}\nreferences {:?}",
            mark_ranges(&f.text, &ranges),
            refs.iter().map(|r| r.range).collect::<Vec<_>>()
        ));
    }

    #[test]
    fn macro_use_to_definition() {
        goto(
            "def blink { jaw <in=1, value=1>; }\nmain { bl$0ink; }",
            expect![[r#"
            main.mimic (0, 34) (4, 9)
        "#]],
        );
    }

    #[test]
    fn defxpr_file_opens_the_file() {
        goto(
            "//- /faces/smile.xpr\njaw 1\n//- /main.mimic\ndefxpr smile \"faces/sm$0ile.xpr\"\nmain { smile; }",
            expect![[r#"
            faces/smile.xpr (0, 0) (0, 0)
        "#]],
        );
    }

    #[test]
    fn constant_to_project_file() {
        goto(
            "//- /mimic.toml\nrate = 30\n[constants]\n  blink = 0.15\n//- /main.mimic\nmain { jaw <in=1, value=bli$0nk>; }",
            expect![[r#"
                mimic.toml (24, 36) (24, 29)
            "#]],
        );
    }

    #[test]
    fn highlights_and_references() {
        highlights(
            "def blink { jaw <in=1, value=1>; }\ndef twice { blink; blink; }\nmain { twice; bl$0ink; }",
            expect![[r#"
                def ⟦blink⟧ { jaw <in=1, value=1>; }
                def twice { ⟦blink⟧; ⟦blink⟧; }
                main { twice; ⟦blink⟧; }
                writes [true, false, false, false]
                references [(47, 52), (54, 59), (77, 82)]"#]],
        );
    }

    #[test]
    fn nothing_on_parameters() {
        goto("main { ja$0w <in=1, value=1>; }", expect![[""]]);
    }
}
