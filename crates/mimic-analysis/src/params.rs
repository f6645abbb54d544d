//! Action parameters `< ... >`: reading a parameter list and the checks of
//! spec section 3, from the vocabulary of [`crate::vocabulary`] (re-exported
//! here).

use mimic_syntax::SyntaxNode;
use mimic_syntax::ast::{AstNode, ParamList, ParamParts, ParamToken};
use mimic_syntax::number::Decimal;
use mimic_syntax::{SyntaxKind, TextRange};

use crate::anchor::TokenTable;
use crate::config::Config;
use crate::diagnostic::{Code, Diagnostic, Fix};
use crate::names::did_you_mean;
use crate::ratio::Ratio;
use crate::resolved::{Blend, Shape};
use crate::time::Time;

pub use crate::vocabulary::{
    Holder, ListClass, ParamClass, ParamDocs, ParamName, ParamSpec, Position, VOCABULARY,
    ValueRule, classify,
};

/// How an action is aligned.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Align {
    /// `left=d` (the default, `d = 0`).
    #[default]
    Default,
    /// `left=d`.
    Left(Time),
    /// `right=d`.
    Right(Time),
}

impl Align {
    /// The `left` shift (0 when right-aligned).
    pub fn left(self) -> Time {
        match self {
            Align::Left(d) => d,
            _ => Time::ZERO,
        }
    }
}

/// The checked parameters of one action.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    /// Alignment.
    pub align: Align,
    /// The shape named here.
    pub shape: Option<Shape>,
    /// The blending mode named here.
    pub blend: Option<Blend>,
    /// `in`.
    pub fade_in: Option<Time>,
    /// `hold`.
    pub hold: Option<Time>,
    /// `out`.
    pub fade_out: Option<Time>,
    /// `value`.
    pub value: Option<f64>,
    /// `connect`.
    pub connect: bool,
    /// `duration`.
    pub duration: Option<Time>,
    /// `freq` or `1/period`.
    pub frequency: Option<Ratio>,
    /// `min`.
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// Whether a check failed (the action is then left out of timing).
    pub invalid: bool,
}

/// A parameter list read in one pass: its parameters, and the list itself
/// for the places that fixes need (its range, its `>`, its commas), found
/// only when a fix asks.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ListParts {
    /// Every parameter's name, `=` and value.
    pub params: Vec<ParamParts>,
    /// The list, `<` to `>`.
    pub list: Option<ParamList>,
}

impl ListParts {
    /// The (valid) names written in the list.
    pub fn names(&self) -> Vec<ParamName> {
        names_in(&self.params)
    }

    /// The whole list, `<` to `>`.
    pub fn range(&self) -> Option<TextRange> {
        self.list.as_ref().map(|l| l.syntax().text_range())
    }

    /// The tokens of the list of kind `kind`.
    fn tokens(&self, kind: SyntaxKind) -> impl Iterator<Item = TextRange> + '_ {
        self.list
            .iter()
            .flat_map(|l| l.syntax().children_with_tokens())
            .filter_map(|e| e.into_token())
            .filter(move |t| t.kind() == kind)
            .map(|t| t.text_range())
    }

    /// The closing `>`, when the list has one.
    pub fn close(&self) -> Option<TextRange> {
        self.tokens(SyntaxKind::R_ANGLE).next()
    }

    /// The commas between the parameters.
    pub fn commas(&self) -> Vec<TextRange> {
        self.tokens(SyntaxKind::COMMA).collect()
    }
}

/// Reads a parameter list (empty when there is none).
pub fn read_list(list: Option<&ParamList>) -> ListParts {
    ListParts {
        params: list.map(ParamList::parts).unwrap_or_default(),
        list: list.cloned(),
    }
}

/// The names present in a parameter list (valid names only).
pub fn names_in(params: &[ParamParts]) -> Vec<ParamName> {
    params
        .iter()
        .filter_map(|p| p.name.as_ref().and_then(|n| ParamName::from_word(n.text())))
        .collect()
}

fn text_range(r: TextRange) -> (u32, u32) {
    (r.start().into(), r.end().into())
}

/// The range of a node's text. The parser attaches leading and trailing
/// trivia to the parent, so this is exactly the node's code (a test below
/// checks it on every conformance case).
pub fn node_range(node: &SyntaxNode) -> (u32, u32) {
    let r = node.text_range();
    (r.start().into(), r.end().into())
}

/// Checks of one parameter list of an item. Its diagnostics are placed by
/// anchors of the item's tokens ([`crate::anchor`]).
pub struct ParamChecker<'a> {
    /// Configuration (constants).
    pub config: &'a Config,
    /// The significant tokens of the item, to anchor ranges.
    pub tokens: &'a TokenTable,
    /// Where problems go.
    pub diagnostics: &'a mut Vec<Diagnostic>,
}

/// A numeric parameter value as written, or its constant.
struct Number {
    decimal: Decimal,
    range: TextRange,
}

impl ParamChecker<'_> {
    fn report(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// The anchors of `range`.
    fn anchored(&self, range: TextRange) -> (u32, u32) {
        self.tokens.anchor_range(text_range(range))
    }

    /// The fix that removes parameter `index` of `list`.
    fn removal(&self, list: &ListParts, index: usize) -> Option<Fix> {
        let param = list.params.get(index)?.range;
        let list_range = list.range()?;
        let removal = if list.params.len() == 1 {
            self.anchored(list_range)
        } else if let Some(next) = list.params.get(index + 1) {
            (
                self.tokens.start_anchor(param.start().into()),
                self.tokens.start_anchor(next.range.start().into()),
            )
        } else {
            let commas = list.commas();
            let comma = commas.iter().rev().find(|c| c.end() <= param.start())?;
            (
                self.tokens.start_anchor(comma.start().into()),
                self.tokens.end_anchor(param.end().into()),
            )
        };
        Some(Fix::RemoveParam {
            param: self.anchored(param),
            list: self.anchored(list_range),
            removal,
        })
    }

    /// Checks `list` standing on `position`; `in_sequence` tells whether the
    /// action stands directly in a sequence.
    pub fn check(&mut self, list: &ListParts, position: Position, in_sequence: bool) -> Params {
        let mut params = Params::default();
        let mut seen: Vec<(ParamName, TextRange)> = Vec::new();
        for (index, param) in list.params.iter().enumerate() {
            let Some(name_token) = &param.name else {
                continue;
            };
            // Anchored only when reported: most parameters have no problem.
            let range = param.range;
            let word = name_token.text();
            let Some(name) = ParamName::from_word(word) else {
                let at = self.anchored(name_token.range);
                let mut d = Diagnostic::error(
                    Code::UnknownParameter,
                    at,
                    format!("unknown parameter `{word}`"),
                );
                match did_you_mean(word, VOCABULARY.iter().map(|s| s.word)) {
                    Some(s) => {
                        d = d
                            .with_help(format!("did you mean `{s}`?"))
                            .with_fix(Fix::Suggestion {
                                range: at,
                                replacement: s.as_str().into(),
                            })
                    }
                    None => {
                        d = d.with_help(format!(
                            "{} takes {}",
                            position.describe(),
                            position.allowed_list()
                        ))
                    }
                }
                self.report(d);
                params.invalid = true;
                continue;
            };
            if !name.allowed_on(position) {
                self.report(
                    Diagnostic::error(
                        Code::NotAllowedHere,
                        self.anchored(range),
                        format!("`{word}` is not allowed on {}", position.describe()),
                    )
                    .with_help(format!(
                        "{} takes {}",
                        position.describe(),
                        position.allowed_list()
                    )),
                );
                params.invalid = true;
                continue;
            }
            if let Some(&(_, first)) = seen.iter().find(|(n, _)| n.same_slot(name)) {
                let (code, message) = match name {
                    ParamName::Shape(_) => (
                        Code::TwoShapes,
                        "two shapes on one action; keep one".to_string(),
                    ),
                    ParamName::Blend(_) => (
                        Code::TwoBlendModes,
                        "two blending modes on one action; keep one".to_string(),
                    ),
                    _ => (
                        Code::DuplicateParameter,
                        format!("`{word}` is given twice; keep one"),
                    ),
                };
                self.report(
                    Diagnostic::error(code, self.anchored(range), message)
                        .with_related(self.anchored(first), "first given here"),
                );
                params.invalid = true;
                continue;
            }
            let conflicting = seen.iter().find(|(n, _)| {
                matches!(
                    (n, name),
                    (ParamName::Left, ParamName::Right) | (ParamName::Right, ParamName::Left)
                )
            });
            if let Some(&(_, first)) = conflicting {
                self.report(
                    Diagnostic::error(
                        Code::LeftAndRight,
                        self.anchored(range),
                        "an action has at most one of `left` and `right`; remove one",
                    )
                    .with_related(self.anchored(first), "the other alignment"),
                );
                params.invalid = true;
                continue;
            }
            seen.push((name, range));
            if name == ParamName::Right && in_sequence {
                let mut d = Diagnostic::error(
                    Code::RightInSequence,
                    self.anchored(range),
                    "`right` is not allowed inside a sequence: actions in a sequence follow each other",
                )
                .with_help("remove `right`, or put the action in a parallel `[ ]`");
                if let Some(fix) = self.removal(list, index) {
                    d = d.with_fix(fix);
                }
                self.report(d);
                params.invalid = true;
                continue;
            }
            if !self.apply(param, name, word, range, &mut params) {
                params.invalid = true;
            }
        }
        params
    }

    /// Reads the value of one parameter into `params`; false on a problem.
    fn apply(
        &mut self,
        param: &ParamParts,
        name: ParamName,
        word: &str,
        range: TextRange,
        params: &mut Params,
    ) -> bool {
        let value = param.value.as_ref();
        match (name.value_rule(), value, param.eq) {
            (ValueRule::Required, None, None) => {
                self.report(
                    Diagnostic::error(
                        Code::NeedsValue,
                        self.anchored(range),
                        format!("`{word}` needs a value"),
                    )
                    .with_help(format!("write `{word}=NUMBER`")),
                );
                return false;
            }
            (ValueRule::None, _, Some(_)) => {
                self.report(
                    Diagnostic::error(
                        Code::TakesNoValue,
                        self.anchored(range),
                        format!("`{word}` takes no value"),
                    )
                    .with_help(format!("write just `{word}`")),
                );
                return false;
            }
            // `=` without a value is a syntax error already.
            (_, None, Some(_)) => return false,
            _ => {}
        }
        match name {
            ParamName::Shape(shape) => params.shape = Some(shape),
            ParamName::Blend(blend) => params.blend = Some(blend),
            ParamName::Connect => params.connect = true,
            ParamName::Left | ParamName::Right => {
                let d = match value {
                    Some(v) => match self.number(v).and_then(|n| self.time(&n, word)) {
                        Some(d) => d,
                        None => return false,
                    },
                    None => Time::ZERO,
                };
                params.align = if name == ParamName::Left {
                    Align::Left(d)
                } else {
                    Align::Right(d)
                };
            }
            ParamName::In | ParamName::Hold | ParamName::Out | ParamName::Duration => {
                let Some(n) = value.and_then(|v| self.number(v)) else {
                    return false;
                };
                if n.decimal.is_negative() {
                    self.report(Diagnostic::error(
                        Code::NegativeDuration,
                        self.anchored(n.range),
                        format!("`{word}` is a duration and must be 0 or more"),
                    ));
                    return false;
                }
                let Some(d) = self.time(&n, word) else {
                    return false;
                };
                let slot = match name {
                    ParamName::In => &mut params.fade_in,
                    ParamName::Hold => &mut params.hold,
                    ParamName::Out => &mut params.fade_out,
                    _ => &mut params.duration,
                };
                *slot = Some(d);
            }
            ParamName::Freq | ParamName::Period => {
                let Some(n) = value.and_then(|v| self.number(v)) else {
                    return false;
                };
                if n.decimal.is_negative() || n.decimal.is_zero() {
                    self.report(Diagnostic::error(
                        Code::NonPositiveFrequency,
                        self.anchored(n.range),
                        format!("`{word}` must be greater than 0"),
                    ));
                    return false;
                }
                let ratio = match n.decimal.to_ratio() {
                    Some((num, den)) => Ratio::new(num, den),
                    None => None,
                }
                .unwrap_or(Ratio::Approx(n.decimal.to_f64()));
                let ratio = if name == ParamName::Period {
                    ratio.recip()
                } else {
                    ratio
                };
                if !ratio.to_f64().is_finite() || ratio.to_f64() <= 0.0 {
                    self.report(Diagnostic::error(
                        Code::NonPositiveFrequency,
                        self.anchored(n.range),
                        format!("`{word}` is out of range"),
                    ));
                    return false;
                }
                params.frequency = Some(ratio);
            }
            ParamName::Value | ParamName::Min | ParamName::Max => {
                let Some(n) = value.and_then(|v| self.number(v)) else {
                    return false;
                };
                let v = n.decimal.to_f64();
                if !v.is_finite() {
                    self.report(Diagnostic::error(
                        Code::NotFinite,
                        self.anchored(n.range),
                        format!("`{word}` is too large to be represented"),
                    ));
                    return false;
                }
                let slot = match name {
                    ParamName::Value => &mut params.value,
                    ParamName::Min => &mut params.min,
                    _ => &mut params.max,
                };
                *slot = Some(v);
            }
        }
        true
    }

    /// The number a value stands for: a NUMBER or a known constant.
    fn number(&mut self, value: &ParamToken) -> Option<Number> {
        let range = value.range;
        let text = value.text();
        if value.kind == SyntaxKind::NUMBER {
            // The lexer only makes NUMBER tokens of the spec's form.
            return Decimal::parse(text).map(|decimal| Number { decimal, range });
        }
        match self.config.constants.get(text) {
            Some(decimal) => Some(Number {
                decimal: decimal.clone(),
                range,
            }),
            None => {
                let range = self.anchored(range);
                let mut d = Diagnostic::error(
                    Code::UnknownConstant,
                    range,
                    format!("unknown constant `{text}`"),
                );
                d = match did_you_mean(text, self.config.constants.keys().map(|k| &**k)) {
                    Some(s) => d
                        .with_help(format!("did you mean `{s}`?"))
                        .with_fix(Fix::Suggestion {
                            range,
                            replacement: s.as_str().into(),
                        }),
                    None => d.with_help(format!(
                        "define it with `--define {text}=NUMBER` or under `[constants]` in mimic.toml"
                    )),
                };
                self.report(d);
                None
            }
        }
    }

    /// A number used as a time, rounded to the nanosecond.
    fn time(&mut self, n: &Number, word: &str) -> Option<Time> {
        match n.decimal.to_nanos() {
            Some(ns) => Some(Time::from_nanos(ns)),
            None => {
                self.report(Diagnostic::error(
                    Code::TimeOutOfRange,
                    self.anchored(n.range),
                    format!("`{word}` is outside the representable time range (about ±292 years)"),
                ));
                None
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_start_and_end_at_significant_tokens() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/conformance/cases");
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "mimic") {
                let text = std::fs::read_to_string(&path).unwrap();
                let parse = mimic_syntax::parse(&text);
                for node in parse.syntax_node().descendants().skip(1) {
                    let r = node.text_range();
                    assert_eq!(
                        node_range(&node),
                        (r.start().into(), r.end().into()),
                        "{node:?} in {path:?}"
                    );
                }
            }
        }
    }
}
