//! Action parameters `< ... >`: what each name means, where it may stand,
//! and the checks of spec section 3.

use mimic_syntax::SyntaxNode;
use mimic_syntax::ast::{ParamList, ParamParts, ParamToken};
use mimic_syntax::number::Decimal;
use mimic_syntax::{SyntaxKind, TextRange};

use crate::config::Config;
use crate::diagnostic::{Code, Diagnostic};
use crate::names::did_you_mean;
use crate::ratio::Ratio;
use crate::resolved::{Blend, Shape};
use crate::time::Time;

/// A parameter name that means something inside `< >`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum ParamName {
    /// `left[=d]`
    Left,
    /// `right[=d]`
    Right,
    /// `in=d`
    In,
    /// `hold=d`
    Hold,
    /// `out=d`
    Out,
    /// `value=v`
    Value,
    /// `connect`
    Connect,
    /// `duration=d`
    Duration,
    /// `freq=f`
    Freq,
    /// `period=p`
    Period,
    /// `min=v`
    Min,
    /// `max=v`
    Max,
    /// `linear`, `sin`, `log`, `exp`
    Shape(Shape),
    /// `add`, `average`, `overwrite`
    Blend(Blend),
}

/// Whether a parameter is written with `=`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ValueRule {
    /// `left`, `right`: with or without.
    Optional,
    /// Numeric parameters: always.
    Required,
    /// `connect`, shapes, blending modes: never.
    None,
}

/// Every parameter name, in the order of the spec's table.
pub const PARAM_NAMES: [&str; 19] = [
    "left",
    "right",
    "in",
    "hold",
    "out",
    "value",
    "connect",
    "duration",
    "freq",
    "period",
    "min",
    "max",
    "linear",
    "sin",
    "log",
    "exp",
    "add",
    "average",
    "overwrite",
];

impl ParamName {
    /// The parameter called `word`.
    pub fn from_word(word: &str) -> Option<ParamName> {
        Some(match word {
            "left" => ParamName::Left,
            "right" => ParamName::Right,
            "in" => ParamName::In,
            "hold" => ParamName::Hold,
            "out" => ParamName::Out,
            "value" => ParamName::Value,
            "connect" => ParamName::Connect,
            "duration" => ParamName::Duration,
            "freq" => ParamName::Freq,
            "period" => ParamName::Period,
            "min" => ParamName::Min,
            "max" => ParamName::Max,
            _ => {
                return Shape::from_keyword(word)
                    .map(ParamName::Shape)
                    .or_else(|| Blend::from_keyword(word).map(ParamName::Blend));
            }
        })
    }

    /// How the parameter takes a value.
    pub fn value_rule(self) -> ValueRule {
        match self {
            ParamName::Left | ParamName::Right => ValueRule::Optional,
            ParamName::Connect | ParamName::Shape(_) | ParamName::Blend(_) => ValueRule::None,
            _ => ValueRule::Required,
        }
    }

    /// Whether it makes an atomic action a fade.
    pub fn is_fade(self) -> bool {
        matches!(
            self,
            ParamName::In
                | ParamName::Hold
                | ParamName::Out
                | ParamName::Value
                | ParamName::Connect
        )
    }

    /// Whether it makes an atomic action an oscillation.
    pub fn is_oscillation(self) -> bool {
        matches!(
            self,
            ParamName::Min
                | ParamName::Max
                | ParamName::Freq
                | ParamName::Period
                | ParamName::Duration
        )
    }

    /// Whether the parameter may stand on `position`.
    pub fn allowed_on(self, position: Position) -> bool {
        let common = matches!(
            self,
            ParamName::Left | ParamName::Right | ParamName::Shape(_) | ParamName::Blend(_)
        );
        match position {
            Position::Fade => common || self.is_fade(),
            Position::Oscillation => common || self.is_oscillation(),
            Position::Expression => common || self.is_fade(),
            Position::Keyframes | Position::Group | Position::Macro => common,
            Position::Main => common && self != ParamName::Right,
        }
    }
}

/// The kind of thing a parameter list belongs to (spec 3, "Allowed where").
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Position {
    /// An atomic fade.
    Fade,
    /// An atomic oscillation.
    Oscillation,
    /// A keyframe action.
    Keyframes,
    /// A nested group.
    Group,
    /// A use of a `def` macro.
    Macro,
    /// A use of a `defxpr` expression.
    Expression,
    /// `main`.
    Main,
}

impl Position {
    /// How the position is called in messages.
    pub fn describe(self) -> &'static str {
        match self {
            Position::Fade => "a fade",
            Position::Oscillation => "an oscillation",
            Position::Keyframes => "a keyframe action",
            Position::Group => "a nested group",
            Position::Macro => "a macro use",
            Position::Expression => "an expression use",
            Position::Main => "`main`",
        }
    }

    /// What may stand there, for messages.
    pub fn allowed_list(self) -> &'static str {
        match self {
            Position::Fade => {
                "left/right, in, hold, out, value, connect, a shape and a blending mode"
            }
            Position::Oscillation => {
                "left/right, duration, freq or period, min, max, a shape and a blending mode"
            }
            Position::Expression => {
                "left/right, in, hold, out, value, connect, a shape and a blending mode"
            }
            Position::Keyframes | Position::Group | Position::Macro => {
                "only left/right, a shape and a blending mode"
            }
            Position::Main => "only left, a shape and a blending mode",
        }
    }
}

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

/// The parameters of a list, each read in one pass.
pub fn read_params(list: Option<&ParamList>) -> Vec<ParamParts> {
    list.map(ParamList::parts).unwrap_or_default()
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

/// Checks of one parameter list.
pub struct ParamChecker<'a> {
    /// Configuration (constants).
    pub config: &'a Config,
    /// Where problems go.
    pub diagnostics: &'a mut Vec<Diagnostic>,
}

/// A numeric parameter value as written, or its constant.
struct Number {
    decimal: Decimal,
    range: (u32, u32),
}

impl ParamChecker<'_> {
    fn report(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// Checks `list` standing on `position`; `in_sequence` tells whether the
    /// action stands directly in a sequence.
    pub fn check(&mut self, list: &[ParamParts], position: Position, in_sequence: bool) -> Params {
        let mut params = Params::default();
        let mut seen: Vec<(ParamName, (u32, u32))> = Vec::new();
        for param in list {
            let Some(name_token) = &param.name else {
                continue;
            };
            let range = (param.range.start().into(), param.range.end().into());
            let word = name_token.text();
            let Some(name) = ParamName::from_word(word) else {
                let mut d = Diagnostic::error(
                    Code::UnknownParameter,
                    text_range(name_token.range),
                    format!("unknown parameter `{word}`"),
                );
                match did_you_mean(word, PARAM_NAMES.iter().copied()) {
                    Some(s) => d = d.with_help(format!("did you mean `{s}`?")),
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
                        range,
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
            if let Some(&(_, first)) = seen.iter().find(|(n, _)| same_slot(*n, name)) {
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
                    Diagnostic::error(code, range, message).with_related(first, "first given here"),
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
                        range,
                        "an action has at most one of `left` and `right`; remove one",
                    )
                    .with_related(first, "the other alignment"),
                );
                params.invalid = true;
                continue;
            }
            seen.push((name, range));
            if name == ParamName::Right && in_sequence {
                self.report(
                    Diagnostic::error(
                        Code::RightInSequence,
                        range,
                        "`right` is not allowed inside a sequence: actions in a sequence follow each other",
                    )
                    .with_help("remove `right`, or put the action in a parallel `[ ]`"),
                );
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
        range: (u32, u32),
        params: &mut Params,
    ) -> bool {
        let value = param.value.as_ref();
        match (name.value_rule(), value, param.eq) {
            (ValueRule::Required, None, None) => {
                self.report(
                    Diagnostic::error(Code::NeedsValue, range, format!("`{word}` needs a value"))
                        .with_help(format!("write `{word}=NUMBER`")),
                );
                return false;
            }
            (ValueRule::None, _, Some(_)) => {
                self.report(
                    Diagnostic::error(
                        Code::TakesNoValue,
                        range,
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
                        n.range,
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
                        n.range,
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
                        n.range,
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
                        n.range,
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
        let range = text_range(value.range);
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
                let mut d = Diagnostic::error(
                    Code::UnknownConstant,
                    range,
                    format!("unknown constant `{text}`"),
                );
                d = match did_you_mean(text, self.config.constants.keys().map(|k| &**k)) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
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
                    n.range,
                    format!("`{word}` is outside the representable time range (about ±292 years)"),
                ));
                None
            }
        }
    }
}

/// Whether two names fill the same slot (a repetition).
fn same_slot(a: ParamName, b: ParamName) -> bool {
    match (a, b) {
        (ParamName::Shape(_), ParamName::Shape(_)) | (ParamName::Blend(_), ParamName::Blend(_)) => {
            true
        }
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::node_range;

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
