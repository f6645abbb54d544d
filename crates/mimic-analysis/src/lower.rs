//! Lowering: the tree of one item (a definition or `main`) becomes its
//! checked, position-free body, names resolved and parameters read (spec
//! 3, 4, 6.4), beside an [`ItemSourceMap`] that tells where each node came
//! from. Every position in the result is an anchor ([`crate::anchor`]), so
//! an item whose code did not change lowers to an equal result, whatever
//! happened to whitespace, comments or other items.

use std::sync::Arc;

use mimic_syntax::ast::{self, AstNode};
use mimic_syntax::{SyntaxKind, SyntaxNode, SyntaxToken};

use crate::ExpressionLoader;
use crate::anchor::{Anchor, TokenTable};
use crate::config::Config;
use crate::diagnostic::{Code, Diagnostic, Fix, ParamFill};
use crate::item::ItemKind;
use crate::names::{NameTable, did_you_mean};
use crate::params::{
    Align, Holder, ListClass, ListParts, ParamChecker, ParamName, Params, Position, classify,
    node_range, read_list,
};
use crate::resolved::Name;
use crate::xpr::ExpressionFile;

pub use crate::body::{
    ExpressionDef, ItemBody, ItemSourceMap, LoweredItem, Node, NodeId, NodeKind,
};

/// What the lowerer builds.
#[derive(Default)]
struct Parts {
    body: ItemBody,
    source_map: ItemSourceMap,
    /// The problems found, placed by anchors.
    pub diagnostics: Vec<Diagnostic>,
    /// A `defxpr`'s file as read, with its own diagnostics.
    pub expression_file: Option<(String, ExpressionFile)>,
}

/// What lowering an item needs besides its tree.
pub struct LowerContext<'a> {
    /// The configuration: parameters and constants.
    pub config: &'a Config,
    /// What each defined name is.
    pub names: &'a NameTable,
    /// Reads the files of `defxpr`s.
    pub loader: &'a dyn ExpressionLoader,
    /// For `main`: the alignment of each root of each of its parts, in
    /// source order ([`ItemBody::root_aligns`]).
    pub parts: &'a [Arc<Vec<Align>>],
}

/// Lowers the item whose tree (rooted at the item) is `item`; `tokens` is
/// the table of its significant tokens.
pub fn lower_item(
    item: &SyntaxNode,
    kind: ItemKind,
    tokens: &TokenTable,
    cx: &LowerContext<'_>,
) -> LoweredItem {
    let mut lowerer = Lowerer {
        cx,
        tokens,
        cursor: 0,
        parameters: Default::default(),
        out: Parts::default(),
    };
    match kind {
        ItemKind::Macro => {
            if let Some(m) = ast::MacroDef::cast(item.clone()) {
                lowerer.out.source_map.name = m.name().map(|t| lowerer.token(&t));
                if let Some(group) = m.group() {
                    let range = lowerer.node(group.syntax());
                    let root = lowerer.lower_group(&group, Params::default(), range);
                    lowerer.out.body.root = Some(root);
                }
            }
        }
        ItemKind::Expression => {
            if let Some(x) = ast::XprDef::cast(item.clone()) {
                lowerer.out.source_map.name = x.name().map(|t| lowerer.token(&t));
                lowerer.expression(&x);
            }
        }
        ItemKind::Main => {
            if let Some(main) = ast::Main::cast(item.clone())
                && let Some(group) = main.group()
            {
                let list = main.params();
                let params = lowerer.check_params(&read_list(list.as_ref()), Position::Main, false);
                let start = match &list {
                    Some(list) => node_range(list.syntax()).0,
                    None => node_range(group.syntax()).0,
                };
                let range = lowerer
                    .tokens
                    .anchor_range((start, node_range(group.syntax()).1));
                let root = lowerer.lower_group(&group, params, range);
                lowerer.note_align(root, list.as_ref());
                lowerer.stand_in_for_parts(root);
                lowerer.out.body.root = Some(root);
            }
        }
        ItemKind::Part => {
            if let Some(group) = ast::Group::cast(item.clone()) {
                let sequence = group.is_sequence();
                let roots: Vec<NodeId> = group
                    .actions()
                    .map(|action| lowerer.lower_action(&action, sequence))
                    .collect();
                lowerer.check_elastic_in_sequence(sequence, &roots);
                lowerer.out.body.roots = roots;
            }
        }
    }
    let out = lowerer.out;
    LoweredItem {
        body: Arc::new(out.body),
        source_map: Arc::new(out.source_map),
        diagnostics: out.diagnostics,
        expression_file: out.expression_file,
    }
}

#[path = "lower_leaves.rs"]
mod leaves;

struct Lowerer<'a> {
    cx: &'a LowerContext<'a>,
    tokens: &'a TokenTable,
    /// The first token of the last node anchored (nodes come in pre-order).
    cursor: usize,
    /// The parameter names met, one shared string each (see
    /// [`crate::ResolvedProgram::actions_by_parameter`]).
    parameters: std::collections::HashSet<Name, rustc_hash::FxBuildHasher>,
    out: Parts,
}

impl Lowerer<'_> {
    /// The anchors of a token.
    fn token(&self, token: &SyntaxToken) -> (Anchor, Anchor) {
        let r = token.text_range();
        self.tokens.anchor_range((r.start().into(), r.end().into()))
    }

    /// The anchors of a node (asked in pre-order).
    fn node(&mut self, node: &SyntaxNode) -> (Anchor, Anchor) {
        self.tokens
            .anchor_range_from(&mut self.cursor, node_range(node))
    }

    fn report(&mut self, diagnostic: Diagnostic) {
        self.out.diagnostics.push(diagnostic);
    }

    fn check_params(&mut self, list: &ListParts, position: Position, in_sequence: bool) -> Params {
        ParamChecker {
            config: self.cx.config,
            tokens: self.tokens,
            diagnostics: &mut self.out.diagnostics,
        }
        .check(list, position, in_sequence)
    }

    /// Adds a node whose text is `range`.
    fn push(&mut self, kind: NodeKind, params: Params, range: (Anchor, Anchor)) -> NodeId {
        let id = self.out.body.nodes.alloc(Node { kind, params });
        self.out.source_map.nodes.insert(id, range);
        id
    }

    /// Records, in pre-order, the syntax node of `kind` at `anchors`; its
    /// node is filled in by [`Lowerer::fill`].
    fn reserve(&mut self, kind: SyntaxKind, anchors: (Anchor, Anchor)) -> usize {
        let none = NodeId::from_raw(la_arena::RawIdx::from_u32(u32::MAX));
        self.out.source_map.by_syntax.push((anchors, kind, none));
        self.out.source_map.by_syntax.len() - 1
    }

    fn fill(&mut self, slot: usize, id: NodeId) {
        self.out.source_map.by_syntax[slot].2 = id;
    }

    fn range_of(&self, id: NodeId) -> (Anchor, Anchor) {
        self.out
            .source_map
            .nodes
            .get(id)
            .copied()
            .unwrap_or_default()
    }

    /// Lowers `group` with its checked `params`; `range` is the node's
    /// text (a group action's, with its parameters).
    fn lower_group(
        &mut self,
        group: &ast::Group,
        params: Params,
        range: (Anchor, Anchor),
    ) -> NodeId {
        let own = self.node(group.syntax());
        let slot = self.reserve(group.syntax().kind(), own);
        let sequence = group.is_sequence();
        let children: Vec<NodeId> = group
            .actions()
            .map(|action| self.lower_action(&action, sequence))
            .collect();
        let kind = NodeKind::Group {
            sequence,
            children: Vec::new(),
        };
        let id = self.push(kind, params, range);
        self.fill(slot, id);
        self.check_elastic_in_sequence(sequence, &children);
        self.out.body.nodes[id].kind = NodeKind::Group { sequence, children };
        id
    }

    /// `main`'s group `root` (lowered from the skeleton, so without
    /// actions) gets a stand-in for each root of each of its parts.
    fn stand_in_for_parts(&mut self, root: NodeId) {
        // Made at once, so that the arena grows once for 10,000 of them.
        let count = self.cx.parts.iter().map(|aligns| aligns.len()).sum();
        let mut nodes = Vec::with_capacity(count);
        for (part, aligns) in self.cx.parts.iter().enumerate() {
            nodes.extend(aligns.iter().enumerate().map(|(index, &align)| Node {
                kind: NodeKind::Part {
                    part: part as u32,
                    index: index as u32,
                },
                params: Params {
                    align,
                    ..Params::default()
                },
            }));
        }
        let stand_ins = self.out.body.nodes.alloc_many(nodes);
        if let NodeKind::Group { children, .. } = &mut self.out.body.nodes[root].kind {
            children.extend(stand_ins);
        }
    }

    /// An oscillation without `duration` directly in a sequence is an
    /// error, and left out of timing.
    fn check_elastic_in_sequence(&mut self, sequence: bool, children: &[NodeId]) {
        for &child in children {
            if sequence && self.out.body.is_elastic(child) {
                self.out.body.nodes[child].params.invalid = true;
                let at = self.range_of(child);
                self.report(
                    Diagnostic::error(
                        Code::ElasticOutsideParallel,
                        at,
                        "an oscillation without `duration` stretches to the end of its parallel, \
                         so it must stand directly in a parallel `[ ]`",
                    )
                    .with_help("add `duration=SECONDS`, or move it into a parallel"),
                );
            }
        }
    }

    fn lower_action(&mut self, action: &ast::Action, in_sequence: bool) -> NodeId {
        let range = self.node(action.syntax());
        let slot = self.reserve(action.syntax().kind(), range);
        let id = self.lower_action_node(action, in_sequence, range);
        self.fill(slot, id);
        self.note_align(id, action.params().as_ref());
        id
    }

    /// Records where the `left` or `right` of node `id` is written, for
    /// the diagnostics about its start.
    fn note_align(&mut self, id: NodeId, list: Option<&ast::ParamList>) {
        let Some(param) = list.and_then(|list| {
            list.params().find(|p| {
                p.name()
                    .is_some_and(|n| matches!(n.text(), "left" | "right"))
            })
        }) else {
            return;
        };
        let anchors = self.tokens.anchor_range(node_range(param.syntax()));
        self.out.source_map.aligns.insert(id, anchors);
    }

    fn lower_action_node(
        &mut self,
        action: &ast::Action,
        in_sequence: bool,
        range: (Anchor, Anchor),
    ) -> NodeId {
        match action {
            ast::Action::Group(g) => {
                let list = read_list(g.params().as_ref());
                let params = self.check_params(&list, Position::Group, in_sequence);
                match g.group() {
                    Some(group) => self.lower_group(&group, params, range),
                    None => self.push(NodeKind::Invalid, params, range),
                }
            }
            ast::Action::Named(named) => {
                let Some(name) = named.name() else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                let list = read_list(named.params().as_ref());
                let defined = self.cx.names.kind(name.text());
                if let Some(kind) = defined {
                    let used: Name = name.text().into();
                    let (position, node) = match kind {
                        ItemKind::Expression => (Position::Expression, NodeKind::Expression(used)),
                        _ => (Position::Macro, NodeKind::Macro(used)),
                    };
                    let params = self.check_params(&list, position, in_sequence);
                    let id = self.push(node, params, range);
                    let name_range = self.token(&name);
                    self.out.source_map.use_names.insert(id, name_range);
                    self.out.body.uses.push(id);
                    return id;
                }
                let Some(parameter) = self.parameter(&name) else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                let names = list.names();
                let position = match classify(Holder::Parameter, &names) {
                    ListClass::At(position) => position,
                    ListClass::Mixed => {
                        self.report(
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
                    ListClass::Unclassified => {
                        self.report(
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
                    self.check_fade(&mut params, &list, &parameter, range);
                    self.push(NodeKind::Fade(parameter), params, range)
                } else {
                    self.check_oscillation(&mut params, &list, &names, &parameter, range);
                    self.push(NodeKind::Oscillation(parameter), params, range)
                }
            }
            ast::Action::Keyframe(k) => {
                let Some(name) = k.name() else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                if self.cx.names.kind(name.text()).is_some() {
                    let at = self.token(&name);
                    let name = name.text();
                    self.report(
                        Diagnostic::error(
                            Code::KeyframesOnDefinition,
                            at,
                            format!(
                                "`{name}` is a definition, not an animation parameter; \
                                     only a parameter takes keyframes"
                            ),
                        )
                        .with_help(format!("use it as `{name}<...>;`")),
                    );
                    return self.push(NodeKind::Invalid, Params::default(), range);
                }
                let Some(parameter) = self.parameter(&name) else {
                    return self.push(NodeKind::Invalid, Params::default(), range);
                };
                let list = read_list(k.params().as_ref());
                let params = self.check_params(&list, Position::Keyframes, in_sequence);
                match k.keyframes().and_then(|keys| self.keyframes(&keys)) {
                    Some((times, values)) => self.push(
                        NodeKind::Keyframes {
                            parameter,
                            times: times.into(),
                            values: values.into(),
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
        let config = self.cx.config;
        if config.is_parameter(text) {
            // The profile's own string, else this item's.
            if let Some((known, _)) = config.parameters.get_key_value(text) {
                return Some(known.clone());
            }
            if let Some(seen) = self.parameters.get(text) {
                return Some(seen.clone());
            }
            let name = Name::from(text);
            self.parameters.insert(name.clone());
            return Some(name);
        }
        let candidates = config
            .parameters
            .keys()
            .map(|k| &**k)
            .chain(self.cx.names.names());
        let at = self.token(name);
        let mut d = Diagnostic::error(
            Code::UnknownName,
            at,
            format!(
                "`{text}` is not an animation parameter of the profile `{}`, a macro or an expression",
                config.profile.as_deref().unwrap_or("")
            ),
        );
        d = match did_you_mean(text, candidates) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")).with_fix(Fix::Suggestion {
                range: at,
                replacement: s.as_str().into(),
            }),
            None => d.with_help(format!("define it with `def {text} {{ ... }}`, or add it under `[parameters]` in mimic.toml")),
        };
        self.report(d.with_fix(Fix::DefineMacro { name: text.into() }));
        None
    }

    /// The fix that appends `params` to `list`, when it is closed.
    fn add_params(&self, list: &ListParts, params: Vec<ParamFill>) -> Option<Fix> {
        let range = list.range()?;
        let close = list.close()?;
        Some(Fix::AddParams {
            list: self
                .tokens
                .anchor_range((range.start().into(), range.end().into())),
            close: self.tokens.start_anchor(close.start().into()),
            has_params: !list.params.is_empty(),
            params,
        })
    }

    fn check_fade(
        &mut self,
        params: &mut Params,
        list: &ListParts,
        parameter: &str,
        range: (Anchor, Anchor),
    ) {
        if params.value.is_none() && !params.invalid {
            let fill = vec![ParamFill {
                name: ParamName::Value,
                value: "1",
            }];
            let mut d = Diagnostic::error(
                Code::FadeWithoutValue,
                range,
                format!(
                    "the fade of `{parameter}` needs a `value`: the level it fades to and holds"
                ),
            )
            .with_help("add `value=NUMBER`");
            if let Some(fix) = self.add_params(list, fill) {
                d = d.with_fix(fix);
            }
            self.report(d);
            params.invalid = true;
        }
    }

    fn check_oscillation(
        &mut self,
        params: &mut Params,
        list: &ListParts,
        names: &[ParamName],
        parameter: &str,
        range: (Anchor, Anchor),
    ) {
        let missing: Vec<ParamFill> = [
            (ParamName::Min, params.min, "0"),
            (ParamName::Max, params.max, "1"),
        ]
        .into_iter()
        .filter(|(n, v, _)| v.is_none() && !names.contains(n))
        .map(|(name, _, value)| ParamFill { name, value })
        .collect();
        if !missing.is_empty() {
            let list_text = missing
                .iter()
                .map(|m| format!("`{}=NUMBER`", m.name.word()))
                .collect::<Vec<_>>()
                .join(" and ");
            let mut d = Diagnostic::error(
                Code::MissingRange,
                range,
                format!("the oscillation of `{parameter}` needs both `min` and `max`"),
            )
            .with_help(format!("add {list_text}"));
            if let Some(fix) = self.add_params(list, missing) {
                d = d.with_fix(fix);
            }
            self.report(d);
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
            self.report(
                Diagnostic::error(Code::FrequencyCount, range, message)
                    .with_help("e.g. `period=2`"),
            );
            params.invalid = true;
        }
        if let (Some(min), Some(max)) = (params.min, params.max)
            && min > max
        {
            self.report(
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NoFiles;
    use crate::item::ItemTree;

    fn lowered(text: &str) -> Vec<LoweredItem> {
        let items = ItemTree::new(&mimic_syntax::parse(text).syntax_node());
        let names = NameTable::new(&items);
        let config = Config::default();
        let cx = LowerContext {
            config: &config,
            names: &names,
            loader: &NoFiles,
            parts: &[],
        };
        items
            .iter()
            .map(|(_, item)| {
                let tokens = TokenTable::new(&item.green);
                lower_item(&item.syntax(), item.kind(), &tokens, &cx)
            })
            .collect()
    }

    #[test]
    fn lowering_does_not_see_whitespace_or_comments() {
        let a = lowered("def m { jaw <in=1>; }\nmain { m; jaw <in=1, valeu=2>; }");
        let b = lowered(
            "def m {\n  // no value\n  jaw <in=1>;\n}\n\n\nmain {\n  m;\n  jaw <in=1,\n       valeu=2>;\n}",
        );
        assert_eq!(a, b);
        // The macro, `main`'s skeleton, `main`'s one part.
        assert_eq!(a.len(), 3);
        assert_eq!(a[0].diagnostics.len(), 1, "{:?}", a[0].diagnostics);
        assert_eq!(a[2].diagnostics.len(), 1, "{:?}", a[2].diagnostics);
        let c = lowered("def m { jaw <in=1>; }\nmain { m; jaw <in=1, value=2>; }");
        assert_eq!(a[0], c[0]);
        assert_eq!(a[1], c[1]);
        assert_ne!(a[2], c[2]);
    }
}
