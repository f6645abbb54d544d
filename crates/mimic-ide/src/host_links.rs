//! How the host links a file to the files it reads and reads them: the
//! rules of what may be read (spec §4, [`crate::disk`]) applied to each
//! `defxpr` path, candidate `mimic.toml` and profile file, and the disk
//! reads themselves (at once, or deferred to the caller).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use mimic_analysis::config::Config;
use mimic_analysis::files::is_profile_path;
use mimic_analysis::{ReadError, ReadPolicy, Setting};
use mimic_syntax::ast::Definition;
use salsa::Setter;

use super::{AnalysisHost, normalize};
use crate::db::{self, FileKind, Links, ProfileLink, SourceFile, Unread, Workspace, file_kind};
use crate::disk::{DiskRead, Rules};

impl AnalysisHost {
    /// Re-reads a file from disk if some program may read it; else forgets
    /// its text.
    pub(super) fn reload(&mut self, file: SourceFile) {
        self.cancel_snapshots();
        if self.disk.contains_key(&file.id(&self.db)) {
            self.start_read(file);
        } else {
            if file.text(&self.db).is_some() {
                self.set_whole_text(file, None);
            }
            self.set_unread(file, Some(Unread::NotRead));
        }
        self.update_links(file);
    }

    /// Sets why `file` has no text (when it changed).
    pub(super) fn set_unread(&mut self, file: SourceFile, unread: Option<Unread>) {
        if file.unread(&self.db) != unread {
            file.set_unread(&mut self.db).to(unread);
        }
    }

    /// Asks for a new read of `file` (under the rules it was linked with);
    /// its previous text stays until the result comes.
    pub(super) fn start_read(&mut self, file: SourceFile) {
        let id = file.id(&self.db);
        let Some((policy, generation)) = self.disk.get_mut(&id) else {
            return;
        };
        *generation += 1;
        let read = DiskRead::new(id, *generation, file.path(&self.db).clone(), policy.clone());
        self.reads.push(read);
        self.set_unread(file, Some(Unread::Reading));
    }

    /// Runs the queued reads here and now, unless the caller runs them.
    pub(super) fn run_reads(&mut self) {
        while !self.deferred && !self.reads.is_empty() {
            for read in std::mem::take(&mut self.reads) {
                let result = read.read();
                if let Some(file) = self.awaiting(&read) {
                    self.store_read(file, result);
                }
            }
        }
    }

    /// The file whose result `read` is, while that result is still wanted:
    /// not for a file opened in the editor meanwhile, nor overtaken by a
    /// newer read of the same file.
    pub(super) fn awaiting(&self, read: &DiskRead) -> Option<SourceFile> {
        let current = self.disk.get(&read.file).map(|d| d.1) == Some(read.generation);
        if !current || self.open.contains(&read.file) {
            return None;
        }
        self.files.get(read.file.0 as usize).copied()
    }

    /// Records the result of a read; a project file that appeared or
    /// vanished changes the rules of the programs below it.
    pub(super) fn store_read(&mut self, file: SourceFile, result: Result<String, ReadError>) {
        let was_present = db::is_present(&self.db, file);
        let (text, unread) = match result {
            Ok(text) => (Some(Arc::<str>::from(text)), None),
            Err(error) => (None, Some(Unread::Failed(error))),
        };
        if file.text(&self.db) != text {
            self.set_whole_text(file, text);
        }
        self.set_unread(file, unread);
        if file_kind(file.path(&self.db)) == FileKind::Project {
            // The profile file it names may have changed.
            self.update_links(file);
            if was_present != db::is_present(&self.db, file) {
                self.rules_changed();
            }
        }
    }

    /// The input of `path`, which the rules `policy` allow reading, read
    /// from disk (queued) if it was not read yet and is not open.
    pub(super) fn link_disk(&mut self, path: &Path, policy: ReadPolicy) -> SourceFile {
        let file = self.ensure(path);
        let id = file.id(&self.db);
        // Read when never read, or again when the rules changed (a new
        // size limit, a grant).
        let read = match self.disk.get_mut(&id) {
            Some(entry) if entry.0 == policy => false,
            Some(entry) => {
                entry.0 = policy;
                true
            }
            None => {
                self.disk.insert(id, (policy, 0));
                true
            }
        };
        let never_read = file.unread(&self.db) == Some(Unread::NotRead);
        if !self.open.contains(&id) && (read || never_read) {
            self.start_read(file);
        }
        file
    }

    /// The input of `path`, in a folder that cannot be read (it does not
    /// exist): an open document, or a missing file.
    pub(super) fn link_missing(&mut self, path: &Path) -> SourceFile {
        let file = self.ensure(path);
        if file.unread(&self.db) == Some(Unread::NotRead) {
            self.set_unread(file, Some(Unread::Failed(ReadError::Missing)));
        }
        file
    }

    /// The rules of what may be read changed: every file's links are made
    /// again. (A project file on disk is relinked when the programs'
    /// relinking reads it again under the new rules.)
    pub(super) fn rules_changed(&mut self) {
        self.epoch += 1;
        let relink: Vec<SourceFile> = (self.files.iter())
            .filter(|f| {
                self.open.contains(&f.id(&self.db))
                    || file_kind(f.path(&self.db)) == FileKind::Expression
            })
            .copied()
            .collect();
        for file in relink {
            self.update_links(file);
        }
    }

    /// Registers the files `file` reads, as the rules allow, and records
    /// them in its links. Touches the file system (paths are resolved) only
    /// when the paths it names or the rules changed.
    pub(super) fn update_links(&mut self, file: SourceFile) {
        let path = file.path(&self.db).clone();
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let kind = file_kind(&path);
        let written = self.written_paths(file, kind);
        let id = file.id(&self.db);
        let key = (written, self.epoch);
        if self.link_keys.get(&id) == Some(&key) {
            return;
        }
        let overrides = (Workspace::get(&self.db).settings(&self.db).overrides).clone();
        let folders = self.folders.clone();
        let rules = Rules {
            overrides: &overrides,
            folders: &folders,
        };
        let mut links = Links::default();
        for candidate in rules.candidates(&dir) {
            let config = if candidate == path {
                file
            } else if let Ok(policy) = rules.candidate_policy(&candidate) {
                self.link_disk(&candidate, policy)
            } else {
                // Its folder is missing (or the settings are unusable,
                // which the program's own rules report).
                self.link_missing(&candidate)
            };
            links.configs.push(config);
        }
        if kind == FileKind::Project {
            // The profile file a project file names: under its own rules.
            if let Some(written) = key.0.first() {
                let full = dir.join(written);
                let policy = rules.candidate_policy(&path).map_err(|_| dir.clone());
                links.profile = Some(ProfileLink {
                    written: written.clone(),
                    path: full.clone(),
                    file: self.link_under(&policy, &full),
                });
            }
        } else {
            let project = (links.configs.iter())
                .find(|c| db::is_present(&self.db, **c))
                .map(|c| c.path(&self.db).clone());
            // The rules, or — when the root folder does not exist (a
            // document that is not on disk) — the root itself: only open
            // documents can be under it, and nothing is read.
            let policy = match rules.program_policy(&dir, project.as_deref()) {
                Ok(policy) => Ok(policy),
                Err(error) => {
                    if error.setting != Setting::Root || overrides.root.is_some() {
                        links.setting_problem = Some(format!(
                            "the `{}` setting: {}",
                            error.setting.key(),
                            error.message
                        ));
                    }
                    ReadPolicy::new(&dir).map_err(|_| {
                        normalize(&mimic_files::project_root(None, project.as_deref(), &dir))
                    })
                }
            };
            if kind == FileKind::Program {
                for name in &key.0 {
                    match self.link_under(&policy, &dir.join(name)) {
                        Ok(target) => {
                            links.xprs.insert(name.clone(), target);
                        }
                        Err(error) => {
                            links.refused.insert(name.clone(), error);
                        }
                    }
                }
            }
            // A `profile` setting that names a file: relative to the
            // workspace folder, read under the program's rules.
            if let Some(written) = (overrides.profile.as_ref()).filter(|p| is_profile_path(p)) {
                let full = rules.resolve(&dir, Path::new(written));
                links.profile = Some(ProfileLink {
                    written: written.clone(),
                    path: full.clone(),
                    file: self.link_under(&policy, &full),
                });
            }
        }
        self.link_keys.insert(id, key);
        if *file.links(&self.db) != links {
            file.set_links(&mut self.db).to(Arc::new(links));
        }
    }

    /// The paths `file` names by itself: a program's `defxpr` paths, a
    /// project file's profile path.
    fn written_paths(&self, file: SourceFile, kind: FileKind) -> Vec<String> {
        let mut written: Vec<String> = Vec::new();
        match kind {
            FileKind::Program => {
                let parse = db::parse(&self.db, file);
                for definition in parse.tree().definitions() {
                    if let Definition::Xpr(x) = definition
                        && let Some(name) = x.path()
                        && !written.contains(&name)
                    {
                        written.push(name);
                    }
                }
            }
            FileKind::Project => {
                if let Some(text) = file.text(&self.db) {
                    written.extend(Config::profile_path_in(&text));
                }
            }
            FileKind::Expression => {}
        }
        written
    }

    /// The input of `full` when the rules `policy` allow reading it (or,
    /// for a root that does not exist, when it is under it); else why not.
    fn link_under(
        &mut self,
        policy: &Result<ReadPolicy, PathBuf>,
        full: &Path,
    ) -> Result<SourceFile, ReadError> {
        match policy {
            Ok(policy) if policy.resolve(full).is_some() => {
                Ok(self.link_disk(full, policy.clone()))
            }
            Err(root) if normalize(full).starts_with(root) => Ok(self.link_missing(full)),
            _ => Err(ReadError::OutsideRoot),
        }
    }
}
