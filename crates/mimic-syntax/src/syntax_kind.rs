//! The kinds of tokens and nodes of the MIMIC syntax tree, defined once.
//!
//! The one table below, given to [`syntax_kinds!`], is the only list of
//! kinds: the enum, the table of every kind, the fixed texts of keywords and
//! punctuation, the keyword lookup of the lexer and the classification
//! helpers are all generated from it.

/// Expands the table of kinds into [`SyntaxKind`] and its helpers.
macro_rules! syntax_kinds {
    (
        trivia { $($(#[doc = $trivia_doc:literal])* $trivia:ident,)* }
        keywords { $($(#[doc = $kw_doc:literal])* $kw:ident = $kw_text:literal,)* }
        literals { $($(#[doc = $lit_doc:literal])* $lit:ident,)* }
        punct { $($(#[doc = $punct_doc:literal])* $punct:ident = $punct_text:literal,)* }
        special { $($(#[doc = $special_doc:literal])* $special:ident,)* }
        nodes { $($(#[doc = $node_doc:literal])* $node:ident,)* }
    ) => {
        /// The kind of a token or a node of the syntax tree.
        ///
        /// Tokens come first (up to [`SyntaxKind::ERROR_TOKEN`]), then the
        /// pseudo-token [`SyntaxKind::EOF`], then nodes.
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
        #[repr(u16)]
        pub enum SyntaxKind {
            $($(#[doc = $trivia_doc])* $trivia,)*
            $($(#[doc = $kw_doc])* $kw,)*
            $($(#[doc = $lit_doc])* $lit,)*
            $($(#[doc = $punct_doc])* $punct,)*
            $($(#[doc = $special_doc])* $special,)*
            $($(#[doc = $node_doc])* $node,)*
        }

        /// Every kind, indexed by its `u16` value.
        const ALL_KINDS: &[SyntaxKind] = &[
            $(SyntaxKind::$trivia,)*
            $(SyntaxKind::$kw,)*
            $(SyntaxKind::$lit,)*
            $(SyntaxKind::$punct,)*
            $(SyntaxKind::$special,)*
            $(SyntaxKind::$node,)*
        ];

        impl SyntaxKind {
            /// Whitespace and comments: tokens without meaning for the grammar.
            pub const fn is_trivia(self) -> bool {
                matches!(self, $(SyntaxKind::$trivia)|*)
            }

            /// `main`, `def` or `defxpr`.
            pub const fn is_keyword(self) -> bool {
                matches!(self, $(SyntaxKind::$kw)|*)
            }

            /// Punctuation: `{ } [ ] < > ( ) , ; =`.
            pub const fn is_punct(self) -> bool {
                matches!(self, $(SyntaxKind::$punct)|*)
            }

            /// The fixed text of keywords and punctuation, e.g. `Some("{")` for [`SyntaxKind::L_BRACE`].
            pub const fn fixed_text(self) -> Option<&'static str> {
                match self {
                    $(SyntaxKind::$kw => Some($kw_text),)*
                    $(SyntaxKind::$punct => Some($punct_text),)*
                    _ => None,
                }
            }

            /// The keyword spelled `text` (`"main"` is [`SyntaxKind::MAIN_KW`]), if any.
            pub fn from_keyword(text: &str) -> Option<SyntaxKind> {
                match text {
                    $($kw_text => Some(SyntaxKind::$kw),)*
                    _ => None,
                }
            }

            /// Every punctuation kind.
            const PUNCT: &[SyntaxKind] = &[$(SyntaxKind::$punct,)*];
        }
    };
}

syntax_kinds! {
    trivia {
        /// Spaces, tabs, carriage returns and line feeds.
        WHITESPACE,
        /// `// ...` up to (not including) the end of the line.
        LINE_COMMENT,
        /// `/* ... */`, or `/* ...` up to the end of the file when unterminated.
        BLOCK_COMMENT,
    }
    keywords {
        /// The keyword `main`.
        MAIN_KW = "main",
        /// The keyword `def`.
        DEF_KW = "def",
        /// The keyword `defxpr`.
        DEFXPR_KW = "defxpr",
    }
    literals {
        /// `[A-Za-z_][A-Za-z0-9_]*` that is not a keyword.
        IDENT,
        /// `[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?`.
        NUMBER,
        /// `"..."` on one line (up to the end of the line when unterminated).
        STRING,
    }
    punct {
        /// `{`
        L_BRACE = "{",
        /// `}`
        R_BRACE = "}",
        /// `[`
        L_BRACK = "[",
        /// `]`
        R_BRACK = "]",
        /// `<`
        L_ANGLE = "<",
        /// `>`
        R_ANGLE = ">",
        /// `(`
        L_PAREN = "(",
        /// `)`
        R_PAREN = ")",
        /// `,`
        COMMA = ",",
        /// `;`
        SEMICOLON = ";",
        /// `=`
        EQ = "=",
    }
    special {
        /// A run of characters that start no token (already reported by the lexer).
        ERROR_TOKEN,
        /// The end of the input: what the parser's lookahead sees after the
        /// last token. Never in a tree.
        EOF,
    }
    nodes {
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
        /// Never made by the parser: in the tree the analysis keeps of `main`
        /// (its skeleton), the empty stand-in for one run of its actions that
        /// is analysed as an item of its own.
        PART,
    }
}

use SyntaxKind::*;

/// The punctuation kind of each byte (`PUNCT_OF_BYTE[b'{']` is `L_BRACE`).
const PUNCT_OF_BYTE: [Option<SyntaxKind>; 256] = {
    let mut table = [None; 256];
    let mut i = 0;
    while i < SyntaxKind::PUNCT.len() {
        let kind = SyntaxKind::PUNCT[i];
        if let Some(text) = kind.fixed_text() {
            table[text.as_bytes()[0] as usize] = Some(kind);
        }
        i += 1;
    }
    table
};

impl SyntaxKind {
    /// True for kinds of tokens in a tree, false for [`EOF`] and node kinds.
    pub fn is_token(self) -> bool {
        self <= ERROR_TOKEN
    }

    /// The kind with the given raw value, if any.
    pub fn from_raw(raw: u16) -> Option<SyntaxKind> {
        ALL_KINDS.get(usize::from(raw)).copied()
    }

    /// The punctuation whose text is the one byte `byte` (`b';'` is [`SEMICOLON`]), if any.
    pub fn from_punct(byte: u8) -> Option<SyntaxKind> {
        PUNCT_OF_BYTE[usize::from(byte)]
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

    #[test]
    fn fixed_texts_map_back_to_their_kinds() {
        for &kind in ALL_KINDS {
            let text = kind.fixed_text();
            assert_eq!(
                text.is_some(),
                kind.is_keyword() || kind.is_punct(),
                "{kind:?}"
            );
            match text {
                Some(text) if kind.is_keyword() => {
                    assert_eq!(SyntaxKind::from_keyword(text), Some(kind));
                }
                Some(text) => {
                    assert_eq!(text.len(), 1, "{kind:?}");
                    assert_eq!(SyntaxKind::from_punct(text.as_bytes()[0]), Some(kind));
                }
                None => {}
            }
        }
        assert_eq!(SyntaxKind::from_keyword("mainx"), None);
        assert_eq!(SyntaxKind::from_punct(b'+'), None);
        assert!(!EOF.is_token() && ERROR_TOKEN.is_token() && !SOURCE_FILE.is_token());
    }

    /// Every token kind a lexer produces lexes back from its fixed text.
    #[test]
    fn fixed_texts_lex_to_their_kinds() {
        for &kind in ALL_KINDS {
            if let Some(text) = kind.fixed_text() {
                let tokens = crate::lex(text);
                assert_eq!(tokens.len(), 1, "{text}");
                assert_eq!(tokens[0].0, kind, "{text}");
            }
        }
    }
}
