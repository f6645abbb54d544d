//! Open documents: the text of each, edited in place, with its line index
//! (LSP line breaks) edited along.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mimic_ide::LineIndex;
use tower_lsp_server::ls_types::{TextDocumentContentChangeEvent, Uri};

use crate::convert::{self, Encoding};

/// What kind of file a document is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Language {
    /// A MIMIC program.
    Mimic,
    /// An expression file (`.xpr`).
    Xpr,
}

impl Language {
    /// The kind of a document from its language id and path.
    pub fn detect(language_id: &str, path: &Path) -> Language {
        let ext_xpr = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("xpr"));
        if ext_xpr || language_id.contains("xpr") {
            Language::Xpr
        } else {
            Language::Mimic
        }
    }
}

/// One open document.
#[derive(Clone, Debug)]
pub struct Document {
    /// The path the analysis knows the document by.
    pub path: PathBuf,
    /// The client's version of the text.
    pub version: i32,
    /// The text.
    pub text: String,
    /// Its line index. Shared with the analysis side until the next edit,
    /// which copies it only if the analysis still holds it.
    pub index: Arc<LineIndex>,
    /// What kind of file it is.
    pub language: Language,
    /// The edits since the analysis last took the text, as byte ranges in
    /// the text left by the edit before each; `None` when the whole text
    /// is new (just opened, or replaced by a change without a range).
    pub unsynced: Option<Vec<mimic_ide::TextEdit>>,
}

impl Document {
    /// A document of `text`.
    pub fn new(path: PathBuf, version: i32, text: String, language: Language) -> Document {
        Document {
            path,
            version,
            index: Arc::new(LineIndex::lsp(&text)),
            text,
            language,
            unsynced: None,
        }
    }

    /// What the analysis has not seen yet, from now on seen: the edits
    /// since the last call, or `None` when the whole text is new.
    pub fn take_unsynced(&mut self) -> Option<Vec<mimic_ide::TextEdit>> {
        self.unsynced.replace(Vec::new())
    }

    /// Applies the changes of one `didChange`, in order. A change without a
    /// range replaces the whole text. The text is edited in place and the
    /// line index re-reads only the lines around each change.
    pub fn apply(&mut self, changes: &[TextDocumentContentChangeEvent], enc: Encoding) {
        for change in changes {
            match change.range {
                Some(r) => {
                    let (a, b) = convert::offset_range(&self.index, r, enc);
                    self.text
                        .replace_range(a as usize..b as usize, &change.text);
                    Arc::make_mut(&mut self.index).edit((a, b), &self.text);
                    if let Some(edits) = &mut self.unsynced {
                        edits.push(mimic_ide::TextEdit {
                            range: (a, b),
                            new_text: change.text.clone(),
                        });
                    }
                }
                None => {
                    self.text.clone_from(&change.text);
                    self.index = Arc::new(LineIndex::lsp(&self.text));
                    self.unsynced = None;
                }
            }
        }
    }
}

/// Why a `didChange` was not applied.
#[derive(Debug, PartialEq, Eq)]
pub enum ChangeError {
    /// The document is not open.
    NotOpen,
    /// The version does not follow the document's (it is logged; the
    /// change is still applied, as the client's text is the truth).
    Version {
        /// The document's version.
        have: i32,
        /// The change's version.
        got: i32,
    },
}

/// The open documents, by URI.
#[derive(Default, Debug)]
pub struct Documents {
    docs: HashMap<Uri, Document>,
}

impl Documents {
    /// Opens (or reopens) a document.
    pub fn open(&mut self, uri: Uri, doc: Document) {
        self.docs.insert(uri, doc);
    }

    /// Closes a document and returns it.
    pub fn close(&mut self, uri: &Uri) -> Option<Document> {
        self.docs.remove(uri)
    }

    /// The document at `uri`.
    pub fn get(&self, uri: &Uri) -> Option<&Document> {
        self.docs.get(uri)
    }

    /// Applies a `didChange`; a version that does not increase is reported
    /// after the change is applied.
    pub fn change(
        &mut self,
        uri: &Uri,
        version: i32,
        changes: &[TextDocumentContentChangeEvent],
        enc: Encoding,
    ) -> Result<&Document, (ChangeError, Option<&Document>)> {
        let Some(doc) = self.docs.get_mut(uri) else {
            return Err((ChangeError::NotOpen, None));
        };
        let have = doc.version;
        doc.apply(changes, enc);
        doc.version = version;
        if version <= have {
            return Err((ChangeError::Version { have, got: version }, Some(doc)));
        }
        Ok(doc)
    }

    /// The document at `uri`, to change.
    pub fn get_mut(&mut self, uri: &Uri) -> Option<&mut Document> {
        self.docs.get_mut(uri)
    }

    /// All open documents.
    pub fn iter(&self) -> impl Iterator<Item = (&Uri, &Document)> {
        self.docs.iter()
    }
}

/// The path the analysis knows a URI by: the file path of a `file:` URI,
/// else the URI text itself (an untitled buffer).
pub fn uri_to_path(uri: &Uri) -> PathBuf {
    let is_file = uri.scheme().as_str().eq_ignore_ascii_case("file");
    match uri.to_file_path() {
        Some(p) if is_file => p.into_owned(),
        _ => PathBuf::from(uri.as_str()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tower_lsp_server::ls_types::{Position, Range};

    fn change(l0: u32, c0: u32, l1: u32, c1: u32, text: &str) -> TextDocumentContentChangeEvent {
        TextDocumentContentChangeEvent {
            range: Some(Range::new(Position::new(l0, c0), Position::new(l1, c1))),
            range_length: None,
            text: text.to_owned(),
        }
    }

    fn doc(text: &str) -> Document {
        Document::new(
            PathBuf::from("/t.mimic"),
            0,
            text.to_owned(),
            Language::Mimic,
        )
    }

    /// The document's text, checking that its index is the text's.
    fn text(d: &Document) -> String {
        assert_eq!(*d.index, LineIndex::lsp(&d.text));
        d.text.clone()
    }

    #[test]
    fn edits_apply_in_order() {
        let mut d = doc("main {\n  jaw;\n}\n");
        d.apply(
            &[change(1, 2, 1, 5, "eyelid"), change(1, 8, 1, 8, " <left>")],
            Encoding::Utf16,
        );
        assert_eq!(text(&d), "main {\n  eyelid <left>;\n}\n");
    }

    #[test]
    fn utf16_edit_after_emoji_and_crlf() {
        let mut d = doc("// 😀 é\r\nmain { jaw; }\r\n");
        // After "// 😀 " (UTF-16: 2 + 1 + 2 + 1 = 6 units), replace "é".
        d.apply(&[change(0, 6, 0, 7, "e")], Encoding::Utf16);
        assert_eq!(text(&d), "// 😀 e\r\nmain { jaw; }\r\n");
        d.apply(&[change(1, 7, 1, 10, "lid")], Encoding::Utf16);
        assert_eq!(text(&d), "// 😀 e\r\nmain { lid; }\r\n");
        // UTF-8 columns: "// 😀 " is 3 + 4 + 1 = 8 bytes.
        d.apply(&[change(0, 8, 0, 9, "x")], Encoding::Utf8);
        assert_eq!(text(&d), "// 😀 x\r\nmain { lid; }\r\n");
    }

    #[test]
    fn out_of_range_edits_clamp() {
        let mut d = doc("ab\ncd");
        d.apply(&[change(0, 99, 7, 3, "!")], Encoding::Utf16);
        assert_eq!(text(&d), "ab!");
        d.apply(&[change(3, 0, 3, 0, "?")], Encoding::Utf8);
        assert_eq!(text(&d), "ab!?");
    }

    #[test]
    fn full_replacement_and_versions() {
        let mut docs = Documents::default();
        let uri: Uri = "file:///t.mimic".parse().expect("uri");
        docs.open(uri.clone(), doc("x"));
        let full = TextDocumentContentChangeEvent {
            range: None,
            range_length: None,
            text: "y".into(),
        };
        assert!(
            docs.change(&uri, 1, std::slice::from_ref(&full), Encoding::Utf16)
                .is_ok()
        );
        let err = docs
            .change(&uri, 1, &[full], Encoding::Utf16)
            .map(|_| ())
            .map_err(|e| e.0);
        assert_eq!(err, Err(ChangeError::Version { have: 1, got: 1 }));
        assert_eq!(docs.get(&uri).map(text), Some("y".to_owned()));
    }

    #[test]
    fn paths() {
        let uri: Uri = "file:///tmp/a%20b/x.xpr".parse().expect("uri");
        assert_eq!(uri_to_path(&uri), PathBuf::from("/tmp/a b/x.xpr"));
        assert_eq!(Language::detect("mimic", &uri_to_path(&uri)), Language::Xpr);
        let untitled: Uri = "untitled:Untitled-1".parse().expect("uri");
        assert_eq!(uri_to_path(&untitled), PathBuf::from("untitled:Untitled-1"));
    }
}
