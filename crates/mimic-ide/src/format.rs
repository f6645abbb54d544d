//! Formatting in the editor: the edits that turn a document into the
//! layout of `mimic_fmt`, with the options of the project's `[format]`
//! table over the editor's over the defaults. An expression file (`.xpr`)
//! gets the layout of `mimic_fmt::format_expression`, which has no options.

use mimic_fmt::FormatSettings;

use crate::TextEdit;
use crate::db::{FileKind, SourceFile, file_kind, parse, project_config, text_of};

/// The edits that turn the file into its formatted text (only within
/// `range` when given); `None` when it has syntax errors (for an
/// expression file: a line that is not `NAME NUMBER`). `editor` holds the
/// editor's options; the project file's `[format]` wins over them (an
/// invalid project file gives none, and is reported as a diagnostic).
pub(crate) fn format_file(
    db: &dyn salsa::Database,
    file: SourceFile,
    range: Option<(u32, u32)>,
    editor: &FormatSettings,
) -> Option<Vec<TextEdit>> {
    let text = text_of(db, file);
    let edits = match file_kind(file.path(db)) {
        FileKind::Expression => {
            let formatted = mimic_fmt::format_expression(&text)?;
            mimic_fmt::expression_edits(&text, &formatted)
        }
        FileKind::Program | FileKind::Project => {
            if !parse(db, file).errors().is_empty() {
                return None;
            }
            let options = project_config(db, file).config.format.or(*editor).resolve();
            let formatted = mimic_fmt::format_with(&text, &options)?;
            mimic_fmt::whitespace_edits(&text, &formatted)
        }
    };
    let edits = edits.into_iter().map(|e| TextEdit {
        range: e.range,
        new_text: e.new_text,
    });
    Some(match range {
        Some((a, b)) => edits.filter(|e| e.range.0 <= b && a <= e.range.1).collect(),
        None => edits.collect(),
    })
}

#[cfg(test)]
mod tests {
    use expect_test::expect;
    use mimic_fmt::FormatSettings;

    use crate::fixture::{Fixture, apply_edits};

    #[test]
    fn edits_of_the_editor() {
        let f = Fixture::new("main {\njaw <in=1,value=1>;\n    $0jaw <in=2,value=1>;$0\n}\n");
        let none = FormatSettings::default();
        let all = f.snap().format(f.file, &none).unwrap().unwrap();
        assert_eq!(
            apply_edits(&f.text, &all),
            mimic_fmt::format_text(&f.text).unwrap()
        );
        let part = f
            .snap()
            .format_range(f.file, f.range(), &none)
            .unwrap()
            .unwrap();
        expect![[r#"
            main {
            jaw <in=1,value=1>;
              jaw <in=2, value=1>;
            }
        "#]]
        .assert_eq(&apply_edits(&f.text, &part));
        let broken = Fixture::new("main { jaw <in=1 }");
        assert_eq!(broken.snap().format(broken.file, &none).unwrap(), None);
    }

    #[test]
    fn expression_files_get_their_own_layout_whatever_the_options() {
        let f = Fixture::new(
            "//- /smile.xpr\n# smile\nzyg_l 0.8\n  zygomatic_r\t0.80 // right\n\n\n$0jaw 0.1$0\n",
        );
        let editor = FormatSettings::from_editor(8, false);
        let all = f.snap().format(f.file, &editor).unwrap().unwrap();
        let expected = "# smile\nzyg_l       0.8\nzygomatic_r 0.80 // right\n\njaw 0.1\n";
        assert_eq!(apply_edits(&f.text, &all), expected);
        assert_eq!(
            Some(expected.to_string()),
            mimic_fmt::format_expression(&f.text)
        );
        // Only the edits that touch the range: the blank lines before `jaw`.
        let part = f
            .snap()
            .format_range(f.file, f.range(), &editor)
            .unwrap()
            .unwrap();
        assert_eq!(
            apply_edits(&f.text, &part),
            "# smile\nzyg_l 0.8\n  zygomatic_r\t0.80 // right\n\njaw 0.1\n"
        );
        // A line that is not `NAME NUMBER`: no formatting.
        let bad = Fixture::new("//- /bad.xpr\njaw\n");
        assert_eq!(bad.snap().format(bad.file, &editor).unwrap(), None);
    }

    fn formatted(spec: &str, editor: FormatSettings) -> String {
        let f = Fixture::new(spec);
        let edits = f.snap().format(f.file, &editor).unwrap().unwrap();
        apply_edits(&f.text, &edits)
    }

    const PROGRAM: &str = "//- /main.mimic\nmain { [ jaw <in=1, value=1>; ] }\n";

    #[test]
    fn the_editor_options_apply_without_a_format_table() {
        expect![[r#"
            main {
                [
                    jaw <in=1, value=1>;
                ]
            }
        "#]]
        .assert_eq(&formatted(PROGRAM, FormatSettings::from_editor(4, true)));
        let tabs = formatted(PROGRAM, FormatSettings::from_editor(4, false));
        assert_eq!(tabs, "main {\n\t[\n\t\tjaw <in=1, value=1>;\n\t]\n}\n");
        // An editor's tab size out of range leaves the default.
        expect![[r#"
            main {
              [
                jaw <in=1, value=1>;
              ]
            }
        "#]]
        .assert_eq(&formatted(PROGRAM, FormatSettings::from_editor(0, true)));
    }

    #[test]
    fn the_format_table_wins_over_the_editor_option_by_option() {
        let project = "//- /mimic.toml\n[format]\nindent_width = 3\n";
        // The table's width; the editor's spaces.
        expect![[r#"
            main {
               [
                  jaw <in=1, value=1>;
               ]
            }
        "#]]
        .assert_eq(&formatted(
            &format!("{project}{PROGRAM}"),
            FormatSettings::from_editor(8, true),
        ));
        let spaces = "//- /mimic.toml\n[format]\nuse_tabs = false\n";
        expect![[r#"
            main {
                    [
                            jaw <in=1, value=1>;
                    ]
            }
        "#]]
        .assert_eq(&formatted(
            &format!("{spaces}{PROGRAM}"),
            FormatSettings::from_editor(8, false),
        ));
        // An invalid project file (reported as a diagnostic) gives no options.
        let broken = "//- /mimic.toml\n[format]\nindent_width = 0\n";
        expect![[r#"
            main {
                [
                    jaw <in=1, value=1>;
                ]
            }
        "#]]
        .assert_eq(&formatted(
            &format!("{broken}{PROGRAM}"),
            FormatSettings::from_editor(4, true),
        ));
    }
}
