//! Diagnostics: every problem has a stable code ([`Code`], shared by every
//! layer), a severity, a precise range, a message that says what is wrong
//! and what to do, related ranges, and the data of its fixes ([`Fix`]): the
//! editor builds its quick fixes from that data, never from the message.
//!
//! Position-free stages report [`NodeDiagnostic`]s, placed at a node, which
//! the source map turns into ranges; lowering reports [`Diagnostic`]s whose
//! positions are the anchors of [`crate::anchor`] until they are placed
//! with [`Diagnostic::map_positions`].

pub use mimic_syntax::{Code, Severity};

use crate::params::ParamName;
use crate::resolved::Name;
use crate::source_map::SourceRef;

/// A range elsewhere that helps explain a diagnostic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Related {
    /// The file, when it is not the diagnostic's own (an expression file).
    pub file: Option<String>,
    /// Byte range.
    pub range: (u32, u32),
    /// What this place is.
    pub message: String,
}

/// One problem found in a program.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// The stable code (syntax errors use `E00xx`).
    pub code: Code,
    /// Error or warning.
    pub severity: Severity,
    /// Byte range in the program (or expression file).
    pub range: (u32, u32),
    /// What is wrong and what to do.
    pub message: String,
    /// Other places that help.
    pub related: Vec<Related>,
    /// A suggestion, shown as `help:`.
    pub help: Option<String>,
    /// What would fix the problem, as data (empty when nothing simple does).
    pub fixes: Vec<Fix>,
}

/// A parameter a fix adds, with the value it is given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamFill {
    /// The parameter.
    pub name: ParamName,
    /// Its value as written (empty for a parameter without `=`).
    pub value: &'static str,
}

/// The data of one fix of a diagnostic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Fix {
    /// Insert `text` at `at` (E0010: the missing `;`).
    Insert {
        /// Where.
        at: u32,
        /// What.
        text: String,
    },
    /// Put the bare file name at `range` in double quotes (E0015).
    QuoteFileName {
        /// The bare name.
        range: (u32, u32),
        /// The string literal, quotes and escapes included.
        quoted: String,
    },
    /// Replace the unknown word at `range` by the close name that "did you
    /// mean" found (E0101, E0201, E0107).
    Suggestion {
        /// The unknown word.
        range: (u32, u32),
        /// The close name.
        replacement: Name,
    },
    /// Define the unknown action name as a macro, before `main` (E0101).
    DefineMacro {
        /// The name to define.
        name: Name,
    },
    /// Remove a parameter from its list (E0208).
    RemoveParam {
        /// The parameter.
        param: (u32, u32),
        /// The whole list, `<` to `>`.
        list: (u32, u32),
        /// What to delete: the parameter with the comma that joins it to
        /// the next (or previous) one, or the whole list when it is alone.
        removal: (u32, u32),
    },
    /// Append parameters to the list of an action (E0212, E0213).
    AddParams {
        /// The whole list, `<` to `>`.
        list: (u32, u32),
        /// The offset of the list's `>`, where the parameters go.
        close: u32,
        /// Whether the list has parameters already (a comma is needed).
        has_params: bool,
        /// The parameters to add, in order.
        params: Vec<ParamFill>,
    },
    /// Remove a definition that nothing uses (W0105).
    RemoveDefinition {
        /// The whole definition.
        range: (u32, u32),
    },
}

impl Fix {
    /// Applies `f` to every position of the fix.
    pub fn map_positions(&mut self, f: &dyn Fn(u32) -> u32) {
        let both = |r: &mut (u32, u32)| *r = (f(r.0), f(r.1));
        match self {
            Fix::Insert { at, .. } => *at = f(*at),
            Fix::QuoteFileName { range, .. }
            | Fix::Suggestion { range, .. }
            | Fix::RemoveDefinition { range } => both(range),
            Fix::DefineMacro { .. } => {}
            Fix::RemoveParam {
                param,
                list,
                removal,
            } => {
                both(param);
                both(list);
                both(removal);
            }
            Fix::AddParams { list, close, .. } => {
                both(list);
                *close = f(*close);
            }
        }
    }
}

impl Diagnostic {
    /// A diagnostic with `code`'s severity.
    pub fn new(code: Code, range: (u32, u32), message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity: code.severity(),
            range,
            message: message.into(),
            related: Vec::new(),
            help: None,
            fixes: Vec::new(),
        }
    }

    /// An error diagnostic (the code decides the severity; this reads well
    /// at call sites that report errors).
    pub fn error(code: Code, range: (u32, u32), message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(code, range, message)
    }

    /// Adds a related range in the same file.
    pub fn with_related(mut self, range: (u32, u32), message: impl Into<String>) -> Diagnostic {
        self.related.push(Related {
            file: None,
            range,
            message: message.into(),
        });
        self
    }

    /// Adds a suggestion.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Adds a fix.
    pub fn with_fix(mut self, fix: Fix) -> Diagnostic {
        self.fixes.push(fix);
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// Applies `f` to every position in this file: the range, the related
    /// ranges in this file and the fixes' positions (lowering uses it to
    /// turn anchors into offsets).
    pub fn map_positions(&mut self, f: &dyn Fn(u32) -> u32) {
        self.range = (f(self.range.0), f(self.range.1));
        for related in &mut self.related {
            if related.file.is_none() {
                related.range = (f(related.range.0), f(related.range.1));
            }
        }
        for fix in &mut self.fixes {
            fix.map_positions(f);
        }
    }

    /// The diagnostic of a syntax error of `text`, with the fixes its code
    /// implies (the missing `;`, the quotes of a bare file name).
    pub fn from_syntax(error: &mimic_syntax::SyntaxError, text: &str) -> Diagnostic {
        let range: (u32, u32) = (error.range.start().into(), error.range.end().into());
        let mut d = Diagnostic::from(error);
        match error.code {
            Code::MissingSemicolon => d.fixes.push(Fix::Insert {
                at: range.0,
                text: ";".to_string(),
            }),
            Code::BareFileName => {
                if let Some(name) = text.get(range.0 as usize..range.1 as usize) {
                    d.fixes.push(Fix::QuoteFileName {
                        range,
                        quoted: quote(name),
                    });
                }
            }
            _ => {}
        }
        d
    }
}

/// `text` as a string literal: in double quotes, with `"` and `\\` escaped
/// (the inverse of [`mimic_syntax::ast::unescape_string`]).
fn quote(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        if matches!(c, '"' | '\\') {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

/// Which part of its node a [`NodeDiagnostic`] underlines.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub enum NodePart {
    /// The whole node.
    #[default]
    Whole,
    /// Its `left` or `right` parameter (the whole node when it has none).
    Align,
}

/// A diagnostic of a position-free stage, placed at a node (`At` is a
/// [`SourceRef`], or a node of the item being laid out); the source map
/// gives its range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NodeDiagnostic<At = SourceRef> {
    /// The node it is about.
    pub at: At,
    /// The part of the node it underlines.
    pub part: NodePart,
    /// The stable code.
    pub code: Code,
    /// What is wrong and what to do.
    pub message: String,
    /// A suggestion, shown as `help:`.
    pub help: Option<String>,
}

impl<At> NodeDiagnostic<At> {
    /// A diagnostic at `at` with `code`'s severity.
    pub fn new(code: Code, at: At, message: impl Into<String>) -> Self {
        NodeDiagnostic {
            at,
            part: NodePart::Whole,
            code,
            message: message.into(),
            help: None,
        }
    }

    /// Underlines `part` of the node rather than all of it.
    pub fn on_part(mut self, part: NodePart) -> Self {
        self.part = part;
        self
    }

    /// Adds a suggestion.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The same diagnostic at another kind of place.
    pub fn map_at<B>(self, f: impl FnOnce(At) -> B) -> NodeDiagnostic<B> {
        NodeDiagnostic {
            at: f(self.at),
            part: self.part,
            code: self.code,
            message: self.message,
            help: self.help,
        }
    }

    /// The diagnostic with its node's range.
    pub fn placed(&self, range: (u32, u32)) -> Diagnostic {
        Diagnostic {
            code: self.code,
            severity: self.code.severity(),
            range,
            message: self.message.clone(),
            related: Vec::new(),
            help: self.help.clone(),
            fixes: Vec::new(),
        }
    }
}

impl From<&mimic_syntax::SyntaxError> for Diagnostic {
    fn from(error: &mimic_syntax::SyntaxError) -> Diagnostic {
        Diagnostic {
            code: error.code,
            severity: error.code.severity(),
            range: (error.range.start().into(), error.range.end().into()),
            message: error.message.clone(),
            related: Vec::new(),
            help: error.help.clone(),
            fixes: Vec::new(),
        }
    }
}
