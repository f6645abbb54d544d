//! The reparse of a run of a group's elements: an edit that lies between
//! the actions of a `{ }` or `[ ]` — a line added, an action deleted or
//! pasted — is parsed as a group of just the actions around it, and those
//! are spliced into the old group in place of the old ones. The smallest
//! enclosing block would be the whole group, which for `main`'s group is
//! nearly the whole file.
//!
//! The group's loop parses each action from the kind of its first token,
//! so the actions after the run are parsed as before as long as the run
//! starts after the last token of an action (or the group's opener) and
//! ends before the first token of one (or the closer), no token crosses
//! those bounds, and nothing in or next to the run is an error (errors
//! depend on the tokens around them): the old run has no error touching
//! it, and the new one, parsed between the group's brackets, has none.

use rowan::{GreenNodeData, GreenTokenData, NodeOrToken, TextRange, TextSize};

use crate::SyntaxKind::{self, *};
use crate::lexer::tokenize;
use crate::reparse::{Context, Shift, parse_fragment};
use crate::{Code, Edit, Parse, SyntaxNode};

/// Tokens after which the lexer starts afresh whatever follows: the last
/// token of an action without errors, or a group's opener.
const ENDS: [SyntaxKind; 6] = [L_BRACE, L_BRACK, SEMICOLON, R_BRACE, R_BRACK, R_PAREN];

/// The parse of `new_text` with the run of elements of one group around
/// `edit` parsed again, if the edit lies between the actions of a group.
pub(crate) fn reparse_elements(
    old: &Parse,
    root: &SyntaxNode,
    edit: &Edit,
    new_text: &str,
) -> Option<(Parse, SyntaxKind)> {
    let group = match root.covering_element(edit.delete) {
        NodeOrToken::Node(node) => node,
        NodeOrToken::Token(token) => token.parent()?,
    };
    let (opener, closer) = match group.kind() {
        SEQUENCE => (L_BRACE, R_BRACE),
        PARALLEL => (L_BRACK, R_BRACK),
        _ => return None,
    };
    // The group's children read from its green node: no cursor per child
    // (`main`'s group may have tens of thousands).
    let green = group.green();
    let mut at = group.text_range().start();
    let children: Vec<Child<'_>> = green
        .children()
        .map(|element| {
            let range = TextRange::at(at, element.text_len());
            at = range.end();
            Child { range, element }
        })
        .collect();
    let (first, last) = (children.first()?, children.last()?);
    if first.kind() != opener || last.kind() != closer || children.len() < 2 {
        return None;
    }
    let (start, end) = (edit.delete.start(), edit.delete.end());
    // The elements the edit touches, with the trivia around them (not the
    // brackets: an edit next to one touches them too).
    let mut lo = children.iter().position(|c| c.range.end() >= start)?.max(1);
    let mut hi = children
        .iter()
        .rposition(|c| c.range.start() <= end)?
        .min(children.len() - 2);
    while lo > 0 && children[lo - 1].kind().is_trivia() {
        lo -= 1;
    }
    while hi + 1 < children.len() && children[hi + 1].kind().is_trivia() {
        hi += 1;
    }
    if lo == 0 || hi + 1 >= children.len() || lo > hi {
        return None;
    }
    let before = last_token_kind(children[lo - 1].element)?;
    let next = &children[hi + 1];
    if !ENDS.contains(&before) || !(next.kind() == closer || next.element.as_node().is_some()) {
        return None;
    }
    let region = TextRange::new(children[lo].range.start(), children[hi].range.end());
    if start < region.start() || end > region.end() {
        return None;
    }
    let errors = old.errors();
    if errors
        .iter()
        .any(|e| e.range.start() <= region.end() && e.range.end() >= region.start())
    {
        return None;
    }
    let new_end =
        (region.end() + TextSize::of(edit.insert.as_str())).checked_sub(edit.delete.len())?;
    let new_region = new_text.get(usize::from(region.start())..usize::from(new_end))?;
    let open_text = opener.fixed_text()?;
    let close_text = closer.fixed_text()?;
    let fragment = format!("{open_text}{new_region}{close_text}");
    let lexed = tokenize(&fragment);
    // The run's last token must not join the first token after it.
    // (An empty run leaves the opener there, which cannot join either.)
    let last_new = *lexed.kinds.get(lexed.kinds.len().checked_sub(2)?)?;
    if !lexed.errors.is_empty() || !(last_new == WHITESPACE || ENDS.contains(&last_new)) {
        return None;
    }
    let (fragment_green, mut new_errors) =
        parse_fragment(&lexed, group.kind(), &Context::of(&group))?;
    // A run without actions is an "empty group" alone, not in a group that
    // has actions outside it.
    let actions_outside = children[..lo]
        .iter()
        .chain(&children[hi + 1..])
        .any(|c| c.element.as_node().is_some());
    let whole = TextRange::up_to(TextSize::of(fragment.as_str()));
    new_errors.retain(|e| !(actions_outside && e.code == Code::EmptyGroup && e.range == whole));
    if !new_errors.is_empty() {
        return None;
    }
    let kids: Vec<_> = fragment_green.children().map(|c| c.to_owned()).collect();
    let inner = kids.get(1..kids.len().checked_sub(1)?)?;
    if kids.first().map(|k| k.kind()) != Some(opener.into())
        || kids.last().map(|k| k.kind()) != Some(closer.into())
    {
        return None;
    }
    let new_group = green.splice_children(lo..hi + 1, inner.iter().cloned());
    // No error touches the region: those before it stay, those after move.
    let shift = Shift {
        keep_until: region.start(),
        old_end: region.end(),
        new_end,
    };
    let errors = errors
        .iter()
        .map(|e| shift.error(e))
        .collect::<Option<Vec<_>>>()?;
    Some((
        Parse {
            green: group.replace_with(new_group),
            errors: errors.into(),
        },
        group.kind(),
    ))
}

/// One child of the group, placed.
struct Child<'a> {
    range: TextRange,
    element: NodeOrToken<&'a GreenNodeData, &'a GreenTokenData>,
}

impl Child<'_> {
    fn kind(&self) -> SyntaxKind {
        kind_of(self.element.kind())
    }
}

fn kind_of(raw: rowan::SyntaxKind) -> SyntaxKind {
    SyntaxKind::from_raw(raw.0).unwrap_or(ERROR)
}

/// The kind of the last token of `element` (a token's own kind).
fn last_token_kind<'a>(
    mut element: NodeOrToken<&'a GreenNodeData, &'a GreenTokenData>,
) -> Option<SyntaxKind> {
    loop {
        match element {
            NodeOrToken::Token(token) => return Some(kind_of(token.kind())),
            NodeOrToken::Node(node) => element = node.children().next_back()?,
        }
    }
}
