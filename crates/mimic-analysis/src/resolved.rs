//! The resolved program: what the timing resolver hands to evaluation and to
//! the editor features. Every instant is exact; every atomic action carries
//! all it needs to be evaluated on its own (levels, active interval).

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::ratio::Ratio;
use crate::source_map::SourceRef;
use crate::time::Time;

/// The name of an animation parameter, macro or expression.
pub type Name = Arc<str>;

/// A shape `f: [0,1] → [0,1]` with `f(0) = 0` and `f(1) = 1` (spec 6.1).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    /// `u`
    Linear,
    /// `(1 − cos πu) / 2`
    Sin,
    /// `log10(1 + 9u)`
    Log,
    /// `(10^u − 1) / 9`
    Exp,
}

impl Shape {
    /// The shape's keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            Shape::Linear => "linear",
            Shape::Sin => "sin",
            Shape::Log => "log",
            Shape::Exp => "exp",
        }
    }

    /// The shape named by a parameter keyword.
    pub fn from_keyword(word: &str) -> Option<Shape> {
        Some(match word {
            "linear" => Shape::Linear,
            "sin" => Shape::Sin,
            "log" => Shape::Log,
            "exp" => Shape::Exp,
            _ => return None,
        })
    }

    /// `f(u)` for `u` in `[0, 1]`.
    pub fn apply(self, u: f64) -> f64 {
        match self {
            Shape::Linear => u,
            Shape::Sin => (1.0 - (std::f64::consts::PI * u).cos()) / 2.0,
            Shape::Log => (1.0 + 9.0 * u).log10(),
            Shape::Exp => (10f64.powf(u) - 1.0) / 9.0,
        }
    }
}

/// How concurrent actions on one parameter combine (spec 7).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Blend {
    /// Offsets from rest add up (the default).
    Add,
    /// The mean of the active values.
    Average,
    /// The latest-activated overwriting action wins.
    Overwrite,
}

impl Blend {
    /// The blending mode's keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            Blend::Add => "add",
            Blend::Average => "average",
            Blend::Overwrite => "overwrite",
        }
    }

    /// The blending mode named by a parameter keyword.
    pub fn from_keyword(word: &str) -> Option<Blend> {
        Some(match word {
            "add" => Blend::Add,
            "average" => Blend::Average,
            "overwrite" => Blend::Overwrite,
            _ => return None,
        })
    }
}

/// What the profile says about one animation parameter.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ParameterInfo {
    /// The rest value, the level when nothing is active.
    pub rest: f64,
    /// The lower bound of the blended value, if any.
    pub min: Option<f64>,
    /// The upper bound of the blended value, if any.
    pub max: Option<f64>,
}

impl Default for ParameterInfo {
    fn default() -> Self {
        ParameterInfo {
            rest: 0.0,
            min: None,
            max: None,
        }
    }
}

/// The kind of a timeline entry, as `mimic timeline` names it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum EntryKind {
    /// `{ ... }`
    Sequence,
    /// `[ ... ]`
    Parallel,
    /// An atomic fade.
    Fade,
    /// An atomic oscillation.
    Oscillation,
    /// A keyframe action.
    Keyframes,
    /// The use of a `def` macro; its expanded group follows it.
    Macro,
    /// The use of a `defxpr` expression; one fade per parameter follows it.
    Expression,
}

impl EntryKind {
    /// The name used in the timeline output.
    pub fn as_str(self) -> &'static str {
        match self {
            EntryKind::Sequence => "sequence",
            EntryKind::Parallel => "parallel",
            EntryKind::Fade => "fade",
            EntryKind::Oscillation => "oscillation",
            EntryKind::Keyframes => "keyframes",
            EntryKind::Macro => "macro",
            EntryKind::Expression => "expression",
        }
    }

    /// Whether the entry is a sequence or a parallel.
    pub fn is_group(self) -> bool {
        matches!(self, EntryKind::Sequence | EntryKind::Parallel)
    }
}

/// One action or group of the expanded program with its resolved interval.
///
/// Position-free: [`TimelineEntry::source`] names the node it comes from;
/// [`crate::SourceMap::entry_range`] gives its byte range in the program
/// and [`crate::SourceMap::entry_lines`] its lines.
#[derive(Clone, Debug, PartialEq)]
pub struct TimelineEntry {
    /// What the entry is.
    pub kind: EntryKind,
    /// The animation parameter of an atomic action.
    pub parameter: Option<Name>,
    /// The node of the program's source it comes from (the fades of an
    /// expression use share the use's node).
    pub source: SourceRef,
    /// Resolved start.
    pub start: Time,
    /// Resolved end.
    pub end: Time,
    /// Nesting depth; `main`'s group is 0.
    pub depth: u32,
    /// The atomic action of this entry, an index into
    /// [`ResolvedProgram::actions`].
    pub action: Option<usize>,
}

/// The curve of one atomic action, with every level resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum Curve {
    /// A fade from `from` to `value`, held, then to `to` (spec 6.2).
    Fade {
        /// The start level `s0`.
        from: f64,
        /// The level faded to and held.
        value: f64,
        /// The end level `e`.
        to: f64,
        /// Fade-in duration.
        fade_in: Time,
        /// Hold duration.
        hold: Time,
        /// Fade-out duration.
        fade_out: Time,
        /// Whether it fades out to the next action's level.
        connect: bool,
        /// The index of the connect target (the next action), if any.
        next: Option<usize>,
    },
    /// An oscillation between `min` and `max` (spec 6.3).
    Oscillation {
        /// The level at the start of every period.
        min: f64,
        /// The level at every half period.
        max: f64,
        /// Frequency in Hz.
        frequency: Ratio,
    },
    /// Keyframes (spec 6.4).
    Keyframes {
        /// Key times relative to the action's start, non-decreasing
        /// (shared with the lowered action and every expansion of it).
        times: Arc<[Time]>,
        /// Key values, as many as times.
        values: Arc<[f64]>,
    },
}

/// An atomic action of the expanded program, ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
pub struct AtomicAction {
    /// The animation parameter it drives.
    pub parameter: Name,
    /// Its entry in [`ResolvedProgram::timeline`].
    pub entry: usize,
    /// Resolved start `a`.
    pub start: Time,
    /// Resolved end (`a + D`).
    pub end: Time,
    /// Its shape.
    pub shape: Shape,
    /// Its blending mode.
    pub blend: Blend,
    /// Its curve.
    pub curve: Curve,
    /// The half-open active interval `[activation, active end)`, `None` when
    /// the action is never active.
    pub active: Option<(Time, Time)>,
}

impl AtomicAction {
    /// The activation: `a + t_1` for keyframes, `a` otherwise.
    pub fn activation(&self) -> Time {
        match &self.curve {
            Curve::Keyframes { times, .. } => self
                .start
                .saturating_add(times.first().copied().unwrap_or(Time::ZERO)),
            _ => self.start,
        }
    }

    /// A fade's phase edges: the ends of its fade in, its hold and its
    /// fade out (`a+I`, `a+I+H`, `a+I+H+O`); `None` for other curves.
    pub fn fade_edges(&self) -> Option<[Time; 3]> {
        let Curve::Fade {
            fade_in,
            hold,
            fade_out,
            ..
        } = &self.curve
        else {
            return None;
        };
        let p1 = self.start.saturating_add(*fade_in);
        let p2 = p1.saturating_add(*hold);
        Some([p1, p2, p2.saturating_add(*fade_out)])
    }

    /// The intrinsic duration `D = end − start`.
    pub fn duration(&self) -> Time {
        self.end.saturating_sub(self.start)
    }

    /// The level at the action's start, as a connect predecessor fades to it.
    pub fn start_level(&self) -> f64 {
        match &self.curve {
            Curve::Fade { value, .. } => *value,
            Curve::Oscillation { min, .. } => *min,
            Curve::Keyframes { values, .. } => values.first().copied().unwrap_or(0.0),
        }
    }
}

/// A program after name resolution, expansion and timing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ResolvedProgram {
    /// The program's length `T`.
    pub duration: Time,
    /// Every action and group in pre-order of the expanded program.
    pub timeline: Vec<TimelineEntry>,
    /// The atomic actions in expanded program order.
    pub actions: Vec<AtomicAction>,
    /// Every parameter with an atomic action, with its profile entry.
    pub parameters: BTreeMap<Name, ParameterInfo>,
}

impl ResolvedProgram {
    /// The indices of the atomic actions of each parameter, in program
    /// order, the parameters in the order they first act. Actions lowered
    /// together share their parameter's string, so most are grouped by
    /// its address, without hashing the name.
    pub fn actions_by_parameter(&self) -> Vec<(Name, Vec<usize>)> {
        use std::collections::HashMap;

        use rustc_hash::FxBuildHasher;

        let mut by_address: HashMap<*const u8, usize, FxBuildHasher> = HashMap::default();
        let mut by_name: HashMap<&str, usize, FxBuildHasher> = HashMap::default();
        let mut groups: Vec<(Name, Vec<usize>)> = Vec::new();
        for (i, action) in self.actions.iter().enumerate() {
            let address = action.parameter.as_ptr();
            let group = match by_address.get(&address) {
                Some(&group) => group,
                None => {
                    let group = *by_name.entry(&action.parameter).or_insert_with(|| {
                        groups.push((action.parameter.clone(), Vec::new()));
                        groups.len() - 1
                    });
                    by_address.insert(address, group);
                    group
                }
            };
            groups[group].1.push(i);
        }
        groups
    }
}
