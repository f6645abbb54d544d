//! What lowering one item gives: its position-free [`ItemBody`] (checked
//! nodes in an arena, typed ids), the [`ItemSourceMap`] that tells where
//! each node came from (by anchors, [`crate::anchor`]), and the item's
//! diagnostics ([`LoweredItem`]).

use std::sync::Arc;

use la_arena::{Arena, ArenaMap, Idx};
use mimic_syntax::SyntaxKind;

use crate::anchor::Anchor;
use crate::diagnostic::Diagnostic;
use crate::params::Params;
use crate::resolved::Name;
use crate::time::Time;
use crate::xpr::{ExpressionFile, Level};

/// The index of a node in [`ItemBody::nodes`].
pub type NodeId = Idx<Node>;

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
        /// Key times (shared with every expansion's atomic action).
        times: Arc<[Time]>,
        /// Key values.
        values: Arc<[f64]>,
    },
    /// A use of the `def` macro of this name.
    Macro(Name),
    /// A use of the `defxpr` expression of this name.
    Expression(Name),
    /// An action left out because of an error.
    Invalid,
    /// In `main`'s body, an action directly in its group, lowered in one
    /// of its parts: the `index`-th of the roots of part `part` (counted
    /// in source order).
    Part {
        /// The part, by its place among `main`'s parts.
        part: u32,
        /// The action, by its place among the part's roots.
        index: u32,
    },
}

/// One lowered action or group.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// What it is.
    pub kind: NodeKind,
    /// Its checked parameters.
    pub params: Params,
}

/// A `defxpr`: its file and the levels read from it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExpressionDef {
    /// The file name as written (unescaped).
    pub path: String,
    /// The levels read (empty when the file could not be read).
    pub levels: Vec<Level>,
}

/// The position-free result of lowering one item.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ItemBody {
    /// Every node.
    pub nodes: Arena<Node>,
    /// The item's group: a macro's body or `main`'s group.
    pub root: Option<NodeId>,
    /// A part's actions, in source order (they stand directly in
    /// `main`'s group).
    pub roots: Vec<NodeId>,
    /// The uses of definitions, in source order.
    pub uses: Vec<NodeId>,
    /// A `defxpr`'s file and levels.
    pub expression: Option<ExpressionDef>,
}

impl ItemBody {
    /// Whether node `id` is an oscillation without `duration`.
    pub fn is_elastic(&self, id: NodeId) -> bool {
        let node = &self.nodes[id];
        matches!(node.kind, NodeKind::Oscillation(_)) && node.params.duration.is_none()
    }

    /// The definition a use names.
    pub fn use_name(&self, id: NodeId) -> Option<&Name> {
        match &self.nodes[id].kind {
            NodeKind::Macro(name) | NodeKind::Expression(name) => Some(name),
            _ => None,
        }
    }

    /// The alignment of each of a part's roots, in order.
    pub fn root_aligns(&self) -> Vec<crate::params::Align> {
        self.roots
            .iter()
            .map(|&r| self.nodes[r].params.align)
            .collect()
    }

    /// The levels of a `defxpr` (none for other items).
    pub fn levels(&self) -> &[Level] {
        self.expression.as_ref().map_or(&[], |e| &e.levels)
    }
}

/// Where the nodes of an [`ItemBody`] come from, by anchors.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ItemSourceMap {
    /// The text of each node (a group's includes its parameters; `main`'s
    /// starts at its `<` or bracket).
    pub nodes: ArenaMap<NodeId, (Anchor, Anchor)>,
    /// The name of each use.
    pub use_names: ArenaMap<NodeId, (Anchor, Anchor)>,
    /// The alignment parameter (`left` or `right`, name and value) of each
    /// node that has one.
    pub aligns: ArenaMap<NodeId, (Anchor, Anchor)>,
    /// The syntax node (anchors and kind) each node was lowered from, in
    /// pre-order, so sorted by start; a group action and its bracketed
    /// group both map to its node.
    pub(crate) by_syntax: Vec<((Anchor, Anchor), SyntaxKind, NodeId)>,
    /// The defined name of a definition.
    pub name: Option<(Anchor, Anchor)>,
    /// The file name of a `defxpr`.
    pub file: Option<(Anchor, Anchor)>,
}

impl ItemSourceMap {
    /// The node lowered from the syntax node of `kind` at `anchors`.
    pub fn node_for(&self, kind: SyntaxKind, anchors: (Anchor, Anchor)) -> Option<NodeId> {
        let first = self.by_syntax.partition_point(|e| e.0.0 < anchors.0);
        self.by_syntax[first..]
            .iter()
            .take_while(|e| e.0.0 == anchors.0)
            .find(|e| e.1 == kind && e.0 == anchors)
            .map(|e| e.2)
    }
}

/// The result of lowering one item.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoweredItem {
    /// The checked body.
    pub body: Arc<ItemBody>,
    /// Where its nodes come from.
    pub source_map: Arc<ItemSourceMap>,
    /// The problems found, placed by anchors.
    pub diagnostics: Vec<Diagnostic>,
    /// A `defxpr`'s file as read, with its own diagnostics.
    pub expression_file: Option<(String, ExpressionFile)>,
}
