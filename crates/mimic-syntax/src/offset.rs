//! The token at an offset, found by binary search at every level of the
//! tree: rowan's `token_at_offset` scans each node's children in order,
//! which costs the length of `main`'s group (tens of thousands of
//! actions) on every hover or completion in a long program.

use rowan::{NodeOrToken, TextRange, TextSize, TokenAtOffset};

use crate::{SyntaxNode, SyntaxToken};

/// The token(s) at `offset` in `node`: as rowan's
/// `SyntaxNode::token_at_offset` (`Between` at the boundary of two
/// tokens, `None` outside the node or in an empty one), in logarithmic
/// time per level.
pub fn token_at_offset(node: &SyntaxNode, offset: TextSize) -> TokenAtOffset<SyntaxToken> {
    let range = node.text_range();
    if range.is_empty() || offset < range.start() || offset > range.end() {
        return TokenAtOffset::None;
    }
    let one = TextSize::from(1);
    let left = (offset > range.start())
        .then(|| token_covering(node, TextRange::new(offset - one, offset)));
    let right =
        (offset < range.end()).then(|| token_covering(node, TextRange::new(offset, offset + one)));
    match (left.flatten(), right.flatten()) {
        (Some(l), Some(r)) if l == r => TokenAtOffset::Single(l),
        (Some(l), Some(r)) => TokenAtOffset::Between(l, r),
        (Some(t), None) | (None, Some(t)) => TokenAtOffset::Single(t),
        (None, None) => TokenAtOffset::None,
    }
}

/// The token whose range holds the non-empty `range` (one character).
fn token_covering(node: &SyntaxNode, range: TextRange) -> Option<SyntaxToken> {
    let mut node = node.clone();
    loop {
        match node.child_or_token_at_range(range)? {
            NodeOrToken::Token(token) => return Some(token),
            NodeOrToken::Node(child) => node = child,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_tokens_as_rowan_at_every_offset() {
        let texts = [
            "def blink { eyelid <in=0.1, out=0.1, value=1>; }\nmain {\n  blink; // x\n  [ jaw <in=1,value=0.5>; brow ( 0 1; 1 2; ) ]\n}\n",
            "main { jaw <in=1 value=; [ } ] /* open",
            "",
            "x",
            "\r\n  main\t{}",
        ];
        for text in texts {
            let root = crate::parse(text).syntax_node();
            for offset in 0..=text.len() as u32 {
                let offset = TextSize::from(offset);
                let ours: Vec<_> = token_at_offset(&root, offset).collect();
                let rowans: Vec<_> = root.token_at_offset(offset).collect();
                assert_eq!(ours, rowans, "{text:?} at {offset:?}");
            }
        }
    }
}
