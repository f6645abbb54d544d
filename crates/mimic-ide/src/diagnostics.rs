//! Diagnostics of every kind of file, converted for the editor.
//!
//! A program gets its syntax and semantic diagnostics, the problems of its
//! configuration, and — when it has no errors — the warnings of producing
//! its tracks (clamping, see [`crate::track_check`]). An expression file
//! gets its own problems, a project file its configuration error.

use std::sync::Arc;

use mimic_analysis::{Code, Diagnostic};

use crate::db::{
    self, ConfigProblem, FileKind, SourceFile, expression_file, file_kind, project_toml,
};
use crate::semantics::analysis;
use crate::{FileRange, IdeDiagnostic, Severity};

/// Converts a diagnostic of `file`; related ranges in expression files
/// (named as written in the program) point to those files.
pub(crate) fn convert(db: &dyn salsa::Database, file: SourceFile, d: &Diagnostic) -> IdeDiagnostic {
    let links = file.links(db);
    IdeDiagnostic {
        range: d.range,
        severity: match d.severity {
            mimic_analysis::Severity::Error => Severity::Error,
            mimic_analysis::Severity::Warning => Severity::Warning,
        },
        code: d.code,
        message: d.message.clone(),
        help: d.help.clone(),
        related: d
            .related
            .iter()
            .map(|r| {
                let target = match &r.file {
                    Some(path) => links.xprs.get(path).map_or(file, |f| *f),
                    None => file,
                };
                (
                    FileRange {
                        file: target.id(db),
                        range: r.range,
                    },
                    r.message.clone(),
                )
            })
            .collect(),
        unnecessary: d.code == Code::UnusedDefinition,
        fixes: d.fixes.clone(),
    }
}

/// A configuration problem as a diagnostic at the start of `file`.
fn config_problem(db: &dyn salsa::Database, problem: &ConfigProblem) -> IdeDiagnostic {
    IdeDiagnostic {
        range: (0, 0),
        severity: Severity::Error,
        code: problem.code,
        message: problem.message.clone(),
        help: Some(if problem.code == Code::ConfigError {
            "fix the project file or the editor settings".to_string()
        } else {
            mimic_analysis::files::help_for(problem.code).to_string()
        }),
        related: problem
            .at
            .iter()
            .map(|(toml, range)| {
                (
                    FileRange {
                        file: toml.id(db),
                        range: *range,
                    },
                    "the project file".to_string(),
                )
            })
            .collect(),
        unnecessary: false,
        fixes: Vec::new(),
    }
}

/// The diagnostics of any file, sorted by range.
#[salsa::tracked(returns(clone))]
pub(crate) fn diagnostics(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<IdeDiagnostic>> {
    let mut out = Vec::new();
    match file_kind(file.path(db)) {
        FileKind::Program => {
            let analysis = analysis(db, file);
            out.extend(
                analysis
                    .config
                    .problems
                    .iter()
                    .map(|p| config_problem(db, p)),
            );
            out.extend(analysis.diagnostics.iter().map(|d| convert(db, file, d)));
            let tracks = crate::track_check::track_check(db, file);
            out.extend(
                tracks
                    .iter()
                    .map(|d| convert(db, file, &analysis.source_map.place_at(d))),
            );
        }
        FileKind::Expression => {
            let config = db::project_config(db, file);
            out.extend(config.problems.iter().map(|p| config_problem(db, p)));
            let xpr = expression_file(db, file);
            out.extend(xpr.diagnostics.iter().map(|d| convert(db, file, d)));
        }
        FileKind::Project => {
            if file.text(db).is_some()
                && let Err(error) = &*project_toml(db, file)
            {
                let text = db::text_of(db, file);
                let range = match error.range {
                    Some((a, b)) => (a as u32, b as u32),
                    None => (0, text.find('\n').unwrap_or(text.len()) as u32),
                };
                out.push(IdeDiagnostic {
                    range,
                    severity: Severity::Error,
                    code: error.code,
                    message: error.message.clone(),
                    help: None,
                    related: Vec::new(),
                    unnecessary: false,
                    fixes: Vec::new(),
                });
            }
        }
    }
    out.sort_by_key(|d| d.range);
    Arc::new(out)
}

#[cfg(test)]
mod tests {
    use expect_test::expect;

    use crate::fixture::{Fixture, render_diagnostics};

    #[test]
    fn expression_and_project_files() {
        let f = Fixture::new(
            "//- /mimic.toml\nprofile = \"paper\"\nrate = \"fast\"\n//- /smile.xpr\njaw 0.5\nbrow 1\njaw 2\n//- /main.mimic\ndefxpr smile \"smile.xpr\"\nmain { smile; }\n",
        );
        let xpr = f.host.file_id(&crate::fixture::path("smile.xpr")).unwrap();
        let toml = f.host.file_id(&crate::fixture::path("mimic.toml")).unwrap();
        expect![[r#"
            0..0 Error E0701 the project file `/mimic-fixture/mimic.toml` is invalid: invalid type: string "fast", expected f64
              help: fix the project file or the editor settings
              related 25..31 in mimic.toml: the project file
            13..24 Error E0404 `smile.xpr` has 1 error(s); line 3: `jaw` is set twice in this expression; keep one line
              related 15..18 in smile.xpr: `jaw` is set twice in this expression; keep one line
            ---
            0..0 Error E0701 the project file `/mimic-fixture/mimic.toml` is invalid: invalid type: string "fast", expected f64
              help: fix the project file or the editor settings
              related 25..31 in mimic.toml: the project file
            15..18 Error E0402 `jaw` is set twice in this expression; keep one line
              related 0..3 in smile.xpr: first set here
            ---
            25..31 Error E0701 invalid type: string "fast", expected f64
        "#]].assert_eq(&format!(
            "{}---\n{}---\n{}",
            render_diagnostics(&f, f.file),
            render_diagnostics(&f, xpr),
            render_diagnostics(&f, toml)
        ));
    }

    #[test]
    fn program_diagnostics_with_help_and_related() {
        let f = Fixture::new(
            "//- /mimic.toml\nprofile = \"paper\"\n//- /main.mimic\ndef a { jaw <in=1, value=0.5>; }\ndef a { jaw <in=1, value=0.5>; }\ndef b { jaw <in=1, value=0.5>; }\nmain { jwa <in=1, value=1>; a; }\n",
        );
        expect![[r#"
            37..38 Error E0102 `a` is defined twice; rename one of the definitions
              related 4..5 in main.mimic: first defined here
            70..71 Warning W0105 `b` is defined but never used (unnecessary)
              help: use it as an action, or remove the definition
            106..109 Error E0101 `jwa` is not an animation parameter of the profile `paper`, a macro or an expression
              help: did you mean `jaw`?
        "#]]
        .assert_eq(&render_diagnostics(&f, f.file));
    }
}
