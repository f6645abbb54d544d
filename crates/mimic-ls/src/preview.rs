//! The live preview inside the language server (see `docs/preview.md`).
//!
//! `workspace/executeCommand` `mimic.preview` (argument: the document's URI,
//! or `{"uri", "quiet"}`; none: the program last opened, changed or asked
//! about, see [`crate::recent`]) starts a preview
//! server for an open program and answers `{"url"}`; unless `quiet`, the
//! URL is also sent with `window/showMessage` for clients that show no
//! command result. Every edit of any document rebuilds the open previews
//! from the unsaved texts. The notification `mimic/previewCursor`
//! (`TextDocumentPositionParams`) highlights the bars at the cursor and
//! moves the playhead; a click on a bar in the page comes back as
//! `window/showDocument` with the bar's source range selected.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use mimic_preview::{Mode, PageEvent, PreviewServer, ServerOptions};
use serde_json::{Value, json};
use tokio::sync::{Notify, mpsc};
use tower_lsp_server::Client;
use tower_lsp_server::jsonrpc::{self, ErrorCode};
use tower_lsp_server::ls_types::{
    MessageType, ShowDocumentParams, TextDocumentPositionParams, Uri,
};

use crate::convert;
use crate::documents::{Language, uri_to_path};
use crate::world::{QueryError, Shared, blocking};

/// The command that opens a preview.
pub const COMMAND: &str = "mimic.preview";

/// The notification of the editor's cursor.
pub const CURSOR: &str = "mimic/previewCursor";

/// How long the text must be still before a preview is rebuilt.
const DEBOUNCE: Duration = Duration::from_millis(5);

/// The open previews, one per document.
#[derive(Default)]
pub struct Previews {
    open: Mutex<HashMap<Uri, Arc<Preview>>>,
}

struct Preview {
    uri: Uri,
    server: PreviewServer,
    changed: Notify,
}

impl Previews {
    fn list(&self) -> Vec<Arc<Preview>> {
        let open = self.open.lock().unwrap_or_else(|e| e.into_inner());
        open.values().cloned().collect()
    }

    fn get(&self, uri: &Uri) -> Option<Arc<Preview>> {
        let open = self.open.lock().unwrap_or_else(|e| e.into_inner());
        open.get(uri).cloned()
    }
}

/// A document changed: every open preview is rebuilt (a program's preview
/// also depends on its `.xpr` files and `mimic.toml`).
pub fn changed(shared: &Shared, _uri: &Uri) {
    for preview in shared.preview.list() {
        preview.changed.notify_one();
    }
}

fn invalid(message: String) -> jsonrpc::Error {
    jsonrpc::Error {
        code: ErrorCode::InvalidParams,
        message: message.into(),
        data: None,
    }
}

/// The document and the `quiet` flag of the command's argument.
fn target(shared: &Shared, arguments: &[Value]) -> Result<(Uri, bool), jsonrpc::Error> {
    let (uri, fields) = crate::recent::document_argument(COMMAND, arguments)?;
    let quiet = fields
        .get("quiet")
        .and_then(Value::as_bool)
        .unwrap_or(false);
    let uri = match uri {
        Some(uri) => uri,
        None => shared
            .lock()
            .recent_program()
            .ok_or_else(|| crate::recent::no_program(COMMAND))?,
    };
    Ok((uri, quiet))
}

/// `mimic.preview`: starts (or finds) the document's preview; its URL.
pub async fn execute(
    client: &Client,
    shared: &Arc<Shared>,
    arguments: Vec<Value>,
) -> jsonrpc::Result<Option<Value>> {
    let (uri, quiet) = target(shared, &arguments)?;
    {
        let world = shared.lock();
        match world.docs.get(&uri) {
            Some(doc) if doc.language == Language::Mimic => {}
            Some(_) => {
                return Err(invalid(format!(
                    "{COMMAND}: {} is an expression file; preview the program that uses it",
                    uri.as_str()
                )));
            }
            None => {
                return Err(invalid(format!("{COMMAND}: {} is not open", uri.as_str())));
            }
        }
    }
    let preview = match shared.preview.get(&uri) {
        Some(preview) => preview,
        None => start(client, shared, uri.clone()).await?,
    };
    let url = preview.server.url();
    if !quiet {
        let name = uri_to_path(&uri)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        client
            .show_message(MessageType::INFO, format!("MIMIC preview of {name}: {url}"))
            .await;
    }
    Ok(Some(json!({ "url": url })))
}

async fn start(client: &Client, shared: &Arc<Shared>, uri: Uri) -> jsonrpc::Result<Arc<Preview>> {
    let title = uri_to_path(&uri)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| uri.as_str().to_owned());
    let (events, clicks) = mpsc::unbounded_channel();
    let options = ServerOptions {
        port: None,
        mode: Mode::Editor,
        title,
    };
    let server = PreviewServer::start(options, Some(events))
        .await
        .map_err(|e| jsonrpc::Error {
            code: ErrorCode::InternalError,
            message: format!("{COMMAND}: cannot start the preview server: {e}").into(),
            data: None,
        })?;
    let preview = Arc::new(Preview {
        uri: uri.clone(),
        server,
        changed: Notify::new(),
    });
    rebuild(client, shared, &preview).await;
    {
        let mut open = shared
            .preview
            .open
            .lock()
            .unwrap_or_else(|e| e.into_inner());
        if let Some(existing) = open.get(&uri) {
            // Another command started one meanwhile; keep that one.
            return Ok(existing.clone());
        }
        open.insert(uri, preview.clone());
    }
    tokio::spawn(updates(client.clone(), shared.clone(), preview.clone()));
    tokio::spawn(reveals(
        client.clone(),
        shared.clone(),
        preview.clone(),
        clicks,
    ));
    Ok(preview)
}

/// Rebuilds the preview after every change, debounced.
async fn updates(client: Client, shared: Arc<Shared>, preview: Arc<Preview>) {
    loop {
        preview.changed.notified().await;
        while tokio::time::timeout(DEBOUNCE, preview.changed.notified())
            .await
            .is_ok()
        {}
        rebuild(&client, &shared, &preview).await;
    }
}

/// Analyses the document's open text and publishes the result.
async fn rebuild(client: &Client, shared: &Arc<Shared>, preview: &Preview) {
    let uri = preview.uri.clone();
    let shared = shared.clone();
    let built = blocking(move || {
        let Some((snap, applied, _)) = shared.settled_snapshot_of(&uri)? else {
            return Ok(None); // closed: the page keeps what it shows
        };
        Ok(Some(mimic_preview::build(
            &snap.program_view(applied.file)?,
        )))
    });
    match built.await {
        Ok(Some(build)) => preview.server.publish(build),
        Ok(None) => {}
        // A newer change cancelled it and notified again.
        Err(QueryError::Cancelled) => preview.changed.notify_one(),
        Err(QueryError::Panic(msg)) => {
            client
                .log_message(
                    MessageType::ERROR,
                    format!("mimic-ls: preview failed (panic: {msg})"),
                )
                .await;
        }
    }
}

/// Clicks on bars: `window/showDocument` with the bar's range selected.
async fn reveals(
    client: Client,
    shared: Arc<Shared>,
    preview: Arc<Preview>,
    mut clicks: mpsc::UnboundedReceiver<PageEvent>,
) {
    while let Some(PageEvent::Reveal { range, .. }) = clicks.recv().await {
        let selection = {
            let world = shared.lock();
            let Some(doc) = world.docs.get(&preview.uri) else {
                continue;
            };
            convert::range(&doc.index, range, world.enc)
        };
        let params = ShowDocumentParams {
            uri: preview.uri.clone(),
            external: Some(false),
            take_focus: Some(true),
            selection: Some(selection),
        };
        let client = client.clone();
        // The client's answer does not matter; never wait for it here.
        tokio::spawn(async move {
            let _ = client.show_document(params).await;
        });
    }
}

/// `mimic/previewCursor`: highlights what is at the cursor in the preview
/// of that document.
pub fn cursor(shared: &Shared, params: TextDocumentPositionParams) {
    let uri = params.text_document.uri;
    let Some(preview) = shared.preview.get(&uri) else {
        return;
    };
    let offset = {
        let world = shared.lock();
        let Some(doc) = world.docs.get(&uri) else {
            return;
        };
        convert::position_to_offset(&doc.index, params.position, world.enc)
    };
    preview.server.cursor(offset);
}
