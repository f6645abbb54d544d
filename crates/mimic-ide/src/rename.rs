//! Renaming macros and expressions (the definition and every use).

use mimic_syntax::SyntaxKind::*;

use mimic_analysis::DefId;

use crate::db::{FileKind, SourceFile, file_kind, parse};
use crate::navigation::def_at;
use crate::semantics::{ProgramAnalysis, analysis};
use crate::util::{is_ident, is_keyword, token_at, token_range};
use crate::{SourceChange, TextEdit};

/// Why the name at `offset` cannot be renamed.
fn refusal(db: &dyn salsa::Database, file: SourceFile, offset: u32) -> String {
    let root = parse(db, file).syntax_node();
    match token_at(&root, offset) {
        Some(t)
            if t.kind() == IDENT
                && t.parent()
                    .is_some_and(|p| matches!(p.kind(), NAMED_ACTION | KEYFRAME_ACTION)) =>
        {
            format!(
                "`{}` is an animation parameter; only macros and expressions can be renamed",
                t.text()
            )
        }
        Some(t) if t.kind() == IDENT && t.parent().is_some_and(|p| p.kind() == PARAM) => {
            "parameter names and constants cannot be renamed here".to_string()
        }
        _ => "there is no macro or expression name here".to_string(),
    }
}

/// The range of the name that [`rename`] would change.
pub(crate) fn prepare_rename(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
) -> Result<(u32, u32), String> {
    if file_kind(file.path(db)) != FileKind::Program {
        return Err("only names in programs can be renamed".to_string());
    }
    let root = parse(db, file).syntax_node();
    let analysis = analysis(db, file);
    match def_at(&analysis, &root, offset) {
        Some(_) => token_at(&root, offset)
            .map(|t| token_range(&t))
            .ok_or_else(|| refusal(db, file, offset)),
        None => Err(refusal(db, file, offset)),
    }
}

/// Why `new_name` cannot be the name of definition `id`, if it cannot.
fn check_name(
    analysis: &ProgramAnalysis,
    root: &mimic_syntax::SyntaxNode,
    id: DefId,
    new_name: &str,
) -> Result<(), String> {
    if !is_ident(new_name) {
        return Err(format!(
            "`{new_name}` is not a valid name: use letters, digits and `_`, not starting with a digit"
        ));
    }
    if is_keyword(new_name) {
        return Err(format!("`{new_name}` is a keyword"));
    }
    if let Some((other, _)) = analysis.def(new_name)
        && other != id
    {
        return Err(format!("`{new_name}` is already defined in this program"));
    }
    let config = &analysis.config.config;
    if config.parameters.contains_key(new_name) {
        return Err(format!(
            "`{new_name}` is an animation parameter of the profile; a definition cannot take its name"
        ));
    }
    let used_as_parameter = root
        .descendants_with_tokens()
        .filter_map(|e| e.into_token())
        .any(|t| {
            t.kind() == IDENT
                && t.text() == new_name
                && t.parent()
                    .is_some_and(|p| matches!(p.kind(), NAMED_ACTION | KEYFRAME_ACTION))
        });
    if used_as_parameter {
        return Err(format!(
            "`{new_name}` is already used as an animation parameter in this program"
        ));
    }
    Ok(())
}

/// Renames the definition at `offset` to `new_name`.
pub(crate) fn rename(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
    new_name: &str,
) -> Result<SourceChange, String> {
    prepare_rename(db, file, offset)?;
    let root = parse(db, file).syntax_node();
    let analysis = analysis(db, file);
    let id = def_at(&analysis, &root, offset).ok_or_else(|| refusal(db, file, offset))?;
    let def = &analysis.definitions.list[id];
    if config_parameter(&analysis, &def.name) {
        return Err(format!(
            "`{}` is an animation parameter of the profile and cannot be renamed",
            def.name
        ));
    }
    if *def.name == *new_name {
        return Ok(SourceChange::default());
    }
    check_name(&analysis, &root, id, new_name)?;
    let mut edits: Vec<TextEdit> = std::iter::once(analysis.def_name_range(id))
        .chain(
            analysis
                .uses
                .uses
                .iter()
                .filter(|u| u.def == id)
                .map(|u| analysis.use_range(u)),
        )
        .map(|range| TextEdit {
            range,
            new_text: new_name.to_string(),
        })
        .collect();
    edits.sort_by_key(|e| e.range);
    edits.dedup();
    Ok(SourceChange {
        edits: vec![(file.id(db), edits)],
    })
}

/// Whether `name` is a parameter of the profile (a definition named so is
/// already an error; renaming it would not help the uses).
fn config_parameter(analysis: &ProgramAnalysis, name: &str) -> bool {
    analysis.config.config.parameters.contains_key(name)
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::{Fixture, apply_edits};

    fn check(spec: &str, new_name: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let snap = f.snap();
        let prepared = snap.prepare_rename(f.file, f.offset()).unwrap();
        let actual = match snap.rename(f.file, f.offset(), new_name).unwrap() {
            Ok(change) => {
                let edits = change
                    .edits
                    .first()
                    .map(|(_, e)| e.clone())
                    .unwrap_or_default();
                format!("{prepared:?}\n{}", apply_edits(&f.text, &edits))
            }
            Err(why) => format!("{prepared:?}\nrefused: {why}"),
        };
        expected.assert_eq(&actual);
    }

    const PROGRAM: &str =
        "def blink { jaw <in=1, value=1>; }\ndef twice { blink; blink; }\nmain { twice; bl$0ink; }";

    #[test]
    fn renames_definition_and_uses() {
        check(
            PROGRAM,
            "wink",
            expect![[r#"
            Ok((77, 82))
            def wink { jaw <in=1, value=1>; }
            def twice { wink; wink; }
            main { twice; wink; }"#]],
        );
    }

    #[test]
    fn refuses_bad_names() {
        check(
            PROGRAM,
            "2x",
            expect![[r#"
            Ok((77, 82))
            refused: `2x` is not a valid name: use letters, digits and `_`, not starting with a digit"#]],
        );
        check(
            PROGRAM,
            "main",
            expect![[r#"
            Ok((77, 82))
            refused: `main` is a keyword"#]],
        );
        check(
            PROGRAM,
            "twice",
            expect![[r#"
            Ok((77, 82))
            refused: `twice` is already defined in this program"#]],
        );
        check(
            PROGRAM,
            "jaw",
            expect![[r#"
            Ok((77, 82))
            refused: `jaw` is already used as an animation parameter in this program"#]],
        );
    }

    #[test]
    fn refuses_profile_parameters_and_animation_parameters() {
        check(
            "//- /mimic.toml\nprofile = \"paper\"\n//- /main.mimic\ndef blink { jaw <in=1, value=1>; }\nmain { bl$0ink; }",
            "eyelid_left",
            expect![[r#"
                Ok((42, 47))
                refused: `eyelid_left` is an animation parameter of the profile; a definition cannot take its name"#]],
        );
        check(
            "main { ja$0w <in=1, value=1>; }",
            "mouth",
            expect![[r#"
            Err("`jaw` is an animation parameter; only macros and expressions can be renamed")
            refused: `jaw` is an animation parameter; only macros and expressions can be renamed"#]],
        );
    }
}
