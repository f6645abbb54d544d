//! The requests a [`Snapshot`] answers; each delegates to its feature module.

use std::sync::Arc;

use mimic_fmt::FormatSettings;
use mimic_tracks::output::Format;

use crate::db::{self, text_of};
use crate::util::{clamp_offset, clamp_range};
use crate::{
    Assist, Cancellable, CodeLens, CompletionItem, DocumentSymbol, FileId, FileRange, Fold,
    Highlight, Hover, IdeDiagnostic, InlayHint, LineIndex, NavigationTarget, SemanticToken,
    Snapshot, SourceChange, TextEdit,
};

impl Snapshot {
    /// The text of a file (empty when it is missing).
    pub fn file_text(&self, file: FileId) -> Cancellable<Arc<str>> {
        self.with(file, || Arc::from(""), text_of)
    }

    /// The line index of a file with LSP line breaks (LF, CRLF, lone CR).
    pub fn line_index(&self, file: FileId) -> Cancellable<Arc<LineIndex>> {
        self.with(file, || Arc::new(LineIndex::lsp("")), db::line_index)
    }

    /// Whether the file exists (an open document, or a file read from
    /// disk that was there and UTF-8 when it was last read).
    pub fn file_exists(&self, file: FileId) -> Cancellable<bool> {
        self.with(file, || false, |db, f| f.text(db).is_some())
    }

    /// Whether the file, or a file it reads (an expression file, a
    /// candidate project file), is still being read from disk (see
    /// [`crate::AnalysisHost::set_deferred_reads`]): its diagnostics would
    /// not be final yet.
    pub fn is_waiting(&self, file: FileId) -> Cancellable<bool> {
        self.with(
            file,
            || false,
            |db, f| {
                let links = f.links(db);
                db::is_reading(db, f)
                    || db::profile_is_reading(db, &links)
                    || links.xprs.values().any(|x| db::is_reading(db, *x))
                    || (links.configs.iter())
                        .any(|c| db::is_reading(db, *c) || db::profile_is_reading(db, &c.links(db)))
            },
        )
    }

    /// Diagnostics: a program's syntax, semantic and track problems; an
    /// expression file's own problems; a project file's error.
    pub fn diagnostics(&self, file: FileId) -> Cancellable<Vec<IdeDiagnostic>> {
        self.with(file, Vec::new, |db, f| {
            crate::diagnostics::diagnostics(db, f).to_vec()
        })
    }

    /// What the text at `offset` is and does (times, shape, definition ...).
    pub fn hover(&self, file: FileId, offset: u32) -> Cancellable<Option<Hover>> {
        self.with(
            file,
            || None,
            |db, f| {
                let offset = clamp_offset(&text_of(db, f), offset);
                crate::hover::hover(db, f, offset)
            },
        )
    }

    /// The byte range of the text each timeline entry comes from, by entry
    /// index (empty without a program): what a preview needs to show where
    /// an action is written.
    pub fn entry_ranges(&self, file: FileId) -> Cancellable<Vec<(u32, u32)>> {
        self.with(file, Vec::new, |db, f| {
            let analysis = crate::semantics::analysis(db, f);
            analysis.program().map_or_else(Vec::new, |p| {
                p.timeline
                    .iter()
                    .map(|e| analysis.source_map.entry_range(e))
                    .collect()
            })
        })
    }

    /// The times of every group and action, and the program's length.
    pub fn code_lenses(&self, file: FileId) -> Cancellable<Vec<CodeLens>> {
        self.with(file, Vec::new, crate::lenses::code_lenses)
    }

    /// The times of the actions that end within `range`.
    pub fn inlay_hints(&self, file: FileId, range: (u32, u32)) -> Cancellable<Vec<InlayHint>> {
        self.with(file, Vec::new, |db, f| {
            let range = clamp_range(&text_of(db, f), range);
            crate::inlay::inlay_hints(db, f, range)
        })
    }

    /// Every classified token, in order; none spans lines.
    pub fn semantic_tokens(&self, file: FileId) -> Cancellable<Vec<SemanticToken>> {
        self.with(file, Vec::new, |db, f| {
            crate::semantic_tokens::semantic_tokens(db, f, None)
        })
    }

    /// The classified tokens that touch `range`, in order; only that part
    /// of the tree is walked.
    pub fn semantic_tokens_in(
        &self,
        file: FileId,
        range: (u32, u32),
    ) -> Cancellable<Vec<SemanticToken>> {
        self.with(file, Vec::new, |db, f| {
            let range = clamp_range(&text_of(db, f), range);
            crate::semantic_tokens::semantic_tokens(db, f, Some(range))
        })
    }

    /// Completions at `offset`.
    pub fn completions(&self, file: FileId, offset: u32) -> Cancellable<Vec<CompletionItem>> {
        self.with(file, Vec::new, |db, f| {
            let offset = clamp_offset(&text_of(db, f), offset);
            crate::completion::completions(db, f, offset)
        })
    }

    /// Where the macro, expression, file or constant at `offset` is defined.
    pub fn goto_definition(&self, file: FileId, offset: u32) -> Cancellable<Vec<NavigationTarget>> {
        self.with(file, Vec::new, |db, f| {
            let offset = clamp_offset(&text_of(db, f), offset);
            crate::navigation::goto_definition(db, f, offset)
        })
    }

    /// Every use of the definition at `offset` (and the definition itself
    /// when `include_declaration`).
    pub fn references(
        &self,
        file: FileId,
        offset: u32,
        include_declaration: bool,
    ) -> Cancellable<Vec<FileRange>> {
        self.with(file, Vec::new, |db, f| {
            let offset = clamp_offset(&text_of(db, f), offset);
            crate::navigation::references(db, f, offset, include_declaration)
        })
    }

    /// The occurrences of the name at `offset` in its file.
    pub fn document_highlights(&self, file: FileId, offset: u32) -> Cancellable<Vec<Highlight>> {
        self.with(file, Vec::new, |db, f| {
            let offset = clamp_offset(&text_of(db, f), offset);
            crate::navigation::document_highlights(db, f, offset)
        })
    }

    /// The range of the name that would be renamed, or why nothing can be.
    pub fn prepare_rename(
        &self,
        file: FileId,
        offset: u32,
    ) -> Cancellable<Result<(u32, u32), String>> {
        self.with(
            file,
            || Err("unknown file".to_string()),
            |db, f| {
                let offset = clamp_offset(&text_of(db, f), offset);
                crate::rename::prepare_rename(db, f, offset)
            },
        )
    }

    /// Renames the macro or expression at `offset`; refuses invalid
    /// identifiers, keywords, names already taken and profile parameters.
    pub fn rename(
        &self,
        file: FileId,
        offset: u32,
        new_name: &str,
    ) -> Cancellable<Result<SourceChange, String>> {
        self.with(
            file,
            || Err("unknown file".to_string()),
            |db, f| {
                let offset = clamp_offset(&text_of(db, f), offset);
                crate::rename::rename(db, f, offset, new_name)
            },
        )
    }

    /// The outline: definitions and `main`, with their nested groups.
    pub fn document_symbols(&self, file: FileId) -> Cancellable<Vec<DocumentSymbol>> {
        self.with(file, Vec::new, crate::symbols::document_symbols)
    }

    /// Groups, long parameter lists and keyframes, comments.
    pub fn folding_ranges(&self, file: FileId) -> Cancellable<Vec<Fold>> {
        self.with(file, Vec::new, crate::folding::folding_ranges)
    }

    /// For each offset, the ranges around it, innermost first.
    pub fn selection_ranges(
        &self,
        file: FileId,
        offsets: &[u32],
    ) -> Cancellable<Vec<Vec<(u32, u32)>>> {
        self.with(file, Vec::new, |db, f| {
            crate::selection::selection_ranges(db, f, offsets)
        })
    }

    /// The edits that format the file; `None` when it has syntax errors.
    /// `editor` holds the editor's options, below the project's `[format]`.
    pub fn format(
        &self,
        file: FileId,
        editor: &FormatSettings,
    ) -> Cancellable<Option<Vec<TextEdit>>> {
        self.with(
            file,
            || None,
            |db, f| crate::format::format_file(db, f, None, editor),
        )
    }

    /// The edits of [`Snapshot::format`] that touch `range`.
    pub fn format_range(
        &self,
        file: FileId,
        range: (u32, u32),
        editor: &FormatSettings,
    ) -> Cancellable<Option<Vec<TextEdit>>> {
        self.with(
            file,
            || None,
            |db, f| {
                let range = clamp_range(&text_of(db, f), range);
                crate::format::format_file(db, f, Some(range), editor)
            },
        )
    }

    /// Quick fixes for the diagnostics in `range`.
    pub fn code_actions(&self, file: FileId, range: (u32, u32)) -> Cancellable<Vec<Assist>> {
        self.with(file, Vec::new, |db, f| {
            let range = clamp_range(&text_of(db, f), range);
            crate::assists::code_actions(db, f, range)
        })
    }

    /// The program's tracks in `format`, or its errors.
    pub fn compile(
        &self,
        file: FileId,
        format: Format,
    ) -> Cancellable<Result<String, Vec<IdeDiagnostic>>> {
        self.with(
            file,
            || Err(Vec::new()),
            |db, f| crate::output::compile(db, f, format),
        )
    }

    /// The program as a Live Link Face take or a glTF (animation `name`),
    /// or its errors.
    pub fn export(
        &self,
        file: FileId,
        format: crate::output::ExportFormat,
        name: &str,
    ) -> Cancellable<Result<Vec<u8>, Vec<IdeDiagnostic>>> {
        self.with(
            file,
            || Err(Vec::new()),
            |db, f| crate::output::export(db, f, format, name),
        )
    }

    /// The program's timeline as JSON (`json`) or indented text, or its errors.
    pub fn timeline(
        &self,
        file: FileId,
        json: bool,
    ) -> Cancellable<Result<String, Vec<IdeDiagnostic>>> {
        self.with(
            file,
            || Err(Vec::new()),
            |db, f| crate::output::timeline(db, f, json),
        )
    }

    /// A plot of the program's tracks as SVG, or its errors.
    pub fn plot_svg(&self, file: FileId) -> Cancellable<Result<String, Vec<IdeDiagnostic>>> {
        self.with(file, || Err(Vec::new()), crate::output::plot_svg)
    }
}
