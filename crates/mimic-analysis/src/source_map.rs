//! The source map: where the position-free results of the analysis stand
//! in the program's text.
//!
//! A [`SourceRef`] names a node of an item's body; the item's
//! [`ItemSourceMap`] gives its anchors, the item's [`TokenTable`] turns
//! them into offsets within the item, and the item's offset into offsets
//! in the file. Only this last step changes when an edit elsewhere moves
//! the item, and only the token table when whitespace inside it changes.

use std::sync::Arc;

use mimic_syntax::SyntaxKind;

use crate::anchor::{Anchor, TokenTable};
use crate::diagnostic::{Diagnostic, NodeDiagnostic, NodePart};
use crate::item::{ItemId, item_index};
use crate::lines::LineIndex;
use crate::lower::{ItemSourceMap, NodeId};
use crate::resolved::TimelineEntry;

/// A node of the program: an item and a node of its body.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceRef {
    /// The item.
    pub item: ItemId,
    /// The node in the item's body.
    pub node: NodeId,
}

/// Where one item stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ItemPlace {
    /// The byte offset of the item in the file.
    pub offset: u32,
    /// Its significant tokens, relative to its start.
    pub tokens: Arc<TokenTable>,
    /// Where its nodes are, by anchors.
    pub map: Arc<ItemSourceMap>,
}

impl ItemPlace {
    /// The file range of a range of anchors of this item.
    pub fn range(&self, anchors: (Anchor, Anchor)) -> (u32, u32) {
        let (a, b) = self.tokens.range(anchors);
        (self.offset + a, self.offset + b)
    }

    /// The anchors of a file range inside this item.
    pub fn anchors(&self, (a, b): (u32, u32)) -> (Anchor, Anchor) {
        self.tokens
            .anchor_range((a.saturating_sub(self.offset), b.saturating_sub(self.offset)))
    }
}

/// The places of every item of a program, by item.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SourceMap {
    items: Vec<ItemPlace>,
}

/// The 1-based first and last lines (spec 8: LF ends a line) of `range`.
pub fn lines_of(range: (u32, u32), lines: &LineIndex) -> (u32, u32) {
    (
        lines.line_number(range.0),
        lines.line_number(range.1.saturating_sub(1).max(range.0)),
    )
}

impl SourceMap {
    /// The source map of items placed so, in source order.
    pub fn new(items: Vec<ItemPlace>) -> SourceMap {
        SourceMap { items }
    }

    /// Where `item` stands.
    pub fn item(&self, item: ItemId) -> Option<&ItemPlace> {
        self.items.get(item_index(item))
    }

    /// The file range of node `at`.
    pub fn node_range(&self, at: SourceRef) -> (u32, u32) {
        self.item(at.item).map_or((0, 0), |place| {
            place.range(place.map.nodes.get(at.node).copied().unwrap_or_default())
        })
    }

    /// The file range of `part` of node `at` (the whole node when that
    /// part is not written).
    pub fn part_range(&self, at: SourceRef, part: NodePart) -> (u32, u32) {
        let written = match part {
            NodePart::Whole => None,
            NodePart::Align => self
                .item(at.item)
                .and_then(|place| Some(place.range(*place.map.aligns.get(at.node)?))),
        };
        written.unwrap_or_else(|| self.node_range(at))
    }

    /// The file range of the text an entry comes from.
    pub fn entry_range(&self, entry: &TimelineEntry) -> (u32, u32) {
        self.node_range(entry.source)
    }

    /// The first and last lines of the text an entry comes from.
    pub fn entry_lines(&self, entry: &TimelineEntry, lines: &LineIndex) -> (u32, u32) {
        lines_of(self.entry_range(entry), lines)
    }

    /// The file range of the name at the use `at`.
    pub fn use_name_range(&self, at: SourceRef) -> Option<(u32, u32)> {
        let place = self.item(at.item)?;
        Some(place.range(*place.map.use_names.get(at.node)?))
    }

    /// The file range of a definition's name.
    pub fn name_range(&self, item: ItemId) -> Option<(u32, u32)> {
        let place = self.item(item)?;
        Some(place.range(place.map.name?))
    }

    /// The file range of a `defxpr`'s file name.
    pub fn file_range(&self, item: ItemId) -> Option<(u32, u32)> {
        let place = self.item(item)?;
        Some(place.range(place.map.file?))
    }

    /// The node lowered from the syntax node of `kind` at file range
    /// `range` in `item`.
    pub fn node_at(&self, item: ItemId, kind: SyntaxKind, range: (u32, u32)) -> Option<NodeId> {
        let place = self.item(item)?;
        place.map.node_for(kind, place.anchors(range))
    }

    /// A diagnostic of lowering `item` (placed by anchors), placed in the
    /// file.
    pub fn place(&self, item: ItemId, diagnostic: &Diagnostic) -> Diagnostic {
        let mut placed = diagnostic.clone();
        if let Some(place) = self.item(item) {
            placed.map_positions(&|anchor| place.offset + place.tokens.offset(anchor));
        }
        placed
    }

    /// A diagnostic of a position-free stage, placed at its node.
    pub fn place_node(&self, diagnostic: &NodeDiagnostic) -> Diagnostic {
        diagnostic.placed(self.part_range(diagnostic.at, diagnostic.part))
    }

    /// A diagnostic placed at a node, if any (else at the file's start).
    pub fn place_at(&self, diagnostic: &NodeDiagnostic<Option<SourceRef>>) -> Diagnostic {
        diagnostic.placed(
            diagnostic
                .at
                .map_or((0, 0), |at| self.part_range(at, diagnostic.part)),
        )
    }
}
