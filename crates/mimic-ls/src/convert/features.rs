//! mimic-ide results to LSP types.
//!
//! Results that name other files ([`FileId`]s) convert in two steps: positions
//! first, on the blocking thread that holds the snapshot ([`Texts`] gives the
//! line index of any file), then URIs ([`FileEdits`], [`FileLoc`],
//! [`PendingDiagnostic`]).

use std::collections::HashMap;
use std::sync::Arc;

use mimic_ide::{
    Assist, AssistKind, Cancellable, CompletionItem, CompletionKind, DocumentSymbol, FileId, Fold,
    FoldKind, Highlight, IdeDiagnostic, InlayHint, LineIndex, Severity, Snapshot, SourceChange,
    SymbolKind, TextEdit,
};
use serde_json::Value;
use tower_lsp_server::ls_types::{
    self as lsp, CodeActionKind, CompletionItemKind, DiagnosticRelatedInformation,
    DiagnosticSeverity, DiagnosticTag, DocumentHighlightKind, FoldingRangeKind, InsertTextFormat,
    Location, MarkupContent, MarkupKind, NumberOrString, Range, Uri, WorkspaceEdit,
};

use super::{Encoding, offset_to_position, range};

/// The line indexes of the files a result names: the request's document's
/// (the one of the text the snapshot holds) or else the snapshot's, built
/// once per revision of the file.
pub struct Texts<'a> {
    snap: &'a Snapshot,
    indexes: HashMap<FileId, Arc<LineIndex>>,
}

impl<'a> Texts<'a> {
    /// `known` is the index of an open document's text as the snapshot sees it.
    pub fn new(snap: &'a Snapshot, known: Option<(FileId, Arc<LineIndex>)>) -> Texts<'a> {
        Texts {
            snap,
            indexes: known.into_iter().collect(),
        }
    }

    /// The line index of `file`.
    pub fn index(&mut self, file: FileId) -> Cancellable<Arc<LineIndex>> {
        if let Some(index) = self.indexes.get(&file) {
            return Ok(index.clone());
        }
        let index = self.snap.line_index(file)?;
        self.indexes.insert(file, index.clone());
        Ok(index)
    }
}

/// A range in a file whose URI is not resolved yet.
#[derive(Clone, Debug)]
pub struct FileLoc {
    /// The file.
    pub file: FileId,
    /// The range, in the negotiated encoding.
    pub range: Range,
}

impl FileLoc {
    /// Converts `range` of `file`.
    pub fn new(texts: &mut Texts, file: FileId, r: (u32, u32), enc: Encoding) -> Cancellable<Self> {
        let index = texts.index(file)?;
        Ok(FileLoc {
            file,
            range: range(&index, r, enc),
        })
    }

    /// The LSP location, if the file has a URI.
    pub fn location(&self, uri_of: &dyn Fn(FileId) -> Option<Uri>) -> Option<Location> {
        Some(Location::new(uri_of(self.file)?, self.range))
    }
}

/// Edits per file, before URIs are resolved.
pub type FileEdits = Vec<(FileId, Vec<lsp::TextEdit>)>;

/// A text edit.
pub fn text_edit(index: &LineIndex, e: &TextEdit, enc: Encoding) -> lsp::TextEdit {
    lsp::TextEdit::new(range(index, e.range, enc), e.new_text.clone())
}

/// Converts the positions of a source change.
pub fn source_change(texts: &mut Texts, c: &SourceChange, enc: Encoding) -> Cancellable<FileEdits> {
    let mut out = Vec::with_capacity(c.edits.len());
    for (file, edits) in &c.edits {
        let index = texts.index(*file)?;
        out.push((
            *file,
            edits.iter().map(|e| text_edit(&index, e, enc)).collect(),
        ));
    }
    Ok(out)
}

/// A workspace edit of `changes` (files without a URI are left out).
pub fn workspace_edit(changes: FileEdits, uri_of: &dyn Fn(FileId) -> Option<Uri>) -> WorkspaceEdit {
    let mut map: HashMap<Uri, Vec<lsp::TextEdit>> = HashMap::new();
    for (file, edits) in changes {
        if let Some(uri) = uri_of(file) {
            map.entry(uri).or_default().extend(edits);
        }
    }
    WorkspaceEdit {
        changes: Some(map),
        ..WorkspaceEdit::default()
    }
}

/// A diagnostic whose related locations still need URIs.
#[derive(Clone, Debug)]
pub struct PendingDiagnostic {
    /// The diagnostic without `related_information`.
    pub diagnostic: lsp::Diagnostic,
    /// Related ranges and their messages.
    pub related: Vec<(FileLoc, String)>,
}

impl PendingDiagnostic {
    /// The finished diagnostic (related ranges in files without a URI are left out).
    pub fn finish(self, uri_of: &dyn Fn(FileId) -> Option<Uri>) -> lsp::Diagnostic {
        let mut d = self.diagnostic;
        let related: Vec<_> = self
            .related
            .into_iter()
            .filter_map(|(loc, message)| {
                Some(DiagnosticRelatedInformation {
                    location: loc.location(uri_of)?,
                    message,
                })
            })
            .collect();
        if !related.is_empty() {
            d.related_information = Some(related);
        }
        d
    }
}

/// The LSP severity of a diagnostic.
pub fn severity(s: Severity) -> DiagnosticSeverity {
    match s {
        Severity::Error => DiagnosticSeverity::ERROR,
        Severity::Warning => DiagnosticSeverity::WARNING,
        Severity::Hint => DiagnosticSeverity::HINT,
    }
}

/// A diagnostic of the file whose line index is `index`; its message ends with the
/// help, if any, on a line of its own.
pub fn diagnostic(
    index: &LineIndex,
    d: &IdeDiagnostic,
    texts: &mut Texts,
    enc: Encoding,
) -> Cancellable<PendingDiagnostic> {
    let message = match &d.help {
        Some(help) => format!("{}\nhelp: {help}", d.message),
        None => d.message.clone(),
    };
    let mut related = Vec::with_capacity(d.related.len());
    for (fr, msg) in &d.related {
        related.push((FileLoc::new(texts, fr.file, fr.range, enc)?, msg.clone()));
    }
    let diagnostic = lsp::Diagnostic {
        range: range(index, d.range, enc),
        severity: Some(severity(d.severity)),
        code: Some(NumberOrString::String(d.code.as_str().to_string())),
        source: Some("mimic".to_owned()),
        message,
        tags: d.unnecessary.then(|| vec![DiagnosticTag::UNNECESSARY]),
        ..lsp::Diagnostic::default()
    };
    Ok(PendingDiagnostic {
        diagnostic,
        related,
    })
}

/// A markdown hover.
pub fn hover(index: &LineIndex, h: &mimic_ide::Hover, enc: Encoding) -> lsp::Hover {
    lsp::Hover {
        contents: lsp::HoverContents::Markup(MarkupContent {
            kind: MarkupKind::Markdown,
            value: h.markdown.clone(),
        }),
        range: Some(range(index, h.range, enc)),
    }
}

/// Fills a missing or null `"uri"` of a command argument object.
fn with_uri(arg: &Value, uri: &Uri) -> Value {
    match arg {
        Value::Object(map) => {
            let mut map = map.clone();
            if map.get("uri").is_none_or(Value::is_null) {
                map.insert("uri".to_owned(), uri.as_str().into());
            }
            // `file` is the path the analysis knows the document by; a
            // document that is not a file (untitled) has a made-up one.
            if !crate::workspace::Roots::is_file(uri) {
                map.remove("file");
            }
            Value::Object(map)
        }
        other => other.clone(),
    }
}

/// A code lens; command argument objects without a `uri` (mimic-ide does not
/// know URIs) get the document's.
pub fn code_lens(
    index: &LineIndex,
    l: &mimic_ide::CodeLens,
    uri: &Uri,
    enc: Encoding,
) -> lsp::CodeLens {
    let command = l.command.as_ref().map(|c| {
        let arguments = match &c.arguments {
            Value::Array(items) => items.iter().map(|a| with_uri(a, uri)).collect(),
            Value::Null => vec![serde_json::json!({ "uri": uri.as_str() })],
            other => vec![with_uri(other, uri)],
        };
        lsp::Command {
            title: l.title.clone(),
            command: c.name.clone(),
            arguments: Some(arguments),
        }
    });
    // A lens without a command still shows its title.
    let command = command.or_else(|| {
        Some(lsp::Command {
            title: l.title.clone(),
            command: String::new(),
            arguments: None,
        })
    });
    lsp::CodeLens {
        range: range(index, l.range, enc),
        command,
        data: None,
    }
}

/// An inlay hint.
pub fn inlay_hint(index: &LineIndex, h: &InlayHint, enc: Encoding) -> lsp::InlayHint {
    lsp::InlayHint {
        position: offset_to_position(index, h.offset, enc),
        label: lsp::InlayHintLabel::String(h.label.clone()),
        kind: None,
        text_edits: None,
        tooltip: None,
        padding_left: Some(true),
        padding_right: None,
        data: None,
    }
}

fn completion_kind(k: CompletionKind) -> CompletionItemKind {
    match k {
        CompletionKind::Keyword => CompletionItemKind::KEYWORD,
        CompletionKind::Macro => CompletionItemKind::FUNCTION,
        CompletionKind::Expression => CompletionItemKind::CLASS,
        CompletionKind::AnimationParameter => CompletionItemKind::FIELD,
        CompletionKind::ParameterName => CompletionItemKind::PROPERTY,
        CompletionKind::Constant => CompletionItemKind::CONSTANT,
        CompletionKind::Snippet => CompletionItemKind::SNIPPET,
        CompletionKind::File => CompletionItemKind::FILE,
    }
}

/// A snippet's text without its tab stops and placeholders (`${1:x}` → `x`,
/// `$1` → nothing, `\$` → `$`), for clients without snippet support.
pub fn strip_snippet(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                if let Some(n) = chars.next() {
                    out.push(n);
                }
            }
            '$' => match chars.peek() {
                Some('{') => {
                    chars.next();
                    while chars.peek().is_some_and(char::is_ascii_digit) {
                        chars.next();
                    }
                    if chars.peek() == Some(&':') {
                        chars.next();
                    }
                }
                Some(d) if d.is_ascii_digit() => {
                    while chars.peek().is_some_and(char::is_ascii_digit) {
                        chars.next();
                    }
                }
                _ => out.push('$'),
            },
            '}' => {}
            _ => out.push(c),
        }
    }
    out
}

/// A completion item; snippets become plain text when the client lacks
/// them. The text goes in a `textEdit` replacing the word being typed, and
/// the documentation is Markdown.
pub fn completion(
    index: &LineIndex,
    c: &CompletionItem,
    snippets: bool,
    enc: Encoding,
) -> lsp::CompletionItem {
    let (insert_text, format) = if c.is_snippet && snippets {
        (c.insert_text.clone(), InsertTextFormat::SNIPPET)
    } else if c.is_snippet {
        (strip_snippet(&c.insert_text), InsertTextFormat::PLAIN_TEXT)
    } else {
        (c.insert_text.clone(), InsertTextFormat::PLAIN_TEXT)
    };
    lsp::CompletionItem {
        label: c.label.clone(),
        kind: Some(completion_kind(c.kind)),
        detail: c.detail.clone(),
        documentation: c.documentation.as_ref().map(|d| {
            lsp::Documentation::MarkupContent(MarkupContent {
                kind: MarkupKind::Markdown,
                value: d.clone(),
            })
        }),
        text_edit: Some(lsp::CompletionTextEdit::Edit(lsp::TextEdit {
            range: range(index, c.replace, enc),
            new_text: insert_text,
        })),
        insert_text_format: Some(format),
        ..lsp::CompletionItem::default()
    }
}

/// A document highlight.
pub fn highlight(index: &LineIndex, h: &Highlight, enc: Encoding) -> lsp::DocumentHighlight {
    lsp::DocumentHighlight {
        range: range(index, h.range, enc),
        kind: Some(if h.write {
            DocumentHighlightKind::WRITE
        } else {
            DocumentHighlightKind::READ
        }),
    }
}

/// The LSP kind of a symbol.
pub fn symbol_kind(k: SymbolKind) -> lsp::SymbolKind {
    match k {
        SymbolKind::Main => lsp::SymbolKind::FUNCTION,
        SymbolKind::Macro => lsp::SymbolKind::FUNCTION,
        SymbolKind::Expression => lsp::SymbolKind::CONSTANT,
        SymbolKind::Sequence => lsp::SymbolKind::ARRAY,
        SymbolKind::Parallel => lsp::SymbolKind::STRUCT,
    }
}

/// A hierarchical document symbol (its selection range kept inside its range).
#[allow(deprecated)] // `deprecated` is a required field of the LSP type
pub fn document_symbol(
    index: &LineIndex,
    s: &DocumentSymbol,
    enc: Encoding,
) -> lsp::DocumentSymbol {
    let full = s.full_range;
    let focus = (s.focus_range.0.max(full.0), s.focus_range.1.min(full.1));
    let focus = if focus.0 <= focus.1 {
        focus
    } else {
        (full.0, full.0)
    };
    lsp::DocumentSymbol {
        name: if s.name.is_empty() {
            "?".to_owned()
        } else {
            s.name.clone()
        },
        detail: s.detail.clone(),
        kind: symbol_kind(s.kind),
        tags: None,
        deprecated: None,
        range: range(index, full, enc),
        selection_range: range(index, focus, enc),
        children: Some(
            s.children
                .iter()
                .map(|c| document_symbol(index, c, enc))
                .collect(),
        ),
    }
}

/// A folding range in whole lines of `text`. A fold that ends with a
/// closing bracket first on its line ends on the line before, so the
/// bracket stays visible. Folds of one line are dropped.
pub fn folding_range(
    index: &LineIndex,
    text: &str,
    f: &Fold,
    enc: Encoding,
) -> Option<lsp::FoldingRange> {
    let (s, e) = (f.range.0.min(f.range.1), f.range.0.max(f.range.1));
    let e = e.min(index.len());
    let start = offset_to_position(index, s, enc).line;
    let last = e.saturating_sub(1).max(s);
    let mut end = index.line(last);
    if f.kind == FoldKind::Region && end > start {
        let line_start = index.line_start(end).unwrap_or(0) as usize;
        let closing = matches!(
            text.as_bytes().get(last as usize),
            Some(b'}' | b']' | b')' | b'>')
        );
        let before = text.get(line_start..(last as usize).max(line_start));
        if closing && before.is_some_and(|b| b.trim().is_empty()) {
            end -= 1;
        }
    }
    (end > start).then(|| lsp::FoldingRange {
        start_line: start,
        end_line: end,
        kind: Some(match f.kind {
            FoldKind::Region => FoldingRangeKind::Region,
            FoldKind::Comment => FoldingRangeKind::Comment,
        }),
        ..lsp::FoldingRange::default()
    })
}

/// A selection range from mimic-ide's ranges, innermost first.
pub fn selection_range(
    index: &LineIndex,
    ranges: &[(u32, u32)],
    at: lsp::Position,
    enc: Encoding,
) -> lsp::SelectionRange {
    let mut current: Option<lsp::SelectionRange> = None;
    for r in ranges.iter().rev() {
        current = Some(lsp::SelectionRange {
            range: range(index, *r, enc),
            parent: current.map(Box::new),
        });
    }
    current.unwrap_or(lsp::SelectionRange {
        range: Range::new(at, at),
        parent: None,
    })
}

/// A code action; the request's diagnostics with the assist's code are attached.
pub fn code_action(
    a: &Assist,
    edits: FileEdits,
    context: &[lsp::Diagnostic],
    uri_of: &dyn Fn(FileId) -> Option<Uri>,
) -> lsp::CodeAction {
    let diagnostics: Vec<lsp::Diagnostic> = match &a.diagnostic_code {
        Some(code) => context
            .iter()
            .filter(|d| matches!(&d.code, Some(NumberOrString::String(c)) if c == code.as_str()))
            .cloned()
            .collect(),
        None => Vec::new(),
    };
    lsp::CodeAction {
        title: a.title.clone(),
        kind: Some(match a.kind {
            AssistKind::QuickFix => CodeActionKind::QUICKFIX,
        }),
        is_preferred: a.preferred.then_some(true),
        diagnostics: (!diagnostics.is_empty()).then_some(diagnostics),
        edit: Some(workspace_edit(edits, uri_of)),
        ..lsp::CodeAction::default()
    }
}
