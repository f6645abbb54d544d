//! The lexer: text to a flat list of tokens (trivia included) and lexical errors.

use logos::Logos;
use rowan::{TextRange, TextSize};

use crate::SyntaxKind::{self, *};
use crate::code::Code;
use crate::error::SyntaxError;

/// A lexical problem found inside an otherwise valid token.
#[derive(Clone, Copy, Debug)]
enum LexProblem {
    /// `/*` at this offset has no `*/`.
    UnterminatedComment(usize),
    /// The string token has no closing quote.
    UnterminatedString,
    /// A bad escape at `start..end`.
    BadEscape(usize, usize),
}

/// The lexer's classes of tokens; [`kind_of`] turns them into
/// [`SyntaxKind`]s, looking keywords and punctuation up in the one table of
/// kinds.
#[derive(Logos, Clone, Copy, Debug, PartialEq, Eq)]
#[logos(extras = Vec<LexProblem>)]
enum Tok {
    #[regex(r"[ \t\r\n]+")]
    Whitespace,
    #[token("//", line_comment)]
    LineComment,
    #[token("/*", block_comment)]
    BlockComment,
    #[token("\"", string)]
    Str,
    /// An IDENT or a keyword.
    #[regex("[A-Za-z_][A-Za-z0-9_]*")]
    Word,
    #[regex(r"[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?")]
    Number,
    /// One character of punctuation.
    #[regex(r"[{}\[\]<>(),;=]")]
    Punct,
}

/// Extends `//` to the end of the line (a CR before the LF is not part of it).
fn line_comment(lex: &mut logos::Lexer<Tok>) {
    let rest = lex.remainder().as_bytes();
    let len = match rest.iter().position(|&b| b == b'\n') {
        Some(nl) if nl > 0 && rest[nl - 1] == b'\r' => nl - 1,
        Some(nl) => nl,
        None => rest.len(),
    };
    lex.bump(len);
}

/// Extends `/*` to the first `*/`, or to the end of the file.
fn block_comment(lex: &mut logos::Lexer<Tok>) {
    let rest = lex.remainder();
    match rest.find("*/") {
        Some(i) => lex.bump(i + 2),
        None => {
            let start = lex.span().start;
            lex.extras.push(LexProblem::UnterminatedComment(start));
            lex.bump(rest.len());
        }
    }
}

/// Extends `"` to the closing quote, or to the end of the line.
fn string(lex: &mut logos::Lexer<Tok>) {
    let base = lex.span().end;
    let rest = lex.remainder().as_bytes();
    let mut i = 0;
    loop {
        match rest.get(i) {
            Some(b'"') => {
                lex.bump(i + 1);
                return;
            }
            Some(b'\\') => match rest.get(i + 1) {
                Some(b'"' | b'\\') => i += 2,
                Some(b'\n') | None => {
                    lex.extras
                        .push(LexProblem::BadEscape(base + i, base + i + 1));
                    i += 1;
                }
                Some(b'\r') if rest.get(i + 2) == Some(&b'\n') => {
                    lex.extras
                        .push(LexProblem::BadEscape(base + i, base + i + 1));
                    i += 1;
                }
                Some(_) => {
                    // The escaped character may be multi-byte: cover all of it.
                    let tail = &lex.remainder()[i + 1..];
                    let width = tail.chars().next().map_or(1, char::len_utf8);
                    lex.extras
                        .push(LexProblem::BadEscape(base + i, base + i + 1 + width));
                    i += 1 + width;
                }
            },
            Some(b'\n') | None => {
                let mut end = i;
                if end > 0 && rest[end - 1] == b'\r' && rest.get(end) == Some(&b'\n') {
                    end -= 1;
                }
                lex.bump(end);
                lex.extras.push(LexProblem::UnterminatedString);
                return;
            }
            Some(_) => i += 1,
        }
    }
}

/// The kind of the token `text` of class `tok`.
fn kind_of(tok: Tok, text: &str) -> SyntaxKind {
    match tok {
        Tok::Whitespace => WHITESPACE,
        Tok::LineComment => LINE_COMMENT,
        Tok::BlockComment => BLOCK_COMMENT,
        Tok::Str => STRING,
        Tok::Word => SyntaxKind::from_keyword(text).unwrap_or(IDENT),
        Tok::Number => NUMBER,
        Tok::Punct => text
            .bytes()
            .next()
            .and_then(SyntaxKind::from_punct)
            .unwrap_or(ERROR_TOKEN),
    }
}

/// The lexed form of a text: parallel arrays of kinds and offsets.
pub(crate) struct Lexed<'a> {
    /// The source text.
    pub(crate) text: &'a str,
    /// Token kinds.
    pub(crate) kinds: Vec<SyntaxKind>,
    /// Start offset of each token, plus one final entry: the text length.
    pub(crate) starts: Vec<u32>,
    /// Indices of the significant tokens (neither trivia nor ERROR_TOKEN).
    pub(crate) sig: Vec<u32>,
    /// The kinds of the significant tokens.
    pub(crate) sig_kinds: Vec<SyntaxKind>,
    /// Lexical errors in source order.
    pub(crate) errors: Vec<SyntaxError>,
}

impl<'a> Lexed<'a> {
    /// Number of tokens.
    pub(crate) fn len(&self) -> usize {
        self.kinds.len()
    }

    /// The range of token `i`.
    pub(crate) fn range(&self, i: usize) -> TextRange {
        TextRange::new(self.starts[i].into(), self.starts[i + 1].into())
    }

    /// The text of token `i`.
    pub(crate) fn text(&self, i: usize) -> &'a str {
        let text: &'a str = self.text;
        &text[self.starts[i] as usize..self.starts[i + 1] as usize]
    }

    fn push(&mut self, kind: SyntaxKind, start: usize) {
        if !kind.is_trivia() && kind != ERROR_TOKEN {
            self.sig.push(self.kinds.len() as u32);
            self.sig_kinds.push(kind);
        }
        self.kinds.push(kind);
        self.starts.push(start as u32);
    }

    /// Adds the ERROR_TOKEN `start..end` and its error.
    fn push_error_token(&mut self, start: usize, end: usize) {
        let chars = &self.text[start..end];
        self.push(ERROR_TOKEN, start);
        let mut error = SyntaxError::new(
            Code::UnexpectedChar,
            describe_chars(chars),
            range(start, end),
        );
        if let Some(help) = char_help(chars) {
            error = error.with_help(help);
        }
        self.errors.push(error);
    }

    fn push_problem(&mut self, problem: LexProblem, token: TextRange) {
        self.errors.push(match problem {
            LexProblem::UnterminatedComment(start) => SyntaxError::new(
                Code::UnterminatedComment,
                "unterminated block comment: `/*` has no closing `*/`",
                range(start, start + 2),
            )
            .with_help("add `*/` where the comment ends"),
            LexProblem::UnterminatedString => SyntaxError::new(
                Code::UnterminatedString,
                "unterminated string: add the closing `\"` on the same line",
                token,
            ),
            LexProblem::BadEscape(start, end) => SyntaxError::new(
                Code::InvalidEscape,
                "invalid escape in string: only `\\\"` and `\\\\` are allowed",
                range(start, end),
            )
            .with_help("write a backslash as `\\\\`"),
        });
    }
}

fn offset(n: usize) -> TextSize {
    // Texts are at most u32::MAX bytes long (checked in `tokenize`).
    TextSize::new(n as u32)
}

fn range(start: usize, end: usize) -> TextRange {
    TextRange::new(offset(start), offset(end))
}

/// Describes the characters of an error token for the message.
fn describe_chars(s: &str) -> String {
    let shown: String = s.chars().take(16).flat_map(char::escape_debug).collect();
    let more = if s.chars().nth(16).is_some() {
        "…"
    } else {
        ""
    };
    if s.chars().count() == 1 {
        format!("unexpected character `{shown}`; remove it")
    } else {
        format!("unexpected characters `{shown}{more}`; remove them")
    }
}

fn char_help(s: &str) -> Option<&'static str> {
    match s {
        "+" | "-" => Some("a sign must be written directly before the digits, as in `-0.5`"),
        "'" => Some("strings use double quotes: \"...\""),
        "." => Some("a number needs a digit next to its point, as in `0.5` or `5.`"),
        _ if s.starts_with('/') => Some("comments start with `//` or `/*`"),
        _ => None,
    }
}

/// Lexes `text`. Adjacent characters that start no token form one ERROR_TOKEN.
///
/// Texts longer than `u32::MAX` bytes are not supported (the tree's offsets are 32-bit).
pub(crate) fn tokenize(text: &str) -> Lexed<'_> {
    assert!(
        u32::try_from(text.len()).is_ok(),
        "MIMIC sources are limited to 4 GiB"
    );
    // Programs have 2.5 to 3.5 bytes per token, about half of them
    // significant: reserving for 2 and 3 bytes avoids growing (copying) the
    // arrays, and the pages reserved but not written cost nothing.
    let estimate = text.len() / 2 + 2;
    let mut out = Lexed {
        text,
        kinds: Vec::with_capacity(estimate),
        starts: Vec::with_capacity(estimate + 1),
        sig: Vec::with_capacity(text.len() / 3 + 2),
        sig_kinds: Vec::with_capacity(text.len() / 3 + 2),
        errors: Vec::new(),
    };
    let mut lexer = Tok::lexer(text);
    // A run of unlexable characters not yet added.
    let mut pending_error: Option<(usize, usize)> = None;
    while let Some(result) = lexer.next() {
        let span = lexer.span();
        match result {
            Ok(tok) => {
                if let Some((start, end)) = pending_error.take() {
                    out.push_error_token(start, end);
                }
                out.push(kind_of(tok, lexer.slice()), span.start);
                if !lexer.extras.is_empty() {
                    let token = range(span.start, span.end);
                    for problem in std::mem::take(&mut lexer.extras) {
                        out.push_problem(problem, token);
                    }
                }
            }
            Err(()) => match &mut pending_error {
                Some((_, end)) if *end == span.start => *end = span.end,
                _ => {
                    if let Some((start, end)) = pending_error.take() {
                        out.push_error_token(start, end);
                    }
                    pending_error = Some((span.start, span.end));
                }
            },
        }
    }
    if let Some((start, end)) = pending_error {
        out.push_error_token(start, end);
    }
    out.starts.push(text.len() as u32);
    // Within a string, its bad escapes are found before it is known to be
    // unterminated: restore source order.
    out.errors.sort_by_key(|e| e.range.start());
    out
}

/// Lexes `text` into tokens (trivia included) with their ranges.
///
/// The ranges cover the text without gaps. Adjacent characters that start no
/// token are one [`SyntaxKind::ERROR_TOKEN`]. Lexical errors are reported by
/// [`crate::parse`] and [`lex_with_errors`].
pub fn lex(text: &str) -> Vec<(SyntaxKind, TextRange)> {
    lex_with_errors(text).0
}

/// Like [`lex`], also returning the lexical errors (codes E0001–E0004).
pub fn lex_with_errors(text: &str) -> (Vec<(SyntaxKind, TextRange)>, Vec<SyntaxError>) {
    let lexed = tokenize(text);
    let tokens = (0..lexed.len())
        .map(|i| (lexed.kinds[i], lexed.range(i)))
        .collect();
    (tokens, lexed.errors)
}
