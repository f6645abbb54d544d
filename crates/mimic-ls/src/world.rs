//! The server's state, its two locks, and how analysis runs off the async
//! threads.
//!
//! - [`World`], behind the *documents lock* ([`Shared::lock`]): the open
//!   documents (text and line index), the settings, the diagnostics
//!   bookkeeping and the changes the analysis has not seen yet. Handlers
//!   that change something (`didOpen`, `didChange`, ...) take it, apply the
//!   change to the document and queue it, before their first `.await`, so
//!   changes keep their arrival order. Nothing under it parses, analyses,
//!   or touches the file system; the only work proportional to a document
//!   is the edit itself.
//! - [`Analysis`], behind the *analysis lock*: the [`AnalysisHost`] and
//!   what it has applied. Only blocking threads take it ([`Shared::sync`]):
//!   they move the queued changes into the host (where the program is
//!   parsed) and take a [`Snapshot`]. The lock order is analysis, then
//!   documents, never the reverse, and a snapshot is never held while the
//!   analysis lock is taken, so a host mutation (which cancels running
//!   queries and waits for them) cannot deadlock.
//!
//! A burst of edits is applied at once: the queue holds which documents
//! changed, not their texts, so the host sees (and the analysis runs on)
//! the last text only, and applying it cancels what runs on older
//! snapshots (salsa's cancellation).

use std::any::Any;
use std::collections::{HashMap, HashSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};

use mimic_ide::{AnalysisHost, Cancellable, FileId, LineIndex, Snapshot};
use tower_lsp_server::jsonrpc::{self, ErrorCode};
use tower_lsp_server::ls_types::{Position, Uri};

use crate::convert::{self, Encoding, Texts};
use crate::documents::{Documents, Language};
use mimic_ide::Settings;

/// The file name of a project file.
const PROJECT_FILE: &str = "mimic.toml";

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

/// A change for the host other than a document's text, in arrival order.
#[derive(Debug)]
pub enum HostOp {
    /// A document was closed.
    Close(Uri, PathBuf),
    /// New settings.
    Settings(Settings),
    /// Files changed on disk.
    Disk(Vec<PathBuf>),
    /// The workspace folders (at `initialize`).
    Folders(Vec<PathBuf>),
    /// A read of a file from disk ended ([`crate::disk_reads`]).
    Read(
        Box<mimic_ide::DiskRead>,
        Result<String, mimic_ide::ReadError>,
    ),
}

/// Everything behind the documents lock.
pub struct World {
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
    /// Changes the host has not seen, in order.
    pending: Vec<HostOp>,
    /// Open documents whose text the host has not seen.
    pending_text: HashSet<Uri>,
}

impl World {
    /// A world with nothing open.
    pub fn new() -> World {
        World {
            docs: Documents::default(),
            config: Settings::default(),
            settings_given: false,
            enc: Encoding::Utf16,
            caps: ClientCaps::default(),
            dirty: HashSet::new(),
            closed: HashSet::new(),
            published: HashMap::new(),
            pending: Vec::new(),
            pending_text: HashSet::new(),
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

    /// Marks every open document for publishing.
    pub fn mark_all_dirty(&mut self) {
        let uris: Vec<Uri> = self.docs.iter().map(|(u, _)| u.clone()).collect();
        self.dirty.extend(uris);
    }

    /// Queues a change of `uri`'s text for the host.
    pub fn text_changed(&mut self, uri: &Uri) {
        self.pending_text.insert(uri.clone());
        self.dirty.insert(uri.clone());
    }

    /// Queues another change for the host.
    pub fn queue(&mut self, op: HostOp) {
        if let HostOp::Close(uri, _) = &op {
            self.pending_text.remove(uri);
        }
        self.pending.push(op);
    }

    /// Whether the host has seen version `version` of `uri`, and it is the
    /// document's current one.
    pub fn is_current(&self, uri: &Uri, version: i32) -> bool {
        !self.pending_text.contains(uri) && self.docs.get(uri).map(|d| d.version) == Some(version)
    }
}

impl Default for World {
    fn default() -> Self {
        World::new()
    }
}

/// An open document as the host has it.
#[derive(Clone, Debug)]
pub struct Applied {
    /// The host's id of its path.
    pub file: FileId,
    /// The version the host has.
    pub version: i32,
    /// The line index of that text.
    pub index: Arc<LineIndex>,
    /// What kind of file it is.
    pub language: Language,
}

/// Everything behind the analysis lock.
pub struct Analysis {
    /// The analysis.
    pub host: AnalysisHost,
    /// The open documents, as applied to the host.
    pub open: HashMap<Uri, Applied>,
    /// Counts the changes applied to the host (the key of the caches).
    pub revision: u64,
}

impl Default for Analysis {
    /// A host that leaves its disk reads to [`crate::disk_reads`], so that
    /// no read happens under the analysis lock.
    fn default() -> Self {
        let mut host = AnalysisHost::new();
        host.set_deferred_reads(true);
        Analysis {
            host,
            open: HashMap::new(),
            revision: 0,
        }
    }
}

impl Analysis {
    /// Files the host reads from disk and the server publishes without the
    /// editor having them open: expression files an open program's
    /// `defxpr` names and the project files (`mimic.toml`) of open
    /// documents, with their paths; whether they exist is the snapshot's to
    /// say.
    pub fn disk_files(&self) -> Vec<(FileId, PathBuf)> {
        self.host
            .files()
            .into_iter()
            .filter(|f| !self.host.is_open(*f))
            .map(|f| (f, self.host.path(f)))
            .filter(|(_, path)| {
                Language::detect("", path) == Language::Xpr
                    || path.file_name().is_some_and(|n| n == PROJECT_FILE)
            })
            .collect()
    }
}

/// What a request's query sees: the file, its line index, the snapshot.
pub struct Ctx<'a> {
    /// The snapshot the query runs on.
    pub snap: &'a Snapshot,
    /// The file of the request.
    pub file: FileId,
    /// Its URI.
    pub uri: Uri,
    /// The document's version the snapshot holds.
    pub version: i32,
    /// The host's revision of the snapshot.
    pub revision: u64,
    /// The line index of its text, as the snapshot sees it.
    pub index: Arc<LineIndex>,
    /// The negotiated encoding.
    pub enc: Encoding,
    /// The client's capabilities.
    pub caps: ClientCaps,
    /// The client's settings.
    pub config: Settings,
    /// Line indexes of other files.
    pub texts: Texts<'a>,
    /// The open programs (not expression files), as the snapshot holds them.
    pub programs: Vec<FileId>,
}

impl Ctx<'_> {
    /// The byte offset of a position in the request's file.
    pub fn offset(&self, pos: Position) -> u32 {
        convert::position_to_offset(&self.index, pos, self.enc)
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

/// What a query of request `what` runs first: the test hook that panics
/// on purpose when `MIMIC_LS_TEST_PANIC` names the request.
#[cfg(feature = "test-hooks")]
fn test_hook(shared: &Shared, what: &str) -> impl FnOnce() + Send + 'static {
    let panic = shared.panic_on.as_deref() == Some(what);
    move || {
        if panic {
            panic!("MIMIC_LS_TEST_PANIC");
        }
    }
}

/// Nothing outside test builds.
#[cfg(not(feature = "test-hooks"))]
fn test_hook(_: &Shared, _: &str) -> impl FnOnce() + Send + 'static {
    || {}
}

/// The state shared by the handlers.
#[derive(Default)]
pub struct Shared {
    world: Mutex<World>,
    analysis: Mutex<Analysis>,
    /// The URI of every file the host knows, by id (open documents' own).
    uris: Mutex<Vec<Option<Uri>>>,
    /// Results kept per document for the host revision they were computed at.
    pub cache: crate::cache::Caches,
    /// Signalled on every change that needs new diagnostics.
    pub changed: tokio::sync::Notify,
    /// Set when `shutdown` arrives.
    pub shutdown: std::sync::atomic::AtomicBool,
    /// Signalled when `exit` arrives.
    pub exited: tokio::sync::Notify,
    /// A request method whose queries panic on purpose (the environment
    /// variable `MIMIC_LS_TEST_PANIC`, for testing the panic handling; only
    /// in test builds).
    #[cfg(feature = "test-hooks")]
    pub panic_on: Option<String>,
    /// A file name whose disk reads hang (the environment variable
    /// `MIMIC_LS_TEST_STUCK_READ`, for testing the read timeout; only in
    /// test builds).
    #[cfg(feature = "test-hooks")]
    pub stuck_read: Option<String>,
    /// The open live previews.
    pub preview: crate::preview::Previews,
    /// Disk reads the host asked for, not started yet.
    reads: Mutex<Vec<mimic_ide::DiskRead>>,
    /// Signalled when `reads` got more.
    pub reads_ready: tokio::sync::Notify,
}

/// What the host gets of a changed document.
enum TextChange {
    /// The edits since it last took the text.
    Edits(Vec<mimic_ide::TextEdit>),
    /// The whole text.
    Text(Arc<str>),
}

/// Locks a mutex; a panic elsewhere does not poison it for good.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Shared {
    /// The state of a starting server (in test builds with the test hooks
    /// the environment asks for).
    pub fn new() -> Shared {
        Shared {
            #[cfg(feature = "test-hooks")]
            panic_on: std::env::var("MIMIC_LS_TEST_PANIC").ok(),
            #[cfg(feature = "test-hooks")]
            stuck_read: std::env::var("MIMIC_LS_TEST_STUCK_READ").ok(),
            ..Shared::default()
        }
    }

    /// Locks the documents (never held across an `.await` or while
    /// analysing).
    pub fn lock(&self) -> MutexGuard<'_, World> {
        lock(&self.world)
    }

    /// Brings the host up to date with the documents and returns it,
    /// locked. Blocking: parses what changed. Call it on a blocking thread
    /// only, and drop the guard before running queries on a snapshot.
    pub fn sync(&self) -> MutexGuard<'_, Analysis> {
        let mut analysis = lock(&self.analysis);
        let (ops, texts) = {
            let mut world = self.lock();
            let ops = std::mem::take(&mut world.pending);
            let uris = std::mem::take(&mut world.pending_text);
            let texts: Vec<_> = uris
                .into_iter()
                .filter_map(|uri| {
                    let d = world.docs.get_mut(&uri)?;
                    // Edits when the host has the text before them (it is
                    // reparsed from its last tree), else the one copy of
                    // the whole text.
                    let change = match d.take_unsynced() {
                        Some(edits) if analysis.open.contains_key(&uri) => TextChange::Edits(edits),
                        _ => TextChange::Text(Arc::from(d.text.as_str())),
                    };
                    let applied = (d.path.clone(), d.version, d.index.clone(), d.language);
                    Some((uri, change, applied))
                })
                .collect();
            (ops, texts)
        };
        if ops.is_empty() && texts.is_empty() {
            return analysis;
        }
        let a = &mut *analysis;
        for op in ops {
            match op {
                HostOp::Close(uri, path) => {
                    a.open.remove(&uri);
                    a.host.close_file(&path);
                }
                HostOp::Settings(settings) => a.host.set_settings(settings),
                HostOp::Disk(paths) => {
                    for path in paths {
                        a.host.file_changed_on_disk(&path);
                    }
                }
                HostOp::Folders(folders) => a.host.set_workspace_folders(&folders),
                HostOp::Read(read, result) => a.host.finish_disk_read(&read, result),
            }
        }
        for (uri, change, (path, version, index, language)) in texts {
            let file = match change {
                TextChange::Edits(edits) => a.host.edit_file(&path, &edits),
                TextChange::Text(text) => a.host.set_file_text(&path, text),
            };
            let applied = Applied {
                file,
                version,
                index,
                language,
            };
            a.open.insert(uri, applied);
        }
        a.revision += 1;
        self.update_uris(a);
        let reads = a.host.take_disk_reads();
        if !reads.is_empty() {
            lock(&self.reads).extend(reads);
            self.reads_ready.notify_one();
        }
        analysis
    }

    /// The disk reads to start.
    pub fn take_reads(&self) -> Vec<mimic_ide::DiskRead> {
        std::mem::take(&mut *lock(&self.reads))
    }

    /// A disk read ended: its result goes to the host with the next
    /// changes, and the documents waiting for it get their diagnostics.
    pub fn read_done(
        &self,
        read: mimic_ide::DiskRead,
        result: Result<String, mimic_ide::ReadError>,
    ) {
        self.lock().queue(HostOp::Read(Box::new(read), result));
        self.changed.notify_one();
    }

    /// Records the URIs of the files the host knows.
    fn update_uris(&self, a: &Analysis) {
        let files = a.host.files();
        let mut uris = lock(&self.uris);
        for f in &files[uris.len().min(files.len())..] {
            uris.push(Uri::from_file_path(a.host.path(*f)));
        }
        for (uri, applied) in &a.open {
            if let Some(slot) = uris.get_mut(applied.file.0 as usize) {
                *slot = Some(uri.clone());
            }
        }
    }

    /// The URI of a file: the open document's own URI, else one made from the path.
    pub fn uri_of(&self, file: FileId) -> Option<Uri> {
        lock(&self.uris).get(file.0 as usize).cloned().flatten()
    }

    /// Runs `f` with the resolver of file URIs.
    pub fn with_uris<R>(&self, f: impl FnOnce(&dyn Fn(FileId) -> Option<Uri>) -> R) -> R {
        let uris = lock(&self.uris);
        f(&|file| uris.get(file.0 as usize).cloned().flatten())
    }

    /// A snapshot of the host with every change applied, and the document
    /// at `uri` as it holds it. Blocking.
    pub fn snapshot_of(&self, uri: &Uri) -> Option<(Snapshot, Applied, u64)> {
        let analysis = self.sync();
        let applied = analysis.open.get(uri)?.clone();
        Some((analysis.host.snapshot(), applied, analysis.revision))
    }

    /// [`Shared::snapshot_of`] once the files the document reads are read
    /// (a read ends within [`crate::disk_reads::READ_TIMEOUT`]): a request
    /// on a document whose expression file or `mimic.toml` is still being
    /// read waits for it, as its diagnostics do; other documents never
    /// wait. Blocking.
    pub fn settled_snapshot_of(&self, uri: &Uri) -> Cancellable<Option<(Snapshot, Applied, u64)>> {
        let give_up = std::time::Instant::now()
            + crate::disk_reads::READ_TIMEOUT
            + std::time::Duration::from_secs(1);
        loop {
            let Some((snap, applied, revision)) = self.snapshot_of(uri) else {
                return Ok(None);
            };
            if !snap.is_waiting(applied.file)? || std::time::Instant::now() > give_up {
                return Ok(Some((snap, applied, revision)));
            }
            drop(snap);
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
    }

    /// The open programs (not expression files) the host holds. Blocking.
    pub fn open_programs(&self) -> Vec<FileId> {
        let analysis = self.sync();
        analysis
            .open
            .values()
            .filter(|a| a.language == Language::Mimic)
            .map(|a| a.file)
            .collect()
    }

    /// Runs a query (for request `what`) on the document at `uri` on a
    /// blocking thread, after applying every change. `Ok(None)` if the
    /// document is not open.
    pub async fn query<T, F>(
        self: &Arc<Self>,
        what: &str,
        uri: &Uri,
        f: F,
    ) -> Result<Option<T>, QueryError>
    where
        T: Send + 'static,
        F: FnMut(&mut Ctx<'_>) -> Cancellable<T> + Send + 'static,
    {
        let (enc, caps, config) = {
            let mut world = self.lock();
            world.touch(uri);
            if world.docs.get(uri).is_none() {
                return Ok(None);
            }
            (world.enc, world.caps, world.config.clone())
        };
        let uri = uri.clone();
        let hook = test_hook(self, what);
        let shared = self.clone();
        let mut f = f;
        blocking(move || {
            hook();
            // A query cancelled by a change that is not the user's (a
            // file read from disk arrived) runs again on the new state.
            let mut retries = 3;
            loop {
                let programs = shared.open_programs();
                let Some((snap, applied, revision)) = shared.settled_snapshot_of(&uri)? else {
                    return Ok(None);
                };
                let version = applied.version;
                let texts = Texts::new(&snap, Some((applied.file, applied.index.clone())));
                let mut cx = Ctx {
                    snap: &snap,
                    file: applied.file,
                    uri: uri.clone(),
                    version,
                    revision,
                    index: applied.index,
                    enc,
                    caps,
                    config: config.clone(),
                    texts,
                    programs,
                };
                match f(&mut cx) {
                    Err(_) if retries > 0 && shared.lock().is_current(&uri, version) => {
                        retries -= 1;
                    }
                    result => return result.map(Some),
                }
            }
        })
        .await
    }
}
