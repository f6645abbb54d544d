//! The printer: the tokens of a tree without syntax errors laid out in
//! the canonical layout (see the crate documentation).

use mimic_syntax::SyntaxKind::{self, *};
use mimic_syntax::{SyntaxElement, SyntaxNode, SyntaxToken};

use crate::FormatOptions;

/// Keyframes stay on one line up to this column (or `max_width`).
const KEYFRAME_WIDTH: usize = 80;

/// How a token is separated from what precedes it.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Sep {
    /// Nothing.
    None,
    /// One space.
    Space,
    /// `n` spaces (aligned columns).
    Pad(usize),
    /// A line break and the continuation column.
    Cont,
    /// A line break and the block indentation.
    Line,
    /// A line break (and a kept blank line) and the block indentation.
    Item,
}

/// What the comments printed before a token ask of it.
struct Before {
    /// A line break (after a line comment, or a comment followed by one).
    must_break: bool,
    /// A space (after a block comment on the token's line).
    must_space: bool,
    /// The comments start their line and the token follows on it.
    leads_line: bool,
}

/// A token of the input with the line breaks before it.
struct Tok {
    kind: SyntaxKind,
    text: String,
    breaks: usize,
}

/// The state of the printer.
pub(crate) struct Printer {
    toks: Vec<Tok>,
    /// Index in `toks` of each significant token, by its offset.
    index: std::collections::HashMap<u32, usize>,
    /// The next token of `toks` to print.
    cursor: usize,
    out: String,
    newline: &'static str,
    indent: usize,
    col: usize,
    /// Continuation columns of the enclosing `<` and `(`.
    cont: Vec<usize>,
    blank_allowed: bool,
    /// Columns per indentation level.
    unit: usize,
    use_tabs: bool,
    /// Parameter lists wrap before this column.
    param_width: usize,
    /// Keyframes go on two rows past this column.
    keyframe_width: usize,
}

impl Printer {
    pub(crate) fn new(text: &str, root: &SyntaxNode, options: &FormatOptions) -> Printer {
        let crlf = text
            .find('\n')
            .is_some_and(|i| i > 0 && text.as_bytes()[i - 1] == b'\r');
        let mut toks = Vec::new();
        let mut index = std::collections::HashMap::new();
        let mut breaks = 0;
        for token in root
            .descendants_with_tokens()
            .filter_map(SyntaxElement::into_token)
        {
            if token.kind() == WHITESPACE {
                breaks += token.text().matches('\n').count();
                continue;
            }
            if !token.kind().is_trivia() {
                index.insert(u32::from(token.text_range().start()), toks.len());
            }
            toks.push(Tok {
                kind: token.kind(),
                text: token.text().to_string(),
                breaks,
            });
            breaks = 0;
        }
        Printer {
            toks,
            index,
            cursor: 0,
            out: String::with_capacity(text.len() + text.len() / 8),
            newline: if crlf { "\r\n" } else { "\n" },
            indent: 0,
            col: 0,
            cont: Vec::new(),
            blank_allowed: false,
            unit: usize::from(options.indent_width),
            use_tabs: options.use_tabs,
            param_width: usize::from(options.max_width),
            keyframe_width: KEYFRAME_WIDTH.min(usize::from(options.max_width)),
        }
    }

    pub(crate) fn print(mut self, root: &SyntaxNode) -> String {
        for item in root.children() {
            match item.kind() {
                MACRO_DEF | XPR_DEF | MAIN => self.item(&item),
                _ => {}
            }
        }
        let end = self.toks.len();
        self.comments_until(end, 0);
        if !self.out.is_empty() {
            self.out.push_str(self.newline);
        }
        self.out
    }

    fn write(&mut self, s: &str) {
        self.out.push_str(s);
        self.col += s.chars().count();
    }

    fn line_break(&mut self) {
        // No trailing spaces.
        while self.out.ends_with([' ', '\t']) {
            self.out.pop();
        }
        self.out.push_str(self.newline);
        self.col = 0;
    }

    fn spaces(&mut self, n: usize) {
        for _ in 0..n {
            self.out.push(' ');
        }
        self.col += n;
    }

    /// Starts a line (after a line break) at indentation `level` and `extra`
    /// columns of alignment, always spaces.
    fn indent_line(&mut self, level: usize, extra: usize) {
        if self.use_tabs {
            for _ in 0..level {
                self.out.push('\t');
            }
            self.col += level * self.unit;
        } else {
            self.spaces(level * self.unit);
        }
        self.spaces(extra);
    }

    /// Starts a continuation line at column `col` (when given and not left
    /// of the indentation), else two levels deeper than the block.
    fn continue_line(&mut self, col: Option<usize>) {
        match col {
            Some(col) if col >= self.indent * self.unit => {
                self.indent_line(self.indent, col - self.indent * self.unit);
            }
            _ => self.indent_line(self.indent + 2, 0),
        }
    }

    /// The column a token separated by `sep` would start at.
    fn col_after(&self, sep: Sep) -> usize {
        match sep {
            Sep::None => self.col,
            Sep::Space => self.col + 1,
            Sep::Pad(n) => self.col + n,
            Sep::Cont => self
                .cont
                .last()
                .copied()
                .unwrap_or((self.indent + 2) * self.unit),
            Sep::Line | Sep::Item => self.indent * self.unit,
        }
    }

    fn at_line_start(&self) -> bool {
        self.col == 0
    }

    /// Prints the comments before token `end`; returns whether a line
    /// break must follow, whether a space must, and whether the comments
    /// stand at the start of their line with the token following them on
    /// it (`/* ... */ blink;`).
    fn comments_until(&mut self, end: usize, comment_indent: usize) -> Before {
        let mut must_break = false;
        let mut must_space = false;
        let mut own_line = false;
        while self.cursor < end {
            let i = self.cursor;
            self.cursor += 1;
            let (breaks, kind) = (self.toks[i].breaks, self.toks[i].kind);
            let text = std::mem::take(&mut self.toks[i].text);
            if breaks > 0 || self.out.is_empty() {
                if !self.out.is_empty() {
                    if !self.at_line_start() {
                        self.line_break();
                    }
                    if breaks > 1 && self.blank_allowed {
                        self.line_break();
                    }
                }
                self.indent_line(comment_indent, 0);
                own_line = true;
            } else {
                self.write(" ");
            }
            self.write(&text);
            self.blank_allowed = true;
            let next_breaks = self.toks.get(i + 1).map_or(1, |t| t.breaks);
            must_break = kind == LINE_COMMENT || next_breaks > 0;
            must_space = !must_break;
        }
        Before {
            must_break,
            must_space,
            leads_line: own_line && must_space,
        }
    }

    /// Prints a significant token with its separator and the comments
    /// before it.
    fn token(&mut self, token: &SyntaxToken, sep: Sep) {
        self.token_with(token, sep, self.indent);
    }

    fn token_with(&mut self, token: &SyntaxToken, sep: Sep, comment_indent: usize) {
        let Some(&i) = self.index.get(&u32::from(token.text_range().start())) else {
            return;
        };
        let Before {
            must_break,
            must_space,
            leads_line,
        } = self.comments_until(i, comment_indent);
        let sep = match sep {
            _ if self.out.is_empty() => Sep::None,
            // A block comment that starts the line of an item stays before it.
            Sep::Item if leads_line => Sep::Space,
            Sep::None | Sep::Space | Sep::Pad(_) if must_break => Sep::Cont,
            Sep::None if must_space => Sep::Space,
            other => other,
        };
        let breaks = self.toks[i].breaks;
        match sep {
            Sep::None => {}
            Sep::Space => self.write(" "),
            Sep::Pad(n) => self.spaces(n),
            Sep::Cont => {
                self.line_break();
                self.continue_line(self.cont.last().copied());
            }
            Sep::Line | Sep::Item => {
                if !self.at_line_start() {
                    self.line_break();
                }
                if sep == Sep::Item && breaks > 1 && self.blank_allowed {
                    self.line_break();
                }
                self.indent_line(self.indent, 0);
            }
        }
        let text = std::mem::take(&mut self.toks[i].text);
        self.write(&text);
        self.cursor = i + 1;
        self.blank_allowed = !matches!(token.kind(), L_BRACE | L_BRACK);
    }

    /// The direct child tokens of `node` (no trivia).
    fn tokens(node: &SyntaxNode) -> Vec<SyntaxToken> {
        node.children_with_tokens()
            .filter_map(SyntaxElement::into_token)
            .filter(|t| !t.kind().is_trivia())
            .collect()
    }

    /// A definition or `main`: laid out like an action (keyword, name or
    /// parameters, then a group).
    fn item(&mut self, item: &SyntaxNode) {
        self.action(item);
    }

    /// Tokens of an unexpected node, space-separated (not reached for
    /// files without syntax errors).
    fn verbatim(&mut self, node: &SyntaxNode, sep: Sep) {
        let mut sep = sep;
        for t in node
            .descendants_with_tokens()
            .filter_map(SyntaxElement::into_token)
        {
            if !t.kind().is_trivia() {
                self.token(&t, sep);
                sep = Sep::Space;
            }
        }
    }

    /// `{ ... }` or `[ ... ]`.
    fn group(&mut self, group: &SyntaxNode, sep: Sep) {
        let mut opened = false;
        for element in group.children_with_tokens() {
            match element {
                SyntaxElement::Token(t) if matches!(t.kind(), L_BRACE | L_BRACK) => {
                    self.token(&t, sep);
                    self.indent += 1;
                    opened = true;
                }
                SyntaxElement::Token(t) if matches!(t.kind(), R_BRACE | R_BRACK) => {
                    let inner = self.indent;
                    self.indent = self.indent.saturating_sub(1);
                    opened = false;
                    self.token_with(&t, Sep::Line, inner);
                }
                SyntaxElement::Token(t) if !t.kind().is_trivia() => self.token(&t, Sep::Item),
                SyntaxElement::Node(n) => self.action(&n),
                SyntaxElement::Token(_) => {}
            }
        }
        if opened {
            self.indent = self.indent.saturating_sub(1);
        }
    }

    /// One action of a group (also a definition or `main`): its tokens on
    /// one line, its parameter list, keyframes or group laid out in turn.
    fn action(&mut self, action: &SyntaxNode) {
        let mut sep = Sep::Item;
        for element in action.children_with_tokens() {
            match element {
                SyntaxElement::Token(t) if t.kind().is_trivia() => {}
                SyntaxElement::Token(t) => {
                    let this = if t.kind() == SEMICOLON {
                        Sep::None
                    } else {
                        sep
                    };
                    self.token(&t, this);
                    sep = Sep::Space;
                }
                SyntaxElement::Node(n) => {
                    match n.kind() {
                        PARAM_LIST => self.param_list(&n, sep),
                        SEQUENCE | PARALLEL => self.group(&n, sep),
                        KEYFRAMES => self.keyframes(&n, sep),
                        _ => self.verbatim(&n, sep),
                    }
                    sep = Sep::Space;
                }
            }
        }
    }

    /// Whether any comment lies inside `node`.
    fn has_comments(node: &SyntaxNode) -> bool {
        let range = node.text_range();
        node.descendants_with_tokens()
            .filter_map(SyntaxElement::into_token)
            .any(|t| {
                matches!(t.kind(), LINE_COMMENT | BLOCK_COMMENT)
                    && range.contains_range(t.text_range())
            })
    }

    /// Whether a line break lies between the first and the last token of
    /// `node`.
    fn has_line_break(node: &SyntaxNode) -> bool {
        let range = node.text_range();
        node.descendants_with_tokens()
            .filter_map(SyntaxElement::into_token)
            .any(|t| {
                t.kind() == WHITESPACE
                    && range.contains_range(t.text_range())
                    && t.text().contains('\n')
            })
    }

    /// `<name=value, ...>`.
    fn param_list(&mut self, list: &SyntaxNode, sep: Sep) {
        let params: Vec<Vec<SyntaxToken>> = list
            .children()
            .filter(|n| n.kind() == PARAM)
            .map(|p| Self::tokens(&p))
            .collect();
        let text_len =
            |p: &[SyntaxToken]| p.iter().map(|t| t.text().chars().count()).sum::<usize>();
        let flat: usize = 2
            + params.iter().map(|p| text_len(p)).sum::<usize>()
            + params.len().saturating_sub(1) * 2;
        let start_col = self.col_after(sep);
        let wrap =
            !Self::has_comments(list) && start_col + flat > self.param_width && params.len() > 1;
        let mut after_comma = false;
        for element in list.children_with_tokens() {
            match element {
                SyntaxElement::Token(t) if t.kind() == L_ANGLE => {
                    self.token(&t, sep);
                    self.cont.push(self.col);
                }
                SyntaxElement::Token(t) if t.kind() == COMMA => {
                    self.token(&t, Sep::None);
                    after_comma = true;
                }
                SyntaxElement::Token(t) if t.kind() == R_ANGLE => self.token(&t, Sep::None),
                SyntaxElement::Token(_) => {}
                SyntaxElement::Node(p) => {
                    let tokens = Self::tokens(&p);
                    let len = text_len(&tokens) + 1;
                    let mut first = if after_comma { Sep::Space } else { Sep::None };
                    if wrap && after_comma && self.col + 1 + len > self.param_width {
                        first = Sep::Cont;
                    }
                    for (k, t) in tokens.iter().enumerate() {
                        self.token(t, if k == 0 { first } else { Sep::None });
                    }
                    after_comma = false;
                }
            }
        }
        self.cont.pop();
    }

    /// `( times ; values ; )`, on one line or two aligned lines.
    fn keyframes(&mut self, keys: &SyntaxNode, sep: Sep) {
        let section = |kind| {
            keys.children()
                .find(|n| n.kind() == kind)
                .map(|n| Self::tokens(&n))
                .unwrap_or_default()
        };
        let times = section(KEY_TIMES);
        let values = section(KEY_VALUES);
        let outer = Self::tokens(keys);
        let (Some(open), Some(close)) = (outer.first(), outer.last()) else {
            return self.verbatim(keys, sep);
        };
        let numbers = |s: &[SyntaxToken]| -> Vec<String> {
            s.iter()
                .filter(|t| t.kind() == NUMBER)
                .map(|t| t.text().to_string())
                .collect()
        };
        let (tn, vn) = (numbers(&times), numbers(&values));
        let one_line: usize = 2 + tn.iter().chain(&vn).map(|n| n.len() + 1).sum::<usize>() + 3;
        let start_col = self.col_after(sep);
        // Two rows when one line would be too long, or when the times and
        // the values were written on two rows (the paper's layout).
        let aligned = !Self::has_comments(keys)
            && (start_col + one_line > self.keyframe_width || Self::has_line_break(keys));
        self.token(open, sep);
        self.cont.push(self.col + 1);
        let widths: Vec<usize> = (0..tn.len().max(vn.len()))
            .map(|k| {
                let t = tn.get(k).map_or(0, |s| s.chars().count());
                let v = vn.get(k).map_or(0, |s| s.chars().count());
                t.max(v)
            })
            .collect();
        for (line, section) in [&times, &values].into_iter().enumerate() {
            let mut k = 0;
            let mut previous: Option<usize> = None;
            for t in section {
                if t.kind() == NUMBER {
                    let sep = match previous {
                        None if line == 1 && aligned => Sep::Cont,
                        None => Sep::Space,
                        Some(len) if aligned => Sep::Pad(widths[k - 1] - len + 1),
                        Some(_) => Sep::Space,
                    };
                    self.token(t, sep);
                    previous = Some(t.text().chars().count());
                    k += 1;
                } else if previous.is_none() && line == 1 && aligned {
                    self.token(t, Sep::Cont);
                } else {
                    let sep = if previous.is_none() {
                        Sep::Space
                    } else {
                        Sep::None
                    };
                    self.token(t, sep);
                }
            }
        }
        self.cont.pop();
        self.token(close, Sep::Space);
    }
}
