//! The kinds of tokens and nodes of the MIMIC syntax tree.

/// The kind of a token or a node of the syntax tree.
///
/// Tokens come first (up to [`SyntaxKind::ERROR_TOKEN`]), nodes after.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
#[repr(u16)]
pub enum SyntaxKind {
    // ----- tokens -----
    /// Spaces, tabs, carriage returns and line feeds.
    WHITESPACE = 0,
    /// `// ...` up to (not including) the end of the line.
    LINE_COMMENT,
    /// `/* ... */`, or `/* ...` up to the end of the file when unterminated.
    BLOCK_COMMENT,
    /// The keyword `main`.
    MAIN_KW,
    /// The keyword `def`.
    DEF_KW,
    /// The keyword `defxpr`.
    DEFXPR_KW,
    /// `[A-Za-z_][A-Za-z0-9_]*` that is not a keyword.
    IDENT,
    /// `[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?`.
    NUMBER,
    /// `"..."` on one line (up to the end of the line when unterminated).
    STRING,
    /// `{`
    L_BRACE,
    /// `}`
    R_BRACE,
    /// `[`
    L_BRACK,
    /// `]`
    R_BRACK,
    /// `<`
    L_ANGLE,
    /// `>`
    R_ANGLE,
    /// `(`
    L_PAREN,
    /// `)`
    R_PAREN,
    /// `,`
    COMMA,
    /// `;`
    SEMICOLON,
    /// `=`
    EQ,
    /// A run of characters that start no token (already reported by the lexer).
    ERROR_TOKEN,

    // ----- nodes -----
    /// The whole file: definitions and `main`.
    SOURCE_FILE,
    /// `def NAME group`.
    MACRO_DEF,
    /// `defxpr NAME "file" ;?`.
    XPR_DEF,
    /// `main PARAM_LIST? group` (the keyword may be missing after an error).
    MAIN,
    /// `{ action... }`.
    SEQUENCE,
    /// `[ action... ]`.
    PARALLEL,
    /// `NAME PARAM_LIST? KEYFRAMES`.
    KEYFRAME_ACTION,
    /// `NAME PARAM_LIST? ;` — a generated action, a macro use or an expression use.
    NAMED_ACTION,
    /// `PARAM_LIST? group` — a nested group.
    GROUP_ACTION,
    /// `< param, ... >`.
    PARAM_LIST,
    /// `name` or `name = value`.
    PARAM,
    /// `( KEY_TIMES KEY_VALUES )`.
    KEYFRAMES,
    /// The times of keyframes: NUMBERs then `;`.
    KEY_TIMES,
    /// The values of keyframes: NUMBERs then `;`.
    KEY_VALUES,
    /// Tokens the parser could not place (stray tokens, bare file names, too deep nesting).
    ERROR,
}

use SyntaxKind::*;

/// Every kind, indexed by its `u16` value.
const ALL_KINDS: [SyntaxKind; ERROR as usize + 1] = [
    WHITESPACE,
    LINE_COMMENT,
    BLOCK_COMMENT,
    MAIN_KW,
    DEF_KW,
    DEFXPR_KW,
    IDENT,
    NUMBER,
    STRING,
    L_BRACE,
    R_BRACE,
    L_BRACK,
    R_BRACK,
    L_ANGLE,
    R_ANGLE,
    L_PAREN,
    R_PAREN,
    COMMA,
    SEMICOLON,
    EQ,
    ERROR_TOKEN,
    SOURCE_FILE,
    MACRO_DEF,
    XPR_DEF,
    MAIN,
    SEQUENCE,
    PARALLEL,
    KEYFRAME_ACTION,
    NAMED_ACTION,
    GROUP_ACTION,
    PARAM_LIST,
    PARAM,
    KEYFRAMES,
    KEY_TIMES,
    KEY_VALUES,
    ERROR,
];

impl SyntaxKind {
    /// Whitespace and comments: tokens without meaning for the grammar.
    pub fn is_trivia(self) -> bool {
        matches!(self, WHITESPACE | LINE_COMMENT | BLOCK_COMMENT)
    }

    /// `main`, `def` or `defxpr`.
    pub fn is_keyword(self) -> bool {
        matches!(self, MAIN_KW | DEF_KW | DEFXPR_KW)
    }

    /// Punctuation: `{ } [ ] < > ( ) , ; =`.
    pub fn is_punct(self) -> bool {
        matches!(
            self,
            L_BRACE
                | R_BRACE
                | L_BRACK
                | R_BRACK
                | L_ANGLE
                | R_ANGLE
                | L_PAREN
                | R_PAREN
                | COMMA
                | SEMICOLON
                | EQ
        )
    }

    /// True for token kinds, false for node kinds.
    pub fn is_token(self) -> bool {
        self <= ERROR_TOKEN
    }

    /// The kind with the given raw value, if any.
    pub fn from_raw(raw: u16) -> Option<SyntaxKind> {
        ALL_KINDS.get(usize::from(raw)).copied()
    }

    /// The fixed text of keywords and punctuation, e.g. `Some("{")` for [`L_BRACE`].
    pub fn fixed_text(self) -> Option<&'static str> {
        Some(match self {
            MAIN_KW => "main",
            DEF_KW => "def",
            DEFXPR_KW => "defxpr",
            L_BRACE => "{",
            R_BRACE => "}",
            L_BRACK => "[",
            R_BRACK => "]",
            L_ANGLE => "<",
            R_ANGLE => ">",
            L_PAREN => "(",
            R_PAREN => ")",
            COMMA => ",",
            SEMICOLON => ";",
            EQ => "=",
            _ => return None,
        })
    }
}

impl From<SyntaxKind> for rowan::SyntaxKind {
    fn from(kind: SyntaxKind) -> Self {
        rowan::SyntaxKind(kind as u16)
    }
}

/// The rowan language of MIMIC syntax trees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum MimicLanguage {}

impl rowan::Language for MimicLanguage {
    type Kind = SyntaxKind;

    fn kind_from_raw(raw: rowan::SyntaxKind) -> SyntaxKind {
        // Trees are only built by this crate, so every raw kind is valid;
        // fall back to ERROR rather than panicking on a foreign tree.
        SyntaxKind::from_raw(raw.0).unwrap_or(ERROR)
    }

    fn kind_to_raw(kind: SyntaxKind) -> rowan::SyntaxKind {
        kind.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_round_trip() {
        for (i, kind) in ALL_KINDS.iter().enumerate() {
            assert_eq!(*kind as usize, i);
            assert_eq!(SyntaxKind::from_raw(i as u16), Some(*kind));
        }
        assert_eq!(SyntaxKind::from_raw(ALL_KINDS.len() as u16), None);
    }
}
