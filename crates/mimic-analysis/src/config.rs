//! Profiles and project configuration (spec 9).
//!
//! A profile lists the valid animation parameters with optional `min`,
//! `max` and `rest`. Four are built in; `mimic.toml`, found by walking up
//! from the program's folder, may choose one, add or override parameters and
//! set `rate`, `tolerance`, constants and the formatter's options
//! (`[format]`). Command-line flags override it.
//! The walk up and every read follow spec §4 "What may be read": see
//! [`Config::discover`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mimic_syntax::number::Decimal;
use serde::Deserialize;

use crate::diagnostic::Code;
use crate::files::{FsProfiles, LoadError, NoProfileFiles, ProfileLoader, ReadPolicy};
use crate::format_table::FormatTable;
use crate::overrides::{OverrideError, Overrides};
use crate::resolved::{Name, ParameterInfo};

/// The name of the project file.
pub const PROJECT_FILE: &str = "mimic.toml";

/// The built-in profiles: name and TOML text.
const BUILTIN_PROFILES: [(&str, &str); 4] = [
    ("arkit", include_str!("../profiles/arkit.toml")),
    ("mpeg4", include_str!("../profiles/mpeg4.toml")),
    ("facs", include_str!("../profiles/facs.toml")),
    ("paper", include_str!("../profiles/paper.toml")),
];

/// The names of the built-in profiles.
pub fn builtin_profile_names() -> impl Iterator<Item = &'static str> {
    BUILTIN_PROFILES.iter().map(|(name, _)| *name)
}

/// A set of animation parameters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile {
    /// The profile's name.
    pub name: String,
    /// Its parameters.
    pub parameters: BTreeMap<Name, ParameterInfo>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ParameterEntry {
    min: Option<f64>,
    max: Option<f64>,
    rest: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProfileFile {
    name: Option<String>,
    #[serde(default)]
    parameters: BTreeMap<String, ParameterEntry>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ProjectFile {
    profile: Option<String>,
    rate: Option<f64>,
    tolerance: Option<f64>,
    #[serde(default)]
    parameters: BTreeMap<String, ParameterEntry>,
    #[serde(default)]
    constants: BTreeMap<String, f64>,
    #[serde(default)]
    export: ExportSection,
    #[serde(default)]
    format: FormatTable,
}

/// `[export]`: the tables that map parameters to the names an exporter
/// writes (`docs/pipelines.md`).
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ExportSection {
    arkit: Option<BTreeMap<String, ExportEntry>>,
}

/// One entry of an export table as written: a name, `{ to, scale }`, or a
/// list of them.
#[derive(Deserialize)]
#[serde(untagged)]
enum ExportEntry {
    Name(String),
    Scaled {
        to: String,
        #[serde(default = "unit_scale")]
        scale: f64,
    },
    Many(Vec<ExportEntry>),
}

fn unit_scale() -> f64 {
    1.0
}

impl ExportEntry {
    fn flatten_into(self, out: &mut Vec<ExportTarget>) {
        match self {
            ExportEntry::Name(name) => out.push(ExportTarget { name, scale: 1.0 }),
            ExportEntry::Scaled { to, scale } => out.push(ExportTarget { name: to, scale }),
            ExportEntry::Many(entries) => {
                for entry in entries {
                    entry.flatten_into(out);
                }
            }
        }
    }
}

/// Where one parameter goes in an exported format: the target's name
/// (a Live Link Face column, a morph target) and the factor its value is
/// multiplied by.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportTarget {
    /// The target's name as written in the table.
    pub name: String,
    /// The factor applied to the parameter's value.
    pub scale: f64,
}

/// An export table: per parameter, the targets it drives.
pub type ExportTable = BTreeMap<Name, Vec<ExportTarget>>;

impl ParameterEntry {
    fn merge_into(self, info: &mut ParameterInfo) {
        if let Some(rest) = self.rest {
            info.rest = rest;
        }
        if self.min.is_some() {
            info.min = self.min;
        }
        if self.max.is_some() {
            info.max = self.max;
        }
    }
}

/// A built-in profile by name.
pub fn builtin_profile(name: &str) -> Option<Profile> {
    let (_, text) = BUILTIN_PROFILES.iter().find(|(n, _)| *n == name)?;
    Profile::from_toml(text, name).ok()
}

impl Profile {
    /// Reads a profile file (the format of the built-in ones: an optional
    /// `name` and `[parameters.NAME]` tables of `min`, `max`, `rest`);
    /// `default_name` names it when it has no `name`. The error is the
    /// message and its byte range.
    pub fn from_toml(
        text: &str,
        default_name: &str,
    ) -> Result<Profile, (String, Option<std::ops::Range<usize>>)> {
        let file: ProfileFile =
            toml::from_str(text).map_err(|e| (e.message().to_string(), e.span()))?;
        let mut profile = Profile {
            name: file.name.unwrap_or_else(|| default_name.to_string()),
            parameters: BTreeMap::new(),
        };
        for (param, entry) in file.parameters {
            let mut info = ParameterInfo::default();
            entry.merge_into(&mut info);
            profile.parameters.insert(param.into(), info);
        }
        Ok(profile)
    }
}

/// A problem in a configuration file or setting.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError {
    /// The diagnostic's code: `E0701`, or `E0400`/`E0405`–`E0408` when a
    /// file could not be read.
    pub code: Code,
    /// The file, when the problem is in one.
    pub path: Option<PathBuf>,
    /// Byte range in that file.
    pub range: Option<(usize, usize)>,
    /// What is wrong and what to do.
    pub message: String,
}

impl ConfigError {
    /// The error as a diagnostic (code [`ConfigError::code`]) at its range in
    /// the project file, or at the start of the program when it has none.
    pub fn to_diagnostic(&self) -> crate::diagnostic::Diagnostic {
        let range = self.range.map_or((0, 0), |(a, b)| (a as u32, b as u32));
        let message = match &self.path {
            Some(path) => format!("{}: {}", path.display(), self.message),
            None => self.message.clone(),
        };
        crate::diagnostic::Diagnostic::error(self.code, range, message)
    }

    /// A file of the configuration (the project file, a profile) that could
    /// not be read.
    pub(crate) fn unreadable(path: &Path, what: &str, error: LoadError) -> ConfigError {
        ConfigError {
            code: error.code,
            path: Some(path.to_path_buf()),
            range: None,
            message: format!("cannot read the {what}: {}", error.reason),
        }
    }
}

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.path {
            Some(path) => write!(f, "{}: {}", path.display(), self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// The configuration a program is compiled with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Config {
    /// The chosen profile; without one every name that is not a definition
    /// is a parameter.
    pub profile: Option<String>,
    /// Known parameters: the profile's with `[parameters]` merged in. With a
    /// profile this is the complete list of valid names.
    pub parameters: BTreeMap<Name, ParameterInfo>,
    /// Frame rate, as written.
    pub rate: Option<Decimal>,
    /// Thinning tolerance.
    pub tolerance: Option<f64>,
    /// The most distinct sample instants, summed over tracks (only an
    /// override sets it; `mimic.toml` cannot).
    pub max_samples: Option<u64>,
    /// Symbolic constants for `value=NAME`, as written.
    pub constants: BTreeMap<Name, Decimal>,
    /// The project file this came from, if any.
    pub source: Option<PathBuf>,
    /// `[export.arkit]`: parameters mapped to ARKit names, when given.
    pub export_arkit: Option<ExportTable>,
    /// `[format]`: the formatter's options for the project.
    pub format: mimic_fmt::FormatSettings,
}

/// A decimal as binary64 writes it shortest, which is the decimal written in
/// the file for any number of up to 15 significant digits.
fn decimal_of(value: f64) -> Option<Decimal> {
    Decimal::parse(&format!("{value:?}"))
}

impl Config {
    /// Whether a profile restricts the valid names.
    pub fn has_profile(&self) -> bool {
        self.profile.is_some()
    }

    /// Whether `name` is an animation parameter under this configuration.
    pub fn is_parameter(&self, name: &str) -> bool {
        !self.has_profile() || self.parameters.contains_key(name)
    }

    /// The profile entry of `name` (defaults when none).
    pub fn parameter_info(&self, name: &str) -> ParameterInfo {
        self.parameters.get(name).copied().unwrap_or_default()
    }

    /// Switches to the built-in profile `name`, keeping `[parameters]`
    /// overrides already merged.
    pub fn select_profile(&mut self, name: &str) -> Result<(), ConfigError> {
        self.select_profile_with(name, &NoProfileFiles)
    }

    /// Switches to the profile `name`: a built-in one, or a profile file
    /// when `name` is a path ([`is_profile_path`](crate::files::is_profile_path)),
    /// read through `profiles`.
    pub fn select_profile_with(
        &mut self,
        name: &str,
        profiles: &dyn ProfileLoader,
    ) -> Result<(), ConfigError> {
        let profile = if crate::files::is_profile_path(name) {
            let text = profiles
                .load_profile(name)
                .map_err(|e| ConfigError::unreadable(&profiles.path_of(name), "profile", e))?;
            let stem = Path::new(name)
                .file_stem()
                .map_or_else(|| name.to_string(), |s| s.to_string_lossy().into_owned());
            Profile::from_toml(&text, &stem).map_err(|(message, range)| ConfigError {
                code: Code::ConfigError,
                path: Some(profiles.path_of(name)),
                range: range.map(|r| (r.start, r.end)),
                message: format!("invalid profile: {message}"),
            })?
        } else {
            builtin_profile(name).ok_or_else(|| ConfigError {
                code: Code::ConfigError,
                path: None,
                range: None,
                message: format!(
                    "unknown profile `{name}`; the built-in profiles are {}",
                    builtin_profile_names().collect::<Vec<_>>().join(", ")
                ),
            })?
        };
        let overrides = std::mem::take(&mut self.parameters);
        self.parameters = profile.parameters;
        for (param, info) in overrides {
            self.parameters.insert(param, info);
        }
        self.profile = Some(profile.name);
        Ok(())
    }

    /// The `[export.arkit]` table of the project file: for each parameter
    /// the ARKit blendshape or rotation names it drives.
    pub fn arkit_export_table(&self) -> Option<&ExportTable> {
        self.export_arkit.as_ref()
    }

    /// Reads a project file's text (a `profile` path is an error: see
    /// [`Config::from_project_toml_with`]).
    pub fn from_project_toml(text: &str, path: Option<&Path>) -> Result<Config, ConfigError> {
        Config::from_project_toml_with(text, path, &NoProfileFiles)
    }

    /// The profile file a project file's text names (its `profile` when it
    /// is a path, see [`crate::files::is_profile_path`]), as written; `None`
    /// for a built-in profile, no profile, or text that is not TOML.
    pub fn profile_path_in(text: &str) -> Option<String> {
        let table: toml::Table = toml::from_str(text).ok()?;
        let profile = table.get("profile")?.as_str()?;
        crate::files::is_profile_path(profile).then(|| profile.to_string())
    }

    /// Reads a project file's text; a `profile` given by path is read
    /// through `profiles` (relative to the project file's folder).
    pub fn from_project_toml_with(
        text: &str,
        path: Option<&Path>,
        profiles: &dyn ProfileLoader,
    ) -> Result<Config, ConfigError> {
        let error = |message: String, range: Option<std::ops::Range<usize>>| ConfigError {
            code: Code::ConfigError,
            path: path.map(Path::to_path_buf),
            range: range.map(|r| (r.start, r.end)),
            message,
        };
        let file: ProjectFile = toml::from_str(text).map_err(|e| {
            let message = if e.message().contains("untagged enum ExportEntry") {
                "an `[export.arkit]` entry is a name (\"JawOpen\"), \
                 `{ to = \"JawOpen\", scale = 0.5 }`, or a list of them"
                    .to_string()
            } else {
                e.message().to_string()
            };
            error(message, e.span())
        })?;
        let mut config = Config {
            source: path.map(Path::to_path_buf),
            format: file
                .format
                .settings()
                .map_err(|(message, range)| error(message, Some(range)))?,
            ..Config::default()
        };
        if let Some(name) = &file.profile {
            config
                .select_profile_with(name, profiles)
                .map_err(|e| match e.path {
                    None => error(e.message, None),
                    Some(_) => e,
                })?;
        }
        for (param, entry) in file.parameters {
            let info = config.parameters.entry(param.into()).or_default();
            entry.merge_into(info);
        }
        if let Some(rate) = file.rate {
            if rate.is_nan() || rate <= 0.0 || rate.is_infinite() {
                return Err(error(
                    format!("`rate` must be a positive number, not {rate}"),
                    None,
                ));
            }
            config.rate = decimal_of(rate);
        }
        if let Some(tolerance) = file.tolerance {
            if tolerance.is_nan() || tolerance < 0.0 {
                return Err(error(
                    format!("`tolerance` must be zero or positive, not {tolerance}"),
                    None,
                ));
            }
            config.tolerance = Some(tolerance);
        }
        for (name, value) in file.constants {
            let decimal = decimal_of(value)
                .ok_or_else(|| error(format!("constant `{name}` is not a finite number"), None))?;
            config.constants.insert(name.into(), decimal);
        }
        if let Some(table) = file.export.arkit {
            let mut export = ExportTable::new();
            for (param, entry) in table {
                let mut targets = Vec::new();
                entry.flatten_into(&mut targets);
                if let Some(bad) = targets.iter().find(|t| !t.scale.is_finite()) {
                    return Err(error(
                        format!(
                            "[export.arkit] `{param}`: the scale of `{}` must be a finite number",
                            bad.name
                        ),
                        None,
                    ));
                }
                export.insert(param.into(), targets);
            }
            config.export_arkit = Some(export);
        }
        Ok(config)
    }

    /// Finds and reads the project file of a program in the folder `dir`
    /// (spec §4, §9) and decides what the program may read:
    ///
    /// - the walk up starts at `dir`, stops at the first `mimic.toml`, and
    ///   never goes above the `root` override or, when none is given,
    ///   `ceiling` (the workspace folder holding the document in the
    ///   editor; none in the CLI);
    /// - the project root is the `root` override, else the project file's
    ///   folder, else `dir`; the `allow_read` grants and `max_file_bytes`
    ///   come from the overrides (never from the project file);
    /// - the project file and a profile it names by path are read under
    ///   that policy.
    pub fn discover(
        dir: &Path,
        overrides: &Overrides,
        ceiling: Option<&Path>,
    ) -> Result<Project, DiscoverError> {
        let ceiling = overrides.root.as_deref().or(ceiling);
        let file = find_project_file(dir, ceiling);
        let root = mimic_files::project_root(overrides.root.as_deref(), file.as_deref(), dir);
        let policy = overrides
            .read_policy(&root)
            .map_err(DiscoverError::Setting)?;
        let config = match &file {
            Some(path) => {
                Config::read_project_file(path, &policy).map_err(DiscoverError::Project)?
            }
            None => Config::default(),
        };
        Ok(Project {
            config,
            policy,
            file,
        })
    }

    /// Reads the project file `path` under `policy`, with a profile given by
    /// path read relative to its folder.
    pub fn read_project_file(path: &Path, policy: &ReadPolicy) -> Result<Config, ConfigError> {
        let text = mimic_files::read_text(path, policy)
            .map_err(|e| ConfigError::unreadable(path, "project file", e.into()))?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let profiles = FsProfiles {
            dir: folder,
            policy,
        };
        Config::from_project_toml_with(&text, Some(path), &profiles)
    }
}

/// A program's project: its configuration and what it may read.
#[derive(Clone, Debug, PartialEq)]
pub struct Project {
    /// The project file's configuration (the default when there is none).
    pub config: Config,
    /// What the program may read.
    pub policy: ReadPolicy,
    /// The project file, if any.
    pub file: Option<PathBuf>,
}

/// Why a program's project could not be set up.
#[derive(Clone, Debug, PartialEq)]
pub enum DiscoverError {
    /// A `root` or `allow_read` override that cannot be used.
    Setting(OverrideError),
    /// The project file cannot be read or is invalid.
    Project(ConfigError),
}

impl std::fmt::Display for DiscoverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DiscoverError::Setting(error) => {
                write!(f, "{}: {}", error.setting.flag(), error.message)
            }
            DiscoverError::Project(error) => error.fmt(f),
        }
    }
}

/// The nearest `mimic.toml` in `dir` or a folder above it, never above
/// `ceiling` (spec §4).
pub fn find_project_file(dir: &Path, ceiling: Option<&Path>) -> Option<PathBuf> {
    mimic_files::find_project_file(dir, PROJECT_FILE, ceiling)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_profiles_load() {
        let arkit = builtin_profile("arkit").unwrap();
        assert_eq!(arkit.parameters.len(), 61);
        assert_eq!(arkit.parameters["headYaw"].min, Some(-1.0));
        assert_eq!(arkit.parameters["jawOpen"].max, Some(1.0));
        for name in builtin_profile_names() {
            assert!(
                !builtin_profile(name).unwrap().parameters.is_empty(),
                "{name}"
            );
        }
        assert!(
            builtin_profile("paper")
                .unwrap()
                .parameters
                .contains_key("jaw")
        );
    }

    #[test]
    fn project_file_overrides_profile() {
        let config = Config::from_project_toml(
            "profile = \"paper\"\nrate = 30\n[parameters.jaw]\nmax = 0.5\n\
             [parameters.brow]\nrest = 0.1\n[constants]\nblink = 0.15\n",
            None,
        )
        .unwrap();
        assert_eq!(config.profile.as_deref(), Some("paper"));
        assert_eq!(config.parameters["jaw"].max, Some(0.5));
        assert_eq!(config.parameters["brow"].rest, 0.1);
        assert!(config.is_parameter("eyelid_left"));
        assert!(!config.is_parameter("smile"));
        assert_eq!(config.constants["blink"].to_nanos(), Some(150_000_000));
        assert_eq!(config.rate.unwrap().to_ratio(), Some((30, 1)));
    }

    #[test]
    fn export_tables_are_read() {
        let config = Config::from_project_toml(
            "[export.arkit]\njaw = \"JawOpen\"\nlook = [\"LeftEyeYaw\", { to = \"RightEyeYaw\", scale = -0.5 }]\n",
            None,
        )
        .unwrap();
        let table = config.arkit_export_table().unwrap();
        assert_eq!(
            table["jaw"],
            vec![ExportTarget {
                name: "JawOpen".into(),
                scale: 1.0
            }]
        );
        assert_eq!(table["look"][1].scale, -0.5);
        let err = Config::from_project_toml("[export.arkit]\njaw = 3\n", None).unwrap_err();
        assert!(
            err.message.contains("`[export.arkit]` entry"),
            "{}",
            err.message
        );
        assert!(err.range.is_some());
        let err = Config::from_project_toml("[export.fbx]\njaw = \"x\"\n", None).unwrap_err();
        assert!(err.message.contains("fbx"), "{}", err.message);
    }

    #[test]
    fn bad_project_files_are_errors() {
        let err = Config::from_project_toml("profile = \"nope\"", None).unwrap_err();
        assert!(
            err.message.contains("unknown profile `nope`"),
            "{}",
            err.message
        );
        let err = Config::from_project_toml("rate = -1", None).unwrap_err();
        assert!(err.message.contains("rate"));
        let err = Config::from_project_toml("frobnicate = 1", None).unwrap_err();
        assert!(err.range.is_some());
    }
}
