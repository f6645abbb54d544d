//! The host (owner of the database, mutated by the server) and snapshots
//! (read-only views answering requests on other threads).

use std::collections::{HashMap, HashSet};
use std::panic::AssertUnwindSafe;
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

use mimic_syntax::ast::Definition;
use salsa::{Database as _, Setter};

use crate::db::{self, Database, FileKind, Links, SourceFile, Workspace, file_kind};
use crate::{FileId, Settings};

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

/// The contents of a file on disk, `None` when missing or not UTF-8.
fn read_disk(path: &Path) -> Option<Arc<str>> {
    let bytes = std::fs::read(path).ok()?;
    String::from_utf8(bytes).ok().map(Arc::from)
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
            file.set_text(&mut self.db).to(Some(text));
        }
        self.update_links(file);
        id
    }

    /// The document was closed: from now on its contents come from disk
    /// (re-read now).
    pub fn close_file(&mut self, path: &Path) {
        let Some(&file) = self.by_path.get(&normalize(path)) else {
            return;
        };
        self.open.remove(&file.id(&self.db));
        self.reload(file);
    }

    /// A file changed, appeared or vanished on disk (file watcher); re-read
    /// it if it is not open. Files nothing reads are ignored.
    pub fn file_changed_on_disk(&mut self, path: &Path) {
        let Some(&file) = self.by_path.get(&normalize(path)) else {
            return;
        };
        if !self.open.contains(&file.id(&self.db)) {
            self.reload(file);
        }
    }

    /// Replaces the settings.
    pub fn set_settings(&mut self, settings: Settings) {
        let workspace = Workspace::get(&self.db);
        if *workspace.settings(&self.db) != settings {
            self.cancel_snapshots();
            workspace.set_settings(&mut self.db).to(settings);
        }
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

    /// The input of `path`, created (from disk) when new.
    fn ensure(&mut self, path: &Path) -> SourceFile {
        let path = normalize(path);
        if let Some(&file) = self.by_path.get(&path) {
            return file;
        }
        let id = FileId(self.files.len() as u32);
        let text = read_disk(&path);
        let file = SourceFile::new(&self.db, id, path.clone(), text, Arc::new(Links::default()));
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

    /// Re-reads a file from disk.
    fn reload(&mut self, file: SourceFile) {
        self.cancel_snapshots();
        let text = read_disk(file.path(&self.db));
        if file.text(&self.db) != text {
            file.set_text(&mut self.db).to(text);
        }
        self.update_links(file);
    }

    /// Registers the files `file` reads and records them in its links.
    fn update_links(&mut self, file: SourceFile) {
        let path = file.path(&self.db).clone();
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let mut links = Links::default();
        for folder in dir.ancestors() {
            let candidate = folder.join(mimic_analysis::config::PROJECT_FILE);
            if candidate != path {
                links.configs.push(self.ensure(&candidate));
            } else {
                links.configs.push(file);
            }
        }
        if file_kind(&path) == FileKind::Program {
            let parse = db::parse(&self.db, file);
            for definition in parse.tree().definitions() {
                if let Definition::Xpr(x) = definition
                    && let Some(written) = x.path()
                    && !links.xprs.contains_key(&written)
                {
                    let target = self.ensure(&dir.join(&written));
                    links.xprs.insert(written, target);
                }
            }
        }
        if *file.links(&self.db) != links {
            file.set_links(&mut self.db).to(Arc::new(links));
        }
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
