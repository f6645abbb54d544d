//! The document a command acts on when it names none.
//!
//! Some clients cannot pass arguments to a workspace command (Helix's
//! `:lsp-workspace-command mimic.compile`), others pass `null`. The
//! protocol has no focus signal, so "the current document" is the program
//! last opened, changed or asked about (any request on it: hover, lenses,
//! tokens ...). [`Recent`] keeps those programs, most recent first;
//! [`document_argument`] reads the argument every `mimic.*` command that
//! takes a document accepts: nothing, `null`, a bare URI string, or an
//! object whose `uri` may be missing or `null`.

use serde_json::{Map, Value};
use tower_lsp_server::jsonrpc::{self, ErrorCode};
use tower_lsp_server::ls_types::Uri;

use crate::documents::{Documents, Language};

/// How many programs are remembered.
const KEEP: usize = 32;

/// Programs by how recently they were opened, changed or asked about.
#[derive(Debug, Default)]
pub struct Recent {
    /// Most recent first.
    uris: Vec<Uri>,
}

impl Recent {
    /// Records that `uri` was opened, changed or asked about; expression
    /// files and unknown documents are not recorded (a command acts on a
    /// program).
    pub fn touch(&mut self, docs: &Documents, uri: &Uri) {
        if docs.get(uri).is_none_or(|d| d.language != Language::Mimic) {
            return;
        }
        if self.uris.first() == Some(uri) {
            return;
        }
        self.uris.retain(|u| u != uri);
        self.uris.insert(0, uri.clone());
        self.uris.truncate(KEEP);
    }

    /// The most recent program that is still open; else the open program
    /// first by URI; `None` when no program is open.
    pub fn pick(&self, docs: &Documents) -> Option<Uri> {
        let open = |u: &&Uri| docs.get(u).is_some_and(|d| d.language == Language::Mimic);
        if let Some(uri) = self.uris.iter().find(open) {
            return Some(uri.clone());
        }
        docs.iter()
            .filter(|(_, d)| d.language == Language::Mimic)
            .map(|(u, _)| u)
            .min_by(|a, b| a.as_str().cmp(b.as_str()))
            .cloned()
    }
}

fn invalid(message: String) -> jsonrpc::Error {
    jsonrpc::Error {
        code: ErrorCode::InvalidParams,
        message: message.into(),
        data: None,
    }
}

/// The document named by a command's first argument (`None`: the command
/// named none) and the argument's other fields.
pub fn document_argument(
    command: &str,
    arguments: &[Value],
) -> Result<(Option<Uri>, Map<String, Value>), jsonrpc::Error> {
    let (text, fields) = match arguments.first() {
        None | Some(Value::Null) => (None, Map::new()),
        Some(Value::String(s)) => (Some(s.clone()), Map::new()),
        Some(Value::Object(o)) => {
            let mut fields = o.clone();
            let text = match fields.remove("uri") {
                None | Some(Value::Null) => None,
                Some(Value::String(s)) => Some(s),
                Some(other) => {
                    return Err(invalid(format!(
                        "{command}: \"uri\" must be the document's URI as a string, not {other}"
                    )));
                }
            };
            (text, fields)
        }
        Some(other) => {
            return Err(invalid(format!(
                "{command}: the argument must be the document's URI or an object \
                 {{\"uri\": ...}} (or nothing, for the program last used), not {other}"
            )));
        }
    };
    let uri = match text {
        Some(text) => Some(text.parse::<Uri>().map_err(|e| {
            invalid(format!(
                "{command}: {text:?} is not a URI ({e}); pass the document's URI, \
                 such as file:///home/me/face.mimic"
            ))
        })?),
        None => None,
    };
    Ok((uri, fields))
}

/// The error of a command that named no document while no program is open.
pub fn no_program(command: &str) -> jsonrpc::Error {
    invalid(format!(
        "{command}: no MIMIC program is open; open one, or pass its URI as the argument"
    ))
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use serde_json::json;

    use super::*;
    use crate::documents::Document;

    fn open(docs: &mut Documents, uri: &str, language: Language) -> Uri {
        let uri: Uri = uri.parse().expect("uri");
        let doc = Document::new(
            PathBuf::from(uri.path().as_str()),
            1,
            String::new(),
            language,
        );
        docs.open(uri.clone(), doc);
        uri
    }

    #[test]
    fn most_recent_open_program() {
        let mut docs = Documents::default();
        let mut recent = Recent::default();
        assert_eq!(recent.pick(&docs), None);
        let b = open(&mut docs, "file:///b.mimic", Language::Mimic);
        let a = open(&mut docs, "file:///a.mimic", Language::Mimic);
        let x = open(&mut docs, "file:///s.xpr", Language::Xpr);
        // Nothing touched yet: the first open program by URI.
        assert_eq!(recent.pick(&docs), Some(a.clone()));
        recent.touch(&docs, &b);
        recent.touch(&docs, &x);
        assert_eq!(recent.pick(&docs), Some(b.clone()));
        recent.touch(&docs, &a);
        assert_eq!(recent.pick(&docs), Some(a.clone()));
        docs.close(&a);
        assert_eq!(recent.pick(&docs), Some(b.clone()));
        docs.close(&b);
        assert_eq!(recent.pick(&docs), None);
    }

    #[test]
    fn arguments() {
        let none = document_argument("mimic.compile", &[]).expect("none");
        assert_eq!(none, (None, Map::new()));
        let null = document_argument("mimic.compile", &[Value::Null]).expect("null");
        assert_eq!(null, (None, Map::new()));
        let (uri, _) = document_argument("mimic.compile", &[json!("file:///a.mimic")]).expect("s");
        assert_eq!(
            uri.map(|u| u.as_str().to_owned()),
            Some("file:///a.mimic".into())
        );
        let (uri, fields) =
            document_argument("mimic.compile", &[json!({"format": "csv", "uri": null})])
                .expect("object");
        assert_eq!(uri, None);
        assert_eq!(fields.get("format"), Some(&json!("csv")));
        let e = document_argument("mimic.plot", &[json!(3)])
            .map(|_| ())
            .map_err(|e| e.message);
        assert!(
            e.as_ref().is_err_and(|m| m.contains("the document's URI")),
            "{e:?}"
        );
        assert!(document_argument("mimic.plot", &[json!({"uri": 3})]).is_err());
        assert!(document_argument("mimic.plot", &[json!("not a uri")]).is_err());
    }
}
