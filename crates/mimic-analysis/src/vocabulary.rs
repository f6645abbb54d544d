//! The parameter vocabulary of spec section 3 as one table,
//! [`VOCABULARY`]: each name's word, value rule, class, exclusions and
//! documentation. The checks ([`crate::params`]), the messages' "takes ..."
//! lists, the editor's hover and its completion are all derived from it,
//! as is the one classification of parameter lists ([`classify`]) that
//! lowering and completion share.

use crate::resolved::{Blend, Shape};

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

/// What a parameter is about, which decides where it may stand.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ParamClass {
    /// `left`, `right`: on anything but `right` on `main`.
    Alignment,
    /// Makes an atomic action a fade; also on expression uses.
    Fade,
    /// Makes an atomic action an oscillation.
    Oscillation,
    /// A shape: anywhere, inherited.
    Shape,
    /// A blending mode: anywhere, inherited.
    Blend,
}

/// One word of the parameter vocabulary (spec 3).
#[derive(Debug)]
pub struct ParamSpec {
    /// The parameter.
    pub name: ParamName,
    /// How it is written.
    pub word: &'static str,
    /// Whether it takes `=value`.
    pub value: ValueRule,
    /// What it is about.
    pub class: ParamClass,
    /// The parameter it excludes (`left`/`right`, `freq`/`period`).
    pub excludes: Option<ParamName>,
    /// Its documentation.
    pub docs: ParamDocs,
}

/// The documentation of a parameter, for hover and completion.
#[derive(Debug)]
pub struct ParamDocs {
    /// A few words, for completion.
    pub short: &'static str,
    /// What it does.
    pub summary: &'static str,
    /// How it is written and its value's rules.
    pub usage: &'static str,
    /// Where it may stand, in words.
    pub allowed: &'static str,
}

const ALIGN: &str = "any action, group or macro use (`left` also on `main`)";
const FADE: &str = "fades and expression uses";
const OSCILLATION: &str = "oscillations";
const STYLE: &str = "any action, group, macro use or `main` (inherited by the actions inside)";

/// A word of [`VOCABULARY`].
const fn spec(
    name: ParamName,
    word: &'static str,
    value: ValueRule,
    class: ParamClass,
    docs: ParamDocs,
) -> ParamSpec {
    ParamSpec {
        name,
        word,
        value,
        class,
        excludes: match name {
            ParamName::Left => Some(ParamName::Right),
            ParamName::Right => Some(ParamName::Left),
            ParamName::Freq => Some(ParamName::Period),
            ParamName::Period => Some(ParamName::Freq),
            _ => None,
        },
        docs,
    }
}

use ParamClass as C;
use ValueRule as V;

/// Every parameter name, in the order of the spec's table.
pub static VOCABULARY: [ParamSpec; 19] = [
    spec(
        ParamName::Left,
        "left",
        V::Optional,
        C::Alignment,
        ParamDocs {
            short: "start shift in seconds (optional)",
            summary: "Starts the action at its default start (the sequence cursor, or the parallel's start), shifted by `d` seconds; positive is later.",
            usage: "`left` or `left=d` (d defaults to 0, may be negative). At most one of `left` and `right`.",
            allowed: ALIGN,
        },
    ),
    spec(
        ParamName::Right,
        "right",
        V::Optional,
        C::Alignment,
        ParamDocs {
            short: "end shift from the parallel's end (optional)",
            summary: "Ends the action at the enclosing parallel's reference end (the latest end of its left-aligned actions), shifted by `d` seconds; positive is later.",
            usage: "`right` or `right=d` (d defaults to 0, may be negative). Not inside a sequence, not on an elastic oscillation or on `main`.",
            allowed: "actions and groups directly in a parallel",
        },
    ),
    spec(
        ParamName::In,
        "in",
        V::Required,
        C::Fade,
        ParamDocs {
            short: "fade-in, seconds",
            summary: "Fade-in duration: the time to move from the start level to `value`.",
            usage: "`in=d` with d ≥ 0 seconds (default 0: a jump).",
            allowed: FADE,
        },
    ),
    spec(
        ParamName::Hold,
        "hold",
        V::Required,
        C::Fade,
        ParamDocs {
            short: "hold, seconds",
            summary: "Hold duration: the time `value` is kept after the fade-in.",
            usage: "`hold=d` with d ≥ 0 seconds (default 0).",
            allowed: FADE,
        },
    ),
    spec(
        ParamName::Out,
        "out",
        V::Required,
        C::Fade,
        ParamDocs {
            short: "fade-out, seconds",
            summary: "Fade-out duration: the time to move from `value` back to rest (or, with `connect`, to the next action's level).",
            usage: "`out=d` with d ≥ 0 seconds (default 0: a jump).",
            allowed: FADE,
        },
    ),
    spec(
        ParamName::Value,
        "value",
        V::Required,
        C::Fade,
        ParamDocs {
            short: "level (scale of an expression)",
            summary: "The level a fade moves to and holds; on an expression use, the scale of the expression's levels.",
            usage: "`value=v`, a number or a constant (`value=NAME`). Required for a fade; default 1 on an expression use.",
            allowed: FADE,
        },
    ),
    spec(
        ParamName::Connect,
        "connect",
        V::None,
        C::Fade,
        ParamDocs {
            short: "fade out to the next action's level",
            summary: "Fades out to the start level of the next action on the same parameter instead of rest, and holds that level until it begins; the next action's fade-in is then flat.",
            usage: "`connect`, without a value.",
            allowed: FADE,
        },
    ),
    spec(
        ParamName::Duration,
        "duration",
        V::Required,
        C::Oscillation,
        ParamDocs {
            short: "length of an oscillation, seconds",
            summary: "The length of an oscillation. Without it the oscillation is elastic: it stretches to the end of its parallel.",
            usage: "`duration=d` with d ≥ 0 seconds. Omit it only directly inside a parallel.",
            allowed: OSCILLATION,
        },
    ),
    spec(
        ParamName::Freq,
        "freq",
        V::Required,
        C::Oscillation,
        ParamDocs {
            short: "frequency, Hz",
            summary: "The oscillation's frequency in Hz (periods per second).",
            usage: "`freq=f` with f > 0. Exactly one of `freq` and `period`.",
            allowed: OSCILLATION,
        },
    ),
    spec(
        ParamName::Period,
        "period",
        V::Required,
        C::Oscillation,
        ParamDocs {
            short: "period, seconds",
            summary: "The oscillation's period in seconds.",
            usage: "`period=p` with p > 0. Exactly one of `freq` and `period`.",
            allowed: OSCILLATION,
        },
    ),
    spec(
        ParamName::Min,
        "min",
        V::Required,
        C::Oscillation,
        ParamDocs {
            short: "lowest level",
            summary: "The lowest level of an oscillation, where every period starts.",
            usage: "`min=v`, a number or a constant; required, min ≤ max.",
            allowed: OSCILLATION,
        },
    ),
    spec(
        ParamName::Max,
        "max",
        V::Required,
        C::Oscillation,
        ParamDocs {
            short: "highest level",
            summary: "The highest level of an oscillation, reached at every half period.",
            usage: "`max=v`, a number or a constant; required, min ≤ max.",
            allowed: OSCILLATION,
        },
    ),
    spec(
        ParamName::Shape(Shape::Linear),
        "linear",
        V::None,
        C::Shape,
        ParamDocs {
            short: "shape: straight",
            summary: "Shape `f(u) = u`: straight ramps; oscillations become triangle waves. The default of fades and keyframes.",
            usage: "`linear`, without a value; at most one shape per action.",
            allowed: STYLE,
        },
    ),
    spec(
        ParamName::Shape(Shape::Sin),
        "sin",
        V::None,
        C::Shape,
        ParamDocs {
            short: "shape: eased in and out",
            summary: "Shape `f(u) = (1 − cos πu) / 2`: eases in and out; oscillations are smooth cosine waves (their default).",
            usage: "`sin`, without a value; at most one shape per action.",
            allowed: STYLE,
        },
    ),
    spec(
        ParamName::Shape(Shape::Log),
        "log",
        V::None,
        C::Shape,
        ParamDocs {
            short: "shape: fast, then slow",
            summary: "Shape `f(u) = log10(1 + 9u)`: fast at first, then slowing down.",
            usage: "`log`, without a value; at most one shape per action.",
            allowed: STYLE,
        },
    ),
    spec(
        ParamName::Shape(Shape::Exp),
        "exp",
        V::None,
        C::Shape,
        ParamDocs {
            short: "shape: slow, then fast",
            summary: "Shape `f(u) = (10^u − 1) / 9`: slow at first, then speeding up.",
            usage: "`exp`, without a value; at most one shape per action.",
            allowed: STYLE,
        },
    ),
    spec(
        ParamName::Blend(Blend::Add),
        "add",
        V::None,
        C::Blend,
        ParamDocs {
            short: "blend: add offsets from rest",
            summary: "Blending: concurrent actions add up as offsets from the parameter's rest value (the default).",
            usage: "`add`, without a value; at most one blending mode per action.",
            allowed: STYLE,
        },
    ),
    spec(
        ParamName::Blend(Blend::Average),
        "average",
        V::None,
        C::Blend,
        ParamDocs {
            short: "blend: mean of the active levels",
            summary: "Blending: the value is the mean of the levels of all actions active on the parameter.",
            usage: "`average`, without a value; at most one blending mode per action.",
            allowed: STYLE,
        },
    ),
    spec(
        ParamName::Blend(Blend::Overwrite),
        "overwrite",
        V::None,
        C::Blend,
        ParamDocs {
            short: "blend: replace the others",
            summary: "Blending: this action's level replaces the others'; among several, the latest-activated one wins.",
            usage: "`overwrite`, without a value; at most one blending mode per action.",
            allowed: STYLE,
        },
    ),
];

impl ParamName {
    /// The parameter called `word`.
    pub fn from_word(word: &str) -> Option<ParamName> {
        VOCABULARY.iter().find(|s| s.word == word).map(|s| s.name)
    }

    /// Its entry in [`VOCABULARY`].
    pub fn spec(self) -> &'static ParamSpec {
        match VOCABULARY.iter().find(|s| s.name == self) {
            Some(spec) => spec,
            // Every name has an entry (checked by a test).
            None => &VOCABULARY[0],
        }
    }

    /// How it is written.
    pub fn word(self) -> &'static str {
        self.spec().word
    }

    /// How the parameter takes a value.
    pub fn value_rule(self) -> ValueRule {
        self.spec().value
    }

    /// What the parameter is about.
    pub fn class(self) -> ParamClass {
        self.spec().class
    }

    /// Whether it makes an atomic action a fade.
    pub fn is_fade(self) -> bool {
        self.class() == ParamClass::Fade
    }

    /// Whether it makes an atomic action an oscillation.
    pub fn is_oscillation(self) -> bool {
        self.class() == ParamClass::Oscillation
    }

    /// Whether `self` and `other` fill the same slot: the same name, or
    /// two shapes, or two blending modes (the second is a repetition).
    pub fn same_slot(self, other: ParamName) -> bool {
        match (self.class(), other.class()) {
            (ParamClass::Shape, ParamClass::Shape) | (ParamClass::Blend, ParamClass::Blend) => true,
            _ => self == other,
        }
    }

    /// Whether writing `other` after `self` is a repetition or a conflict.
    pub fn conflicts_with(self, other: ParamName) -> bool {
        self.same_slot(other) || self.spec().excludes == Some(other)
    }

    /// Whether the parameter may stand on `position`.
    pub fn allowed_on(self, position: Position) -> bool {
        let common = matches!(
            self.class(),
            ParamClass::Alignment | ParamClass::Shape | ParamClass::Blend
        );
        match position {
            Position::Fade | Position::Expression => common || self.is_fade(),
            Position::Oscillation => common || self.is_oscillation(),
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

    /// What may stand there, for messages, from [`VOCABULARY`]:
    /// `left/right, in, hold, ..., a shape and a blending mode`.
    pub fn allowed_list(self) -> String {
        let allowed = |class: ParamClass| {
            VOCABULARY
                .iter()
                .filter(move |s| s.class == class && s.name.allowed_on(self))
        };
        let alignment: Vec<&str> = allowed(ParamClass::Alignment).map(|s| s.word).collect();
        let mut parts = vec![alignment.join("/")];
        let mut specific = 0;
        for class in [ParamClass::Fade, ParamClass::Oscillation] {
            let mut previous: Option<&ParamSpec> = None;
            for s in allowed(class) {
                match previous {
                    Some(p) if p.excludes == Some(s.name) => {
                        if let Some(last) = parts.last_mut() {
                            last.push_str(" or ");
                            last.push_str(s.word);
                        }
                    }
                    _ => parts.push(s.word.to_string()),
                }
                previous = Some(s);
                specific += 1;
            }
        }
        let only = if specific == 0 { "only " } else { "" };
        format!("{only}{}, a shape and a blending mode", parts.join(", "))
    }
}

/// What holds a parameter list.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Holder {
    /// `main <...>`.
    Main,
    /// `<...> { }` or `<...> [ ]`.
    Group,
    /// `name <...> ( ... )`.
    Keyframes,
    /// A use of a macro.
    Macro,
    /// A use of an expression.
    Expression,
    /// An atomic action on an animation parameter.
    Parameter,
}

/// The classification of a parameter list.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ListClass {
    /// The list stands on this position.
    At(Position),
    /// An atomic action with both fade and oscillation parameters.
    Mixed,
    /// An atomic action with neither (not a fade nor an oscillation yet).
    Unclassified,
}

/// What the list held by `holder`, with the (valid) names `names`, is:
/// the one classification that lowering and completion share.
pub fn classify(holder: Holder, names: &[ParamName]) -> ListClass {
    let position = match holder {
        Holder::Main => Position::Main,
        Holder::Group => Position::Group,
        Holder::Keyframes => Position::Keyframes,
        Holder::Macro => Position::Macro,
        Holder::Expression => Position::Expression,
        Holder::Parameter => {
            let fade = names.iter().any(|n| n.is_fade());
            let oscillation = names.iter().any(|n| n.is_oscillation());
            return match (fade, oscillation) {
                (true, false) => ListClass::At(Position::Fade),
                (false, true) => ListClass::At(Position::Oscillation),
                (true, true) => ListClass::Mixed,
                (false, false) => ListClass::Unclassified,
            };
        }
    };
    ListClass::At(position)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vocabulary_names_every_parameter_once() {
        for (i, spec) in VOCABULARY.iter().enumerate() {
            assert_eq!(ParamName::from_word(spec.word), Some(spec.name));
            assert!(
                std::ptr::eq(spec.name.spec(), &VOCABULARY[i]),
                "{}",
                spec.word
            );
        }
        assert_eq!(ParamName::from_word("valeu"), None);
    }

    #[test]
    fn allowed_lists_come_from_the_vocabulary() {
        let lists: Vec<String> = [
            Position::Fade,
            Position::Oscillation,
            Position::Keyframes,
            Position::Main,
        ]
        .into_iter()
        .map(Position::allowed_list)
        .collect();
        assert_eq!(
            lists,
            [
                "left/right, in, hold, out, value, connect, a shape and a blending mode",
                "left/right, duration, freq or period, min, max, a shape and a blending mode",
                "only left/right, a shape and a blending mode",
                "only left, a shape and a blending mode",
            ]
        );
    }

    #[test]
    fn lists_are_classified_by_holder_and_names() {
        let c = |holder, names: &[ParamName]| classify(holder, names);
        assert_eq!(c(Holder::Main, &[]), ListClass::At(Position::Main));
        assert_eq!(
            c(
                Holder::Parameter,
                &[ParamName::Shape(Shape::Sin), ParamName::In]
            ),
            ListClass::At(Position::Fade)
        );
        assert_eq!(
            c(Holder::Parameter, &[ParamName::Period]),
            ListClass::At(Position::Oscillation)
        );
        assert_eq!(
            c(Holder::Parameter, &[ParamName::Value, ParamName::Max]),
            ListClass::Mixed
        );
        assert_eq!(
            c(Holder::Parameter, &[ParamName::Left]),
            ListClass::Unclassified
        );
    }
}
