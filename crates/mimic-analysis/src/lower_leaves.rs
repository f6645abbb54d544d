//! Lowering the leaves that need more than their parameters: keyframes
//! (spec 6.4) and the expression file of a `defxpr` (spec 4).

use mimic_syntax::SyntaxToken;
use mimic_syntax::ast::{self, AstNode};
use mimic_syntax::number::Decimal;

use super::Lowerer;
use crate::body::ExpressionDef;
use crate::diagnostic::{Code, Diagnostic, Related};
use crate::time::Time;
use crate::xpr::parse_expression_file;

impl Lowerer<'_> {
    /// Checks and reads keyframes (spec 6.4).
    pub(super) fn keyframes(&mut self, keys: &ast::Keyframes) -> Option<(Vec<Time>, Vec<f64>)> {
        let time_tokens = keys.times();
        let value_tokens = keys.values();
        let keys_range = self.node(keys.syntax());
        let mut ok = true;
        if time_tokens.len() != value_tokens.len() {
            self.report(Diagnostic::error(
                Code::KeyCountMismatch,
                keys_range,
                format!(
                    "{} keyframe times but {} values; give one value per time",
                    time_tokens.len(),
                    value_tokens.len()
                ),
            ));
            ok = false;
        } else if time_tokens.len() < 2 {
            self.report(
                Diagnostic::error(
                    Code::TooFewKeys,
                    keys_range,
                    "a keyframe action needs at least two keyframes",
                )
                .with_help("e.g. `( 0 1; 0 0.5; )`"),
            );
            ok = false;
        }
        let mut times = Vec::with_capacity(time_tokens.len());
        let mut previous: Option<(Decimal, &SyntaxToken)> = None;
        for token in &time_tokens {
            let Some(decimal) = Decimal::parse(token.text()) else {
                ok = false;
                continue;
            };
            if decimal.is_negative() {
                let at = self.token(token);
                self.report(Diagnostic::error(
                    Code::NegativeKeyTime,
                    at,
                    "keyframe times are relative to the action's start and must be 0 or more",
                ));
                ok = false;
            }
            if let Some((prev, prev_token)) = &previous
                && decimal.cmp_value(prev) == std::cmp::Ordering::Less
            {
                let at = self.token(token);
                let before = self.token(prev_token);
                self.report(
                    Diagnostic::error(
                        Code::DecreasingKeyTimes,
                        at,
                        format!(
                            "keyframe time {} comes after {}; times must not decrease",
                            token.text(),
                            prev_token.text()
                        ),
                    )
                    .with_related(before, "the previous time"),
                );
                ok = false;
            }
            match decimal.to_nanos() {
                Some(ns) => times.push(Time::from_nanos(ns)),
                None => {
                    let at = self.token(token);
                    self.report(Diagnostic::error(
                        Code::TimeOutOfRange,
                        at,
                        "keyframe time outside the representable range (about ±292 years)",
                    ));
                    ok = false;
                }
            }
            previous = Some((decimal, token));
        }
        let mut values = Vec::with_capacity(value_tokens.len());
        for token in &value_tokens {
            match Decimal::parse(token.text()).map(|d| d.to_f64()) {
                Some(v) if v.is_finite() => values.push(v),
                _ => {
                    let at = self.token(token);
                    self.report(Diagnostic::error(
                        Code::NotFinite,
                        at,
                        "keyframe value too large to be represented",
                    ));
                    ok = false;
                }
            }
        }
        ok.then_some((times, values))
    }

    /// Reads the expression file of a `defxpr`, reporting problems at its
    /// file name.
    pub(super) fn expression(&mut self, x: &ast::XprDef) {
        let (Some(path), Some(token)) = (x.path(), x.file()) else {
            return;
        };
        let at = self.token(&token);
        self.out.source_map.file = Some(at);
        let text = match self.cx.loader.load(&path) {
            Ok(text) => text,
            Err(why) => {
                self.report(
                    Diagnostic::error(
                        why.code,
                        at,
                        format!("cannot read `{path}`: {}", why.reason),
                    )
                    .with_help(why.help()),
                );
                self.out.body.expression = Some(ExpressionDef {
                    path,
                    levels: Vec::new(),
                });
                return;
            }
        };
        let config = self.cx.config;
        let file = parse_expression_file(&text, &|name| config.is_parameter(name));
        if let Some(first) = file.diagnostics.first() {
            let line = crate::LineIndex::new(&text).line_number(first.range.0);
            let mut d = Diagnostic::error(
                Code::XprHasErrors,
                at,
                format!(
                    "`{path}` has {} error(s); line {line}: {}",
                    file.diagnostics.len(),
                    first.message
                ),
            );
            for problem in &file.diagnostics {
                d.related.push(Related {
                    file: Some(path.clone()),
                    range: problem.range,
                    message: problem.message.clone(),
                });
            }
            self.report(d);
        }
        self.out.body.expression = Some(ExpressionDef {
            path: path.clone(),
            levels: file.levels.clone(),
        });
        self.out.expression_file = Some((path, file));
    }
}
