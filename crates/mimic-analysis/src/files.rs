//! The I/O edge of the analysis: the loaders that read expression files and
//! profiles from disk through `mimic-files` (spec §4 "What may be read"),
//! and what their failures mean as diagnostics.
//!
//! [`analyze`](crate::analyze) itself never touches the file system: it asks
//! an [`ExpressionLoader`](crate::ExpressionLoader). The loaders here are the
//! ones the CLI (and tests) use; the editor reads through its database.

use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use mimic_files::{ReadError, ReadPolicy};

use crate::diagnostic::Code;

/// Why a file a program names could not be loaded: the code of the
/// diagnostic and the reason, without the path (the caller names the path as
/// the program wrote it).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LoadError {
    /// The diagnostic's code (`E0400`, or `E0405`–`E0408` for the rules of
    /// what may be read).
    pub code: Code,
    /// What is wrong, e.g. "no such file".
    pub reason: String,
}

impl LoadError {
    /// The fix to suggest, by code.
    pub fn help(&self) -> &'static str {
        help_for(self.code)
    }
}

/// The fix for a file that could not be read, by code.
pub fn help_for(code: Code) -> &'static str {
    match code {
        Code::FileOutsideRoot => "grant its folder with --allow-read / allowRead",
        Code::NotRegularFile => {
            "name a regular file; folders, FIFOs, sockets and devices are not read"
        }
        Code::FileTooLarge => "raise the limit with --max-file-bytes / maxFileBytes",
        Code::ReadTimedOut => {
            "the file system did not answer in time; check the disk or network share it is on"
        }
        _ => "the path is relative to the folder of this program",
    }
}

/// The diagnostic code of a read error.
pub fn code_of(error: &ReadError) -> Code {
    match error {
        ReadError::OutsideRoot => Code::FileOutsideRoot,
        ReadError::NotRegular(_) => Code::NotRegularFile,
        ReadError::TooLarge { .. } => Code::FileTooLarge,
        ReadError::TimedOut { .. } => Code::ReadTimedOut,
        ReadError::Missing | ReadError::NotUtf8 { .. } | ReadError::Io { .. } => {
            Code::XprUnreadable
        }
    }
}

impl From<ReadError> for LoadError {
    fn from(error: ReadError) -> LoadError {
        LoadError {
            code: code_of(&error),
            reason: error.to_string(),
        }
    }
}

impl From<String> for LoadError {
    /// A file that cannot be had for another reason (`E0400`).
    fn from(reason: String) -> LoadError {
        LoadError {
            code: Code::XprUnreadable,
            reason,
        }
    }
}

/// Reads expression files from disk, relative to the program's folder
/// `dir`, under `policy` (the project root, the granted folders, the size
/// limit).
pub struct ProjectLoader {
    /// The folder of the program; paths are relative to it.
    pub dir: PathBuf,
    /// What may be read.
    pub policy: ReadPolicy,
}

impl crate::ExpressionLoader for ProjectLoader {
    fn load(&self, path: &str) -> Result<Arc<str>, LoadError> {
        let text = mimic_files::read_text(&self.dir.join(path), &self.policy)?;
        Ok(Arc::from(text))
    }
}

/// Reads expression files from disk relative to `dir`, which is also the
/// project root (no grants, the default size limit): a program without a
/// project file.
pub struct FsLoader {
    /// The folder of the program; paths are relative to it.
    pub dir: PathBuf,
}

impl crate::ExpressionLoader for FsLoader {
    fn load(&self, path: &str) -> Result<Arc<str>, LoadError> {
        let policy = ReadPolicy::new(&self.dir).map_err(|e| LoadError::from(e.to_string()))?;
        let text = mimic_files::read_text(&self.dir.join(path), &policy)?;
        Ok(Arc::from(text))
    }
}

/// Reads profiles given by path (`--profile faces/studio.toml`, `profile =
/// "studio.toml"` in `mimic.toml`): the configuration's I/O edge.
pub trait ProfileLoader {
    /// The text of the profile file `path` (as written; relative to the
    /// loader's folder).
    fn load_profile(&self, path: &str) -> Result<Arc<str>, LoadError>;

    /// The file `path` names, for messages and snippets.
    fn path_of(&self, path: &str) -> PathBuf {
        PathBuf::from(path)
    }
}

/// For callers that have no files: a profile path is an error.
pub struct NoProfileFiles;

impl ProfileLoader for NoProfileFiles {
    fn load_profile(&self, path: &str) -> Result<Arc<str>, LoadError> {
        Err(LoadError::from(format!(
            "`{path}` is a profile file, and profile files are not read here; use a built-in profile"
        )))
    }
}

/// Reads profile files from disk, relative to `dir`, under `policy`.
pub struct FsProfiles<'a> {
    /// The folder relative paths start from.
    pub dir: &'a Path,
    /// What may be read.
    pub policy: &'a ReadPolicy,
}

impl ProfileLoader for FsProfiles<'_> {
    fn load_profile(&self, path: &str) -> Result<Arc<str>, LoadError> {
        let text = mimic_files::read_text(&self.path_of(path), self.policy)?;
        Ok(Arc::from(text))
    }

    fn path_of(&self, path: &str) -> PathBuf {
        self.dir.join(path)
    }
}

/// Whether a profile setting names a file rather than a built-in profile:
/// it has a `/` (or `\`) or ends in `.toml`.
pub fn is_profile_path(profile: &str) -> bool {
    profile.contains(['/', '\\']) || profile.ends_with(".toml")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ExpressionLoader;

    #[test]
    fn read_errors_have_their_codes_and_fixes() {
        let cases = [
            (
                ReadError::OutsideRoot,
                Code::FileOutsideRoot,
                "--allow-read",
            ),
            (
                ReadError::NotRegular(mimic_files::FileKind::Fifo),
                Code::NotRegularFile,
                "regular file",
            ),
            (
                ReadError::TooLarge {
                    size: Some(20),
                    max: 10,
                },
                Code::FileTooLarge,
                "--max-file-bytes",
            ),
            (
                ReadError::TimedOut {
                    after: std::time::Duration::from_secs(2),
                },
                Code::ReadTimedOut,
                "did not answer in time",
            ),
            (ReadError::Missing, Code::XprUnreadable, "relative"),
            (
                ReadError::NotUtf8 { offset: 3 },
                Code::XprUnreadable,
                "relative",
            ),
        ];
        for (error, code, fix) in cases {
            let load = LoadError::from(error.clone());
            assert_eq!(load.code, code, "{error}");
            assert_eq!(load.reason, error.to_string());
            assert!(load.help().contains(fix), "{}", load.help());
        }
    }

    #[test]
    fn the_fs_loader_keeps_to_the_programs_folder() {
        let dir = std::env::temp_dir().join(format!("mimic-analysis-{}", std::process::id()));
        let project = dir.join("project");
        std::fs::create_dir_all(&project).expect("mkdir");
        std::fs::write(project.join("smile.xpr"), "jaw 1\n").expect("write");
        std::fs::write(dir.join("secret.xpr"), "jaw 1\n").expect("write");
        let loader = FsLoader {
            dir: project.clone(),
        };
        assert_eq!(loader.load("smile.xpr").as_deref(), Ok("jaw 1\n"));
        let outside = loader.load("../secret.xpr").expect_err("outside");
        assert_eq!(outside.code, Code::FileOutsideRoot);
        assert_eq!(loader.load("/etc/shadow"), Err(outside));
        let mut policy = ReadPolicy::new(&project).expect("root");
        policy.grant(&dir).expect("grant");
        let granted = ProjectLoader {
            dir: project,
            policy,
        };
        assert_eq!(granted.load("../secret.xpr").as_deref(), Ok("jaw 1\n"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn profile_paths_are_told_from_names() {
        for path in ["faces/studio.toml", "studio.toml", "./x", "C:\\p\\x"] {
            assert!(is_profile_path(path), "{path}");
        }
        for name in ["arkit", "paper", "mpeg4"] {
            assert!(!is_profile_path(name), "{name}");
        }
    }
}
