//! Code actions: quick fixes built from the fix data of each diagnostic
//! ([`Fix`]); no fix ever reads a message or a help text.
//!
//! | fix | diagnostics |
//! | --- | --- |
//! | add the missing `;` | E0010 |
//! | quote the bare file name | E0015 |
//! | apply the "did you mean `x`?" suggestion | E0101, E0201, E0107 |
//! | define the unknown name as a macro before `main` | E0101 |
//! | remove `right` inside a sequence | E0208 |
//! | add the missing `value=` / `min=` / `max=` | E0212, E0213 |
//! | remove the unused definition (and the comment after it) | W0105 |
//!
//! The first fix of each diagnostic is its preferred one (`isPreferred`):
//! the analysis lists a "did you mean" suggestion before the definition of
//! a new macro. "Define as a macro" inserts a body with one fade on a real
//! parameter — the profile's closest to the unknown name, else one the
//! program already drives — and is offered only where the use's `< >`
//! holds nothing a macro use refuses (so that it adds no error).

use mimic_analysis::names::did_you_mean;
use mimic_analysis::params::{Position, read_list};
use mimic_analysis::{Fix, ParamFill};
use mimic_syntax::SyntaxKind::*;
use mimic_syntax::SyntaxNode;
use mimic_syntax::ast::{AstNode, ParamList};

use crate::db::{SourceFile, parse, text_of};
use crate::semantics::analysis;
use crate::util::token_at;
use crate::{Assist, AssistKind, FileId, IdeDiagnostic, SourceChange, TextEdit};

/// The quick fixes of the diagnostics that touch `range`.
pub(crate) fn code_actions(
    db: &dyn salsa::Database,
    file: SourceFile,
    range: (u32, u32),
) -> Vec<Assist> {
    let diagnostics = crate::diagnostics::diagnostics(db, file);
    let text = text_of(db, file);
    let analysis = analysis(db, file);
    let main = analysis.items.main().map(|m| analysis.items[m].offset);
    let profile: Vec<&str> = analysis
        .config
        .config
        .parameters
        .keys()
        .map(|k| &**k)
        .collect();
    let used: Vec<&str> = analysis
        .program()
        .map(|p| p.parameters.keys().map(|k| &**k).collect())
        .unwrap_or_default();
    let ctx = Ctx {
        text: &text,
        main,
        root: Some(parse(db, file).syntax_node()),
        profile,
        used,
    };
    assists(&ctx, file.id(db), &diagnostics, range)
}

/// The quick fixes of `diagnostics` of `file` that touch `range`.
fn assists(
    ctx: &Ctx<'_>,
    file: FileId,
    diagnostics: &[IdeDiagnostic],
    range: (u32, u32),
) -> Vec<Assist> {
    let mut out = Vec::new();
    for d in diagnostics {
        if d.range.0 > range.1 || range.0 > d.range.1 {
            continue;
        }
        let mut first = true;
        for fix in &d.fixes {
            let Some((title, edits)) = edits(ctx, d, fix) else {
                continue;
            };
            out.push(Assist {
                title,
                kind: AssistKind::QuickFix,
                preferred: std::mem::take(&mut first),
                diagnostic_code: Some(d.code),
                change: SourceChange {
                    edits: vec![(file, edits)],
                },
            });
        }
    }
    out
}

/// What the edits need besides the fix.
struct Ctx<'a> {
    text: &'a str,
    /// Where `main` starts, if there is one.
    main: Option<u32>,
    /// The program's tree (for the uses of unknown names).
    root: Option<SyntaxNode>,
    /// The animation parameters of the profile.
    profile: Vec<&'a str>,
    /// The parameters the program drives.
    used: Vec<&'a str>,
}

/// An edit.
fn edit(range: (u32, u32), new_text: impl Into<String>) -> TextEdit {
    TextEdit {
        range,
        new_text: new_text.into(),
    }
}

/// The title and edits of one fix.
fn edits(ctx: &Ctx<'_>, d: &IdeDiagnostic, fix: &Fix) -> Option<(String, Vec<TextEdit>)> {
    Some(match fix {
        Fix::Insert { at, text } => (format!("Add `{text}`"), vec![edit((*at, *at), text)]),
        Fix::QuoteFileName { range, quoted } => (
            format!("Quote the file name: {quoted}"),
            vec![edit(*range, quoted)],
        ),
        Fix::Suggestion { range, replacement } => (
            format!("Change to `{replacement}`"),
            vec![edit(*range, &**replacement)],
        ),
        Fix::DefineMacro { name } => {
            let at = ctx.main?;
            if !macro_use_fits(ctx.root.as_ref()?, d.range.0) {
                return None;
            }
            let parameter = did_you_mean(name, ctx.profile.iter().copied())
                .or_else(|| ctx.used.first().map(|p| p.to_string()))
                .or_else(|| ctx.profile.first().map(|p| p.to_string()))?;
            (
                format!("Define `{name}` as a macro"),
                vec![edit(
                    (at, at),
                    format!("def {name} {{\n  {parameter} <in=1, value=1>;\n}}\n"),
                )],
            )
        }
        Fix::RemoveParam {
            param,
            list,
            removal,
        } => {
            let word = ctx.text.get(param.0 as usize..param.1 as usize)?;
            let word = word.split('=').next().unwrap_or(word).trim();
            let range = if removal == list {
                // The whole `<...>`, with the blanks before it.
                let before = ctx.text.get(..list.0 as usize)?;
                (before.trim_end_matches([' ', '\t']).len() as u32, list.1)
            } else {
                *removal
            };
            (format!("Remove `{word}`"), vec![edit(range, "")])
        }
        Fix::AddParams {
            list,
            close,
            has_params,
            params,
        } => add_params(ctx, *list, *close, *has_params, params)?,
        Fix::RemoveDefinition { range } => (
            "Remove the unused definition".to_string(),
            vec![edit(
                whole_lines(ctx.text, with_comment(ctx.text, *range)),
                "",
            )],
        ),
    })
}

/// Appends `params` before the list's `>`, in the list's own style.
fn add_params(
    ctx: &Ctx<'_>,
    list: (u32, u32),
    close: u32,
    has_params: bool,
    params: &[ParamFill],
) -> Option<(String, Vec<TextEdit>)> {
    let list_text = ctx.text.get(list.0 as usize..list.1 as usize)?;
    let sep = if list_text.contains(", ") || !list_text.contains(',') {
        ", "
    } else {
        ","
    };
    let written: Vec<String> = params
        .iter()
        .map(|p| match p.value {
            "" => p.name.word().to_string(),
            value => format!("{}={value}", p.name.word()),
        })
        .collect();
    let mut text = if has_params {
        sep.to_string()
    } else {
        String::new()
    };
    text.push_str(&written.join(sep));
    Some((
        format!("Add `{}`", written.join("`, `")),
        vec![edit((close, close), text)],
    ))
}

/// Whether the action whose name starts at `at` has no parameter a macro
/// use refuses (`in`, `value`, ...).
fn macro_use_fits(root: &SyntaxNode, at: u32) -> bool {
    let Some(action) = token_at(root, at)
        .and_then(|t| t.parent())
        .filter(|p| p.kind() == NAMED_ACTION)
    else {
        return false;
    };
    let list = action.children().find_map(ParamList::cast);
    read_list(list.as_ref())
        .names()
        .iter()
        .all(|n| n.allowed_on(Position::Macro))
}

/// `range` with the line comment that follows it on its last line.
fn with_comment(text: &str, (a, b): (u32, u32)) -> (u32, u32) {
    let rest = &text[b as usize..];
    let line = &rest[..rest.find('\n').unwrap_or(rest.len())];
    if line.trim_start().starts_with("//") {
        (a, b + line.trim_end().len() as u32)
    } else {
        (a, b)
    }
}

/// `range` widened to whole lines when nothing else stands on them.
fn whole_lines(text: &str, (mut a, mut b): (u32, u32)) -> (u32, u32) {
    let line_start = text[..a as usize].rfind('\n').map_or(0, |i| i + 1);
    if text[line_start..a as usize].trim().is_empty() {
        a = line_start as u32;
    }
    let rest = &text[b as usize..];
    let line_end = rest.find('\n').map_or(rest.len(), |i| i + 1);
    if rest[..line_end].trim().is_empty() {
        b += line_end as u32;
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::{Fixture, apply_edits};

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let range = if f.offsets.is_empty() {
            (0, f.text.len() as u32)
        } else {
            f.range()
        };
        let assists = f.snap().code_actions(f.file, range).unwrap();
        let mut out = String::new();
        for a in assists {
            let edits = a
                .change
                .edits
                .first()
                .map(|(_, e)| e.clone())
                .unwrap_or_default();
            out.push_str(&format!(
                "{} [{}]{}\n{}\n",
                a.title,
                a.diagnostic_code.map_or("", crate::Code::as_str),
                if a.preferred { " preferred" } else { "" },
                apply_edits(&f.text, &edits).replace(" \n", "·\n")
            ));
        }
        expected.assert_eq(&out);
    }

    #[test]
    fn quote_bare_file_name() {
        check(
            "defxpr smile smile.xpr\nmain { smile; }",
            expect![[r#"
                Quote the file name: "smile.xpr" [E0015] preferred
                defxpr smile "smile.xpr"
                main { smile; }
            "#]],
        );
    }

    #[test]
    fn did_you_mean_and_define_macro() {
        check(
            "//- /mimic.toml\nprofile = \"paper\"\n[constants]\nblink = 0.1\n//- /main.mimic\nmain {\n  jwa <in=1, value=1>;\n  jaw <in=1, valeu=1>;\n  jaw <in=1, value=blnk>;\n}",
            expect![[r#"
                Change to `jaw` [E0101] preferred
                main {
                  jaw <in=1, value=1>;
                  jaw <in=1, valeu=1>;
                  jaw <in=1, value=blnk>;
                }
                Change to `value` [E0201] preferred
                main {
                  jwa <in=1, value=1>;
                  jaw <in=1, value=1>;
                  jaw <in=1, value=blnk>;
                }
                Change to `blink` [E0107] preferred
                main {
                  jwa <in=1, value=1>;
                  jaw <in=1, valeu=1>;
                  jaw <in=1, value=blink>;
                }
            "#]],
        );
    }

    /// The suggestion is preferred; the macro gets a body that is an
    /// action on the closest parameter of the profile.
    #[test]
    fn define_macro_with_a_body() {
        check(
            "//- /mimic.toml\nprofile = \"paper\"\n//- /main.mimic\nmain {\n  jwa <left=1>;\n  [ eyelid_rigth; ]\n}",
            expect![[r#"
                Change to `jaw` [E0101] preferred
                main {
                  jaw <left=1>;
                  [ eyelid_rigth; ]
                }
                Define `jwa` as a macro [E0101]
                def jwa {
                  jaw <in=1, value=1>;
                }
                main {
                  jwa <left=1>;
                  [ eyelid_rigth; ]
                }
                Change to `eyelid_right` [E0101] preferred
                main {
                  jwa <left=1>;
                  [ eyelid_right; ]
                }
                Define `eyelid_rigth` as a macro [E0101]
                def eyelid_rigth {
                  eyelid_right <in=1, value=1>;
                }
                main {
                  jwa <left=1>;
                  [ eyelid_rigth; ]
                }
            "#]],
        );
    }

    #[test]
    fn remove_unused_definition_with_its_comment() {
        check(
            "def a { jaw <in=1, value=1>; } // trailing\nmain { jaw <in=1, value=1>; }\n",
            expect![[r#"
                Remove the unused definition [W0105] preferred
                main { jaw <in=1, value=1>; }

            "#]],
        );
    }

    #[test]
    fn remove_right_in_sequence() {
        check(
            "main { jaw <in=1, right, value=1>; <right> [ jaw <in=1, value=1>; ] }",
            expect![[r#"
                Remove `right` [E0208] preferred
                main { jaw <in=1, value=1>; <right> [ jaw <in=1, value=1>; ] }
                Remove `right` [E0208] preferred
                main { jaw <in=1, right, value=1>; [ jaw <in=1, value=1>; ] }
            "#]],
        );
    }

    #[test]
    fn add_missing_params() {
        check(
            "main [ jaw <in=1,hold=2>; jaw <max=1, period=2>; ]",
            expect![[r#"
                Add `value=1` [E0212] preferred
                main [ jaw <in=1,hold=2,value=1>; jaw <max=1, period=2>; ]
                Add `min=0` [E0213] preferred
                main [ jaw <in=1,hold=2>; jaw <max=1, period=2, min=0>; ]
            "#]],
        );
    }

    #[test]
    fn remove_unused_definition() {
        check(
            "def unused {\n  jaw <in=1, value=1>;\n}\ndef used { jaw <in=1, value=1>; }\nmain { used; }\n",
            expect![[r#"
                Remove the unused definition [W0105] preferred
                def used { jaw <in=1, value=1>; }
                main { used; }

            "#]],
        );
    }

    /// Rewording a message or a help text never loses a fix: every
    /// diagnostic's message and help replaced by "x", the fixes are the
    /// same.
    #[test]
    fn fixes_never_read_messages() {
        let program = "defxpr smile smile.xpr\ndef unused { jaw <in=1, value=1>; }\n\
                       main [ jwa <in=1, value=1>; jaw <in=1, valeu=1>; jaw <in=1,hold=2>; \
                       jaw <max=1, period=2>; { jaw <in=1, right, value=1>; } jaw <in=1, value=1> ]";
        let f = Fixture::new(program);
        let snap = f.snap();
        let whole = (0, f.text.len() as u32);
        let before = snap.code_actions(f.file, whole).unwrap();
        assert!(before.len() >= 8, "{before:#?}");
        let diagnostics = snap.diagnostics(f.file).unwrap();
        let root = mimic_syntax::parse(&f.text).syntax_node();
        let ctx = super::Ctx {
            text: &f.text,
            main: f.text.find("main").map(|m| m as u32),
            root: Some(root),
            profile: vec!["jaw"],
            used: Vec::new(),
        };
        let reworded: Vec<crate::IdeDiagnostic> = diagnostics
            .into_iter()
            .map(|mut d| {
                d.message = "x".to_string();
                d.help = d.help.map(|_| "x".to_string());
                for (_, message) in &mut d.related {
                    *message = "x".to_string();
                }
                d
            })
            .collect();
        let after = super::assists(&ctx, f.file, &reworded, whole);
        assert_eq!(before, after);
    }

    #[test]
    fn missing_semicolon() {
        check(
            "main { jaw <in=1, value=1> }",
            expect![[r#"
                Add `;` [E0010] preferred
                main { jaw <in=1, value=1>; }
            "#]],
        );
    }
}
