//! Incremental reparsing: the parse of a text after one edit, built from the
//! parse before it by re-lexing one token or re-parsing one block, and
//! always identical to a parse from scratch.
//!
//! Four paths, tried in order (see `docs/architecture.md`):
//!
//! 1. **Token.** The edit stays inside one whitespace, comment, name, number
//!    or string token, the new text is one token of the same kind, it does
//!    not merge with its neighbours (the tokens around it are lexed again
//!    with it), a line break is neither added to nor removed from trivia,
//!    and no error message quotes the token. The grammar only looks at kinds
//!    and line breaks, so it would decide exactly as before.
//! 2. **Block.** The smallest enclosing `{ }`, `[ ]`, `< >`, `( ; )`,
//!    definition or `main` whose new text, lexed alone, starts with the same
//!    token and ends with punctuation (so no token crosses its bounds) is
//!    parsed alone by the grammar function that built it, with the groups
//!    around it open (and, after a keyword, the next token's kind kept: the
//!    enclosing grammar looks at it). The parser notes any look at the end of the fragment
//!    or before its start (EOF, the text length, the previous token): the
//!    fragment must be parsed without one, and must consume every token,
//!    so it makes the decisions the full parse makes. The new subtree
//!    replaces the old one.
//! 3. **Elements** (`reparse_list.rs`, tried before the block): an edit
//!    between the actions of a group re-parses the run of actions around
//!    it and splices them into the old group.
//! 4. **Full.** Anything else is parsed from scratch.
//!
//! Errors outside the reparsed region are kept, those after it shifted by
//! the edit's length change; the region's errors come from its reparse. At
//! one offset the parser's errors precede the lexer's and, among the
//! parser's, the enclosing construct's come first: the merge keeps that
//! order, and gives up (full parse) when the old list does not split as
//! expected.

use rowan::{Direction, GreenNode, GreenToken, NodeOrToken, TextRange, TextSize};

use crate::SyntaxKind::{self, *};
use crate::error::SyntaxError;
use crate::lexer::{Lexed, tokenize};
use crate::parser::Parser;
use crate::{Parse, SyntaxNode, SyntaxToken, action, grammar, merge_errors};

/// One edit of a text: the bytes `delete` are replaced by `insert`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Edit {
    /// The range of the old text that is replaced (empty for an insertion).
    pub delete: TextRange,
    /// The text put in its place (empty for a deletion).
    pub insert: String,
}

impl Edit {
    /// Replaces `delete` by `insert`.
    pub fn new(delete: TextRange, insert: impl Into<String>) -> Edit {
        Edit {
            delete,
            insert: insert.into(),
        }
    }

    /// `text` with the edit applied; `None` if the range is not inside the
    /// text or does not fall on character boundaries.
    pub fn apply(&self, text: &str) -> Option<String> {
        let start = usize::from(self.delete.start());
        let end = usize::from(self.delete.end());
        let (before, after) = (text.get(..start)?, text.get(end..)?);
        let mut out = String::with_capacity(before.len() + self.insert.len() + after.len());
        out.push_str(before);
        out.push_str(&self.insert);
        out.push_str(after);
        Some(out)
    }
}

/// How [`Parse::reparse`] built its result.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Reparsed {
    /// One token was lexed again and replaced.
    Token,
    /// One node of this kind was parsed again and replaced.
    Block(SyntaxKind),
    /// A run of the actions of a group of this kind was parsed again and
    /// spliced into it.
    Elements(SyntaxKind),
    /// The whole text was parsed again.
    Full,
}

/// Kinds of tokens whose text the grammar never looks at (beyond line breaks).
const TOKEN_KINDS: [SyntaxKind; 6] = [
    WHITESPACE,
    LINE_COMMENT,
    BLOCK_COMMENT,
    IDENT,
    NUMBER,
    STRING,
];

/// Nodes built by one grammar function that the reparser can call alone.
const BLOCK_KINDS: [SyntaxKind; 7] = [
    SEQUENCE, PARALLEL, PARAM_LIST, KEYFRAMES, MACRO_DEF, XPR_DEF, MAIN,
];

/// The first tokens a block may start with: neither can join the token before.
const OPENERS: [SyntaxKind; 7] = [
    L_BRACE, L_BRACK, L_ANGLE, L_PAREN, DEF_KW, DEFXPR_KW, MAIN_KW,
];

/// How many enclosing blocks are tried before parsing the whole text.
const MAX_BLOCKS: usize = 4;

/// How far (in bytes) the lexer may look past the end of a token before it
/// decides where the token ends (`1e+` needs three): the tokens this close
/// to an edited token are lexed again with it.
const LEXER_REACH: u32 = 8;

impl Parse {
    /// The parse of `new_text`, which must be this parse's text with `edit`
    /// applied, and which path built it. The result is always equal to
    /// [`crate::parse`]`(new_text)` (tree and errors); when the edit does not
    /// fit this parse (its range is not in the old text, or the lengths do
    /// not add up), `new_text` is parsed from scratch.
    pub fn reparse(&self, edit: &Edit, new_text: &str) -> (Parse, Reparsed) {
        if fits(self, edit, new_text) {
            let root = self.syntax_node();
            if let Some(parse) = reparse_token(self, &root, edit) {
                return (parse, Reparsed::Token);
            }
            if let Some((parse, kind)) =
                crate::reparse_list::reparse_elements(self, &root, edit, new_text)
            {
                return (parse, Reparsed::Elements(kind));
            }
            if let Some((parse, kind)) = reparse_block(self, &root, edit, new_text) {
                return (parse, Reparsed::Block(kind));
            }
        }
        (crate::parse(new_text), Reparsed::Full)
    }
}

/// Whether `edit` turns a text of this parse's length into one of
/// `new_text`'s, with the inserted text where the edit puts it.
fn fits(old: &Parse, edit: &Edit, new_text: &str) -> bool {
    let old_len = u64::from(u32::from(old.green.text_len()));
    let start = usize::from(edit.delete.start());
    u64::from(u32::from(edit.delete.end())) <= old_len
        && u32::try_from(new_text.len()).is_ok()
        && new_text.len() as u64 + u64::from(u32::from(edit.delete.len()))
            == old_len + edit.insert.len() as u64
        && new_text.get(start..start + edit.insert.len()) == Some(edit.insert.as_str())
}

/// Maps old offsets to new ones around a changed region: kept up to
/// `keep_until`, moved by the length change from `old_end` on, and unknown
/// in between.
pub(crate) struct Shift {
    pub(crate) keep_until: TextSize,
    pub(crate) old_end: TextSize,
    pub(crate) new_end: TextSize,
}

impl Shift {
    fn offset(&self, offset: TextSize) -> Option<TextSize> {
        if offset <= self.keep_until {
            Some(offset)
        } else if offset >= self.old_end {
            Some(offset - self.old_end + self.new_end)
        } else {
            None
        }
    }

    pub(crate) fn error(&self, error: &SyntaxError) -> Option<SyntaxError> {
        let start = self.offset(error.range.start())?;
        let end = self.offset(error.range.end())?;
        Some(SyntaxError {
            range: TextRange::new(start, end),
            ..error.clone()
        })
    }
}

/// `errors` (relative to a fragment) moved to start at `base`.
fn rebased(errors: Vec<SyntaxError>, base: TextSize) -> Vec<SyntaxError> {
    errors
        .into_iter()
        .map(|e| SyntaxError {
            range: e.range + base,
            ..e
        })
        .collect()
}

/// The new error list: `errors` split at the region `[start, old_end)` of
/// old offsets. The errors starting in it must be the enclosing
/// constructs' errors at `start` followed by `old_region` (the region's
/// own, recomputed); they are replaced by the enclosing ones and
/// `new_region`, and the others go through `shift`.
fn merge_region(
    errors: &[SyntaxError],
    start: TextSize,
    shift: &Shift,
    old_region: &[SyntaxError],
    new_region: Vec<SyntaxError>,
) -> Option<Vec<SyntaxError>> {
    let i0 = errors.partition_point(|e| e.range.start() < start);
    let i1 = errors.partition_point(|e| e.range.start() < shift.old_end);
    let inside = &errors[i0..i1];
    let enclosing = inside.strip_suffix(old_region)?;
    if enclosing.iter().any(|e| e.range.start() != start) {
        return None;
    }
    let mut out =
        Vec::with_capacity(errors.len() - inside.len() + enclosing.len() + new_region.len());
    for error in errors[..i0].iter().chain(enclosing) {
        out.push(shift.error(error)?);
    }
    out.extend(new_region);
    for error in &errors[i1..] {
        out.push(shift.error(error)?);
    }
    Some(out)
}

// ----- path 1: one token -----

fn reparse_token(old: &Parse, root: &SyntaxNode, edit: &Edit) -> Option<Parse> {
    if edit.delete.is_empty() {
        // An insertion between two tokens may extend either (the left one
        // first). `covering_element` finds a token by binary search, where
        // `token_at_offset` scans the children of wide groups.
        let offset = edit.delete.start();
        let found = match root.covering_element(edit.delete) {
            NodeOrToken::Token(token) => token,
            NodeOrToken::Node(node) => node.first_token()?,
        };
        let range = found.text_range();
        let (left, right) = if range.start() == offset && range.end() != offset {
            (found.prev_token(), Some(found))
        } else if range.end() == offset {
            (Some(found.clone()), found.next_token())
        } else {
            (Some(found), None)
        };
        left.and_then(|t| reparse_one_token(old, &t, edit))
            .or_else(|| right.and_then(|t| reparse_one_token(old, &t, edit)))
    } else {
        match root.covering_element(edit.delete) {
            NodeOrToken::Token(token) => reparse_one_token(old, &token, edit),
            NodeOrToken::Node(_) => None,
        }
    }
}

fn reparse_one_token(old: &Parse, token: &SyntaxToken, edit: &Edit) -> Option<Parse> {
    let kind = token.kind();
    let range = token.text_range();
    // Bare file names (in `defxpr`) quote the text of every token in them.
    if !TOKEN_KINDS.contains(&kind)
        || !range.contains_range(edit.delete)
        || token.parent_ancestors().any(|n| n.kind() == XPR_DEF)
    {
        return None;
    }
    let old_text = token.text();
    let local = edit.delete - range.start();
    let mut new_text = String::with_capacity(old_text.len() + edit.insert.len());
    new_text.push_str(old_text.get(..usize::from(local.start()))?);
    new_text.push_str(&edit.insert);
    new_text.push_str(old_text.get(usize::from(local.end())..)?);
    if kind.is_trivia() && old_text.contains('\n') != new_text.contains('\n') {
        // `newline_before_current` decides by line breaks in trivia.
        return None;
    }
    if matches!(kind, IDENT | NUMBER | STRING) && quoted_in_errors(old.errors(), kind, old_text) {
        return None;
    }
    let alone = tokenize(&new_text);
    if alone.len() != 1 || alone.kinds[0] != kind {
        return None;
    }
    if !neighbours_unchanged(token, &new_text) {
        return None;
    }
    let new_end = range.start() + TextSize::of(new_text.as_str());
    let shift = Shift {
        keep_until: range.start(),
        old_end: range.end(),
        new_end,
    };
    let old_lexer_errors = rebased(tokenize(old_text).errors, range.start());
    let new_lexer_errors = rebased(alone.errors, range.start());
    let errors = merge_region(
        old.errors(),
        range.start(),
        &shift,
        &old_lexer_errors,
        new_lexer_errors,
    )?;
    let green = token.replace_with(GreenToken::new(kind.into(), &new_text));
    Some(Parse {
        green,
        errors: errors.into(),
    })
}

/// Whether an error message may quote the token `text` of `kind`: the
/// parser quotes names, numbers and strings the way `parser::describe`
/// does (its first 24 characters, after a backquote or after `string `),
/// and the name of an action missing its `;` in backquotes.
fn quoted_in_errors(errors: &[SyntaxError], kind: SyntaxKind, text: &str) -> bool {
    let short: String = text.chars().take(24).collect();
    let needle = if kind == STRING {
        format!("string {short}")
    } else {
        format!("`{short}")
    };
    errors.iter().any(|e| {
        e.message.contains(&needle) || e.help.as_deref().is_some_and(|h| h.contains(&needle))
    })
}

/// Whether the tokens within [`LEXER_REACH`] of `token`, lexed again with
/// its new text, keep their kinds and lengths (and the new text stays one
/// token): then the edit cannot have joined or split tokens.
fn neighbours_unchanged(token: &SyntaxToken, new_text: &str) -> bool {
    let range = token.text_range();
    let mut first = token.clone();
    while first.text_range().start() + TextSize::new(LEXER_REACH) > range.start() {
        match first.prev_token() {
            Some(prev) => first = prev,
            None => break,
        }
    }
    let mut window = String::new();
    let mut expected = Vec::new();
    let mut current = Some(first);
    while let Some(t) = current {
        if t == *token {
            window.push_str(new_text);
            expected.push((t.kind(), TextSize::of(new_text)));
        } else {
            window.push_str(t.text());
            expected.push((t.kind(), t.text_range().len()));
        }
        if t.text_range().start() > range.end() + TextSize::new(LEXER_REACH) {
            break;
        }
        current = t.next_token();
    }
    let lexed = tokenize(&window);
    lexed.len() == expected.len()
        && (0..lexed.len()).all(|i| (lexed.kinds[i], lexed.range(i).len()) == expected[i])
}

// ----- path 2: one block -----

/// What the parser knows when it reaches a block: the groups open around
/// it, and (for definitions) whether `main` came before.
pub(crate) struct Context {
    open: Vec<SyntaxKind>,
    after_main: bool,
}

impl Context {
    pub(crate) fn of(node: &SyntaxNode) -> Context {
        let mut open: Vec<SyntaxKind> = node
            .ancestors()
            .skip(1)
            .filter_map(|a| match a.kind() {
                SEQUENCE => Some(R_BRACE),
                PARALLEL => Some(R_BRACK),
                _ => None,
            })
            .collect();
        open.reverse();
        let after_main = node
            .siblings(Direction::Prev)
            .skip(1)
            .any(|s| s.kind() == MAIN);
        Context { open, after_main }
    }
}

fn reparse_block(
    old: &Parse,
    root: &SyntaxNode,
    edit: &Edit,
    new_text: &str,
) -> Option<(Parse, SyntaxKind)> {
    let start = match root.covering_element(edit.delete) {
        NodeOrToken::Node(node) => node,
        NodeOrToken::Token(token) => token.parent()?,
    };
    start
        .ancestors()
        .filter(|n| BLOCK_KINDS.contains(&n.kind()))
        .take(MAX_BLOCKS)
        .find_map(|node| reparse_node(old, &node, edit, new_text).map(|parse| (parse, node.kind())))
}

fn reparse_node(old: &Parse, node: &SyntaxNode, edit: &Edit, new_text: &str) -> Option<Parse> {
    let range = node.text_range();
    let first = node.first_token()?;
    let last = node.last_token()?;
    if !OPENERS.contains(&first.kind()) || !last.kind().is_punct() {
        return None;
    }
    // A parameter list tells its caller whether it was closed (it was if,
    // and only if, it ends with `>`); the new one must be too.
    if node.kind() == PARAM_LIST && last.kind() != R_ANGLE {
        return None;
    }
    let new_end =
        (range.end() + TextSize::of(edit.insert.as_str())).checked_sub(edit.delete.len())?;
    let block_text = new_text.get(usize::from(range.start())..usize::from(new_end))?;
    let lexed = tokenize(block_text);
    if lexed.kinds.first() != Some(&first.kind()) || !lexed.kinds.last()?.is_punct() {
        return None;
    }
    // At a keyword the enclosing grammar looks one token further (is it a
    // keyword used as a definition's name?): that token's kind must stay.
    if first.kind().is_keyword() {
        let old_second = std::iter::successors(first.next_token(), SyntaxToken::next_token)
            .find(|t| !t.kind().is_trivia() && t.kind() != ERROR_TOKEN)
            .filter(|t| t.text_range().end() <= range.end())
            .map(|t| t.kind());
        if lexed.sig_kinds.get(1).copied() != old_second {
            return None;
        }
    }
    let context = Context::of(node);
    let (green, new_errors) = parse_fragment(&lexed, node.kind(), &context)?;
    let new_len = TextSize::of(block_text);
    if new_errors.iter().any(|e| e.range.start() >= new_len) {
        return None;
    }
    let errors = old.errors();
    // The old parse of the block may have looked past it (its errors may
    // then be at its end, at the next significant token or at the end of
    // the text): its errors are recomputed unless no error is at any of
    // these places, and it must not have looked outside.
    let next_sig = std::iter::successors(last.next_token(), SyntaxToken::next_token)
        .find(|t| !t.kind().is_trivia() && t.kind() != ERROR_TOKEN)
        .map_or(old.green.text_len(), |t| t.text_range().start());
    let i0 = errors.partition_point(|e| e.range.start() < range.start());
    let has_old = errors[i0..].iter().any(|e| {
        let key = e.range.start();
        key <= range.end() || key == next_sig || key == old.green.text_len()
    });
    let old_region = if has_old {
        let old_text = node.text().to_string();
        let (_, old_errors) = parse_fragment(&tokenize(&old_text), node.kind(), &context)?;
        if old_errors.iter().any(|e| e.range.start() >= range.len()) {
            return None;
        }
        rebased(old_errors, range.start())
    } else {
        Vec::new()
    };
    let shift = Shift {
        // The first token is the same: offsets in it are kept.
        keep_until: first.text_range().end(),
        old_end: range.end(),
        new_end: range.start() + new_len,
    };
    let errors = merge_region(
        errors,
        range.start(),
        &shift,
        &old_region,
        rebased(new_errors, range.start()),
    )?;
    Some(Parse {
        green: node.replace_with(green),
        errors: errors.into(),
    })
}

/// Parses `lexed` as one node of `kind` in `context`, if the grammar does
/// so without looking outside the fragment and consumes all of it.
pub(crate) fn parse_fragment(
    lexed: &Lexed<'_>,
    kind: SyntaxKind,
    context: &Context,
) -> Option<(GreenNode, Vec<SyntaxError>)> {
    let mut p = Parser::fragment(lexed, context.open.clone());
    let complete = match kind {
        SEQUENCE | PARALLEL => {
            grammar::group(&mut p);
            true
        }
        PARAM_LIST => grammar::param_list(&mut p),
        KEYFRAMES => {
            action::keyframes(&mut p);
            true
        }
        MACRO_DEF => {
            grammar::macro_def(&mut p, context.after_main);
            true
        }
        XPR_DEF => {
            grammar::xpr_def(&mut p, context.after_main);
            true
        }
        MAIN => {
            grammar::main(&mut p);
            true
        }
        _ => false,
    };
    if !complete || p.looked_outside() || !p.consumed_all() {
        return None;
    }
    let (green, errors, suppressed) = p.finish_fragment();
    let green = green.filter(|g| g.kind() == kind.into())?;
    Some((green, merge_errors(errors, &suppressed, &lexed.errors)))
}
