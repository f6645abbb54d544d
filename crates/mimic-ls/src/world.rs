//! The server's state and how analysis runs off the async threads.
//!
//! All state lives in one [`World`] behind a `std::sync::Mutex`. Handlers
//! that change it (`didOpen`, `didChange`, ...) lock it and apply the change
//! to the rope and the [`AnalysisHost`] before their first `.await`, so
//! changes are applied in the order they arrive even though tower-lsp-server
//! runs several handlers at once. Requests lock it only to take a
//! [`Snapshot`] and cheap rope clones, then run the query on a blocking
//! thread ([`Shared::query`]). A snapshot is never held while the lock is
//! taken, so a host mutation (which cancels and waits for snapshots) cannot
//! deadlock.

use std::any::Any;
use std::collections::{HashMap, HashSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, MutexGuard};

use mimic_ide::{AnalysisHost, Cancellable, FileId, Snapshot};
use ropey::Rope;
use tower_lsp_server::jsonrpc::{self, ErrorCode};
use tower_lsp_server::ls_types::{Position, Uri};

use crate::convert::{self, Encoding, Texts};
use crate::documents::{Documents, Language};
use mimic_ide::Settings;

/// What the client can do, from its `initialize` capabilities.
#[derive(Clone, Copy, Debug, Default)]
pub struct ClientCaps {
    /// Completion snippets.
    pub snippets: bool,
    /// `workspace/configuration` requests.
    pub configuration: bool,
    /// Dynamic registration of `workspace/didChangeWatchedFiles`.
    pub watch_files: bool,
    /// `workspace/inlayHint/refresh`.
    pub inlay_refresh: bool,
    /// `workspace/codeLens/refresh`.
    pub lens_refresh: bool,
    /// `workspace/semanticTokens/refresh`.
    pub tokens_refresh: bool,
    /// `window/workDoneProgress/create` (`window.workDoneProgress`).
    pub work_done_progress: bool,
}

/// Everything behind the lock.
pub struct World {
    /// The analysis.
    pub host: AnalysisHost,
    /// The open documents.
    pub docs: Documents,
    /// The client's settings.
    pub config: Settings,
    /// Whether `initialize` brought settings (`initializationOptions`).
    pub settings_given: bool,
    /// Position encoding (fixed at `initialize`).
    pub enc: Encoding,
    /// The client's capabilities (fixed at `initialize`).
    pub caps: ClientCaps,
    /// Documents whose diagnostics must be published on the next round.
    pub dirty: HashSet<Uri>,
    /// Closed documents whose diagnostics must be cleared.
    pub closed: HashSet<Uri>,
    /// What was published last, per URI.
    pub published: HashMap<Uri, Vec<tower_lsp_server::ls_types::Diagnostic>>,
    /// The programs last opened, changed or asked about.
    pub recent: crate::recent::Recent,
    /// The workspace folder (fixed at `initialize`).
    pub roots: crate::workspace::Roots,
}

impl World {
    /// A world with nothing open.
    pub fn new() -> World {
        World {
            host: AnalysisHost::new(),
            docs: Documents::default(),
            config: Settings::default(),
            settings_given: false,
            enc: Encoding::Utf16,
            caps: ClientCaps::default(),
            dirty: HashSet::new(),
            closed: HashSet::new(),
            published: HashMap::new(),
            recent: crate::recent::Recent::default(),
            roots: crate::workspace::Roots::default(),
        }
    }

    /// Records that `uri` was opened, changed or asked about.
    pub fn touch(&mut self, uri: &Uri) {
        self.recent.touch(&self.docs, uri);
    }

    /// The program a command without a document acts on.
    pub fn recent_program(&self) -> Option<Uri> {
        self.recent.pick(&self.docs)
    }

    /// The URI of a file: the open document's own URI, else one made from the path.
    pub fn uri_of(&self, file: FileId) -> Option<Uri> {
        if let Some((uri, _)) = self.docs.by_file(file) {
            return Some(uri.clone());
        }
        Uri::from_file_path(self.host.path(file))
    }

    /// Ropes of all open documents, by file.
    pub fn open_ropes(&self) -> HashMap<FileId, Rope> {
        self.docs
            .iter()
            .map(|(_, d)| (d.file, d.rope.clone()))
            .collect()
    }

    /// Marks every open document for publishing.
    pub fn mark_all_dirty(&mut self) {
        let uris: Vec<Uri> = self.docs.iter().map(|(u, _)| u.clone()).collect();
        self.dirty.extend(uris);
    }

    /// Expression files the host reads from disk (named by an open
    /// program's `defxpr`, not open themselves), with their URIs.
    pub fn disk_xprs(&self) -> Vec<(Uri, FileId)> {
        self.host
            .files()
            .into_iter()
            .filter(|f| !self.host.is_open(*f))
            .filter_map(|f| {
                let path = self.host.path(f);
                let xpr = Language::detect("", &path) == Language::Xpr && path.is_file();
                if xpr {
                    Some((Uri::from_file_path(&path)?, f))
                } else {
                    None
                }
            })
            .collect()
    }
}

impl Default for World {
    fn default() -> Self {
        World::new()
    }
}

/// What a request's query sees: the file, its text, the snapshot.
pub struct Ctx<'a> {
    /// The snapshot the query runs on.
    pub snap: &'a Snapshot,
    /// The file of the request.
    pub file: FileId,
    /// Its URI.
    pub uri: Uri,
    /// Its text, as the snapshot sees it.
    pub rope: Rope,
    /// The negotiated encoding.
    pub enc: Encoding,
    /// The client's capabilities.
    pub caps: ClientCaps,
    /// The client's settings.
    pub config: Settings,
    /// Texts of other files.
    pub texts: Texts<'a>,
}

impl Ctx<'_> {
    /// The byte offset of a position in the request's file.
    pub fn offset(&self, pos: Position) -> u32 {
        convert::position_to_offset(&self.rope, pos, self.enc)
    }
}

/// Why a query gave no answer.
pub enum QueryError {
    /// The text changed while the query ran.
    Cancelled,
    /// The query panicked; the message.
    Panic(String),
}

impl QueryError {
    /// The JSON-RPC error answering a request.
    pub fn into_rpc(self, what: &str) -> jsonrpc::Error {
        match self {
            QueryError::Cancelled => jsonrpc::Error {
                code: ErrorCode::ContentModified,
                message: "content modified".into(),
                data: None,
            },
            QueryError::Panic(msg) => jsonrpc::Error {
                code: ErrorCode::InternalError,
                message: format!("internal error in {what}: {msg}").into(),
                data: None,
            },
        }
    }
}

/// The message of a panic payload.
pub fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_owned()
    }
}

/// Runs `f` on a blocking thread, catching panics.
pub async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Cancellable<T> + Send + 'static,
) -> Result<T, QueryError> {
    let joined = tokio::task::spawn_blocking(move || catch_unwind(AssertUnwindSafe(f))).await;
    match joined {
        Ok(Ok(Ok(v))) => Ok(v),
        Ok(Ok(Err(_cancelled))) => Err(QueryError::Cancelled),
        Ok(Err(payload)) => Err(QueryError::Panic(panic_message(payload.as_ref()))),
        Err(join) => Err(QueryError::Panic(join.to_string())),
    }
}

/// The state shared by the handlers.
#[derive(Default)]
pub struct Shared {
    world: Mutex<World>,
    /// Signalled on every change that needs new diagnostics.
    pub changed: tokio::sync::Notify,
    /// Set when `shutdown` arrives.
    pub shutdown: std::sync::atomic::AtomicBool,
    /// Signalled when `exit` arrives.
    pub exited: tokio::sync::Notify,
    /// A request method whose queries panic on purpose (the environment
    /// variable `MIMIC_LS_TEST_PANIC`, for testing the panic handling).
    pub panic_on: Option<String>,
    /// The open live previews.
    pub preview: crate::preview::Previews,
}

impl Shared {
    /// Locks the world (a panic elsewhere does not poison it for good).
    pub fn lock(&self) -> MutexGuard<'_, World> {
        self.world.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Runs `f` with the resolver of file URIs.
    pub fn with_uris<R>(&self, f: impl FnOnce(&dyn Fn(FileId) -> Option<Uri>) -> R) -> R {
        let world = self.lock();
        f(&|file| world.uri_of(file))
    }

    /// Runs a query (for request `what`) on the document at `uri` on a
    /// blocking thread. `Ok(None)` if the document is not open.
    pub async fn query<T, F>(&self, what: &str, uri: &Uri, f: F) -> Result<Option<T>, QueryError>
    where
        T: Send + 'static,
        F: FnOnce(&mut Ctx<'_>) -> Cancellable<T> + Send + 'static,
    {
        let (snap, file, rope, enc, caps, config, open) = {
            let mut world = self.lock();
            world.touch(uri);
            let Some(doc) = world.docs.get(uri) else {
                return Ok(None);
            };
            (
                world.host.snapshot(),
                doc.file,
                doc.rope.clone(),
                world.enc,
                world.caps,
                world.config.clone(),
                world.open_ropes(),
            )
        };
        let uri = uri.clone();
        let panic = self.panic_on.as_deref() == Some(what);
        blocking(move || {
            if panic {
                panic!("MIMIC_LS_TEST_PANIC");
            }
            let texts = Texts::new(&snap, open);
            let mut cx = Ctx {
                snap: &snap,
                file,
                uri,
                rope,
                enc,
                caps,
                config,
                texts,
            };
            f(&mut cx)
        })
        .await
        .map(Some)
    }
}
