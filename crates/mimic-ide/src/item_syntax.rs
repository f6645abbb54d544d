//! An item's tree as the item queries compare it: [`ItemGreen`] exactly
//! (whitespace included, for the token table), [`ItemCode`] without its
//! trivia (for lowering, which ignores whitespace and comments). Both
//! recognise shared subtrees by address, so a tree that an incremental
//! reparse left untouched compares in constant time.

use mimic_syntax::SyntaxKind;
use rowan::{Children, GreenNode, GreenNodeData, NodeOrToken};

/// An item's tree (`None` when the file has no such item), equal when
/// its text is.
#[derive(Clone, Debug)]
pub(crate) struct ItemGreen(pub(crate) Option<GreenNode>);

impl PartialEq for ItemGreen {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => same_tree(a, b),
            (None, None) => true,
            _ => false,
        }
    }
}

impl Eq for ItemGreen {}

/// An item's tree, equal when its code is: the same nodes and the same
/// significant tokens, whatever whitespace and comments lie between them.
#[derive(Clone, Debug)]
pub(crate) struct ItemCode(pub(crate) Option<GreenNode>);

impl PartialEq for ItemCode {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (Some(a), Some(b)) => same_code(a, b),
            (None, None) => true,
            _ => false,
        }
    }
}

impl Eq for ItemCode {}

fn is_trivia(kind: rowan::SyntaxKind) -> bool {
    SyntaxKind::from_raw(kind.0).is_some_and(SyntaxKind::is_trivia)
}

/// Whether two trees are equal (an explicit stack: no recursion).
fn same_tree(a: &GreenNodeData, b: &GreenNodeData) -> bool {
    let mut stack = vec![(a, b)];
    while let Some((a, b)) = stack.pop() {
        if std::ptr::eq(a, b) {
            continue;
        }
        if a.kind() != b.kind()
            || a.text_len() != b.text_len()
            || a.children().len() != b.children().len()
        {
            return false;
        }
        for pair in a.children().zip(b.children()) {
            match pair {
                (NodeOrToken::Node(x), NodeOrToken::Node(y)) => stack.push((x, y)),
                (NodeOrToken::Token(x), NodeOrToken::Token(y)) => {
                    if x.kind() != y.kind() || x.text() != y.text() {
                        return false;
                    }
                }
                _ => return false,
            }
        }
    }
    true
}

/// One step of a walk over a tree's code.
#[derive(PartialEq)]
enum Step<'a> {
    /// A node starts.
    Enter(&'a GreenNodeData),
    /// The innermost open node ends.
    Leave,
    /// A significant token.
    Token(rowan::SyntaxKind, &'a str),
}

/// A pre-order walk over the nodes and significant tokens of a tree.
struct Walk<'a> {
    stack: Vec<Children<'a>>,
}

impl<'a> Walk<'a> {
    fn new(root: &'a GreenNodeData) -> Walk<'a> {
        Walk {
            stack: vec![root.children()],
        }
    }

    /// The next step; entering a node does not descend into it until
    /// [`Walk::descend`] is called.
    fn next(&mut self) -> Option<Step<'a>> {
        loop {
            let children = self.stack.last_mut()?;
            match children.next() {
                None => {
                    self.stack.pop();
                    return Some(Step::Leave);
                }
                Some(NodeOrToken::Node(node)) => return Some(Step::Enter(node)),
                Some(NodeOrToken::Token(token)) if !is_trivia(token.kind()) => {
                    return Some(Step::Token(token.kind(), token.text()));
                }
                Some(NodeOrToken::Token(_)) => {}
            }
        }
    }

    fn descend(&mut self, node: &'a GreenNodeData) {
        self.stack.push(node.children());
    }
}

/// Whether two trees have the same code.
fn same_code(a: &GreenNodeData, b: &GreenNodeData) -> bool {
    if std::ptr::eq(a, b) {
        return true;
    }
    if a.kind() != b.kind() {
        return false;
    }
    let (mut x, mut y) = (Walk::new(a), Walk::new(b));
    loop {
        match (x.next(), y.next()) {
            (None, None) => return true,
            (Some(Step::Enter(m)), Some(Step::Enter(n))) => {
                if std::ptr::eq(m, n) {
                    continue;
                }
                if m.kind() != n.kind() {
                    return false;
                }
                x.descend(m);
                y.descend(n);
            }
            (p, q) if p == q => {}
            _ => return false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn green(text: &str) -> GreenNode {
        mimic_syntax::parse(text).green().clone()
    }

    #[test]
    fn code_ignores_trivia_and_tree_does_not() {
        let a = green("def a { jaw <in=1, value=1>; }");
        let b = green("def a {\n  // a comment\n  jaw <in=1,value=1>;\n}");
        let c = green("def a { jaw <in=1, value=2>; }");
        let d = green("def a { jaw <in=1> <value=1>; }");
        assert_eq!(ItemCode(Some(a.clone())), ItemCode(Some(b.clone())));
        assert_ne!(ItemCode(Some(a.clone())), ItemCode(Some(c.clone())));
        assert_ne!(ItemCode(Some(a.clone())), ItemCode(Some(d)));
        assert_ne!(ItemGreen(Some(a.clone())), ItemGreen(Some(b)));
        assert_ne!(ItemGreen(Some(a.clone())), ItemGreen(Some(c)));
        assert_eq!(
            ItemGreen(Some(a.clone())),
            ItemGreen(Some(green("def a { jaw <in=1, value=1>; }")))
        );
        assert_ne!(ItemGreen(Some(a)), ItemGreen(None));
    }
}
