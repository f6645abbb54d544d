//! The host (owner of the database, mutated by the server) and snapshots
//! (read-only views answering requests on other threads).

use std::collections::{HashMap, HashSet};
use std::panic::AssertUnwindSafe;
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

use salsa::{Database as _, Setter};

use mimic_analysis::{ItemKind, ReadError, ReadPolicy};

use crate::db::{self, Database, FileKind, Links, SourceFile, Unread, Workspace, file_kind};
use crate::disk::DiskRead;
use crate::drop_later::drop_later;
use crate::{FileId, Settings};

#[path = "host_links.rs"]
mod links;

/// The result of a query on a [`Snapshot`] after the host changed.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Cancelled;

impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the request was cancelled because a file or setting changed")
    }
}

impl std::error::Error for Cancelled {}

/// A result that is `Err(Cancelled)` when the host changed meanwhile.
pub type Cancellable<T> = Result<T, Cancelled>;

/// The shared state of one snapshot: its database handle, taken away by
/// the host before it changes anything.
struct SnapshotInner {
    db: Mutex<Option<Database>>,
    token: salsa::CancellationToken,
    files: Arc<Vec<SourceFile>>,
}

/// Owns the database of every known file; the server's main loop mutates
/// it, requests run on [`Snapshot`]s.
pub struct AnalysisHost {
    db: Database,
    /// Every known file by normalised path.
    by_path: HashMap<PathBuf, SourceFile>,
    /// Every known file by id.
    files: Arc<Vec<SourceFile>>,
    /// Files whose text comes from the editor.
    open: HashSet<FileId>,
    /// The snapshots that may still hold a database handle.
    snapshots: Mutex<Vec<Weak<SnapshotInner>>>,
    /// The workspace folders, normalised: where the walk up for
    /// `mimic.toml` stops, and what relative settings are relative to.
    folders: Vec<PathBuf>,
    /// Whether the caller runs the disk reads ([`AnalysisHost::take_disk_reads`]).
    deferred: bool,
    /// Reads asked for and not taken yet.
    reads: Vec<DiskRead>,
    /// Per file read from disk: the rules it is read under and the
    /// generation of its latest read (older results are dropped).
    disk: HashMap<FileId, (ReadPolicy, u64)>,
    /// Per file: what its links were made from (the `defxpr` paths and the
    /// rules' epoch), so that an edit that keeps them touches no file.
    link_keys: HashMap<FileId, (Vec<String>, u64)>,
    /// Counts the changes of the rules of what may be read: settings,
    /// workspace folders, a project file appearing or vanishing.
    epoch: u64,
}

impl Default for AnalysisHost {
    fn default() -> Self {
        AnalysisHost::new()
    }
}

/// `path` made absolute (against the current folder) and without `.` and
/// `..` components, so that one file has one id however it is named.
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let mut out = PathBuf::new();
    for component in absolute.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// `offset` clamped to `text` and rounded down to a character boundary.
fn floor_char_boundary(text: &str, offset: u32) -> usize {
    let mut offset = (offset as usize).min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

impl AnalysisHost {
    /// An empty host with default settings.
    pub fn new() -> AnalysisHost {
        let db = Database::new();
        Workspace::new(&db, Settings::default());
        AnalysisHost {
            db,
            by_path: HashMap::new(),
            files: Arc::new(Vec::new()),
            open: HashSet::new(),
            snapshots: Mutex::new(Vec::new()),
            folders: Vec::new(),
            deferred: false,
            reads: Vec::new(),
            disk: HashMap::new(),
            link_keys: HashMap::new(),
            epoch: 0,
        }
    }

    /// Registers or updates an open document (program `.mimic`, expression
    /// `.xpr`, or `mimic.toml`) by absolute path.
    pub fn set_file_text(&mut self, path: &Path, text: Arc<str>) -> FileId {
        self.cancel_snapshots();
        let file = self.ensure(path);
        let id = file.id(&self.db);
        self.open.insert(id);
        if file.text(&self.db).as_deref() != Some(&*text) {
            self.set_whole_text(file, Some(text));
        }
        self.set_unread(file, None);
        self.update_links(file);
        self.run_reads();
        id
    }

    /// Applies `edits` to an open document (registered as for
    /// [`AnalysisHost::set_file_text`] if new) and reparses a program
    /// incrementally from its last parse (see [`mimic_syntax::Parse::reparse`]):
    /// each edit's range is in bytes of the text left by the edits before
    /// it, clamped to that text and rounded down to character boundaries.
    /// The result is the same as `set_file_text` with the final text.
    pub fn edit_file(&mut self, path: &Path, edits: &[crate::TextEdit]) -> FileId {
        self.cancel_snapshots();
        let file = self.ensure(path);
        let id = file.id(&self.db);
        self.open.insert(id);
        let mut text = db::text_of(&self.db, file).to_string();
        let mut parse = (file_kind(file.path(&self.db)) == FileKind::Program)
            .then(|| db::parse(&self.db, file));
        for edit in edits {
            let start = floor_char_boundary(&text, edit.range.0);
            let end = floor_char_boundary(&text, edit.range.1).max(start);
            text.replace_range(start..end, &edit.new_text);
            if let Some(old) = &parse {
                let edit = mimic_syntax::Edit::new(
                    mimic_syntax::TextRange::new((start as u32).into(), (end as u32).into()),
                    edit.new_text.clone(),
                );
                parse = Some(old.reparse(&edit, &text).0);
            }
        }
        if file.text(&self.db).as_deref() != Some(text.as_str()) {
            let parts = self.part_slots(file);
            let splice = !self.edits_a_definition(file, edits);
            // The old text and tree are freed on another thread.
            drop_later(file.set_text(&mut self.db).to(Some(Arc::from(text))));
            drop_later(file.set_reparsed(&mut self.db).to(parse));
            file.set_previous_parts(&mut self.db).to(parts);
            if file.splice_parts(&self.db) != splice {
                file.set_splice_parts(&mut self.db).to(splice);
            }
        }
        self.set_unread(file, None);
        self.update_links(file);
        self.run_reads();
        id
    }

    /// Gives `file` a whole new text, parsed from scratch: no incremental
    /// parse, and no part keys to keep (the new tree shares no element
    /// with the previous one).
    pub(crate) fn set_whole_text(&mut self, file: SourceFile, text: Option<Arc<str>>) {
        file.set_text(&mut self.db).to(text);
        file.set_reparsed(&mut self.db).to(None);
        file.set_previous_parts(&mut self.db).to(Arc::default());
    }

    /// Whether one of `edits` starts inside a definition of the program
    /// `file` (as it is before them).
    fn edits_a_definition(&self, file: SourceFile, edits: &[crate::TextEdit]) -> bool {
        if file_kind(file.path(&self.db)) != FileKind::Program {
            return false;
        }
        let tree = crate::semantics::item_tree(&self.db, file);
        edits.iter().any(|edit| {
            tree.at_offset(edit.range.0).is_some_and(|item| {
                matches!(tree[item].kind(), ItemKind::Macro | ItemKind::Expression)
            })
        })
    }

    /// The keys of a program's parts now, for its next text.
    fn part_slots(&self, file: SourceFile) -> Arc<mimic_analysis::PartSlots> {
        if file_kind(file.path(&self.db)) != FileKind::Program {
            return Arc::default();
        }
        Arc::new(crate::semantics::item_tree(&self.db, file).part_slots())
    }

    /// The document was closed: from now on its contents come from disk
    /// (re-read now).
    pub fn close_file(&mut self, path: &Path) {
        let Some(&file) = self.by_path.get(&normalize(path)) else {
            return;
        };
        self.open.remove(&file.id(&self.db));
        self.reload(file);
        self.run_reads();
    }

    /// A file changed, appeared or vanished on disk (file watcher); re-read
    /// it if it is not open. Files nothing reads are ignored.
    pub fn file_changed_on_disk(&mut self, path: &Path) {
        let Some(&file) = self.by_path.get(&normalize(path)) else {
            return;
        };
        if !self.open.contains(&file.id(&self.db)) {
            self.reload(file);
            self.run_reads();
        }
    }

    /// Replaces the settings.
    pub fn set_settings(&mut self, settings: Settings) {
        let workspace = Workspace::get(&self.db);
        let before = workspace.settings(&self.db);
        if *before != settings {
            let rules_changed = before.overrides.root != settings.overrides.root
                || before.overrides.profile != settings.overrides.profile
                || before.overrides.allow_read != settings.overrides.allow_read
                || before.overrides.max_file_bytes != settings.overrides.max_file_bytes;
            self.cancel_snapshots();
            workspace.set_settings(&mut self.db).to(settings);
            if rules_changed {
                self.rules_changed();
                self.run_reads();
            }
        }
    }

    /// Sets the workspace folders (the server's `initialize`): the walk up
    /// for `mimic.toml` never goes above the one holding a document, and
    /// the `root` and `allowRead` settings are relative to it.
    pub fn set_workspace_folders(&mut self, folders: &[PathBuf]) {
        let folders: Vec<PathBuf> = folders.iter().map(|f| normalize(f)).collect();
        if folders != self.folders {
            self.cancel_snapshots();
            self.folders = folders;
            self.rules_changed();
            self.run_reads();
        }
    }

    /// With `true`, the host no longer reads files from disk itself: it
    /// queues the reads for [`AnalysisHost::take_disk_reads`], and the
    /// documents that need them wait ([`Snapshot::is_waiting`]) until their
    /// results come back through [`AnalysisHost::finish_disk_read`]. A
    /// server does this to read off its locks, with a timeout. By default
    /// (`false`) every change reads what it needs before returning.
    pub fn set_deferred_reads(&mut self, deferred: bool) {
        self.deferred = deferred;
        self.run_reads();
    }

    /// The disk reads asked for since the last call (with deferred reads).
    pub fn take_disk_reads(&mut self) -> Vec<DiskRead> {
        std::mem::take(&mut self.reads)
    }

    /// The result of a read from [`AnalysisHost::take_disk_reads`]. A result
    /// for a file opened in the editor meanwhile, or overtaken by a newer
    /// read of the same file, is dropped.
    pub fn finish_disk_read(&mut self, read: &DiskRead, result: Result<String, ReadError>) {
        let Some(file) = self.awaiting(read) else {
            return;
        };
        self.cancel_snapshots();
        self.store_read(file, result);
        self.run_reads();
    }

    /// The id of a known file.
    pub fn file_id(&self, path: &Path) -> Option<FileId> {
        self.by_path.get(&normalize(path)).map(|f| f.id(&self.db))
    }

    /// The path of a file (normalised: absolute, without `.` and `..`).
    pub fn path(&self, file: FileId) -> PathBuf {
        self.files
            .get(file.0 as usize)
            .map(|f| f.path(&self.db).clone())
            .unwrap_or_default()
    }

    /// A read-only snapshot, `Send + 'static`, usable on another thread while
    /// the host is mutated: the host takes its database handle away before
    /// any change (cancelling a query running on it), and its queries then
    /// return `Err(Cancelled)`. Dropping snapshots early is not required.
    pub fn snapshot(&self) -> Snapshot {
        let db = self.db.clone();
        let token = db.cancellation_token();
        let inner = Arc::new(SnapshotInner {
            db: Mutex::new(Some(db)),
            token,
            files: Arc::clone(&self.files),
        });
        let mut snapshots = match self.snapshots.lock() {
            Ok(s) => s,
            Err(poisoned) => poisoned.into_inner(),
        };
        snapshots.retain(|w| w.strong_count() > 0);
        snapshots.push(Arc::downgrade(&inner));
        Snapshot { inner }
    }

    /// Records the names of the queries executed from now on (for tests and
    /// profiling of incrementality); `false` stops and clears.
    pub fn set_query_logging(&mut self, enabled: bool) {
        self.db
            .log
            .enabled
            .store(enabled, std::sync::atomic::Ordering::Relaxed);
        if !enabled {
            self.take_query_log();
        }
    }

    /// The queries executed since the last call, e.g. `analysis(Id(1))`.
    pub fn take_query_log(&mut self) -> Vec<String> {
        match self.db.log.entries.lock() {
            Ok(mut entries) => std::mem::take(&mut *entries),
            Err(poisoned) => std::mem::take(&mut *poisoned.into_inner()),
        }
    }

    /// Takes the database handle out of every snapshot, cancelling what runs
    /// on them, so that the host can write.
    fn cancel_snapshots(&mut self) {
        let snapshots = match self.snapshots.get_mut() {
            Ok(s) => std::mem::take(s),
            Err(poisoned) => std::mem::take(poisoned.into_inner()),
        };
        for weak in snapshots {
            if let Some(inner) = weak.upgrade() {
                inner.token.cancel();
                let handle = match inner.db.lock() {
                    Ok(mut db) => db.take(),
                    Err(poisoned) => poisoned.into_inner().take(),
                };
                drop(handle);
            }
        }
    }

    /// The input of `path`, created (not read) when new.
    fn ensure(&mut self, path: &Path) -> SourceFile {
        let path = normalize(path);
        if let Some(&file) = self.by_path.get(&path) {
            return file;
        }
        let id = FileId(self.files.len() as u32);
        let links = Arc::new(Links::default());
        let unread = Some(Unread::NotRead);
        let file = SourceFile::new(
            &self.db,
            id,
            path.clone(),
            None,
            links,
            None,
            Arc::default(),
            unread,
            true,
        );
        Arc::make_mut(&mut self.files).push(file);
        self.by_path.insert(path.clone(), file);
        // An expression file is checked against the profile of its own
        // folder's `mimic.toml`: it needs its links from the start, not only
        // after its first reload. (A program's links are made when it is
        // opened; a project file reads nothing.)
        if file_kind(&path) == FileKind::Expression {
            self.update_links(file);
        }
        file
    }

    /// Whether `file` is open in the editor.
    pub fn is_open(&self, file: FileId) -> bool {
        self.open.contains(&file)
    }

    /// Every known file, open or read from disk.
    pub fn files(&self) -> Vec<FileId> {
        (0..self.files.len() as u32).map(FileId).collect()
    }
}

/// A read-only view of the database at one revision; see
/// [`AnalysisHost::snapshot`]. Every method takes byte offsets into the
/// file's text (clamped to it and rounded down to a character boundary).
pub struct Snapshot {
    inner: Arc<SnapshotInner>,
}

impl Snapshot {
    /// Runs `f` on the database, catching salsa's cancellation.
    pub(crate) fn with<T>(
        &self,
        file: crate::FileId,
        missing: impl FnOnce() -> T,
        f: impl FnOnce(&dyn salsa::Database, SourceFile) -> T,
    ) -> Cancellable<T> {
        let guard = match self.inner.db.lock() {
            Ok(guard) => guard,
            Err(poisoned) => poisoned.into_inner(),
        };
        let Some(db) = guard.as_ref() else {
            return Err(Cancelled);
        };
        let Some(&source) = self.inner.files.get(file.0 as usize) else {
            return Ok(missing());
        };
        salsa::Cancelled::catch(AssertUnwindSafe(|| f(db, source))).map_err(|_| Cancelled)
    }
}
