//! Items: every named definition and `main` is analysed on its own, from
//! its own syntax tree, so that an edit of one item leaves the results of
//! the others as they were.
//!
//! An item's tree is rooted at the item ([`Item::syntax`]): the ranges in
//! it count from the item's start, and its green node does not depend on
//! where the item stands in the file. [`ItemKey`] names an item across
//! edits (its kind, its name and how many items of the same kind and name
//! come before it); [`ItemId`] is its index in the file's [`ItemTree`].
//!
//! `main`'s actions are items too: runs of them, its *parts*
//! ([`crate::parts`]), each named by a number that it keeps while its
//! elements stay the same ([`ItemTree::after`]; a part whose text did
//! not change compares equal). `main`'s own
//! item keeps only its skeleton: its keyword, parameters and brackets,
//! with an empty `PART` node where each part stands.

use la_arena::Idx;
use mimic_syntax::SyntaxKind::{self, *};
use mimic_syntax::SyntaxNode;
use rowan::{GreenNode, NodeOrToken};

use crate::anchor::TokenTable;
use crate::resolved::Name;

/// How many items of each kind and name were seen so far.
type Seen = std::collections::HashMap<(ItemKind, Option<Name>), u32>;

/// The index of an item in its file's [`ItemTree`], in source order.
pub type ItemId = Idx<Item>;

/// What an item is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ItemKind {
    /// `def NAME group`.
    Macro,
    /// `defxpr NAME "file"`.
    Expression,
    /// `main [params] group`.
    Main,
    /// A run of the actions directly in `main`'s group.
    Part,
}

/// An item's identity across edits: inserting, removing or editing other
/// items does not change it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ItemKey {
    /// What the item is.
    pub kind: ItemKind,
    /// The defined name (`None` for `main`).
    pub name: Option<Name>,
    /// How many earlier items have the same kind and name (for a part,
    /// its number, kept across edits by [`ItemTree::after`]).
    pub nth: u32,
}

/// One item: its tree and where it stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Item {
    /// Its identity.
    pub key: ItemKey,
    /// Its syntax tree (position-independent); `main`'s skeleton when it
    /// has parts.
    pub green: GreenNode,
    /// The byte offset of its first character in the file.
    pub offset: u32,
    /// Its length in bytes (`main`'s with its parts).
    pub len: u32,
}

impl Item {
    /// What the item is.
    pub fn kind(&self) -> ItemKind {
        self.key.kind
    }

    /// The defined name (`None` for `main`).
    pub fn name(&self) -> Option<&Name> {
        self.key.name.as_ref()
    }

    /// The item's byte range in the file.
    pub fn range(&self) -> (u32, u32) {
        (self.offset, self.offset + self.len)
    }

    /// The item's tree, rooted at the item: its ranges count from the
    /// item's start.
    pub fn syntax(&self) -> SyntaxNode {
        SyntaxNode::new_root(self.green.clone())
    }
}

/// The items of a file: the definitions that have a name and the first
/// `main`, in source order, then `main`'s parts in source order (a
/// nameless definition or a second `main` is a syntax error already and
/// is not analysed).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ItemTree {
    items: Vec<Item>,
    main: Option<ItemId>,
    /// The number of items before the parts.
    top_level: usize,
    parts: Vec<ItemId>,
    /// The hash of each part's elements' identities, in source order.
    part_hashes: Vec<u64>,
    by_key: std::collections::HashMap<ItemKey, usize>,
}

/// Which key (its `nth`) each of `main`'s parts had, with the hash of its
/// elements' identities: what [`ItemTree::after`] gives the same keys
/// again.
pub type PartSlots = Vec<(u64, u32)>;

fn kind_of(raw: rowan::SyntaxKind) -> SyntaxKind {
    SyntaxKind::from_raw(raw.0).unwrap_or(ERROR)
}

/// The text of the first IDENT token directly in `node`.
fn name_of(node: &rowan::GreenNodeData) -> Option<Name> {
    node.children().find_map(|child| match child {
        NodeOrToken::Token(t) if kind_of(t.kind()) == IDENT => Some(Name::from(t.text())),
        _ => None,
    })
}

/// The `nth` of each part of identity hashes `hashes`: the key of an
/// earlier part of the same elements (the first one left, in order),
/// else the smallest left free.
fn part_slots(hashes: impl Iterator<Item = u64>, previous: &[(u64, u32)]) -> Vec<u32> {
    let mut by_hash: std::collections::HashMap<u64, std::collections::VecDeque<u32>> =
        std::collections::HashMap::new();
    for &(hash, nth) in previous {
        by_hash.entry(hash).or_default().push_back(nth);
    }
    let mut slots: Vec<Option<u32>> = hashes
        .map(|hash| by_hash.get_mut(&hash).and_then(|q| q.pop_front()))
        .collect();
    let taken: std::collections::HashSet<u32> = slots.iter().flatten().copied().collect();
    let mut free = (0u32..).filter(|n| !taken.contains(n));
    for slot in &mut slots {
        if slot.is_none() {
            *slot = free.next();
        }
    }
    slots.into_iter().flatten().collect()
}

impl ItemTree {
    /// The items of the file whose root is `root`, read from the green
    /// tree without building cursors; `main`'s parts are keyed by their
    /// place.
    pub fn new(root: &SyntaxNode) -> ItemTree {
        ItemTree::after(root, &[])
    }

    /// The items of `root` after an edit of a tree whose parts had the
    /// keys `previous` ([`ItemTree::part_slots`]): a part made of the same
    /// elements as an earlier part (the subtrees an incremental reparse
    /// shared, recognised by address) keeps that part's key, so that a cut
    /// made or removed by the edit renumbers no part after it (their
    /// memos are found again); the other parts take the smallest keys
    /// left free. The keys are identities only: nothing but the memos
    /// depends on them, and a wrong match costs only a re-run.
    pub fn after(root: &SyntaxNode, previous: &[(u64, u32)]) -> ItemTree {
        let mut tree = ItemTree::default();
        let mut seen = Seen::new();
        let mut pieces = None;
        let mut offset = u32::from(root.text_range().start());
        for child in root.green().children() {
            let len = u32::from(child.text_len());
            if let NodeOrToken::Node(node) = child {
                let kind = match kind_of(node.kind()) {
                    MACRO_DEF => Some(ItemKind::Macro),
                    XPR_DEF => Some(ItemKind::Expression),
                    MAIN if tree.main.is_none() => Some(ItemKind::Main),
                    _ => None,
                };
                let name = match kind {
                    Some(ItemKind::Macro | ItemKind::Expression) => name_of(node),
                    _ => None,
                };
                if let Some(kind) = kind
                    && (kind == ItemKind::Main || name.is_some())
                {
                    let split = (kind == ItemKind::Main)
                        .then(|| crate::parts::split_main(node))
                        .flatten();
                    let green = split
                        .as_ref()
                        .map_or_else(|| node.to_owned(), |s| s.skeleton.clone());
                    let id = tree.push(&mut seen, kind, name, green, offset, len);
                    if kind == ItemKind::Main {
                        tree.main = Some(id);
                        pieces = split.map(|s| (offset, s.pieces));
                    }
                }
            }
            offset += len;
        }
        // The parts come after every other item, so that an edit of
        // `main` does not renumber the definitions.
        tree.top_level = tree.items.len();
        let Some((main_offset, pieces)) = pieces else {
            return tree;
        };
        let slots = part_slots(pieces.iter().map(|p| p.hash), previous);
        for (piece, nth) in pieces.into_iter().zip(slots) {
            let len = u32::from(piece.green.text_len());
            let key = ItemKey {
                kind: ItemKind::Part,
                name: None,
                nth,
            };
            let part = tree.push_keyed(key, piece.green, main_offset + piece.offset, len);
            tree.parts.push(part);
            tree.part_hashes.push(piece.hash);
        }
        tree
    }

    /// The key (`nth`) of each part with the hash of its elements'
    /// identities, for [`ItemTree::after`].
    pub fn part_slots(&self) -> PartSlots {
        self.parts
            .iter()
            .zip(&self.part_hashes)
            .map(|(&p, &hash)| (hash, self[p].key.nth))
            .collect()
    }

    /// Adds an item, keyed by its kind, name and place among those.
    fn push(
        &mut self,
        seen: &mut Seen,
        kind: ItemKind,
        name: Option<Name>,
        green: GreenNode,
        offset: u32,
        len: u32,
    ) -> ItemId {
        let nth = seen.entry((kind, name.clone())).or_insert(0);
        let key = ItemKey {
            kind,
            name,
            nth: *nth,
        };
        *nth += 1;
        self.push_keyed(key, green, offset, len)
    }

    /// Adds an item with its key.
    fn push_keyed(&mut self, key: ItemKey, green: GreenNode, offset: u32, len: u32) -> ItemId {
        let id = item_id(self.items.len());
        self.by_key.insert(key.clone(), self.items.len());
        self.items.push(Item {
            key,
            green,
            offset,
            len,
        });
        id
    }

    /// Every item, `main` after all the others (so after its parts, which
    /// its lowering and layout read).
    pub fn main_last(&self) -> impl Iterator<Item = ItemId> + '_ {
        self.iter()
            .map(|(id, _)| id)
            .filter(|&id| Some(id) != self.main)
            .chain(self.main)
    }

    /// `main`'s parts, in source order.
    pub fn parts(&self) -> &[ItemId] {
        &self.parts
    }

    /// `main`, then its parts: the items whose uses are `main`'s.
    pub fn main_items(&self) -> Vec<ItemId> {
        self.main.iter().chain(&self.parts).copied().collect()
    }

    /// The lengths of `main`'s parts, in source order.
    pub fn part_lengths(&self) -> Vec<u32> {
        self.parts.iter().map(|&p| self[p].len).collect()
    }

    /// The significant tokens of item `id` (`main`'s own, placed around
    /// its parts).
    pub fn tokens(&self, id: ItemId) -> TokenTable {
        if Some(id) == self.main {
            TokenTable::with_parts(&self[id].green, &self.part_lengths())
        } else {
            TokenTable::new(&self[id].green)
        }
    }

    /// Every item: the definitions and `main` in source order, then
    /// `main`'s parts in source order.
    pub fn iter(&self) -> impl Iterator<Item = (ItemId, &Item)> + '_ {
        self.items
            .iter()
            .enumerate()
            .map(|(index, item)| (item_id(index), item))
    }

    /// The number of items.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether the file has no item.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The first `main`.
    pub fn main(&self) -> Option<ItemId> {
        self.main
    }

    /// The keys of the items, in the order of [`ItemTree::iter`].
    pub fn keys(&self) -> Vec<ItemKey> {
        self.items.iter().map(|i| i.key.clone()).collect()
    }

    /// The item with key `key`.
    pub fn find(&self, key: &ItemKey) -> Option<ItemId> {
        self.by_key.get(key).map(|&index| item_id(index))
    }

    /// The innermost item whose text contains `offset` (its end
    /// included): a part of `main` rather than `main`.
    pub fn at_offset(&self, offset: u32) -> Option<ItemId> {
        let containing = |items: &[Item]| {
            let index = items
                .partition_point(|item| item.offset <= offset)
                .checked_sub(1)?;
            (offset <= items[index].range().1).then_some(index)
        };
        let (top, parts) = self.items.split_at(self.top_level);
        if let Some(index) = containing(parts) {
            return Some(item_id(self.top_level + index));
        }
        containing(top).map(item_id)
    }

    /// The items that are not parts: the definitions and `main`, in
    /// source order (their ids are `0..top_level_len()`).
    pub fn top_level_len(&self) -> usize {
        self.top_level
    }
}

impl std::ops::Index<ItemId> for ItemTree {
    type Output = Item;
    fn index(&self, id: ItemId) -> &Item {
        &self.items[item_index(id)]
    }
}

/// The id of the item at `index` in source order.
pub fn item_id(index: usize) -> ItemId {
    ItemId::from_raw(la_arena::RawIdx::from_u32(index as u32))
}

/// The source-order index of an item.
pub fn item_index(id: ItemId) -> usize {
    u32::from(id.into_raw()) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parts made of earlier parts' elements keep their keys; new ones
    /// take the keys left free, then new keys.
    #[test]
    fn parts_keep_their_keys_across_cuts() {
        let previous = [(10, 0), (11, 1), (12, 2), (13, 3)];
        // Part 1 split in two: its key is free again, the other half is new.
        let split = part_slots([10, 20, 21, 12, 13].into_iter(), &previous);
        assert_eq!(split, [0, 1, 4, 2, 3]);
        // Parts 1 and 2 merged: one key left unused.
        let merged = part_slots([10, 30, 13].into_iter(), &previous);
        assert_eq!(merged, [0, 1, 3]);
        // Without a previous tree, keys by place.
        assert_eq!(part_slots([5, 6, 7].into_iter(), &[]), [0, 1, 2]);
    }

    #[test]
    fn items_are_named_definitions_and_the_first_main() {
        let text = "def a { jaw <in=1, value=1>; }\n  def { }\ndefxpr a \"a.xpr\"\ndef a {}\nmain { a; }\nmain { }";
        let tree = ItemTree::new(&mimic_syntax::parse(text).syntax_node());
        let keys: Vec<String> = tree
            .iter()
            .map(|(_, i)| {
                format!(
                    "{:?} {:?} {} {:?}",
                    i.kind(),
                    i.name(),
                    i.key.nth,
                    i.range()
                )
            })
            .collect();
        assert_eq!(
            keys,
            [
                "Macro Some(\"a\") 0 (0, 30)",
                "Expression Some(\"a\") 0 (41, 57)",
                "Macro Some(\"a\") 1 (58, 66)",
                "Main None 0 (67, 78)",
                "Part None 0 (73, 77)",
            ]
        );
        assert_eq!(tree.main(), Some(item_id(3)));
        assert_eq!(tree.parts(), [item_id(4)]);
        // Inside a part, the part; in `main` around its parts, `main`.
        assert_eq!(tree.at_offset(75), Some(item_id(4)));
        assert_eq!(tree.at_offset(78), Some(item_id(3)));
        assert_eq!(tree.at_offset(68), Some(item_id(3)));
        assert_eq!(tree.at_offset(45), Some(item_id(1)));
        assert_eq!(tree.at_offset(35), None);
        assert_eq!(item_index(item_id(2)), 2);
        assert_eq!(tree[item_id(0)].syntax().text_range().start(), 0.into());
    }
}
