//! The syntax layer of MIMIC: lexer, lossless syntax tree, resilient parser
//! and typed AST (spec §1, §2).
//!
//! ```
//! let parse = mimic_syntax::parse("main { jaw <in=1, value=0.5>; }");
//! assert!(parse.errors().is_empty());
//! assert_eq!(parse.syntax_node().to_string(), "main { jaw <in=1, value=0.5>; }");
//! let main = parse.tree().main().unwrap();
//! assert_eq!(main.group().unwrap().actions().count(), 1);
//! ```
//!
//! [`parse`] never fails and never panics: it always returns a tree holding
//! every byte of the input, plus the syntax errors found on the way.

#![warn(missing_docs)]

mod action;
pub mod ast;
pub mod code;
mod error;
mod grammar;
mod lexer;
pub mod number;
mod offset;
mod parser;
mod reparse;
mod reparse_list;
mod syntax_kind;
mod token_set;
mod tree_builder;

use std::sync::Arc;

pub use code::{Code, Severity};
pub use error::SyntaxError;
pub use lexer::{lex, lex_with_errors};
pub use offset::token_at_offset;
pub use parser::MAX_NESTING;
pub use reparse::{Edit, Reparsed};
pub use rowan::{TextRange, TextSize};
pub use syntax_kind::{MimicLanguage, SyntaxKind};

use ast::AstNode;

/// A node of the MIMIC syntax tree.
pub type SyntaxNode = rowan::SyntaxNode<MimicLanguage>;
/// A token of the MIMIC syntax tree.
pub type SyntaxToken = rowan::SyntaxToken<MimicLanguage>;
/// A node or a token.
pub type SyntaxElement = rowan::SyntaxElement<MimicLanguage>;
/// The children of a node.
pub type SyntaxNodeChildren = rowan::SyntaxNodeChildren<MimicLanguage>;

/// The result of [`parse`]: a lossless tree and the syntax errors.
///
/// Cheap to clone (both parts are reference counted).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub struct Parse {
    green: rowan::GreenNode,
    errors: Arc<[SyntaxError]>,
}

impl Parse {
    /// The root of the tree (a SOURCE_FILE node).
    pub fn syntax_node(&self) -> SyntaxNode {
        SyntaxNode::new_root(self.green.clone())
    }

    /// The typed root of the tree.
    pub fn tree(&self) -> ast::SourceFile {
        match ast::SourceFile::cast(self.syntax_node()) {
            Some(file) => file,
            // The parser always builds a SOURCE_FILE root.
            None => unreachable!("the root of a parse is a SOURCE_FILE"),
        }
    }

    /// The green (immutable, position-independent) tree.
    pub fn green(&self) -> &rowan::GreenNode {
        &self.green
    }

    /// The syntax errors, sorted by start offset.
    pub fn errors(&self) -> &[SyntaxError] {
        &self.errors
    }

    /// True if there are no syntax errors.
    pub fn is_ok(&self) -> bool {
        self.errors.is_empty()
    }

    /// The tree as indented text (one node or token a line, with ranges and
    /// token texts) followed by the errors; used by snapshot tests and `mimic parse`.
    pub fn debug_tree(&self) -> String {
        debug_tree(&self.syntax_node(), &self.errors)
    }
}

/// Renders `root` and `errors` the way [`Parse::debug_tree`] does.
pub fn debug_tree(root: &SyntaxNode, errors: &[SyntaxError]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let mut indent = 0usize;
    for event in root.preorder_with_tokens() {
        match event {
            rowan::WalkEvent::Enter(element) => {
                for _ in 0..indent {
                    out.push_str("  ");
                }
                match element {
                    rowan::NodeOrToken::Node(node) => {
                        let _ = writeln!(out, "{:?}@{:?}", node.kind(), node.text_range());
                    }
                    rowan::NodeOrToken::Token(token) => {
                        let _ = writeln!(
                            out,
                            "{:?}@{:?} {:?}",
                            token.kind(),
                            token.text_range(),
                            token.text()
                        );
                    }
                }
                indent += 1;
            }
            rowan::WalkEvent::Leave(_) => indent -= 1,
        }
    }
    for error in errors {
        let _ = writeln!(
            out,
            "error[{}]@{:?}: {}",
            error.code, error.range, error.message
        );
        if let Some(help) = &error.help {
            let _ = writeln!(out, "  help: {help}");
        }
    }
    out
}

/// Parses a MIMIC program. Never fails: errors are in [`Parse::errors`].
///
/// The tree is lossless: `parse(text).syntax_node().to_string() == text`.
pub fn parse(text: &str) -> Parse {
    let lexed = lexer::tokenize(text);
    let mut p = parser::Parser::new(&lexed);
    grammar::source_file(&mut p);
    let (green, errors, suppressed) = p.finish_tree();
    Parse {
        green,
        errors: merge_errors(errors, &suppressed, &lexed.errors).into(),
    }
}

/// The errors of a parse: the parser's `errors`, then the `lexer`'s errors
/// except those inside a `suppressed` range (replaced by a parser error),
/// stably sorted by start offset (so at one offset the parser's come first).
pub(crate) fn merge_errors(
    mut errors: Vec<SyntaxError>,
    suppressed: &[TextRange],
    lexer: &[SyntaxError],
) -> Vec<SyntaxError> {
    // Both lists are in source order: merge with two cursors.
    let mut next_suppressed = suppressed.iter().peekable();
    for error in lexer {
        while next_suppressed
            .peek()
            .is_some_and(|r| r.end() <= error.range.start() && !r.contains_range(error.range))
        {
            next_suppressed.next();
        }
        let hidden = next_suppressed
            .peek()
            .is_some_and(|r| r.contains_range(error.range));
        if !hidden {
            errors.push(error.clone());
        }
    }
    errors.sort_by_key(|e| e.range.start());
    errors
}

/// Whether `text` has the form of an IDENT of spec §1,
/// `[A-Za-z_][A-Za-z0-9_]*` (keywords included).
pub fn is_ident(text: &str) -> bool {
    let mut chars = text.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
