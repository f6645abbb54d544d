//! Document links on the file names of `defxpr` (to the `.xpr` file, as
//! the program resolves it) and the documentation address of a
//! diagnostic code.

use std::path::PathBuf;

use mimic_syntax::SyntaxKind::*;
use mimic_syntax::ast;

use crate::db::{FileKind, SourceFile, file_kind, parse};
use crate::util::token_range;
use crate::{Cancellable, Code, FileId, Snapshot};

/// A link from a range of text to a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DocumentLink {
    /// The file name, without its quotes.
    pub range: (u32, u32),
    /// The file it names, as the program reads it.
    pub target: PathBuf,
}

impl Snapshot {
    /// The links of a program: every `defxpr` file name.
    pub fn document_links(&self, file: FileId) -> Cancellable<Vec<DocumentLink>> {
        self.with(file, Vec::new, document_links)
    }
}

/// The `defxpr` file names of a program, linked to their files.
fn document_links(db: &dyn salsa::Database, file: SourceFile) -> Vec<DocumentLink> {
    if file_kind(file.path(db)) != FileKind::Program {
        return Vec::new();
    }
    let links = file.links(db);
    let root = parse(db, file).syntax_node();
    root.descendants_with_tokens()
        .filter_map(|e| e.into_token())
        .filter(|t| t.kind() == STRING && t.parent().is_some_and(|p| p.kind() == XPR_DEF))
        .filter_map(|t| {
            let written = ast::unescape_string(t.text());
            let target = links.xprs.get(&written)?;
            let (start, end) = token_range(&t);
            let closed = t.text().len() >= 2 && t.text().ends_with('"');
            Some(DocumentLink {
                range: (start + 1, if closed { end - 1 } else { end }),
                target: target.path(db).clone(),
            })
        })
        .collect()
}

/// The address of the documentation of `code` under `base` (the setting
/// `docsUrl`): `{code}` in `base` is replaced by the code (`E0101`);
/// without it the code is appended. `None` for an empty base.
pub fn code_url(base: &str, code: Code) -> Option<String> {
    let base = base.trim();
    if base.is_empty() {
        return None;
    }
    Some(if base.contains("{code}") {
        base.replace("{code}", code.as_str())
    } else {
        format!("{base}{}", code.as_str())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture::{Fixture, path};

    #[test]
    fn links_to_expression_files() {
        let f = Fixture::new(
            "//- /smile.xpr\njaw 1\n//- /main.mimic\ndefxpr smile \"smile.xpr\"\ndefxpr gone \"faces/gone.xpr\"\nmain { smile; gone; }\n",
        );
        let links = f.snap().document_links(f.file).unwrap();
        let shown: Vec<(&str, PathBuf)> = links
            .iter()
            .map(|l| {
                (
                    &f.text[l.range.0 as usize..l.range.1 as usize],
                    l.target.clone(),
                )
            })
            .collect();
        assert_eq!(
            shown,
            [
                ("smile.xpr", path("smile.xpr")),
                ("faces/gone.xpr", path("faces/gone.xpr")),
            ]
        );
    }

    #[test]
    fn code_urls() {
        assert_eq!(
            code_url("https://example.org/codes/", Code::UnknownName).as_deref(),
            Some("https://example.org/codes/E0101")
        );
        assert_eq!(
            code_url("https://example.org/d.html#{code}", Code::UnknownName).as_deref(),
            Some("https://example.org/d.html#E0101")
        );
        assert_eq!(code_url("  ", Code::UnknownName), None);
    }
}
