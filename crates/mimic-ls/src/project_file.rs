//! Errors of a `mimic.toml` are published in `mimic.toml`.
//!
//! The analysis gives every program of a project with a broken
//! `mimic.toml` the error E0701 at its start, with the project file as a
//! related location, and the project file its own E0701 at the broken
//! line. An editor would show the same error at 1:1 of every program; the
//! server publishes it once, in `mimic.toml` (when the server publishes
//! that file, which it does for every project file a program reads), with
//! a related location per program that uses the file. E0701 about the
//! editor's settings (no project file involved) stays on the program.

use std::collections::HashMap;

use mimic_ide::Code;
use tower_lsp_server::ls_types::{
    Diagnostic, DiagnosticRelatedInformation, Location, NumberOrString, Position, Range, Uri,
};

/// The file name of a project file.
const PROJECT_FILE: &str = "mimic.toml";

/// Whether `uri` names a project file.
pub fn is_project_file(uri: &Uri) -> bool {
    uri.path()
        .as_str()
        .rsplit('/')
        .next()
        .is_some_and(|name| name == PROJECT_FILE)
}

/// Whether `d` is an error of a project file: `E0701`, or a file it names
/// (a profile) that cannot be read (`E0400`, `E0405`–`E0408`).
fn is_config_error(d: &Diagnostic) -> bool {
    const CODES: [Code; 6] = [
        Code::ConfigError,
        Code::XprUnreadable,
        Code::FileOutsideRoot,
        Code::NotRegularFile,
        Code::FileTooLarge,
        Code::ReadTimedOut,
    ];
    matches!(&d.code, Some(NumberOrString::String(code)) if CODES.iter().any(|c| c.as_str() == code))
}

/// The project file a program's diagnostic is about, if it is a project
/// file error with a related location in a project file.
fn project_of(d: &Diagnostic) -> Option<&Uri> {
    if !is_config_error(d) {
        return None;
    }
    d.related_information
        .iter()
        .flatten()
        .map(|r| &r.location.uri)
        .find(|u| is_project_file(u))
}

/// The last segment of a URI's path, for messages.
fn file_name(uri: &Uri) -> String {
    let path = uri.path().as_str();
    let name = path.rsplit('/').next().unwrap_or(path);
    if name.is_empty() {
        uri.as_str().to_owned()
    } else {
        name.replace("%20", " ")
    }
}

/// Moves the project file errors of the programs in `lists` (URI and
/// diagnostics about to be published) to the project files among them;
/// a program keeps an error whose project file is not in `lists` or has no
/// E0701 of its own, so no error is ever lost.
pub fn move_project_errors(lists: &mut [(Uri, Vec<Diagnostic>)]) {
    let has_own_error: HashMap<Uri, usize> = lists
        .iter()
        .enumerate()
        .filter(|(_, (uri, diags))| is_project_file(uri) && diags.iter().any(is_config_error))
        .map(|(i, (uri, _))| (uri.clone(), i))
        .collect();
    if has_own_error.is_empty() {
        return;
    }
    let mut users: Vec<(usize, Uri)> = Vec::new();
    for (uri, diags) in lists.iter_mut() {
        if is_project_file(uri) {
            continue;
        }
        let before = diags.len();
        let mut target = None;
        diags.retain(|d| match project_of(d).and_then(|p| has_own_error.get(p)) {
            Some(&i) => {
                target = Some(i);
                false
            }
            None => true,
        });
        if let Some(i) = target.filter(|_| diags.len() < before) {
            users.push((i, uri.clone()));
        }
    }
    users.sort_by(|a, b| (a.0, a.1.as_str()).cmp(&(b.0, b.1.as_str())));
    for (i, program) in users {
        let start = Range::new(Position::new(0, 0), Position::new(0, 0));
        let related = DiagnosticRelatedInformation {
            location: Location::new(program.clone(), start),
            message: format!("`{}` uses this project file", file_name(&program)),
        };
        for d in lists[i].1.iter_mut().filter(|d| is_config_error(d)) {
            d.related_information
                .get_or_insert_with(Vec::new)
                .push(related.clone());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tower_lsp_server::ls_types::DiagnosticSeverity;

    fn uri(s: &str) -> Uri {
        s.parse().expect("uri")
    }

    fn diag(line: u32, code: &str, related: Option<&Uri>) -> Diagnostic {
        Diagnostic {
            range: Range::new(Position::new(line, 0), Position::new(line, 1)),
            severity: Some(DiagnosticSeverity::ERROR),
            code: Some(NumberOrString::String(code.to_owned())),
            message: format!("{code} here"),
            related_information: related.map(|u| {
                vec![DiagnosticRelatedInformation {
                    location: Location::new(u.clone(), Range::default()),
                    message: "the project file".into(),
                }]
            }),
            ..Diagnostic::default()
        }
    }

    #[test]
    fn errors_move_to_the_project_file() {
        let toml = uri("file:///p/mimic.toml");
        let (a, b) = (uri("file:///p/a.mimic"), uri("file:///p/my%20b.mimic"));
        let mut lists = vec![
            (
                a.clone(),
                vec![diag(0, "E0701", Some(&toml)), diag(3, "E0101", None)],
            ),
            (toml.clone(), vec![diag(1, "E0701", None)]),
            (
                b.clone(),
                vec![diag(0, "E0701", Some(&toml)), diag(0, "E0701", None)],
            ),
        ];
        move_project_errors(&mut lists);
        let codes = |i: usize| -> Vec<String> {
            lists[i]
                .1
                .iter()
                .map(|d| format!("{}:{:?}", d.range.start.line, d.code))
                .collect()
        };
        assert_eq!(codes(0), ["3:Some(String(\"E0101\"))"]);
        // The settings' E0701 (no project file) stays on the program.
        assert_eq!(codes(2), ["0:Some(String(\"E0701\"))"]);
        let related = lists[1].1[0]
            .related_information
            .clone()
            .unwrap_or_default();
        let texts: Vec<_> = related
            .iter()
            .map(|r| format!("{} {}", r.location.uri.as_str(), r.message))
            .collect();
        assert_eq!(
            texts,
            [
                "file:///p/a.mimic `a.mimic` uses this project file",
                "file:///p/my%20b.mimic `my b.mimic` uses this project file",
            ]
        );
    }

    #[test]
    fn errors_stay_without_a_published_project_file() {
        let toml = uri("file:///p/mimic.toml");
        let a = uri("file:///p/a.mimic");
        let mut lists = vec![(a.clone(), vec![diag(0, "E0701", Some(&toml))])];
        move_project_errors(&mut lists);
        assert_eq!(lists[0].1.len(), 1);
        // A project file without an error of its own takes nothing either.
        let mut lists = vec![(a, vec![diag(0, "E0701", Some(&toml))]), (toml, vec![])];
        move_project_errors(&mut lists);
        assert_eq!(lists[0].1.len(), 1);
        assert!(lists[1].1.is_empty());
    }
}
