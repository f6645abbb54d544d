//! The salsa database: inputs (file texts and their links, settings) and
//! the core queries (parse, line index, project configuration, expression
//! files). The program's analysis is a set of item queries
//! ([`crate::semantics`]) that read the program's tree through [`parse`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use mimic_analysis::config::{Config, ConfigError, PROJECT_FILE};
use mimic_analysis::files::code_of;
use mimic_analysis::{
    Code, ExpressionFile, ExpressionLoader, LoadError, ProfileLoader, ReadError,
    parse_expression_file,
};
use mimic_syntax::Parse;

use crate::{FileId, Settings};
use mimic_analysis::lines::LineIndex;

/// Executed queries, recorded while enabled (for tests of incrementality).
#[derive(Default)]
pub(crate) struct QueryLog {
    pub(crate) enabled: AtomicBool,
    pub(crate) entries: Mutex<Vec<String>>,
}

/// The database: salsa storage and the query log.
#[salsa::db]
#[derive(Clone)]
pub(crate) struct Database {
    storage: salsa::Storage<Self>,
    pub(crate) log: Arc<QueryLog>,
}

impl Database {
    /// An empty database.
    pub(crate) fn new() -> Database {
        let log = Arc::new(QueryLog::default());
        let events = Arc::clone(&log);
        let storage = salsa::Storage::new(Some(Box::new(move |event: salsa::Event| {
            if let salsa::EventKind::WillExecute { database_key } = event.kind
                && events.enabled.load(Ordering::Relaxed)
            {
                let entry = format!("{database_key:?}");
                if let Ok(mut entries) = events.entries.lock() {
                    entries.push(entry);
                }
            }
        })));
        Database { storage, log }
    }
}

#[salsa::db]
impl salsa::Database for Database {}

/// What the files a program reads are: its `defxpr` targets (by the path as
/// written) and the candidate project files (nearest folder first), as the
/// rules of what may be read (spec §4) allow.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) struct Links {
    /// `defxpr` file names as written → their inputs, for the paths the
    /// program may read.
    pub(crate) xprs: BTreeMap<String, SourceFile>,
    /// `defxpr` file names as written that the program may not read
    /// (outside the project root and every grant): never looked at.
    pub(crate) refused: BTreeMap<String, ReadError>,
    /// `mimic.toml` in the file's folder and every folder above it, up to
    /// the `root` setting or the workspace folder holding the file.
    pub(crate) configs: Vec<SourceFile>,
    /// Why the `root` or `allowRead` setting could not be used, if so.
    pub(crate) setting_problem: Option<String>,
    /// The profile file it names (a project file's `profile`; for a
    /// program or an expression file, the `profile` setting), when that is
    /// a path: as written, and its input or why it may not be read.
    pub(crate) profile: Option<ProfileLink>,
}

/// A profile file named by path.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct ProfileLink {
    /// The path as written.
    pub(crate) written: String,
    /// The path it names.
    pub(crate) path: PathBuf,
    /// Its input, or why it may not be read (outside the rules).
    pub(crate) file: Result<SourceFile, ReadError>,
}

/// Reads profile files through the database: the one a file's links name.
struct DbProfiles<'a> {
    db: &'a dyn salsa::Database,
    link: Option<&'a ProfileLink>,
}

impl ProfileLoader for DbProfiles<'_> {
    fn load_profile(&self, path: &str) -> Result<Arc<str>, LoadError> {
        let Some(link) = self.link.filter(|l| l.written == path) else {
            return Err(format!("`{path}` is not known to the editor").into());
        };
        let file = link.file.clone()?;
        read_result(self.db, file)
    }

    fn path_of(&self, path: &str) -> PathBuf {
        match self.link {
            Some(link) if link.written == path => link.path.clone(),
            _ => PathBuf::from(path),
        }
    }
}

/// The text of a file read from disk, or why there is none.
fn read_result(db: &dyn salsa::Database, file: SourceFile) -> Result<Arc<str>, LoadError> {
    if let Some(text) = file.text(db) {
        return Ok(text);
    }
    Err(match file.unread(db) {
        Some(Unread::Failed(error)) => error.into(),
        Some(Unread::Reading) => LoadError::from("the file is still being read".to_string()),
        Some(Unread::NotRead) | None => ReadError::Missing.into(),
    })
}

/// Why the host has no text of a file from disk, or not its latest.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Unread {
    /// No program may read it (it was never linked, or only by programs
    /// whose rules refuse it): it was not looked at.
    NotRead,
    /// A read is under way (the text, if any, is the previous one).
    Reading,
    /// The last read failed.
    Failed(ReadError),
}

/// A file: an open document or a file on disk (`None` when missing).
#[salsa::input(debug)]
pub(crate) struct SourceFile {
    /// The host's id of the file.
    #[returns(copy)]
    pub(crate) id: FileId,
    /// The absolute, normalised path.
    #[returns(ref)]
    pub(crate) path: PathBuf,
    /// The text, `None` when the file does not exist or is not UTF-8.
    #[returns(clone)]
    pub(crate) text: Option<Arc<str>>,
    /// The files it reads.
    #[returns(clone)]
    pub(crate) links: Arc<Links>,
    /// The parse of `text` when the host built it incrementally (see
    /// [`crate::AnalysisHost::edit_file`]); `None`: [`parse`] parses the text.
    #[returns(clone)]
    pub(crate) reparsed: Option<Parse>,
    /// The keys of `main`'s parts before the last incremental edit, with
    /// the hashes of their elements' identities, so that the parts keep
    /// them ([`mimic_analysis::ItemTree::after`]); empty after a whole new
    /// text, whose tree shares nothing with the previous one.
    #[returns(clone)]
    pub(crate) previous_parts: Arc<mimic_analysis::PartSlots>,
    /// Why there is no text from disk (or not the latest); `None` for open
    /// documents and files read.
    #[returns(clone)]
    pub(crate) unread: Option<Unread>,
    /// Whether pass two splices `main`'s parts from their fragments
    /// ([`crate::semantics::part_fragments`]): not after an edit inside a
    /// definition, which changes the fragments of every part that uses
    /// it, so that emitting `main` at once costs less. The program is the
    /// same either way.
    #[returns(copy)]
    pub(crate) splice_parts: bool,
}

/// Whether a read of `file` is under way.
pub(crate) fn is_reading(db: &dyn salsa::Database, file: SourceFile) -> bool {
    file.unread(db) == Some(Unread::Reading)
}

/// Whether a read of the profile file that `links` name is under way.
pub(crate) fn profile_is_reading(db: &dyn salsa::Database, links: &Links) -> bool {
    links
        .profile
        .as_ref()
        .and_then(|p| p.file.as_ref().ok())
        .is_some_and(|f| is_reading(db, *f))
}

/// Whether an entry named like `file` exists on disk as far as the host
/// knows: it has a text, or reading it failed for another reason than its
/// absence (a FIFO named `mimic.toml` counts, and is then reported).
pub(crate) fn is_present(db: &dyn salsa::Database, file: SourceFile) -> bool {
    file.text(db).is_some()
        || matches!(file.unread(db), Some(Unread::Failed(e)) if e != ReadError::Missing)
}

/// The editor settings.
#[salsa::input(singleton)]
pub(crate) struct Workspace {
    /// The settings.
    #[returns(ref)]
    pub(crate) settings: Settings,
}

/// What a file is, by its name.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum FileKind {
    /// A `.mimic` program (any other name too).
    Program,
    /// A `.xpr` expression file.
    Expression,
    /// `mimic.toml`.
    Project,
}

/// The kind of the file at `path`.
pub(crate) fn file_kind(path: &Path) -> FileKind {
    if path.file_name().is_some_and(|n| n == PROJECT_FILE) {
        FileKind::Project
    } else if path.extension().is_some_and(|e| e == "xpr") {
        FileKind::Expression
    } else {
        FileKind::Program
    }
}

/// The text of `file`, empty when it is missing.
pub(crate) fn text_of(db: &dyn salsa::Database, file: SourceFile) -> Arc<str> {
    file.text(db).unwrap_or_else(|| Arc::from(""))
}

/// The syntax tree of a program: the host's incremental reparse when it
/// made one (always equal to a parse of the text), else a parse of the
/// text. Never backdated: any change of the text changes the lossless tree,
/// so comparing trees would be wasted work; the item queries downstream
/// compare their parts instead.
#[salsa::tracked(returns(clone), no_eq)]
pub(crate) fn parse(db: &dyn salsa::Database, file: SourceFile) -> Parse {
    match file.reparsed(db) {
        Some(parse) => parse,
        None => mimic_syntax::parse(&text_of(db, file)),
    }
}

/// The line index of any file, with the editor's (LSP) line breaks.
#[salsa::tracked(returns(clone))]
pub(crate) fn line_index(db: &dyn salsa::Database, file: SourceFile) -> Arc<LineIndex> {
    Arc::new(LineIndex::lsp(&text_of(db, file)))
}

/// A project file read on its own.
#[salsa::tracked(returns(clone))]
pub(crate) fn project_toml(
    db: &dyn salsa::Database,
    file: SourceFile,
) -> Arc<Result<Config, ConfigError>> {
    let links = file.links(db);
    let profiles = DbProfiles {
        db,
        link: links.profile.as_ref(),
    };
    Arc::new(Config::from_project_toml_with(
        &text_of(db, file),
        Some(file.path(db)),
        &profiles,
    ))
}

/// A problem with the configuration of a program.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ConfigProblem {
    /// The diagnostic's code (`E0701`, or `E0405`–`E0408` for a project
    /// file that cannot be read).
    pub(crate) code: Code,
    /// What is wrong.
    pub(crate) message: String,
    /// The project file and range, when the problem is in it.
    pub(crate) at: Option<(SourceFile, (u32, u32))>,
}

/// The configuration in force for a file: its project file with the
/// settings applied.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct ProjectConfig {
    /// The configuration.
    pub(crate) config: Config,
    /// The project file, if any.
    pub(crate) project: Option<SourceFile>,
    /// Problems with the project file or the settings.
    pub(crate) problems: Vec<ConfigProblem>,
}

/// The configuration of `file`: the nearest existing `mimic.toml`, then the
/// settings.
#[salsa::tracked(returns(clone))]
pub(crate) fn project_config(db: &dyn salsa::Database, file: SourceFile) -> Arc<ProjectConfig> {
    let mut result = ProjectConfig::default();
    let links = file.links(db);
    if let Some(problem) = &links.setting_problem {
        result.problems.push(ConfigProblem {
            code: Code::ConfigError,
            message: problem.clone(),
            at: None,
        });
    }
    if let Some(&toml) = links.configs.iter().find(|c| is_present(db, **c)) {
        result.project = Some(toml);
        if toml.text(db).is_none() {
            if let Some(Unread::Failed(error)) = toml.unread(db) {
                result.problems.push(ConfigProblem {
                    code: code_of(&error),
                    message: format!(
                        "{}: cannot read the project file: {error}",
                        toml.path(db).display()
                    ),
                    at: None,
                });
            }
            return Arc::new(result);
        }
        match &*project_toml(db, toml) {
            Ok(config) => result.config = config.clone(),
            Err(error) => result.problems.push(ConfigProblem {
                code: error.code,
                message: format!(
                    "the project file `{}` is invalid: {}",
                    toml.path(db).display(),
                    error.message
                ),
                at: Some((
                    toml,
                    error.range.map_or((0, 0), |(a, b)| (a as u32, b as u32)),
                )),
            }),
        }
    }
    let settings = Workspace::get(db).settings(db);
    let profiles = DbProfiles {
        db,
        link: links.profile.as_ref(),
    };
    for error in settings.overrides.apply_with(&mut result.config, &profiles) {
        result.problems.push(ConfigProblem {
            code: Code::ConfigError,
            message: format!("the `{}` setting: {}", error.setting.key(), error.message),
            at: None,
        });
    }
    Arc::new(result)
}

/// Reads expression files through the database.
pub(crate) struct DbLoader<'a> {
    /// The database.
    pub(crate) db: &'a dyn salsa::Database,
    /// The files the program reads.
    pub(crate) links: &'a Links,
}

impl ExpressionLoader for DbLoader<'_> {
    fn load(&self, path: &str) -> Result<Arc<str>, LoadError> {
        if let Some(error) = self.links.refused.get(path) {
            return Err(error.clone().into());
        }
        let Some(&file) = self.links.xprs.get(path) else {
            return Err(format!("`{path}` is not known to the editor").into());
        };
        read_result(self.db, file)
    }
}

/// An expression file read on its own, with the profile of its folder.
#[salsa::tracked(returns(clone))]
pub(crate) fn expression_file(db: &dyn salsa::Database, file: SourceFile) -> Arc<ExpressionFile> {
    let config = project_config(db, file);
    Arc::new(parse_expression_file(&text_of(db, file), &|name| {
        config.config.is_parameter(name)
    }))
}
