//! What the editor's database may read from disk (spec §4 "What may be
//! read"), and the reads themselves.
//!
//! The rules come from the person, never from a repository: the settings
//! `root`, `allowRead` and `maxFileBytes` (relative paths against the
//! workspace folder holding the document) and the workspace folders. For a
//! file they give the *ceiling* of the walk up for `mimic.toml`, the
//! candidate project files, and for a program its [`ReadPolicy`]: the
//! project root (the `root` setting, else the folder of the `mimic.toml`
//! that applies, else the program's folder) with the grants and the size
//! limit. A path outside gets no input at all: the host records it as
//! refused and never opens it.
//!
//! Reads go through [`mimic_files::read_text`] (regular files only, opened
//! without blocking, bounded). The host hands them out as [`DiskRead`]s: a
//! server runs them off its locks with a timeout and gives the results back
//! (see [`crate::AnalysisHost::take_disk_reads`]); otherwise the host runs
//! them itself at once.

use std::path::{Path, PathBuf};

use mimic_analysis::config::PROJECT_FILE;
use mimic_analysis::{OverrideError, Overrides, ReadError, ReadPolicy};

use crate::FileId;

/// A read of a file from disk that the host asked for: run it (anywhere,
/// with any timeout) and give the result to
/// [`crate::AnalysisHost::finish_disk_read`].
#[derive(Clone, Debug)]
pub struct DiskRead {
    pub(crate) file: FileId,
    pub(crate) generation: u64,
    path: PathBuf,
    policy: ReadPolicy,
}

impl DiskRead {
    pub(crate) fn new(file: FileId, generation: u64, path: PathBuf, policy: ReadPolicy) -> Self {
        DiskRead {
            file,
            generation,
            path,
            policy,
        }
    }

    /// The file to read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Reads the file under its rules: only a regular file inside them, of
    /// at most the size limit, opened without blocking. Blocking only on a
    /// stuck file system (callers that must not wait add a timeout).
    pub fn read(&self) -> Result<String, ReadError> {
        mimic_files::read_text(&self.path, &self.policy)
    }
}

/// The rules of what may be read, from the settings and the workspace
/// folders.
pub(crate) struct Rules<'a> {
    /// The overrides of the settings (`root`, `allowRead`, `maxFileBytes`).
    pub(crate) overrides: &'a Overrides,
    /// The workspace folders, normalised.
    pub(crate) folders: &'a [PathBuf],
}

impl Rules<'_> {
    /// The innermost workspace folder holding `dir`.
    fn holding(&self, dir: &Path) -> Option<&Path> {
        (self.folders.iter())
            .filter(|f| dir.starts_with(f))
            .max_by_key(|f| f.as_os_str().len())
            .map(PathBuf::as_path)
    }

    /// A path of a setting (`root`, `allowRead`, the `profile` file) for a
    /// file in `dir`: when relative, against the workspace folder holding
    /// `dir`, else the first one.
    pub(crate) fn resolve(&self, dir: &Path, path: &Path) -> PathBuf {
        let base = self
            .holding(dir)
            .or(self.folders.first().map(PathBuf::as_path));
        match base {
            Some(base) if path.is_relative() => crate::host::normalize(&base.join(path)),
            _ => crate::host::normalize(path),
        }
    }

    /// The `root` setting, made absolute for a file in `dir`.
    fn root(&self, dir: &Path) -> Option<PathBuf> {
        self.overrides.root.as_deref().map(|r| self.resolve(dir, r))
    }

    /// The overrides with their folders made absolute for a file in `dir`.
    fn resolved(&self, dir: &Path) -> Overrides {
        let mut overrides = self.overrides.clone();
        overrides.root = self.root(dir);
        overrides.allow_read = (self.overrides.allow_read.iter())
            .map(|g| self.resolve(dir, g))
            .collect();
        overrides
    }

    /// Where the walk up from `dir` stops: the `root` setting, else the
    /// workspace folder holding `dir`; `None` (no bound) for a file outside
    /// every workspace folder.
    fn ceiling(&self, dir: &Path) -> Option<PathBuf> {
        self.root(dir)
            .or_else(|| self.holding(dir).map(Path::to_path_buf))
    }

    /// The candidate project files of a file in `dir`, nearest first: in
    /// `dir` and each folder above it, never above the ceiling (none when
    /// `dir` is not under it).
    pub(crate) fn candidates(&self, dir: &Path) -> Vec<PathBuf> {
        let ceiling = self.ceiling(dir);
        if let Some(ceiling) = &ceiling
            && !dir.starts_with(ceiling)
        {
            return Vec::new();
        }
        let mut out = Vec::new();
        for folder in dir.ancestors() {
            out.push(folder.join(PROJECT_FILE));
            if ceiling.as_deref() == Some(folder) {
                break;
            }
        }
        out
    }

    /// The rules for reading the candidate project file `candidate` (its
    /// folder, or the `root` setting, is the root), or why it cannot exist
    /// to be read.
    pub(crate) fn candidate_policy(&self, candidate: &Path) -> Result<ReadPolicy, OverrideError> {
        let dir = candidate.parent().unwrap_or(Path::new("/"));
        let overrides = self.resolved(dir);
        let root = overrides.root.clone().unwrap_or_else(|| dir.to_path_buf());
        overrides.read_policy(&root)
    }

    /// The rules of a program in `dir` whose project file is `project`
    /// (spec §4): the project root and the grants, with the size limit.
    pub(crate) fn program_policy(
        &self,
        dir: &Path,
        project: Option<&Path>,
    ) -> Result<ReadPolicy, OverrideError> {
        let overrides = self.resolved(dir);
        let root = mimic_files::project_root(overrides.root.as_deref(), project, dir);
        overrides.read_policy(&root)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules<'a>(overrides: &'a Overrides, folders: &'a [PathBuf]) -> Rules<'a> {
        Rules { overrides, folders }
    }

    #[test]
    fn the_walk_stops_at_the_workspace_folder_or_the_root_setting() {
        let folders = [PathBuf::from("/w")];
        let none = Overrides::default();
        let names = |r: &Rules, dir: &str| -> Vec<String> {
            r.candidates(Path::new(dir))
                .iter()
                .map(|p| p.display().to_string())
                .collect()
        };
        assert_eq!(
            names(&rules(&none, &folders), "/w/a/b"),
            ["/w/a/b/mimic.toml", "/w/a/mimic.toml", "/w/mimic.toml"]
        );
        // Outside every folder: up to the file system's root.
        assert_eq!(
            names(&rules(&none, &folders), "/x/y"),
            ["/x/y/mimic.toml", "/x/mimic.toml", "/mimic.toml"]
        );
        let root = Overrides {
            root: Some(PathBuf::from("a")),
            ..Overrides::default()
        };
        assert_eq!(
            names(&rules(&root, &folders), "/w/a/b"),
            ["/w/a/b/mimic.toml", "/w/a/mimic.toml"]
        );
        // A program outside the root finds no project file.
        assert!(names(&rules(&root, &folders), "/w/c").is_empty());
    }

    #[test]
    fn relative_settings_are_against_the_folder_holding_the_file() {
        let folders = [PathBuf::from("/w"), PathBuf::from("/w/inner")];
        let overrides = Overrides {
            root: Some(PathBuf::from("faces/..")),
            allow_read: vec![PathBuf::from("shared"), PathBuf::from("/abs")],
            ..Overrides::default()
        };
        let r = rules(&overrides, &folders);
        assert_eq!(
            r.root(Path::new("/w/inner/x")),
            Some(PathBuf::from("/w/inner"))
        );
        assert_eq!(r.root(Path::new("/w/x")), Some(PathBuf::from("/w")));
        assert_eq!(r.root(Path::new("/elsewhere")), Some(PathBuf::from("/w")));
        let resolved = r.resolved(Path::new("/w/x"));
        assert_eq!(
            resolved.allow_read,
            [PathBuf::from("/w/shared"), PathBuf::from("/abs")]
        );
    }
}
