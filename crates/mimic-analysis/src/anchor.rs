//! Positions that do not move when whitespace or comments change.
//!
//! What lowering finds in an item (its nodes, its diagnostics, their fixes)
//! is placed by *anchors* rather than byte offsets: the start or the end of
//! one of the item's significant tokens (every token but whitespace and
//! comments), counted from the item's first. Anchor `2 * i` is the start of
//! token `i`, `2 * i + 1` its end. Editing trivia leaves every anchor where
//! it was, so the lowering of an item whose code did not change compares
//! equal; the [`TokenTable`] of the item's current text turns anchors into
//! byte offsets when a result is shown.

use mimic_syntax::SyntaxKind;
use rowan::{GreenNodeData, NodeOrToken};

/// An anchor: the start (even) or the end (odd) of a significant token.
pub type Anchor = u32;

/// The anchor at the start of token `index`.
pub fn start_of(index: u32) -> Anchor {
    index * 2
}

/// The anchor at the end of token `index`.
pub fn end_of(index: u32) -> Anchor {
    index * 2 + 1
}

/// The significant tokens of an item with their byte ranges relative to
/// the item's start.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TokenTable {
    starts: Vec<u32>,
    ends: Vec<u32>,
}

impl TokenTable {
    /// The table of the tree `item` (its offsets count from its start).
    pub fn new(item: &GreenNodeData) -> TokenTable {
        TokenTable::with_parts(item, &[])
    }

    /// The table of `main`'s skeleton `item` whose `PART` nodes stand, in
    /// order, for parts of these lengths: the offsets are those of the
    /// whole `main`.
    pub fn with_parts(item: &GreenNodeData, part_lengths: &[u32]) -> TokenTable {
        let mut parts = part_lengths.iter();
        let mut table = TokenTable::default();
        let mut offset = 0u32;
        // Children still to visit, innermost last (an explicit stack: no
        // recursion, however deep the tree).
        let mut stack = vec![item.children()];
        while let Some(children) = stack.last_mut() {
            let Some(child) = children.next() else {
                stack.pop();
                continue;
            };
            match child {
                NodeOrToken::Node(node) if node.kind() == SyntaxKind::PART.into() => {
                    offset += parts.next().copied().unwrap_or(0);
                }
                NodeOrToken::Node(node) => stack.push(node.children()),
                NodeOrToken::Token(token) => {
                    let len = u32::from(token.text_len());
                    let trivia =
                        SyntaxKind::from_raw(token.kind().0).is_some_and(|k| k.is_trivia());
                    if !trivia {
                        table.starts.push(offset);
                        table.ends.push(offset + len);
                    }
                    offset += len;
                }
            }
        }
        table
    }

    /// How many significant tokens the item has.
    pub fn len(&self) -> usize {
        self.starts.len()
    }

    /// Whether the item has no significant token.
    pub fn is_empty(&self) -> bool {
        self.starts.is_empty()
    }

    /// The anchor of a position where something starts: the start of the
    /// first token at or after `offset`.
    pub fn start_anchor(&self, offset: u32) -> Anchor {
        start_of(self.starts.partition_point(|&s| s < offset) as u32)
    }

    /// The anchor of a position where something ends: the end of the last
    /// token that ends at or before `offset` (the item's start when none).
    pub fn end_anchor(&self, offset: u32) -> Anchor {
        match self.ends.partition_point(|&e| e <= offset) {
            0 => start_of(0),
            n => end_of(n as u32 - 1),
        }
    }

    /// The anchors of a range: its start as a start, its end as an end.
    pub fn anchor_range(&self, (start, end): (u32, u32)) -> (Anchor, Anchor) {
        let a = self.start_anchor(start);
        (a, self.end_anchor(end).max(a))
    }

    /// [`TokenTable::anchor_range`], searching forward from token `hint`
    /// (then set to the range's first token): a walk that asks for ranges
    /// in source order pays for the distance walked, not a full search.
    pub fn anchor_range_from(
        &self,
        hint: &mut usize,
        (start, end): (u32, u32),
    ) -> (Anchor, Anchor) {
        let from = (*hint).min(self.starts.len());
        let first = if from > 0 && self.starts[from - 1] >= start {
            self.starts.partition_point(|&s| s < start)
        } else {
            from + gallop(&self.starts[from..], |s| s < start)
        };
        *hint = first;
        let last = first + gallop(&self.ends[first.min(self.ends.len())..], |e| e <= end);
        let a = start_of(first as u32);
        let b = match last {
            0 => start_of(0),
            n => end_of(n as u32 - 1),
        };
        (a, b.max(a))
    }

    /// The byte offset (relative to the item) of an anchor; past the last
    /// token, the end of the last token.
    pub fn offset(&self, anchor: Anchor) -> u32 {
        let index = (anchor / 2) as usize;
        let side = if anchor.is_multiple_of(2) {
            &self.starts
        } else {
            &self.ends
        };
        match side.get(index) {
            Some(&offset) => offset,
            None => self.ends.last().copied().unwrap_or(0),
        }
    }

    /// The byte range (relative to the item) of a range of anchors.
    pub fn range(&self, (start, end): (Anchor, Anchor)) -> (u32, u32) {
        let a = self.offset(start);
        (a, self.offset(end).max(a))
    }
}

/// The partition point of `pred` in `slice` (true for a prefix), found by
/// doubling steps from the start, then a binary search.
fn gallop(slice: &[u32], pred: impl Fn(u32) -> bool) -> usize {
    let mut lo = 0;
    let mut step = 1;
    while lo + step <= slice.len() && pred(slice[lo + step - 1]) {
        lo += step;
        step *= 2;
    }
    let hi = (lo + step).min(slice.len());
    lo + slice[lo..hi].partition_point(|&x| pred(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> TokenTable {
        TokenTable::new(mimic_syntax::parse(text).green())
    }

    #[test]
    fn anchors_survive_trivia() {
        let a = table("main { jaw <in=1, value=1>; }");
        let b = table("main {\n  // a comment\n  jaw <in=1,value=1>;\n}");
        // `jaw` is token 2 in both; its range moves, its anchors do not.
        assert_eq!(a.anchor_range((7, 10)), (start_of(2), end_of(2)));
        assert_eq!(b.anchor_range((24, 27)), (start_of(2), end_of(2)));
        assert_eq!(b.range((start_of(2), end_of(2))), (24, 27));
        // Adjacent tokens: `<in` starts `in`, ends at `<`.
        assert_eq!(a.start_anchor(12), start_of(4));
        assert_eq!(a.end_anchor(12), end_of(3));
        assert_eq!(a.offset(start_of(99)), 29);
    }

    #[test]
    fn searches_from_a_hint_agree_with_full_searches() {
        let text = "main { jaw <in=1, value=1>; [ brow <min=0,max=1,period=2>; ] }";
        let t = table(text);
        let mut hint = 0;
        for start in 0..text.len() as u32 {
            for end in [start, start + 3, start + 20, text.len() as u32] {
                let mut h = hint;
                assert_eq!(
                    t.anchor_range_from(&mut h, (start, end)),
                    t.anchor_range((start, end)),
                    "{start}..{end} from {hint}"
                );
                // Backwards hints fall back to a full search.
                let mut far = t.len();
                assert_eq!(
                    t.anchor_range_from(&mut far, (start, end)),
                    t.anchor_range((start, end))
                );
            }
            hint = t.start_anchor(start) as usize / 2;
        }
    }
}
