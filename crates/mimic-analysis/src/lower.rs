//! Lowering: the syntax tree of `main` and of every definition becomes a tree
//! of checked actions, names resolved and parameters read (spec 3, 4, 6.4).
//! Each syntax node is lowered and checked once, however often a macro is
//! expanded later.

use mimic_syntax::SyntaxToken;
use mimic_syntax::ast::{self, AstNode};
use mimic_syntax::number::Decimal;

use crate::config::Config;
use crate::diagnostic::{Code, Diagnostic};
use crate::names::{DefId, DefKind, Definitions, Use, did_you_mean};
use crate::params::{ParamChecker, ParamName, Params, Position, names_in, node_range, read_params};
use crate::resolved::Name;
use crate::time::Time;
use mimic_syntax::ast::ParamParts;

/// Index of a node in [`Lowered::nodes`].
pub type NodeId = usize;

/// What a lowered action is.
#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    /// A sequence (`true`) or parallel (`false`) of children.
    Group {
        /// `{ }` rather than `[ ]`.
        sequence: bool,
        /// The children, in source order.
        children: Vec<NodeId>,
    },
    /// An atomic fade.
    Fade(Name),
    /// An atomic oscillation (elastic when it has no `duration`).
    Oscillation(Name),
    /// A keyframe action with times relative to its start.
    Keyframes {
        /// The parameter.
        parameter: Name,
        /// Key times.
        times: Vec<Time>,
        /// Key values.
        values: Vec<f64>,
    },
    /// A use of a `def` macro.
    Macro(DefId),
    /// A use of a `defxpr` expression.
    Expression(DefId),
    /// An action left out because of an error.
    Invalid,
}

/// One lowered action or group.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// What it is.
    pub kind: NodeKind,
    /// Its checked parameters.
    pub params: Params,
    /// Byte range of its text (without surrounding trivia).
    pub range: (u32, u32),
}

/// The lowered program.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lowered {
    /// Every node.
    pub nodes: Vec<Node>,
    /// The group of `main`, whose range starts at `main`'s `<` or bracket.
    pub main: Option<NodeId>,
    /// The group of each `def` macro (by definition index).
    pub macro_groups: Vec<Option<NodeId>>,
    /// Every use of a definition as an action name.
    pub uses: Vec<Use>,
}

impl Lowered {
    /// Whether node `id` is an oscillation without `duration`.
    pub fn is_elastic(&self, id: NodeId) -> bool {
        let node = &self.nodes[id];
        matches!(node.kind, NodeKind::Oscillation(_)) && node.params.duration.is_none()
    }
}

fn token_range(token: &SyntaxToken) -> (u32, u32) {
    let r = token.text_range();
    (r.start().into(), r.end().into())
}

/// Lowers `main` and every macro definition of `file`.
pub struct Lowerer<'a> {
    config: &'a Config,
    defs: &'a Definitions,
    diagnostics: &'a mut Vec<Diagnostic>,
    lowered: Lowered,
    /// The macro being lowered, `None` in `main`.
    inside: Option<DefId>,
}

impl<'a> Lowerer<'a> {
    /// A lowerer for one program.
    pub fn new(
        config: &'a Config,
        defs: &'a Definitions,
        diagnostics: &'a mut Vec<Diagnostic>,
    ) -> Self {
        Lowerer {
            config,
            defs,
            diagnostics,
            lowered: Lowered::default(),
            inside: None,
        }
    }

    /// Lowers the whole file.
    pub fn lower_file(mut self, file: &ast::SourceFile) -> Lowered {
        for (id, def) in self.defs.list.iter().enumerate() {
            let group = match &def.kind {
                DefKind::Macro { group: Some(group) } => {
                    self.inside = Some(id);
                    Some(self.lower_group(group, Params::default(), node_range(group.syntax())))
                }
                _ => None,
            };
            self.lowered.macro_groups.push(group);
        }
        self.inside = None;
        if let Some(main) = file.main()
            && let Some(group) = main.group()
        {
            let list = main.params();
            let params = self.check_params(&read_params(list.as_ref()), Position::Main, false);
            let start = match &list {
                Some(list) => node_range(list.syntax()).0,
                None => node_range(group.syntax()).0,
            };
            let range = (start, node_range(group.syntax()).1);
            self.lowered.main = Some(self.lower_group(&group, params, range));
        }
        self.lowered
    }

    fn check_params(
        &mut self,
        list: &[ParamParts],
        position: Position,
        in_sequence: bool,
    ) -> Params {
        ParamChecker {
            config: self.config,
            diagnostics: self.diagnostics,
        }
        .check(list, position, in_sequence)
    }

    fn push(&mut self, kind: NodeKind, params: Params, range: (u32, u32)) -> NodeId {
        self.lowered.nodes.push(Node {
            kind,
            params,
            range,
        });
        self.lowered.nodes.len() - 1
    }

    fn lower_group(&mut self, group: &ast::Group, params: Params, range: (u32, u32)) -> NodeId {
        let sequence = group.is_sequence();
        let children: Vec<NodeId> = group
            .actions()
            .map(|action| self.lower_action(&action, sequence))
            .collect();
        let id = self.push(
            NodeKind::Group {
                sequence,
                children: Vec::new(),
            },
            params,
            range,
        );
        for &child in &children {
            if sequence && self.lowered.is_elastic(child) {
                let node = &mut self.lowered.nodes[child];
                node.params.invalid = true;
                self.diagnostics.push(
                    Diagnostic::error(
                        Code::ElasticOutsideParallel,
                        node.range,
                        "an oscillation without `duration` stretches to the end of its parallel, \
                         so it must stand directly in a parallel `[ ]`",
                    )
                    .with_help("add `duration=SECONDS`, or move it into a parallel"),
                );
            }
        }
        self.lowered.nodes[id].kind = NodeKind::Group { sequence, children };
        id
    }

    fn lower_action(&mut self, action: &ast::Action, in_sequence: bool) -> NodeId {
        let range = node_range(action.syntax());
        match action {
            ast::Action::Group(g) => {
                let params = self.check_params(
                    &read_params(g.params().as_ref()),
                    Position::Group,
                    in_sequence,
                );
                match g.group() {
                    Some(group) => self.lower_group(&group, params, range),
                    None => self.push(NodeKind::Invalid, params, range),
                }
            }
            ast::Action::Named(named) => {
                let Some(name) = named.name() else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                let list = read_params(named.params().as_ref());
                if let Some((def, definition)) = self.defs.get(name.text()) {
                    self.lowered.uses.push(Use {
                        def,
                        range: token_range(&name),
                        inside: self.inside,
                    });
                    let (position, kind) = match definition.kind {
                        DefKind::Macro { .. } => (Position::Macro, NodeKind::Macro(def)),
                        DefKind::Expression { .. } => {
                            (Position::Expression, NodeKind::Expression(def))
                        }
                    };
                    let params = self.check_params(&list, position, in_sequence);
                    return self.push(kind, params, range);
                }
                let Some(parameter) = self.parameter(&name) else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                let names = names_in(&list);
                let fade = names.iter().any(|n| n.is_fade());
                let oscillation = names.iter().any(|n| n.is_oscillation());
                let position = match (fade, oscillation) {
                    (true, false) => Position::Fade,
                    (false, true) => Position::Oscillation,
                    (true, true) => {
                        self.diagnostics.push(
                            Diagnostic::error(
                                Code::MixedKinds,
                                range,
                                format!("`{parameter}` mixes fade parameters (in, hold, out, value, connect) \
                                         with oscillation parameters (min, max, freq, period, duration)"),
                            )
                            .with_help("split it into two actions, one fade and one oscillation"),
                        );
                        return self.push(NodeKind::Invalid, Params::default(), range);
                    }
                    (false, false) => {
                        self.diagnostics.push(
                            Diagnostic::error(
                                Code::NoKind,
                                range,
                                format!("`{parameter}` needs parameters: a fade or an oscillation"),
                            )
                            .with_help(format!(
                                "e.g. `{parameter} <in=1,hold=1,out=1,value=0.5>;` or \
                                 `{parameter} <min=0,max=1,freq=1,duration=4>;`"
                            )),
                        );
                        return self.push(NodeKind::Invalid, Params::default(), range);
                    }
                };
                let mut params = self.check_params(&list, position, in_sequence);
                if position == Position::Fade {
                    self.check_fade(&mut params, &parameter, range);
                    self.push(NodeKind::Fade(parameter), params, range)
                } else {
                    self.check_oscillation(&mut params, &names, &parameter, range);
                    self.push(NodeKind::Oscillation(parameter), params, range)
                }
            }
            ast::Action::Keyframe(k) => {
                let Some(name) = k.name() else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                if let Some((_, def)) = self.defs.get(name.text()) {
                    self.diagnostics.push(
                        Diagnostic::error(
                            Code::KeyframesOnDefinition,
                            token_range(&name),
                            format!(
                                "`{}` is a definition, not an animation parameter; \
                                     only a parameter takes keyframes",
                                def.name
                            ),
                        )
                        .with_help(format!("use it as `{}<...>;`", def.name)),
                    );
                    return self.push(NodeKind::Invalid, Params::default(), range);
                }
                let Some(parameter) = self.parameter(&name) else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                let params = self.check_params(
                    &read_params(k.params().as_ref()),
                    Position::Keyframes,
                    in_sequence,
                );
                match k.keyframes().and_then(|keys| self.keyframes(&keys, range)) {
                    Some((times, values)) => self.push(
                        NodeKind::Keyframes {
                            parameter,
                            times,
                            values,
                        },
                        params,
                        range,
                    ),
                    None => self.push(NodeKind::Invalid, params, range),
                }
            }
        }
    }

    /// The animation parameter `name`, or an unknown-name error.
    fn parameter(&mut self, name: &SyntaxToken) -> Option<Name> {
        let text = name.text();
        if self.config.is_parameter(text) {
            return Some(text.into());
        }
        let candidates = self
            .config
            .parameters
            .keys()
            .map(|k| &**k)
            .chain(self.defs.by_name.keys().map(|k| &**k));
        let mut d = Diagnostic::error(
            Code::UnknownName,
            token_range(name),
            format!(
                "`{text}` is not an animation parameter of the profile `{}`, a macro or an expression",
                self.config.profile.as_deref().unwrap_or("")
            ),
        );
        d = match did_you_mean(text, candidates) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help(format!("define it with `def {text} {{ ... }}`, or add it under `[parameters]` in mimic.toml")),
        };
        self.diagnostics.push(d);
        None
    }

    fn check_fade(&mut self, params: &mut Params, parameter: &str, range: (u32, u32)) {
        if params.value.is_none() && !params.invalid {
            self.diagnostics.push(
                Diagnostic::error(
                    Code::FadeWithoutValue,
                    range,
                    format!(
                        "the fade of `{parameter}` needs a `value`: the level it fades to and holds"
                    ),
                )
                .with_help("add `value=NUMBER`"),
            );
            params.invalid = true;
        }
    }

    fn check_oscillation(
        &mut self,
        params: &mut Params,
        names: &[ParamName],
        parameter: &str,
        range: (u32, u32),
    ) {
        let missing: Vec<&str> = [("min", params.min), ("max", params.max)]
            .into_iter()
            .filter(|(n, v)| {
                v.is_none()
                    && !names.contains(&ParamName::from_word(n).unwrap_or(ParamName::Connect))
            })
            .map(|(n, _)| n)
            .collect();
        if !missing.is_empty() {
            let list = missing
                .iter()
                .map(|m| format!("`{m}=NUMBER`"))
                .collect::<Vec<_>>()
                .join(" and ");
            self.diagnostics.push(
                Diagnostic::error(
                    Code::MissingRange,
                    range,
                    format!("the oscillation of `{parameter}` needs both `min` and `max`"),
                )
                .with_help(format!("add {list}")),
            );
            params.invalid = true;
        }
        let freq = names.contains(&ParamName::Freq);
        let period = names.contains(&ParamName::Period);
        if freq == period {
            let message = if freq {
                format!("the oscillation of `{parameter}` has both `freq` and `period`; keep one")
            } else {
                format!("the oscillation of `{parameter}` needs `freq` (Hz) or `period` (seconds)")
            };
            self.diagnostics.push(
                Diagnostic::error(Code::FrequencyCount, range, message)
                    .with_help("e.g. `period=2`"),
            );
            params.invalid = true;
        }
        if let (Some(min), Some(max)) = (params.min, params.max)
            && min > max
        {
            self.diagnostics.push(
                Diagnostic::error(
                    Code::MinAboveMax,
                    range,
                    format!("`min` ({min}) is greater than `max` ({max})"),
                )
                .with_help("swap the two values"),
            );
            params.invalid = true;
        }
    }

    /// Checks and reads keyframes (spec 6.4).
    fn keyframes(
        &mut self,
        keys: &ast::Keyframes,
        range: (u32, u32),
    ) -> Option<(Vec<Time>, Vec<f64>)> {
        let time_tokens = keys.times();
        let value_tokens = keys.values();
        let keys_range = node_range(keys.syntax());
        let mut ok = true;
        if time_tokens.len() != value_tokens.len() {
            self.diagnostics.push(Diagnostic::error(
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
            self.diagnostics.push(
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
                self.diagnostics.push(Diagnostic::error(
                    Code::NegativeKeyTime,
                    token_range(token),
                    "keyframe times are relative to the action's start and must be 0 or more",
                ));
                ok = false;
            }
            if let Some((prev, prev_token)) = &previous
                && decimal.cmp_value(prev) == std::cmp::Ordering::Less
            {
                self.diagnostics.push(
                    Diagnostic::error(
                        Code::DecreasingKeyTimes,
                        token_range(token),
                        format!(
                            "keyframe time {} comes after {}; times must not decrease",
                            token.text(),
                            prev_token.text()
                        ),
                    )
                    .with_related(token_range(prev_token), "the previous time"),
                );
                ok = false;
            }
            match decimal.to_nanos() {
                Some(ns) => times.push(Time::from_nanos(ns)),
                None => {
                    self.diagnostics.push(Diagnostic::error(
                        Code::TimeOutOfRange,
                        token_range(token),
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
                    self.diagnostics.push(Diagnostic::error(
                        Code::NotFinite,
                        token_range(token),
                        "keyframe value too large to be represented",
                    ));
                    ok = false;
                }
            }
        }
        let _ = range;
        ok.then_some((times, values))
    }
}
