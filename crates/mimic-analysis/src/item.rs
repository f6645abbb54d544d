//! Items: every named definition and `main` is analysed on its own, from
//! its own syntax tree, so that an edit of one item leaves the results of
//! the others as they were.
//!
//! An item's tree is rooted at the item ([`Item::syntax`]): the ranges in
//! it count from the item's start, and its green node does not depend on
//! where the item stands in the file. [`ItemKey`] names an item across
//! edits (its kind, its name and how many items of the same kind and name
//! come before it); [`ItemId`] is its index in the file's [`ItemTree`].

use la_arena::Idx;
use mimic_syntax::SyntaxKind::{self, *};
use mimic_syntax::SyntaxNode;
use rowan::{GreenNode, NodeOrToken};

use crate::resolved::Name;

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
}

/// An item's identity across edits: inserting, removing or editing other
/// items does not change it.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ItemKey {
    /// What the item is.
    pub kind: ItemKind,
    /// The defined name (`None` for `main`).
    pub name: Option<Name>,
    /// How many earlier items have the same kind and name.
    pub nth: u32,
}

/// One item: its tree and where it stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Item {
    /// Its identity.
    pub key: ItemKey,
    /// Its syntax tree (position-independent).
    pub green: GreenNode,
    /// The byte offset of its first character in the file.
    pub offset: u32,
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
        (self.offset, self.offset + u32::from(self.green.text_len()))
    }

    /// The item's tree, rooted at the item: its ranges count from the
    /// item's start.
    pub fn syntax(&self) -> SyntaxNode {
        SyntaxNode::new_root(self.green.clone())
    }
}

/// The items of a file in source order: the definitions that have a name
/// and the first `main` (a nameless definition or a second `main` is a
/// syntax error already and is not analysed).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ItemTree {
    items: Vec<Item>,
    main: Option<ItemId>,
    by_key: std::collections::HashMap<ItemKey, usize>,
}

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

impl ItemTree {
    /// The items of the file whose root is `root`, read from the green
    /// tree without building cursors.
    pub fn new(root: &SyntaxNode) -> ItemTree {
        let mut tree = ItemTree::default();
        let mut seen: std::collections::HashMap<(ItemKind, Option<Name>), u32> =
            std::collections::HashMap::new();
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
                    let nth = seen.entry((kind, name.clone())).or_insert(0);
                    let key = ItemKey {
                        kind,
                        name,
                        nth: *nth,
                    };
                    *nth += 1;
                    let id = item_id(tree.items.len());
                    tree.by_key.insert(key.clone(), tree.items.len());
                    tree.items.push(Item {
                        key,
                        green: node.to_owned(),
                        offset,
                    });
                    if kind == ItemKind::Main {
                        tree.main = Some(id);
                    }
                }
            }
            offset += len;
        }
        tree
    }

    /// Every item, in source order.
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

    /// The keys of the items, in source order.
    pub fn keys(&self) -> Vec<ItemKey> {
        self.items.iter().map(|i| i.key.clone()).collect()
    }

    /// The item with key `key`.
    pub fn find(&self, key: &ItemKey) -> Option<ItemId> {
        self.by_key.get(key).map(|&index| item_id(index))
    }

    /// The item whose text contains `offset` (its end included).
    pub fn at_offset(&self, offset: u32) -> Option<ItemId> {
        let items = &self.items;
        let after = items.partition_point(|item| item.offset <= offset);
        let index = after.checked_sub(1)?;
        let item = &items[index];
        (offset <= item.range().1).then(|| item_id(index))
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
            ]
        );
        assert_eq!(tree.main(), Some(item_id(3)));
        assert_eq!(tree.at_offset(45), Some(item_id(1)));
        assert_eq!(tree.at_offset(35), None);
        assert_eq!(item_index(item_id(2)), 2);
        assert_eq!(tree[item_id(0)].syntax().text_range().start(), 0.into());
    }
}
