//! The parser's machinery: a cursor over the significant tokens that builds
//! the green tree directly. The grammar itself is in [`crate::grammar`].
//!
//! Trivia (whitespace, comments) and ERROR_TOKENs (already reported by the
//! lexer) are invisible to the grammar: they are attached to whatever node is
//! open when the next significant token is added, so nodes start and end at
//! significant tokens.
//!
//! The parser's state (position, errors, open groups, the ranges whose lexer
//! errors a parser error replaces) changes only through the methods below.

use rowan::{GreenNode, TextRange, TextSize};

use crate::SyntaxKind::{self, *};
use crate::error::SyntaxError;
use crate::lexer::Lexed;
use crate::token_set::TokenSet;
use crate::tree_builder::{Checkpoint, TreeBuilder};

/// Groups nested deeper than this are reported and their contents kept flat.
pub const MAX_NESTING: u32 = 256;

/// How many lookaheads the parser may make without consuming a token before
/// it is considered stuck (checked in debug builds: every loop of the
/// grammar must consume a token or leave).
#[cfg(debug_assertions)]
const FUEL: u32 = 256;

pub(crate) struct Parser<'t> {
    lexed: &'t Lexed<'t>,
    /// Indices of the significant tokens (not trivia, not ERROR_TOKEN).
    sig: &'t [u32],
    /// Their kinds.
    sig_kinds: &'t [SyntaxKind],
    /// Next significant token (index into `sig`).
    sp: usize,
    /// Next raw token not yet added to the tree.
    raw: usize,
    builder: TreeBuilder,
    errors: Vec<SyntaxError>,
    /// Ranges in which lexer errors are replaced by a parser error.
    suppressed: Vec<TextRange>,
    /// The closing brackets expected by the open groups, innermost last
    /// (its length is the current group nesting).
    open: Vec<SyntaxKind>,
    /// Set when the grammar looked past the last token or before the first
    /// one (see [`Parser::looked_outside`]).
    outside: std::cell::Cell<bool>,
    /// Lookaheads left before the parser counts as stuck.
    #[cfg(debug_assertions)]
    fuel: std::cell::Cell<u32>,
}

impl<'t> Parser<'t> {
    pub(crate) fn new(lexed: &'t Lexed<'t>) -> Parser<'t> {
        Parser {
            lexed,
            sig: &lexed.sig,
            sig_kinds: &lexed.sig_kinds,
            sp: 0,
            raw: 0,
            builder: TreeBuilder::new(lexed.text.len()),
            errors: Vec::new(),
            suppressed: Vec::new(),
            open: Vec::new(),
            outside: std::cell::Cell::new(false),
            #[cfg(debug_assertions)]
            fuel: std::cell::Cell::new(FUEL),
        }
    }

    /// A parser for a fragment of a text (a block the reparser parses on its
    /// own) inside groups that `open` closes, outermost first.
    pub(crate) fn fragment(lexed: &'t Lexed<'t>, open: Vec<SyntaxKind>) -> Parser<'t> {
        let mut p = Parser::new(lexed);
        p.open = open;
        p
    }

    /// Whether the grammar looked at the end of the tokens (EOF, the text's
    /// length) or before the first one (the end of a previous token, the
    /// trivia before it). A fragment parsed without looking outside makes
    /// the decisions it would make inside the whole text.
    pub(crate) fn looked_outside(&self) -> bool {
        self.outside.get()
    }

    /// Notes a look outside the tokens.
    #[cold]
    fn outside(&self) {
        self.outside.set(true);
    }

    /// Whether every token (significant or not) has been added to the tree.
    pub(crate) fn consumed_all(&self) -> bool {
        self.sp == self.sig.len() && self.raw == self.lexed.len()
    }

    /// Returns the finished fragment: its one node and the parser's errors.
    pub(crate) fn finish_fragment(self) -> (Option<GreenNode>, Vec<SyntaxError>, Vec<TextRange>) {
        (self.builder.finish_fragment(), self.errors, self.suppressed)
    }

    /// Returns the tree (the root node must be finished).
    pub(crate) fn finish_tree(self) -> (GreenNode, Vec<SyntaxError>, Vec<TextRange>) {
        (self.builder.finish(), self.errors, self.suppressed)
    }

    /// Adds every remaining token (the trailing trivia) to the open node.
    pub(crate) fn bump_rest(&mut self) {
        self.outside();
        self.emit_raw_until(self.lexed.len());
        self.sp = self.sig.len();
    }

    // ----- lookahead -----

    /// The kind of the `n`-th significant token ahead, or [`EOF`].
    pub(crate) fn nth(&self, n: usize) -> SyntaxKind {
        #[cfg(debug_assertions)]
        {
            let fuel = self.fuel.get();
            assert!(fuel > 0, "the parser is stuck at token {}", self.sp);
            self.fuel.set(fuel - 1);
        }
        match self.sig_kinds.get(self.sp + n) {
            Some(&kind) => kind,
            None => {
                self.outside();
                EOF
            }
        }
    }

    /// The kind of the current significant token, or [`EOF`].
    pub(crate) fn current(&self) -> SyntaxKind {
        self.nth(0)
    }

    /// Whether the current token is of `kind` ([`EOF`] at the end).
    pub(crate) fn at(&self, kind: SyntaxKind) -> bool {
        self.current() == kind
    }

    /// Whether the current token's kind is in `set` ([`EOF`] at the end).
    pub(crate) fn at_any(&self, set: TokenSet) -> bool {
        set.contains(self.current())
    }

    /// Whether every significant token has been consumed.
    pub(crate) fn at_eof(&self) -> bool {
        let eof = self.sp >= self.sig.len();
        if eof {
            self.outside();
        }
        eof
    }

    /// The range of the current token (empty at the end of the text at EOF).
    pub(crate) fn current_range(&self) -> TextRange {
        match self.sig.get(self.sp) {
            Some(&i) => self.lexed.range(i as usize),
            None => {
                self.outside();
                TextRange::empty(self.text_len())
            }
        }
    }

    /// The text of the current token ("" at EOF).
    pub(crate) fn current_text(&self) -> &'t str {
        match self.sig.get(self.sp) {
            Some(&i) => token_text(self.lexed, i as usize),
            None => {
                self.outside();
                ""
            }
        }
    }

    pub(crate) fn text_len(&self) -> TextSize {
        self.outside();
        TextSize::new(self.lexed.text.len() as u32)
    }

    /// The end of the last significant token consumed (0 at the start).
    pub(crate) fn prev_end(&self) -> TextSize {
        match self.sp.checked_sub(1).and_then(|p| self.sig.get(p)) {
            Some(&i) => TextSize::new(self.lexed.starts[i as usize + 1]),
            None => {
                self.outside();
                TextSize::new(0)
            }
        }
    }

    /// An empty range just after the last significant token consumed.
    pub(crate) fn after_prev(&self) -> TextRange {
        TextRange::empty(self.prev_end())
    }

    /// True if a line break stands between the previous significant token
    /// (or ERROR_TOKEN) and the current one.
    pub(crate) fn newline_before_current(&self) -> bool {
        let end = match self.sig.get(self.sp) {
            Some(&i) => i as usize,
            None => {
                self.outside();
                self.lexed.len()
            }
        };
        let mut i = end;
        while i > 0 {
            i -= 1;
            let kind = self.lexed.kinds[i];
            if !kind.is_trivia() {
                return false;
            }
            if kind != LINE_COMMENT && self.lexed.text(i).contains('\n') {
                return true;
            }
        }
        self.outside();
        false
    }

    // ----- raw token access (for the bare file name of `defxpr`) -----

    /// Index of the next raw token that is not trivia, and whether a line
    /// break precedes it (counting from the next raw token).
    pub(crate) fn next_raw_non_trivia(&self, from: usize) -> (usize, bool) {
        let mut i = from;
        let mut newline = false;
        while i < self.lexed.len() && self.lexed.kinds[i].is_trivia() {
            if self.lexed.kinds[i] != LINE_COMMENT && self.lexed.text(i).contains('\n') {
                newline = true;
            }
            i += 1;
        }
        if i >= self.lexed.len() {
            self.outside();
        }
        (i, newline)
    }

    pub(crate) fn raw_pos(&self) -> usize {
        self.raw
    }

    /// The kind of raw token `i`, or [`EOF`] after the last.
    pub(crate) fn raw_kind(&self, i: usize) -> SyntaxKind {
        match self.lexed.kinds.get(i) {
            Some(&kind) => kind,
            None => {
                self.outside();
                EOF
            }
        }
    }

    pub(crate) fn raw_range(&self, i: usize) -> TextRange {
        self.lexed.range(i)
    }

    pub(crate) fn raw_text(&self, i: usize) -> &'t str {
        token_text(self.lexed, i)
    }

    /// Adds raw tokens up to and including `last` to the current node.
    pub(crate) fn bump_raw_through(&mut self, last: usize) {
        self.emit_raw_until(last + 1);
        while self.sp < self.sig.len() && (self.sig[self.sp] as usize) <= last {
            self.sp += 1;
        }
        self.refuel();
    }

    // ----- tree building -----

    fn emit_raw_until(&mut self, end: usize) {
        let lexed = self.lexed;
        let mut i = self.raw;
        while i < end {
            let (start, stop) = (lexed.starts[i] as usize, lexed.starts[i + 1] as usize);
            self.builder.token(lexed.kinds[i], lexed.text, start, stop);
            i += 1;
        }
        self.raw = i;
    }

    /// Adds the trivia before the current significant token to the open node.
    fn flush_trivia(&mut self) {
        let end = match self.sig.get(self.sp) {
            Some(&i) => i as usize,
            None => {
                self.outside();
                self.lexed.len()
            }
        };
        self.emit_raw_until(end);
    }

    /// Opens a node at the current significant token.
    pub(crate) fn start(&mut self, kind: SyntaxKind) {
        self.flush_trivia();
        self.builder.start_node(kind);
    }

    /// Opens a node at the next raw token, without adding trivia first.
    pub(crate) fn start_here(&mut self, kind: SyntaxKind) {
        self.builder.start_node(kind);
    }

    /// Closes the innermost open node.
    pub(crate) fn finish(&mut self) {
        self.builder.finish_node();
    }

    /// A place before the current significant token where a node can be opened later.
    pub(crate) fn checkpoint(&mut self) -> Checkpoint {
        self.flush_trivia();
        self.builder.checkpoint()
    }

    /// Opens a node that starts at `checkpoint`.
    pub(crate) fn start_at(&mut self, checkpoint: Checkpoint, kind: SyntaxKind) {
        self.builder.start_node_at(checkpoint, kind);
    }

    /// Adds the current significant token (no-op at EOF).
    pub(crate) fn bump(&mut self) {
        if let Some(&i) = self.sig.get(self.sp) {
            self.emit_raw_until(i as usize + 1);
            self.sp += 1;
            self.refuel();
        } else {
            self.outside();
        }
    }

    /// Progress was made: the lookahead budget starts again.
    #[inline]
    fn refuel(&self) {
        #[cfg(debug_assertions)]
        self.fuel.set(FUEL);
    }

    /// Adds the current token if it is of `kind`.
    pub(crate) fn eat(&mut self, kind: SyntaxKind) -> bool {
        if self.at(kind) {
            self.bump();
            true
        } else {
            false
        }
    }

    /// Adds the current token wrapped in an ERROR node.
    pub(crate) fn bump_error(&mut self) {
        self.start(ERROR);
        self.bump();
        self.finish();
    }

    // ----- errors -----

    /// Reports `error`.
    pub(crate) fn error(&mut self, error: SyntaxError) {
        self.errors.push(error);
    }

    /// Reports `error`, which replaces the lexer's errors inside its range.
    pub(crate) fn error_replacing_lexer_errors(&mut self, error: SyntaxError) {
        self.suppressed.push(error.range);
        self.errors.push(error);
    }

    // ----- groups -----

    /// Enters a group that `closer` closes; false (and nothing entered) if
    /// that would nest groups deeper than [`MAX_NESTING`].
    pub(crate) fn enter_group(&mut self, closer: SyntaxKind) -> bool {
        if self.open.len() >= MAX_NESTING as usize {
            return false;
        }
        self.open.push(closer);
        true
    }

    /// Leaves the innermost group (before looking at its closer). Leaving
    /// is progress too: unclosed groups at the end of the text are left one
    /// after the other without consuming tokens.
    pub(crate) fn leave_group(&mut self) {
        self.open.pop();
        self.refuel();
    }

    /// Whether an enclosing group is closed by `closer`.
    pub(crate) fn is_open(&self, closer: SyntaxKind) -> bool {
        self.open.contains(&closer)
    }
}

fn token_text<'a>(lexed: &Lexed<'a>, i: usize) -> &'a str {
    lexed.text(i)
}

/// How a token is named in messages: "`{`", "identifier `jaw`", "end of file".
pub(crate) fn describe(kind: SyntaxKind, text: &str) -> String {
    if let Some(fixed) = kind.fixed_text() {
        return format!("`{fixed}`");
    }
    let short: String = text.chars().take(24).collect();
    let short = if short.len() < text.len() {
        format!("{short}…")
    } else {
        short
    };
    match kind {
        IDENT => format!("name `{short}`"),
        NUMBER => format!("number `{short}`"),
        STRING => format!("string {short}"),
        EOF => "end of file".to_string(),
        _ => format!("`{short}`"),
    }
}
