//! The `LanguageServer` implementation: protocol glue only. Analysis runs in
//! [`Shared::query`], conversions live in [`crate::convert`].

use std::sync::Arc;

use serde_json::Value;
use tower_lsp_server::jsonrpc::{self, Result};
use tower_lsp_server::ls_types::*;
use tower_lsp_server::{Client, LanguageServer};

use crate::capabilities::{capabilities, client_caps, file_watchers};
use crate::commands;
use crate::config::settings_from_json;
use crate::convert::{self, Encoding, FileLoc};
use crate::documents::{Document, Language, uri_to_path};
use crate::world::{Ctx, HostOp, QueryError, Shared};
use mimic_ide::Settings;

/// The language server.
pub struct Server {
    client: Client,
    shared: Arc<Shared>,
}

impl Server {
    /// A server talking to `client`, sharing `shared` with the diagnostics task.
    pub fn new(client: Client, shared: Arc<Shared>) -> Server {
        Server { client, shared }
    }

    /// Another handle on the same server, for spawned tasks.
    fn handle(&self) -> Server {
        Server {
            client: self.client.clone(),
            shared: self.shared.clone(),
        }
    }

    /// Runs a query on `uri`'s document; logs panics; maps cancellation to
    /// `ContentModified`. `Ok(None)` if the document is not open.
    async fn query<T, F>(&self, what: &str, uri: &Uri, f: F) -> Result<Option<T>>
    where
        T: Send + 'static,
        F: FnMut(&mut Ctx<'_>) -> mimic_ide::Cancellable<T> + Send + 'static,
    {
        match self.shared.query(what, uri, f).await {
            Ok(v) => Ok(v),
            Err(e) => {
                if let QueryError::Panic(msg) = &e {
                    let text = crate::messages::query_panicked(what, uri, msg);
                    self.client.log_message(MessageType::ERROR, text).await;
                }
                Err(e.into_rpc(what))
            }
        }
    }

    /// `mimic/previewCursor`: the editor's cursor, for the live preview.
    pub async fn preview_cursor(&self, params: TextDocumentPositionParams) {
        crate::preview::cursor(&self.shared, params);
    }

    /// The document's semantic tokens, from the cache when the host has not
    /// changed since they were computed.
    async fn tokens(&self, what: &str, uri: &Uri) -> Result<Option<crate::cache::Tokens>> {
        let shared = self.shared.clone();
        self.query(what, uri, move |cx| {
            if let Some(t) = shared.cache.tokens(&cx.uri)
                && t.revision == cx.revision
            {
                return Ok(t);
            }
            let tokens = cx.snap.semantic_tokens(cx.file)?;
            let data = convert::semantic_tokens(&cx.index, tokens, cx.enc, None);
            Ok(shared.cache.store_tokens(&cx.uri, cx.revision, data))
        })
        .await
    }

    async fn log(&self, typ: MessageType, text: String) {
        self.client.log_message(typ, text).await;
    }

    /// Applies new settings and asks for everything that depends on them.
    async fn apply_config(&self, config: Settings, warnings: Vec<String>) {
        let caps = {
            let mut world = self.shared.lock();
            world.queue(HostOp::Settings(config.clone()));
            world.config = config;
            world.mark_all_dirty();
            world.caps
        };
        self.shared.changed.notify_one();
        for w in warnings {
            self.log(MessageType::WARNING, format!("mimic-ls: {w}"))
                .await;
        }
        let client = self.client.clone();
        tokio::spawn(async move {
            // The answers do not matter; a client that fails them just keeps old hints.
            if caps.inlay_refresh {
                let _ = client.inlay_hint_refresh().await;
            }
            if caps.lens_refresh {
                let _ = client.code_lens_refresh().await;
            }
            if caps.tokens_refresh {
                let _ = client.semantic_tokens_refresh().await;
            }
        });
    }

    /// Pulls the `mimic` section with `workspace/configuration`.
    async fn pull_config(&self) {
        let item = ConfigurationItem {
            scope_uri: None,
            section: Some("mimic".to_owned()),
        };
        match self.client.configuration(vec![item]).await {
            Ok(values) => {
                let section = values.into_iter().next().unwrap_or(Value::Null);
                let wrapped = serde_json::json!({ "mimic": section });
                if let Some((c, w)) = settings_from_json(&wrapped) {
                    self.apply_config(c, w).await;
                }
            }
            Err(e) => {
                self.log(
                    MessageType::WARNING,
                    format!("mimic-ls: workspace/configuration failed: {e}"),
                )
                .await
            }
        }
    }
}

fn failed(message: String) -> jsonrpc::Error {
    jsonrpc::Error {
        code: crate::REQUEST_FAILED,
        message: message.into(),
        data: None,
    }
}

/// Resolves URIs of locations (dropping those of files without one).
fn locations(shared: &Shared, locs: Vec<FileLoc>) -> Vec<Location> {
    shared.with_uris(|uri_of| locs.iter().filter_map(|l| l.location(uri_of)).collect())
}

impl LanguageServer for Server {
    async fn initialize(&self, params: InitializeParams) -> Result<InitializeResult> {
        let enc = Encoding::negotiate(
            params
                .capabilities
                .general
                .as_ref()
                .and_then(|g| g.position_encodings.as_deref()),
        );
        let caps = client_caps(&params.capabilities);
        let config = params
            .initialization_options
            .as_ref()
            .and_then(settings_from_json);
        {
            let mut world = self.shared.lock();
            world.enc = enc;
            world.caps = caps;
            world.settings_given = config.is_some();
            world.roots = crate::workspace::Roots::from_initialize(&params);
            let folders = world.roots.folders().to_vec();
            world.queue(HostOp::Folders(folders));
            if let Some((c, _)) = &config {
                world.queue(HostOp::Settings(c.clone()));
                world.config = c.clone();
            }
        }
        Ok(InitializeResult {
            capabilities: capabilities(enc),
            server_info: Some(ServerInfo {
                name: "mimic-ls".to_owned(),
                version: Some(env!("CARGO_PKG_VERSION").to_owned()),
            }),
            offset_encoding: None,
        })
    }

    async fn initialized(&self, _: InitializedParams) {
        let (caps, given) = {
            let world = self.shared.lock();
            (world.caps, world.settings_given)
        };
        // Requests to the client run in a task of their own: a client that
        // never answers must not hold a handler slot.
        let this = self.handle();
        tokio::spawn(async move {
            if caps.watch_files
                && let Err(e) = this.client.register_capability(vec![file_watchers()]).await
            {
                this.log(
                    MessageType::WARNING,
                    format!("mimic-ls: could not watch files: {e}"),
                )
                .await;
            }
            // Without initializationOptions the settings are pulled.
            if caps.configuration && !given {
                this.pull_config().await;
            }
        });
    }

    async fn shutdown(&self) -> Result<()> {
        Ok(())
    }

    async fn did_open(&self, params: DidOpenTextDocumentParams) {
        let doc = params.text_document;
        {
            let mut world = self.shared.lock();
            let path = world.roots.document_path(&doc.uri);
            let language = Language::detect(&doc.language_id, &path);
            let document = Document::new(path, doc.version, doc.text, language);
            world.docs.open(doc.uri.clone(), document);
            world.closed.remove(&doc.uri);
            world.touch(&doc.uri);
            world.text_changed(&doc.uri);
        }
        self.shared.cache.forget(&doc.uri);
        self.shared.changed.notify_one();
    }

    async fn did_change(&self, params: DidChangeTextDocumentParams) {
        let uri = params.text_document.uri;
        let version = params.text_document.version;
        // Applied to the document under the lock, before any `.await`, so
        // changes keep their order; the host gets the text in `Shared::sync`,
        // on a blocking thread.
        let problem = {
            let mut guard = self.shared.lock();
            let world = &mut *guard;
            let (applied, problem) =
                match world
                    .docs
                    .change(&uri, version, &params.content_changes, world.enc)
                {
                    Ok(_) => (true, None),
                    Err((e, doc)) => (doc.is_some(), Some(e)),
                };
            if applied {
                world.text_changed(&uri);
                world.touch(&uri);
            }
            problem
        };
        self.shared.changed.notify_one();
        crate::preview::changed(&self.shared, &uri);
        if let Some(p) = problem {
            let text = crate::messages::change_problem(&uri, version, &p);
            self.log(MessageType::WARNING, text).await;
        }
    }

    async fn did_close(&self, params: DidCloseTextDocumentParams) {
        let uri = params.text_document.uri;
        {
            let mut world = self.shared.lock();
            if let Some(doc) = world.docs.close(&uri) {
                world.queue(HostOp::Close(uri.clone(), doc.path));
            }
            world.dirty.remove(&uri);
            world.closed.insert(uri.clone());
            world.mark_all_dirty();
        }
        self.shared.cache.forget(&uri);
        self.shared.changed.notify_one();
    }

    async fn did_change_configuration(&self, params: DidChangeConfigurationParams) {
        match settings_from_json(&params.settings) {
            Some((c, w)) => self.apply_config(c, w).await,
            None if self.shared.lock().caps.configuration => {
                let this = self.handle();
                tokio::spawn(async move { this.pull_config().await });
            }
            None => {}
        }
    }

    async fn did_change_watched_files(&self, params: DidChangeWatchedFilesParams) {
        {
            // The host ignores open files (the editor's text wins) and files
            // no program reads.
            let paths = params.changes.iter().map(|c| uri_to_path(&c.uri)).collect();
            let mut world = self.shared.lock();
            world.queue(HostOp::Disk(paths));
            world.mark_all_dirty();
        }
        self.shared.changed.notify_one();
    }

    async fn signature_help(&self, params: SignatureHelpParams) -> Result<Option<SignatureHelp>> {
        let p = params.text_document_position_params;
        let r = self.query("signatureHelp", &p.text_document.uri, move |cx| {
            let h = cx.snap.signature_help(cx.file, cx.offset(p.position))?;
            Ok(h.map(|h| convert::signature_help(&h)))
        });
        Ok(r.await?.flatten())
    }

    async fn document_link(&self, params: DocumentLinkParams) -> Result<Option<Vec<DocumentLink>>> {
        let r = self.query("documentLink", &params.text_document.uri, |cx| {
            let links = cx.snap.document_links(cx.file)?;
            Ok(links
                .iter()
                .filter_map(|l| convert::document_link(&cx.index, l, cx.enc))
                .collect())
        });
        r.await
    }

    async fn symbol(
        &self,
        params: WorkspaceSymbolParams,
    ) -> Result<Option<WorkspaceSymbolResponse>> {
        // The open programs (the server knows no others).
        let enc = self.shared.lock().enc;
        let shared = self.shared.clone();
        let query = params.query;
        let found = crate::world::blocking(move || {
            let (snap, files) = {
                let analysis = shared.sync();
                let files: Vec<_> = analysis
                    .open
                    .values()
                    .filter(|a| a.language == Language::Mimic)
                    .map(|a| a.file)
                    .collect();
                (analysis.host.snapshot(), files)
            };
            let mut texts = convert::Texts::new(&snap, None);
            let mut out = Vec::new();
            for (file, symbol) in snap.workspace_symbols(&files, &query)? {
                let loc = FileLoc::new(&mut texts, file, symbol.full_range, enc)?;
                out.push((symbol, loc));
            }
            Ok(out)
        })
        .await
        .map_err(|e| e.into_rpc("workspace/symbol"))?;
        let symbols = self.shared.with_uris(|uri_of| {
            found
                .into_iter()
                .filter_map(|(symbol, loc)| {
                    let location = loc.location(uri_of)?;
                    let container = uri_to_path(&location.uri)
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned());
                    Some(convert::workspace_symbol(&symbol, location, container))
                })
                .collect()
        });
        Ok(Some(WorkspaceSymbolResponse::Nested(symbols)))
    }

    async fn hover(&self, params: HoverParams) -> Result<Option<Hover>> {
        let p = params.text_document_position_params;
        // An expression file's hover names the open programs that use it.
        let xpr = self
            .shared
            .lock()
            .docs
            .get(&p.text_document.uri)
            .is_some_and(|d| d.language == Language::Xpr);
        let r = self.query("hover", &p.text_document.uri, move |cx| {
            let offset = cx.offset(p.position);
            let h = if xpr {
                cx.snap.xpr_hover(cx.file, offset, &cx.programs)?
            } else {
                cx.snap.hover(cx.file, offset)?
            };
            Ok(h.map(|h| convert::hover(&cx.index, &h, cx.enc)))
        });
        Ok(r.await?.flatten())
    }

    async fn code_lens(&self, params: CodeLensParams) -> Result<Option<Vec<CodeLens>>> {
        // Requests on open documents are answered by `crate::direct`;
        // this answers the others (a document closed meanwhile).
        let shared = self.shared.clone();
        let r = self.query("codeLens", &params.text_document.uri, move |cx| {
            crate::direct::lenses_of(&shared, cx)
        });
        Ok(r.await?.map(Arc::unwrap_or_clone))
    }

    async fn inlay_hint(&self, params: InlayHintParams) -> Result<Option<Vec<InlayHint>>> {
        let range = params.range;
        self.query("inlayHint", &params.text_document.uri, move |cx| {
            if !cx.config.inlay_hints {
                return Ok(Vec::new());
            }
            let hints = cx
                .snap
                .inlay_hints(cx.file, convert::offset_range(&cx.index, range, cx.enc))?;
            Ok(hints
                .iter()
                .map(|h| convert::inlay_hint(&cx.index, h, cx.enc))
                .collect())
        })
        .await
    }

    async fn semantic_tokens_full(
        &self,
        params: SemanticTokensParams,
    ) -> Result<Option<SemanticTokensResult>> {
        let r = self.tokens("semanticTokens/full", &params.text_document.uri);
        Ok(r.await?.map(|t| {
            SemanticTokensResult::Tokens(SemanticTokens {
                result_id: Some(t.result_id),
                data: Arc::unwrap_or_clone(t.data),
            })
        }))
    }

    async fn semantic_tokens_full_delta(
        &self,
        params: SemanticTokensDeltaParams,
    ) -> Result<Option<SemanticTokensFullDeltaResult>> {
        let uri = params.text_document.uri;
        let before = self
            .shared
            .cache
            .tokens(&uri)
            .filter(|t| t.result_id == params.previous_result_id);
        let Some(now) = self.tokens("semanticTokens/full/delta", &uri).await? else {
            return Ok(None);
        };
        Ok(Some(match before {
            Some(before) => SemanticTokensFullDeltaResult::TokensDelta(SemanticTokensDelta {
                result_id: Some(now.result_id),
                edits: convert::tokens_delta(&before.data, &now.data),
            }),
            // Not what the client has: everything.
            None => SemanticTokensFullDeltaResult::Tokens(SemanticTokens {
                result_id: Some(now.result_id),
                data: Arc::unwrap_or_clone(now.data),
            }),
        }))
    }

    async fn semantic_tokens_range(
        &self,
        params: SemanticTokensRangeParams,
    ) -> Result<Option<SemanticTokensRangeResult>> {
        let range = params.range;
        let r = self.query(
            "semanticTokens/range",
            &params.text_document.uri,
            move |cx| {
                let within = convert::offset_range(&cx.index, range, cx.enc);
                let tokens = cx.snap.semantic_tokens_in(cx.file, within)?;
                Ok(convert::semantic_tokens(
                    &cx.index,
                    tokens,
                    cx.enc,
                    Some(within),
                ))
            },
        );
        Ok(r.await?.map(|data| {
            SemanticTokensRangeResult::Tokens(SemanticTokens {
                result_id: None,
                data,
            })
        }))
    }

    async fn completion(&self, params: CompletionParams) -> Result<Option<CompletionResponse>> {
        let p = params.text_document_position;
        let r = self.query("completion", &p.text_document.uri, move |cx| {
            let items = cx.snap.completions(cx.file, cx.offset(p.position))?;
            Ok(items
                .iter()
                .map(|c| convert::completion(&cx.index, c, cx.caps.snippets, cx.enc))
                .collect())
        });
        Ok(r.await?.map(CompletionResponse::Array))
    }

    async fn goto_definition(
        &self,
        params: GotoDefinitionParams,
    ) -> Result<Option<GotoDefinitionResponse>> {
        let p = params.text_document_position_params;
        let r = self.query("definition", &p.text_document.uri, move |cx| {
            let targets = cx.snap.goto_definition(cx.file, cx.offset(p.position))?;
            let mut out = Vec::with_capacity(targets.len());
            for t in targets {
                out.push(FileLoc::new(&mut cx.texts, t.file, t.focus_range, cx.enc)?);
            }
            Ok(out)
        });
        let locs = r.await?.unwrap_or_default();
        Ok(Some(GotoDefinitionResponse::Array(locations(
            &self.shared,
            locs,
        ))))
    }

    async fn references(&self, params: ReferenceParams) -> Result<Option<Vec<Location>>> {
        let p = params.text_document_position;
        let decl = params.context.include_declaration;
        let r = self.query("references", &p.text_document.uri, move |cx| {
            let refs = cx.snap.references(cx.file, cx.offset(p.position), decl)?;
            let mut out = Vec::with_capacity(refs.len());
            for fr in refs {
                out.push(FileLoc::new(&mut cx.texts, fr.file, fr.range, cx.enc)?);
            }
            Ok(out)
        });
        let locs = r.await?.unwrap_or_default();
        Ok(Some(locations(&self.shared, locs)))
    }

    async fn document_highlight(
        &self,
        params: DocumentHighlightParams,
    ) -> Result<Option<Vec<DocumentHighlight>>> {
        let p = params.text_document_position_params;
        self.query("documentHighlight", &p.text_document.uri, move |cx| {
            let hs = cx
                .snap
                .document_highlights(cx.file, cx.offset(p.position))?;
            Ok(hs
                .iter()
                .map(|h| convert::highlight(&cx.index, h, cx.enc))
                .collect())
        })
        .await
    }

    async fn prepare_rename(
        &self,
        params: TextDocumentPositionParams,
    ) -> Result<Option<PrepareRenameResponse>> {
        let r = self.query("prepareRename", &params.text_document.uri, move |cx| {
            let answer = cx
                .snap
                .prepare_rename(cx.file, cx.offset(params.position))?;
            Ok(answer.map(|r| convert::range(&cx.index, r, cx.enc)))
        });
        match r.await? {
            None => Ok(None),
            Some(Ok(range)) => Ok(Some(PrepareRenameResponse::Range(range))),
            Some(Err(msg)) => Err(failed(msg)),
        }
    }

    async fn rename(&self, params: RenameParams) -> Result<Option<WorkspaceEdit>> {
        let p = params.text_document_position;
        let new_name = params.new_name;
        let r = self.query("rename", &p.text_document.uri, move |cx| {
            match cx.snap.rename(cx.file, cx.offset(p.position), &new_name)? {
                Ok(change) => Ok(Ok(convert::source_change(&mut cx.texts, &change, cx.enc)?)),
                Err(msg) => Ok(Err(msg)),
            }
        });
        match r.await? {
            None => Ok(None),
            Some(Ok(edits)) => Ok(Some(
                self.shared.with_uris(|u| convert::workspace_edit(edits, u)),
            )),
            Some(Err(msg)) => Err(failed(msg)),
        }
    }

    async fn document_symbol(
        &self,
        params: DocumentSymbolParams,
    ) -> Result<Option<DocumentSymbolResponse>> {
        let r = self.query("documentSymbol", &params.text_document.uri, |cx| {
            let syms = cx.snap.document_symbols(cx.file)?;
            Ok(syms
                .iter()
                .map(|s| convert::document_symbol(&cx.index, s, cx.enc))
                .collect())
        });
        Ok(r.await?.map(DocumentSymbolResponse::Nested))
    }

    async fn folding_range(&self, params: FoldingRangeParams) -> Result<Option<Vec<FoldingRange>>> {
        self.query("foldingRange", &params.text_document.uri, |cx| {
            let folds = cx.snap.folding_ranges(cx.file)?;
            let text = cx.snap.file_text(cx.file)?;
            Ok(folds
                .iter()
                .filter_map(|f| convert::folding_range(&cx.index, &text, f, cx.enc))
                .collect())
        })
        .await
    }

    async fn selection_range(
        &self,
        params: SelectionRangeParams,
    ) -> Result<Option<Vec<SelectionRange>>> {
        let positions = params.positions;
        self.query("selectionRange", &params.text_document.uri, move |cx| {
            let offsets: Vec<u32> = positions.iter().map(|p| cx.offset(*p)).collect();
            let ranges = cx.snap.selection_ranges(cx.file, &offsets)?;
            Ok(positions
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    convert::selection_range(
                        &cx.index,
                        ranges.get(i).map_or(&[], |v| v),
                        *p,
                        cx.enc,
                    )
                })
                .collect())
        })
        .await
    }

    async fn formatting(&self, params: DocumentFormattingParams) -> Result<Option<Vec<TextEdit>>> {
        let editor = editor_format(&params.options);
        let r = self.query("formatting", &params.text_document.uri, move |cx| {
            let edits = cx.snap.format(cx.file, &editor)?;
            Ok(edits.map(|es| {
                es.iter()
                    .map(|e| convert::text_edit(&cx.index, e, cx.enc))
                    .collect()
            }))
        });
        Ok(r.await?.flatten())
    }

    async fn range_formatting(
        &self,
        params: DocumentRangeFormattingParams,
    ) -> Result<Option<Vec<TextEdit>>> {
        let range = params.range;
        let editor = editor_format(&params.options);
        let r = self.query("rangeFormatting", &params.text_document.uri, move |cx| {
            let range = convert::offset_range(&cx.index, range, cx.enc);
            let edits = cx.snap.format_range(cx.file, range, &editor)?;
            Ok(edits.map(|es| {
                es.iter()
                    .map(|e| convert::text_edit(&cx.index, e, cx.enc))
                    .collect()
            }))
        });
        Ok(r.await?.flatten())
    }

    async fn code_action(&self, params: CodeActionParams) -> Result<Option<CodeActionResponse>> {
        let range = params.range;
        let r = self.query("codeAction", &params.text_document.uri, move |cx| {
            let assists = cx
                .snap
                .code_actions(cx.file, convert::offset_range(&cx.index, range, cx.enc))?;
            let mut out = Vec::with_capacity(assists.len());
            for a in assists {
                let edits = convert::source_change(&mut cx.texts, &a.change, cx.enc)?;
                out.push((a, edits));
            }
            Ok(out)
        });
        let Some(assists) = r.await? else {
            return Ok(None);
        };
        let context = params.context.diagnostics;
        let only = params.context.only;
        Ok(Some(self.shared.with_uris(|uri_of| {
            assists
                .into_iter()
                .map(|(a, edits)| convert::code_action(&a, edits, &context, uri_of))
                .filter(|a| match (&only, &a.kind) {
                    (Some(only), Some(kind)) => {
                        only.iter().any(|o| kind.as_str().starts_with(o.as_str()))
                    }
                    _ => true,
                })
                .map(CodeActionOrCommand::CodeAction)
                .collect()
        })))
    }

    async fn execute_command(&self, params: ExecuteCommandParams) -> Result<Option<Value>> {
        if params.command == crate::preview::COMMAND {
            return crate::preview::execute(&self.client, &self.shared, params.arguments).await;
        }
        commands::execute(&self.client, &self.shared, params).await
    }
}

/// The editor's formatting options (below the project's `[format]`; the
/// trimming and final-newline flags are what the layout does anyway).
fn editor_format(options: &FormattingOptions) -> mimic_ide::FormatSettings {
    mimic_ide::FormatSettings::from_editor(options.tab_size, options.insert_spaces)
}
