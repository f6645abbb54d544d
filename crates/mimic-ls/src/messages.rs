//! The words of the server's log messages (`window/logMessage`): sentences
//! a user can act on, never Rust's debug text.

use std::fmt;

use tower_lsp_server::ls_types::Uri;

use crate::documents::ChangeError;

impl fmt::Display for ChangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChangeError::NotOpen => f.write_str(
                "the document is not open (no didOpen came for it), so the change was ignored",
            ),
            ChangeError::Version { have, got } if have == got => write!(
                f,
                "the change has version {got} again, the version the document already has; \
                 it was applied, the editor's text is kept"
            ),
            ChangeError::Version { have, got } => write!(
                f,
                "the change has version {got}, older than the document's version {have}; \
                 it was applied, the editor's text is kept"
            ),
        }
    }
}

/// The log message of a `didChange` the server could not take as it is.
pub fn change_problem(uri: &Uri, version: i32, problem: &ChangeError) -> String {
    format!(
        "mimic-ls: a change of {} (version {version}): {problem}",
        uri.as_str()
    )
}

/// The log message of a request whose query panicked.
pub fn query_panicked(what: &str, uri: &Uri, message: &str) -> String {
    format!("mimic-ls: {what} panicked on {}: {message}", uri.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn change_problems_read_as_sentences() {
        let uri: Uri = "file:///face.mimic".parse().expect("uri");
        let same = change_problem(&uri, 59, &ChangeError::Version { have: 59, got: 59 });
        assert_eq!(
            same,
            "mimic-ls: a change of file:///face.mimic (version 59): the change has version 59 \
             again, the version the document already has; it was applied, the editor's text is kept"
        );
        let older = ChangeError::Version { have: 60, got: 59 }.to_string();
        assert!(
            older.contains("older than the document's version 60"),
            "{older}"
        );
        let closed = change_problem(&uri, 3, &ChangeError::NotOpen);
        assert!(closed.ends_with(
            "the document is not open (no didOpen came for it), so the change was ignored"
        ));
        for text in [same, older, closed] {
            assert!(!text.contains('{') && !text.contains("NotOpen"), "{text}");
        }
    }
}
