//! Signature help inside `< >`: the parameters the list's action kind
//! allows (the classification completion and lowering share), with the one
//! under the cursor active.
//!
//! The label names the holder and its kind, then the parameters in the
//! spec's order, a `=` after those that take a value:
//! `jaw: a fade <left=, in=, hold=, …>`. An atomic action whose kind is not
//! known yet lists both the fade's and the oscillation's parameters;
//! `right` is left out inside a sequence. The active parameter is the one
//! whose name the cursor is on or whose value it is in; on a blank, none.

use mimic_analysis::params::{ParamName, Position, VOCABULARY};
use mimic_analysis::vocabulary::ValueRule;
use mimic_syntax::SyntaxKind::*;
use mimic_syntax::ast::{self, AstNode};
use mimic_syntax::{SyntaxNode, TextSize};

use crate::db::{FileKind, SourceFile, file_kind, parse};
use crate::semantics::analysis;
use crate::util::node_range;
use crate::{Cancellable, FileId, Snapshot};

/// The parameters allowed in a parameter list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureHelp {
    /// `jaw: a fade <left=, in=, …>`.
    pub label: String,
    /// What the list is.
    pub documentation: String,
    /// The parameters, in the label's order.
    pub parameters: Vec<SignatureParameter>,
    /// The index of the parameter at the cursor, if any.
    pub active: Option<usize>,
}

/// One parameter of a [`SignatureHelp`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureParameter {
    /// Its byte range in the label (the label is ASCII up to it).
    pub label: (u32, u32),
    /// What it does and how it is written (Markdown).
    pub documentation: String,
}

impl Snapshot {
    /// The parameters allowed in the `< >` around `offset`, if any.
    pub fn signature_help(&self, file: FileId, offset: u32) -> Cancellable<Option<SignatureHelp>> {
        self.with(
            file,
            || None,
            |db, f| {
                let offset = crate::util::clamp_offset(&crate::db::text_of(db, f), offset);
                signature_help(db, f, offset)
            },
        )
    }
}

/// The signature help at `offset`.
fn signature_help(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
) -> Option<SignatureHelp> {
    if file_kind(file.path(db)) != FileKind::Program {
        return None;
    }
    let root = parse(db, file).syntax_node();
    let list = param_list_at(&root, offset)?;
    let analysis = analysis(db, file);
    let names = crate::completion::written(&list, None);
    let position = crate::completion::position(&analysis, &list, &names)?;
    let holder = list.parent()?;
    let in_sequence = holder.parent().is_some_and(|g| g.kind() == SEQUENCE);
    let allowed = |n: ParamName| match position {
        Some(p) => n.allowed_on(p),
        None => n.allowed_on(Position::Fade) || n.allowed_on(Position::Oscillation),
    };
    let what = match position {
        Some(p) => p.describe(),
        None => "an atomic action (a fade or an oscillation)",
    };
    let subject = match holder.kind() {
        MAIN => "main".to_string(),
        GROUP_ACTION => "group".to_string(),
        _ => ast::Action::cast(holder.clone())
            .and_then(|a| a.name())
            .map_or_else(|| "action".to_string(), |t| t.text().to_string()),
    };
    let mut label = format!("{subject}: {what} <");
    let mut parameters = Vec::new();
    let mut words = Vec::new();
    for spec in &VOCABULARY {
        if !allowed(spec.name) || (spec.name == ParamName::Right && in_sequence) {
            continue;
        }
        if !parameters.is_empty() {
            label.push_str(", ");
        }
        let start = label.len() as u32;
        label.push_str(spec.word);
        if spec.value == ValueRule::Required {
            label.push('=');
        }
        parameters.push(SignatureParameter {
            label: (start, label.len() as u32),
            documentation: format!("{}\n\n{}", spec.docs.summary, spec.docs.usage),
        });
        words.push(spec.name);
    }
    label.push('>');
    let active = active_param(&list, offset).and_then(|name| words.iter().position(|w| *w == name));
    Some(SignatureHelp {
        label,
        documentation: format!("the parameters of {what}"),
        parameters,
        active,
    })
}

/// The parameter list whose `<` is before `offset` and whose `>` (if
/// any) is at or after it.
fn param_list_at(root: &SyntaxNode, offset: u32) -> Option<SyntaxNode> {
    let token = mimic_syntax::token_at_offset(root, TextSize::from(offset)).left_biased()?;
    token.parent_ancestors().find(|n| {
        if n.kind() != PARAM_LIST {
            return false;
        }
        let (start, end) = node_range(n);
        let closed = n.last_token().is_some_and(|t| t.kind() == R_ANGLE);
        start < offset && (offset < end || !closed)
    })
}

/// The name of the parameter the cursor is on: its name or its value.
fn active_param(list: &SyntaxNode, offset: u32) -> Option<ParamName> {
    list.children()
        .filter(|n| n.kind() == PARAM)
        .find(|p| {
            let (start, end) = node_range(p);
            start <= offset && offset <= end
        })
        .and_then(ast::Param::cast)
        .and_then(|p| p.name())
        .and_then(|name| ParamName::from_word(name.text()))
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::Fixture;

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let help = f.snap().signature_help(f.file, f.offset()).unwrap();
        let out = match help {
            None => "none".to_string(),
            Some(h) => {
                let active = h.active.map_or("none".to_string(), |i| {
                    let (a, b) = h.parameters[i].label;
                    h.label[a as usize..b as usize].to_string()
                });
                format!("{}\nactive: {active}", h.label)
            }
        };
        expected.assert_eq(&out);
    }

    #[test]
    fn fade_with_the_value_active() {
        check(
            "main { jaw <in=1, value=0.$05>; }",
            expect![[r#"
                jaw: a fade <left, in=, hold=, out=, value=, connect, linear, sin, log, exp, add, average, overwrite>
                active: value="#]],
        );
    }

    #[test]
    fn unknown_kind_on_a_blank() {
        check(
            "main { jaw < $0 >; }",
            expect![[r#"
            jaw: an atomic action (a fade or an oscillation) <left, in=, hold=, out=, value=, connect, duration=, freq=, period=, min=, max=, linear, sin, log, exp, add, average, overwrite>
            active: none"#]],
        );
    }

    #[test]
    fn macro_use_in_a_sequence_has_no_right() {
        check(
            "def b { jaw <in=1, value=1>; }\nmain { b <le$0ft=1>; }",
            expect![[r#"
                b: a macro use <left, linear, sin, log, exp, add, average, overwrite>
                active: left"#]],
        );
    }

    #[test]
    fn outside_any_list() {
        check("main { jaw$0 <in=1, value=1>; }", expect!["none"]);
        check("main { jaw <in=1, value=1>$0; }", expect!["none"]);
    }

    #[test]
    fn unclosed_list() {
        check(
            "main { brow <min=0, max=1, per$0",
            expect![[r#"
            brow: an oscillation <left, duration=, freq=, period=, min=, max=, linear, sin, log, exp, add, average, overwrite>
            active: none"#]],
        );
    }
}
