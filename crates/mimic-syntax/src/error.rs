//! Syntax errors and their stable codes.

use rowan::TextRange;

/// A syntax error: what the lexer or the parser found wrong, and where.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct SyntaxError {
    /// Stable code such as `"E0010"`; see [`codes`].
    pub code: &'static str,
    /// What is wrong and what to do, in one sentence.
    pub message: String,
    /// The bytes the error is about (may be empty: "expected X here").
    pub range: TextRange,
    /// An optional hint, e.g. the text of a fix.
    pub help: Option<String>,
}

impl SyntaxError {
    /// A new error without help.
    pub fn new(code: &'static str, message: impl Into<String>, range: TextRange) -> SyntaxError {
        SyntaxError {
            code,
            message: message.into(),
            range,
            help: None,
        }
    }

    /// The same error with a help note.
    pub fn with_help(mut self, help: impl Into<String>) -> SyntaxError {
        self.help = Some(help.into());
        self
    }
}

impl std::fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "error[{}] at {:?}: {}",
            self.code, self.range, self.message
        )?;
        if let Some(help) = &self.help {
            write!(f, " (help: {help})")?;
        }
        Ok(())
    }
}

impl std::error::Error for SyntaxError {}

/// The stable codes of syntax errors (`E0001`–`E0031`).
pub mod codes {
    /// A character that starts no token.
    pub const UNEXPECTED_CHAR: &str = "E0001";
    /// `/*` without `*/`.
    pub const UNTERMINATED_COMMENT: &str = "E0002";
    /// `"` without a closing quote on the same line.
    pub const UNTERMINATED_STRING: &str = "E0003";
    /// An escape other than `\"` and `\\` in a string.
    pub const INVALID_ESCAPE: &str = "E0004";
    /// An action not followed by `;` or keyframes.
    pub const MISSING_SEMICOLON: &str = "E0010";
    /// A parameter list without `>`.
    pub const MISSING_R_ANGLE: &str = "E0011";
    /// Keyframes without `)`.
    pub const MISSING_R_PAREN: &str = "E0012";
    /// A group without its closing `}` or `]`, or closed by the other bracket.
    pub const UNCLOSED_GROUP: &str = "E0013";
    /// A token where none of its kind can stand.
    pub const UNEXPECTED_TOKEN: &str = "E0014";
    /// `defxpr NAME file.xpr` without quotes.
    pub const BARE_FILE_NAME: &str = "E0015";
    /// `def` or `defxpr` after `main`.
    pub const DEFINITION_AFTER_MAIN: &str = "E0016";
    /// `{ }` or `[ ]`.
    pub const EMPTY_GROUP: &str = "E0017";
    /// `< >`.
    pub const EMPTY_PARAMS: &str = "E0018";
    /// A file without `main`.
    pub const NO_MAIN: &str = "E0019";
    /// A second `main`.
    pub const SECOND_MAIN: &str = "E0020";
    /// `name =` without a value.
    pub const MISSING_VALUE: &str = "E0021";
    /// `main`, `def NAME` or parameters without the group that must follow.
    pub const MISSING_GROUP: &str = "E0022";
    /// A token other than a number or `;` inside keyframes.
    pub const UNEXPECTED_IN_KEYFRAMES: &str = "E0023";
    /// Groups nested deeper than [`crate::MAX_NESTING`].
    pub const NESTING_TOO_DEEP: &str = "E0024";
    /// `def` or `defxpr` without a name.
    pub const MISSING_NAME: &str = "E0025";
    /// A parameter list entry without a parameter name.
    pub const MISSING_PARAM_NAME: &str = "E0026";
    /// Keyframe times or values without their `;`.
    pub const MISSING_KEYFRAME_SEMICOLON: &str = "E0027";
    /// `defxpr NAME` without a file name.
    pub const MISSING_FILE_NAME: &str = "E0028";
    /// Two parameters without `,` between them.
    pub const MISSING_COMMA: &str = "E0029";
    /// The program's group without the keyword `main`.
    pub const MISSING_MAIN_KW: &str = "E0030";
    /// `( ... )` keyframes without the parameter name before them.
    pub const MISSING_KEYFRAME_NAME: &str = "E0031";

    /// Every code with a one-line summary, in order.
    pub const ALL: &[(&str, &str)] = &[
        (UNEXPECTED_CHAR, "unexpected character"),
        (UNTERMINATED_COMMENT, "unterminated block comment"),
        (UNTERMINATED_STRING, "unterminated string"),
        (INVALID_ESCAPE, "invalid escape in string"),
        (MISSING_SEMICOLON, "expected `;` after an action"),
        (MISSING_R_ANGLE, "expected `>` to close the parameter list"),
        (MISSING_R_PAREN, "expected `)` to close the keyframes"),
        (UNCLOSED_GROUP, "expected `}` or `]` to close a group"),
        (UNEXPECTED_TOKEN, "unexpected token"),
        (BARE_FILE_NAME, "file name without quotes"),
        (DEFINITION_AFTER_MAIN, "definition after `main`"),
        (EMPTY_GROUP, "empty group"),
        (EMPTY_PARAMS, "empty parameter list"),
        (NO_MAIN, "no `main`"),
        (SECOND_MAIN, "second `main`"),
        (MISSING_VALUE, "`=` without a value"),
        (MISSING_GROUP, "expected a group"),
        (UNEXPECTED_IN_KEYFRAMES, "unexpected token in keyframes"),
        (NESTING_TOO_DEEP, "nesting too deep"),
        (MISSING_NAME, "expected a name after `def` or `defxpr`"),
        (MISSING_PARAM_NAME, "expected a parameter name"),
        (MISSING_KEYFRAME_SEMICOLON, "expected `;` in keyframes"),
        (
            MISSING_FILE_NAME,
            "expected a file name after `defxpr NAME`",
        ),
        (MISSING_COMMA, "expected `,` between parameters"),
        (
            MISSING_MAIN_KW,
            "expected `main` before the program's group",
        ),
        (MISSING_KEYFRAME_NAME, "keyframes without a parameter name"),
    ];
}
