//! What each parameter name inside `< >` means and how it takes a value
//! (spec section 3), for hover and completion.

/// One parameter name: a one-line summary and the rules of its value.
pub(crate) struct ParamDoc {
    /// The name.
    pub(crate) name: &'static str,
    /// A few words, for completion.
    pub(crate) short: &'static str,
    /// What it does.
    pub(crate) summary: &'static str,
    /// How it is written.
    pub(crate) value: &'static str,
    /// Where it may stand.
    pub(crate) allowed: &'static str,
}

const ALIGN: &str = "any action, group or macro use (`left` also on `main`)";
const FADE: &str = "fades and expression uses";
const OSCILLATION: &str = "oscillations";
const STYLE: &str = "any action, group, macro use or `main` (inherited by the actions inside)";

/// Every parameter name, in the order of the spec's table.
pub(crate) const DOCS: &[ParamDoc] = &[
    ParamDoc {
        name: "left",
        short: "start shift in seconds (optional)",
        summary: "Starts the action at its default start (the sequence cursor, or the parallel's start), shifted by `d` seconds; positive is later.",
        value: "`left` or `left=d` (d defaults to 0, may be negative). At most one of `left` and `right`.",
        allowed: ALIGN,
    },
    ParamDoc {
        name: "right",
        short: "end shift from the parallel's end (optional)",
        summary: "Ends the action at the enclosing parallel's reference end (the latest end of its left-aligned actions), shifted by `d` seconds; positive is later.",
        value: "`right` or `right=d` (d defaults to 0, may be negative). Not inside a sequence, not on an elastic oscillation or on `main`.",
        allowed: "actions and groups directly in a parallel",
    },
    ParamDoc {
        name: "in",
        short: "fade-in, seconds",
        summary: "Fade-in duration: the time to move from the start level to `value`.",
        value: "`in=d` with d ≥ 0 seconds (default 0: a jump).",
        allowed: FADE,
    },
    ParamDoc {
        name: "hold",
        short: "hold, seconds",
        summary: "Hold duration: the time `value` is kept after the fade-in.",
        value: "`hold=d` with d ≥ 0 seconds (default 0).",
        allowed: FADE,
    },
    ParamDoc {
        name: "out",
        short: "fade-out, seconds",
        summary: "Fade-out duration: the time to move from `value` back to rest (or, with `connect`, to the next action's level).",
        value: "`out=d` with d ≥ 0 seconds (default 0: a jump).",
        allowed: FADE,
    },
    ParamDoc {
        name: "value",
        short: "level (scale of an expression)",
        summary: "The level a fade moves to and holds; on an expression use, the scale of the expression's levels.",
        value: "`value=v`, a number or a constant (`value=NAME`). Required for a fade; default 1 on an expression use.",
        allowed: FADE,
    },
    ParamDoc {
        name: "connect",
        short: "fade out to the next action's level",
        summary: "Fades out to the start level of the next action on the same parameter instead of rest, and holds that level until it begins; the next action's fade-in is then flat.",
        value: "`connect`, without a value.",
        allowed: FADE,
    },
    ParamDoc {
        name: "duration",
        short: "length of an oscillation, seconds",
        summary: "The length of an oscillation. Without it the oscillation is elastic: it stretches to the end of its parallel.",
        value: "`duration=d` with d ≥ 0 seconds. Omit it only directly inside a parallel.",
        allowed: OSCILLATION,
    },
    ParamDoc {
        name: "freq",
        short: "frequency, Hz",
        summary: "The oscillation's frequency in Hz (periods per second).",
        value: "`freq=f` with f > 0. Exactly one of `freq` and `period`.",
        allowed: OSCILLATION,
    },
    ParamDoc {
        name: "period",
        short: "period, seconds",
        summary: "The oscillation's period in seconds.",
        value: "`period=p` with p > 0. Exactly one of `freq` and `period`.",
        allowed: OSCILLATION,
    },
    ParamDoc {
        name: "min",
        short: "lowest level",
        summary: "The lowest level of an oscillation, where every period starts.",
        value: "`min=v`, a number or a constant; required, min ≤ max.",
        allowed: OSCILLATION,
    },
    ParamDoc {
        name: "max",
        short: "highest level",
        summary: "The highest level of an oscillation, reached at every half period.",
        value: "`max=v`, a number or a constant; required, min ≤ max.",
        allowed: OSCILLATION,
    },
    ParamDoc {
        name: "linear",
        short: "shape: straight",
        summary: "Shape `f(u) = u`: straight ramps; oscillations become triangle waves. The default of fades and keyframes.",
        value: "`linear`, without a value; at most one shape per action.",
        allowed: STYLE,
    },
    ParamDoc {
        name: "sin",
        short: "shape: eased in and out",
        summary: "Shape `f(u) = (1 − cos πu) / 2`: eases in and out; oscillations are smooth cosine waves (their default).",
        value: "`sin`, without a value; at most one shape per action.",
        allowed: STYLE,
    },
    ParamDoc {
        name: "log",
        short: "shape: fast, then slow",
        summary: "Shape `f(u) = log10(1 + 9u)`: fast at first, then slowing down.",
        value: "`log`, without a value; at most one shape per action.",
        allowed: STYLE,
    },
    ParamDoc {
        name: "exp",
        short: "shape: slow, then fast",
        summary: "Shape `f(u) = (10^u − 1) / 9`: slow at first, then speeding up.",
        value: "`exp`, without a value; at most one shape per action.",
        allowed: STYLE,
    },
    ParamDoc {
        name: "add",
        short: "blend: add offsets from rest",
        summary: "Blending: concurrent actions add up as offsets from the parameter's rest value (the default).",
        value: "`add`, without a value; at most one blending mode per action.",
        allowed: STYLE,
    },
    ParamDoc {
        name: "average",
        short: "blend: mean of the active levels",
        summary: "Blending: the value is the mean of the levels of all actions active on the parameter.",
        value: "`average`, without a value; at most one blending mode per action.",
        allowed: STYLE,
    },
    ParamDoc {
        name: "overwrite",
        short: "blend: replace the others",
        summary: "Blending: this action's level replaces the others'; among several, the latest-activated one wins.",
        value: "`overwrite`, without a value; at most one blending mode per action.",
        allowed: STYLE,
    },
];

/// The documentation of a parameter name.
pub(crate) fn doc(name: &str) -> Option<&'static ParamDoc> {
    DOCS.iter().find(|d| d.name == name)
}

/// The hover text of a parameter name.
pub(crate) fn markdown(doc: &ParamDoc) -> String {
    format!(
        "**{}** (parameter)\n\n{}\n\n{}\n\nAllowed on {}.",
        doc.name, doc.summary, doc.value, doc.allowed
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_parameter_name_is_documented() {
        for name in mimic_analysis::params::PARAM_NAMES {
            assert!(super::doc(name).is_some(), "{name}");
        }
    }
}
