//! Formatting in the editor: the edits that turn a document into the
//! layout of `mimic_fmt`.

use crate::TextEdit;
use crate::db::{SourceFile, parse, text_of};

/// The edits that turn the file into its formatted text (only within
/// `range` when given); `None` when it has syntax errors.
pub(crate) fn format_file(
    db: &dyn salsa::Database,
    file: SourceFile,
    range: Option<(u32, u32)>,
) -> Option<Vec<TextEdit>> {
    if !parse(db, file).errors().is_empty() {
        return None;
    }
    let text = text_of(db, file);
    let formatted = mimic_fmt::format_text(&text)?;
    let edits = mimic_fmt::whitespace_edits(&text, &formatted)
        .into_iter()
        .map(|e| TextEdit {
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

    use crate::fixture::{Fixture, apply_edits};

    #[test]
    fn edits_of_the_editor() {
        let f = Fixture::new("main {\njaw <in=1,value=1>;\n    $0jaw <in=2,value=1>;$0\n}\n");
        let all = f.snap().format(f.file).unwrap().unwrap();
        assert_eq!(
            apply_edits(&f.text, &all),
            mimic_fmt::format_text(&f.text).unwrap()
        );
        let part = f.snap().format_range(f.file, f.range()).unwrap().unwrap();
        expect![[r#"
            main {
            jaw <in=1,value=1>;
              jaw <in=2, value=1>;
            }
        "#]]
        .assert_eq(&apply_edits(&f.text, &part));
        let broken = Fixture::new("main { jaw <in=1 }");
        assert_eq!(broken.snap().format(broken.file).unwrap(), None);
    }
}
