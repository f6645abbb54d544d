//! The IDE layer of MIMIC: an incremental [salsa] database of the open
//! documents and every editor feature as a plain function, with byte offsets
//! and no LSP types (the server `mimic-ls` converts).
//!
//! [`AnalysisHost`] owns the database and is mutated by the server's main
//! loop ([`AnalysisHost::set_file_text`], [`AnalysisHost::close_file`],
//! [`AnalysisHost::file_changed_on_disk`], [`AnalysisHost::set_settings`]).
//! [`AnalysisHost::snapshot`] gives a [`Snapshot`] that answers requests on
//! any thread; once the host changes, its queries return `Err(Cancelled)`.
//!
//! # Inputs and queries
//!
//! Every file the analysis may read is a salsa input (its text, or `None`
//! when it does not exist): the open documents, and the files they name. The
//! host registers the latter itself, because inputs cannot be created inside
//! queries: after each change of a program it parses it and registers every
//! `defxpr` target (relative to the program's folder) and every
//! `mimic.toml` on the way up from the program's folder, reading them from
//! disk unless they are open. The program's input records these links, and
//! the expression loader of [`mimic_analysis::analyze`] reads `.xpr` texts
//! through the database, so an edit of `smile.xpr` re-runs only the programs
//! that use it. The nearest existing `mimic.toml` is the project file; its
//! text is an input like any other, so editing it updates the diagnostics of
//! the programs below it. [`Settings`] override it (profile, rate, defines).
//!
//! Queries: `parse(file)` → the item queries of `semantics.rs` (each
//! definition and `main` lowered and laid out on its own, position-free,
//! memoised per item) → `resolved(file)` (pass two) → `analysis(file)`
//! (everything placed in the text) → `diagnostics(file)`, with
//! `project_config(file)` and `track_check(file)` (clamping warnings) on
//! the side; docs/architecture.md lists what each depends on and what an
//! edit re-runs. Features are functions of the database in their own
//! modules.

mod api;
mod assists;
#[cfg(test)]
mod assists_tests;
mod completion;
mod db;
mod diagnostics;
mod disk;
mod drop_later;
mod folding;
mod format;
mod host;
mod hover;
mod index;
mod inlay;
mod item_syntax;
mod lenses;
mod links;
mod navigation;
mod output;
mod program_view;
mod rename;
mod selection;
mod semantic_tokens;
mod semantics;
mod signature_help;
mod symbols;
mod track_check;
mod util;
mod xpr;

#[cfg(test)]
mod fixture;

pub use disk::DiskRead;
pub use host::{AnalysisHost, Cancellable, Cancelled, Snapshot};
pub use links::{DocumentLink, code_url};
pub use mimic_analysis::ReadError;
pub use mimic_analysis::lines::{LineBreaks, LineIndex, PositionEncoding};
pub use mimic_analysis::{Decimal, Fix, Overrides, ParamFill};
pub use mimic_fmt::{FormatOptions, FormatSettings};
pub use mimic_syntax::Code;
pub use output::ExportFormat;
pub use program_view::ProgramView;
pub use signature_help::{SignatureHelp, SignatureParameter};

/// A file known to the [`AnalysisHost`]: a program, an expression file or a
/// project file. Stable for the host's lifetime.
#[derive(Copy, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct FileId(pub u32);

/// Editor settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// What overrides the project file (profile, rate, defines, ...), the
    /// same overrides as the CLI's flags.
    pub overrides: Overrides,
    /// Whether to show the times of actions as inlay hints (default true).
    pub inlay_hints: bool,
    /// Where the documentation of the diagnostic codes is (`docsUrl`):
    /// diagnostics link to [`code_url`] of it. None by default.
    pub docs_url: Option<String>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            overrides: Overrides::default(),
            inlay_hints: true,
            docs_url: None,
        }
    }
}

/// How serious a diagnostic is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Severity {
    /// The program cannot be compiled.
    Error,
    /// Compiles, but probably not what was meant.
    Warning,
    /// A suggestion.
    Hint,
}

/// A range in some file.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct FileRange {
    /// The file.
    pub file: FileId,
    /// Byte range in it.
    pub range: (u32, u32),
}

/// A problem in a file, ready for the editor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IdeDiagnostic {
    /// Byte range in the file.
    pub range: (u32, u32),
    /// Error, warning or hint.
    pub severity: Severity,
    /// The stable code.
    pub code: Code,
    /// What is wrong and what to do.
    pub message: String,
    /// A suggestion (`did you mean `x`?`).
    pub help: Option<String>,
    /// Other places that explain the problem.
    pub related: Vec<(FileRange, String)>,
    /// Whether the range is unnecessary code (an unused definition).
    pub unnecessary: bool,
    /// What would fix it, as data (the quick fixes are built from it).
    pub fixes: Vec<Fix>,
}

/// The text shown when hovering.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hover {
    /// The range the hover is about.
    pub range: (u32, u32),
    /// Markdown.
    pub markdown: String,
}

/// A command attached to a code lens.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LensCommand {
    /// The command, e.g. `mimic.compile`.
    pub name: String,
    /// Its arguments (JSON).
    pub arguments: serde_json::Value,
}

/// A line of text above an action or group.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CodeLens {
    /// The range it is about (shown above its first line).
    pub range: (u32, u32),
    /// The text, e.g. `0 s → 132 s`.
    pub title: String,
    /// The command run when it is clicked.
    pub command: Option<LensCommand>,
}

/// A label shown inside the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InlayHint {
    /// Where it is shown (byte offset).
    pub offset: u32,
    /// The label, e.g. ` ⟨0 s → 30 s⟩`.
    pub label: String,
}

/// The kinds of semantic tokens.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum SemanticTokenKind {
    /// `main`, `def`, `defxpr`.
    Keyword,
    /// A `def` macro name.
    Macro,
    /// A `defxpr` expression name.
    Expression,
    /// An animation parameter (`jaw`).
    AnimationParameter,
    /// A parameter name inside `< >` (`in`, `sin`).
    ParameterName,
    /// A number.
    Number,
    /// A string (file name).
    String,
    /// A comment.
    Comment,
    /// A symbolic constant (`value=NAME`).
    Constant,
}

/// One classified range of text; never spans lines.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct SemanticToken {
    /// Byte range.
    pub range: (u32, u32),
    /// Its kind.
    pub kind: SemanticTokenKind,
    /// Whether this is where the name is defined.
    pub declaration: bool,
}

/// The kinds of completion items.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum CompletionKind {
    /// `main`, `def`, `defxpr`.
    Keyword,
    /// An animation parameter.
    AnimationParameter,
    /// A `def` macro.
    Macro,
    /// A `defxpr` expression.
    Expression,
    /// A parameter name inside `< >`.
    ParameterName,
    /// A symbolic constant.
    Constant,
    /// A group of parameters (a snippet).
    Snippet,
    /// A file name.
    File,
}

/// One completion proposal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompletionItem {
    /// What is shown.
    pub label: String,
    /// Its kind.
    pub kind: CompletionKind,
    /// A detail shown beside it (a range, a duration).
    pub detail: Option<String>,
    /// What is inserted.
    pub insert_text: String,
    /// Whether `insert_text` is an LSP snippet (`${1:x}` placeholders).
    pub is_snippet: bool,
    /// What it is, in Markdown (a parameter's rules, a macro's text).
    pub documentation: Option<String>,
    /// The byte range `insert_text` replaces: the word being typed, or
    /// the empty range at the cursor.
    pub replace: (u32, u32),
}

/// A place to go to.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct NavigationTarget {
    /// The file.
    pub file: FileId,
    /// The whole item (a definition).
    pub full_range: (u32, u32),
    /// Its name.
    pub focus_range: (u32, u32),
}

/// An occurrence of the name under the cursor.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Highlight {
    /// Byte range.
    pub range: (u32, u32),
    /// Whether this is the definition.
    pub write: bool,
}

/// A replacement of a range of text.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TextEdit {
    /// Byte range replaced.
    pub range: (u32, u32),
    /// The new text.
    pub new_text: String,
}

/// Edits of one or more files.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SourceChange {
    /// Per file, non-overlapping edits sorted by offset.
    pub edits: Vec<(FileId, Vec<TextEdit>)>,
}

/// The kinds of document symbols.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// `def NAME { }`.
    Macro,
    /// `defxpr NAME "file"`.
    Expression,
    /// `main`.
    Main,
    /// `{ }`.
    Sequence,
    /// `[ ]`.
    Parallel,
}

/// An entry of the outline.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DocumentSymbol {
    /// The name.
    pub name: String,
    /// Times or the file name.
    pub detail: Option<String>,
    /// Its kind.
    pub kind: SymbolKind,
    /// The whole item.
    pub full_range: (u32, u32),
    /// Its name or opening bracket.
    pub focus_range: (u32, u32),
    /// Nested symbols.
    pub children: Vec<DocumentSymbol>,
}

/// The kinds of folding ranges.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum FoldKind {
    /// A group, parameter list or keyframes.
    Region,
    /// A block comment or a run of line comments.
    Comment,
}

/// A foldable range.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Fold {
    /// Byte range (over at least two lines).
    pub range: (u32, u32),
    /// Its kind.
    pub kind: FoldKind,
}

/// The kinds of code actions.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum AssistKind {
    /// Fixes a diagnostic (no refactoring is offered yet).
    QuickFix,
}

/// A code action.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Assist {
    /// What it does.
    pub title: String,
    /// Quick fix or refactoring.
    pub kind: AssistKind,
    /// Whether it is the preferred fix of its diagnostic (exactly one per
    /// diagnostic: its first fix).
    pub preferred: bool,
    /// The code of the diagnostic it fixes.
    pub diagnostic_code: Option<Code>,
    /// The edits.
    pub change: SourceChange,
}
