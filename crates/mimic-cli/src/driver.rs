//! Loading a program the way every subcommand does: read the file, find the
//! project configuration, apply the command-line overrides, parse, analyse,
//! and report diagnostics.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use mimic_analysis::config::{Config, ConfigError, DiscoverError};
use mimic_analysis::files::FsProfiles;
use mimic_analysis::{
    Analysis, Decimal, OverrideError, Overrides, ProjectLoader, ReadPolicy, analyze,
};
use mimic_syntax::TextRange;
use mimic_tracks::Options;

use crate::Exit;
use crate::render::{self, Diagnostic, Severity};
use crate::source::read_source_limited;

/// Options shared by the subcommands that compile.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CompileArgs {
    /// Frames per second (any positive decimal; default 60 or `rate` in mimic.toml).
    #[arg(long, value_name = "R", value_parser = parse_decimal, allow_negative_numbers = true)]
    pub rate: Option<Decimal>,
    /// Thinning tolerance (default 1e-6 or `tolerance` in mimic.toml).
    #[arg(long, value_name = "E", allow_negative_numbers = true)]
    pub tolerance: Option<f64>,
    /// Profile: arkit, mpeg4, facs, paper, or the path of a profile file
    /// (a value with a `/` or ending in `.toml`; read like any project file).
    #[arg(long, value_name = "NAME|FILE")]
    pub profile: Option<String>,
    /// A constant for `value=NAME` (repeatable), overriding mimic.toml.
    #[arg(long = "define", value_name = "NAME=NUMBER")]
    pub defines: Vec<String>,
    /// The most distinct sample instants, summed over tracks [default: 10000000].
    #[arg(long, value_name = "N")]
    pub max_samples: Option<u64>,
    /// The project root: files a program names are read only inside it
    /// [default: the folder of mimic.toml, else the program's folder].
    #[arg(long, value_name = "DIR")]
    pub root: Option<PathBuf>,
    /// Also allow reading files under DIR (repeatable).
    #[arg(long = "allow-read", value_name = "DIR")]
    pub allow_read: Vec<PathBuf>,
    /// The largest file read, in bytes [default: 16777216 (16 MiB)].
    #[arg(long, value_name = "N")]
    pub max_file_bytes: Option<u64>,
    /// Threads that compile the tracks (0, the default: one per core). The
    /// output is the same for every number.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub jobs: usize,
}

/// A NUMBER of the language, for clap.
fn parse_decimal(text: &str) -> Result<Decimal, String> {
    Decimal::parse(text.trim()).ok_or_else(|| format!("`{text}` is not a number"))
}

impl CompileArgs {
    /// The flags as overrides of the project file.
    pub fn overrides(&self) -> Result<Overrides, OverrideError> {
        let mut overrides = Overrides {
            profile: self.profile.clone(),
            rate: self.rate.clone(),
            tolerance: self.tolerance,
            max_samples: self.max_samples,
            root: self.root.clone(),
            allow_read: self.allow_read.clone(),
            max_file_bytes: self.max_file_bytes,
            ..Overrides::default()
        };
        for define in &self.defines {
            overrides.add_define(define)?;
        }
        Ok(overrides)
    }
}

/// A program read, configured and analysed.
pub struct Loaded {
    /// The program's path as given.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// The configuration in force.
    pub config: Config,
    /// The analysis.
    pub analysis: Analysis,
    /// Sampling options.
    pub options: Options,
    /// What the program may read.
    pub policy: ReadPolicy,
}

/// A usage error: a one-line message and exit status 2.
fn usage(message: String) -> Exit {
    render::emit_plain_error(&message);
    Exit::Failure
}

/// A flag that cannot be used: a usage error.
fn flag_error(error: OverrideError) -> Exit {
    usage(format!("{}: {}", error.setting.flag(), error.message))
}

/// The folder of the program at `path` (`.` for a bare name).
pub(crate) fn program_folder(path: &Path) -> PathBuf {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Runs `f` on the program at `path` once loaded; a program that cannot be
/// loaded ends with the exit [`load`] gives.
pub fn with_loaded(path: &Path, args: &CompileArgs, f: impl FnOnce(&Loaded) -> Exit) -> Exit {
    match load(path, args) {
        Ok(loaded) => f(&loaded),
        Err(exit) => exit,
    }
}

/// Runs `f` on the program at `path`, its resolved form and its tracks
/// once it compiles; otherwise its diagnostics are reported and the exit
/// is [`Exit::Errors`] (or the exit of a failed load).
pub fn with_tracks(
    path: &Path,
    args: &CompileArgs,
    f: impl FnOnce(&Loaded, &mimic_analysis::ResolvedProgram, mimic_tracks::Tracks) -> Exit,
) -> Exit {
    with_loaded(path, args, |loaded| match loaded.compile_reporting() {
        Some((program, tracks)) => f(loaded, program, tracks),
        None => Exit::Errors,
    })
}

/// Reads, configures and analyses `path`; on an I/O, usage or
/// configuration error prints it and returns the exit status.
///
/// The program file is read as a regular file within the size limit; its
/// project file, the profile and the expression files it names are read
/// under the project root's rules (spec §4).
pub fn load(path: &Path, args: &CompileArgs) -> Result<Loaded, Exit> {
    let overrides = args.overrides().map_err(flag_error)?;
    let max_bytes = overrides
        .max_file_bytes
        .unwrap_or(mimic_files::DEFAULT_MAX_FILE_BYTES);
    let text = read_source_limited(path, max_bytes).map_err(|message| {
        render::emit_plain_error(&message);
        Exit::Failure
    })?;
    let dir = program_folder(path);
    let project = match Config::discover(&dir, &overrides, None) {
        Ok(project) => project,
        Err(DiscoverError::Setting(error)) => return Err(flag_error(error)),
        Err(DiscoverError::Project(error)) => {
            report_config_error(&error, max_bytes);
            return Err(Exit::Errors);
        }
    };
    let mut config = project.config;
    let policy = project.policy;
    // A `--profile` path is relative to the current folder, like any path
    // on the command line.
    let profiles = FsProfiles {
        dir: Path::new(""),
        policy: &policy,
    };
    if let Some(error) = overrides
        .apply_with(&mut config, &profiles)
        .into_iter()
        .next()
    {
        return Err(flag_error(error));
    }
    let options = Options {
        jobs: args.jobs,
        ..Options::from_config(&config)
    };
    let parse = mimic_syntax::parse(&text);
    let loader = ProjectLoader {
        dir,
        policy: policy.clone(),
    };
    let analysis = analyze(&text, &parse, &config, &loader);
    Ok(Loaded {
        path: path.to_path_buf(),
        text,
        config,
        analysis,
        options,
        policy,
    })
}

/// Prints a problem in `mimic.toml` (or a profile it names), with a snippet
/// when it has a range.
pub(crate) fn report_config_error(error: &ConfigError, max_bytes: u64) {
    let (Some(path), Some((start, end))) = (&error.path, error.range) else {
        render::emit_coded_error(error.code, &error.to_string());
        return;
    };
    // The file was just read under the rules; read it again the same way.
    let text = mimic_files::read_regular_text(path, max_bytes).unwrap_or_default();
    let diagnostic = Diagnostic {
        code: error.code,
        severity: Severity::Error,
        message: format!("invalid project configuration: {}", error.message),
        range: TextRange::new((start as u32).into(), (end as u32).into()),
        related: Vec::new(),
        help: None,
    };
    let _ = render::emit(&path.display().to_string(), &text, &[diagnostic]);
}

/// The renderable form of an analysis diagnostic (related ranges in other
/// files are reported with those files).
pub fn convert(d: &mimic_analysis::Diagnostic) -> Diagnostic {
    let range = |(a, b): (u32, u32)| TextRange::new(a.into(), b.max(a).into());
    Diagnostic {
        code: d.code,
        severity: match d.severity {
            mimic_analysis::Severity::Error => Severity::Error,
            mimic_analysis::Severity::Warning => Severity::Warning,
        },
        message: d.message.clone(),
        range: range(d.range),
        related: d
            .related
            .iter()
            .filter(|r| r.file.is_none())
            .map(|r| (range(r.range), r.message.clone()))
            .collect(),
        help: d.help.clone(),
    }
}

impl Loaded {
    /// The first and last source lines of a timeline entry (spec 8).
    pub fn entry_lines(&self) -> impl Fn(&mimic_analysis::TimelineEntry) -> (u32, u32) + '_ {
        let index = mimic_analysis::LineIndex::new(&self.text);
        move |entry| self.analysis.source_map.entry_lines(entry, &index)
    }

    /// Prints `extra` and the analysis diagnostics (and those of the
    /// expression files) to standard error; whether any is an error.
    pub fn report(&self, extra: &[mimic_analysis::Diagnostic]) -> bool {
        let all: Vec<&mimic_analysis::Diagnostic> =
            self.analysis.diagnostics.iter().chain(extra).collect();
        let rendered: Vec<Diagnostic> = all.iter().map(|d| convert(d)).collect();
        let name = self.path.display().to_string();
        if !rendered.is_empty() && render::emit(&name, &self.text, &rendered).is_err() {
            render::emit_plain_error(&format!("cannot print the diagnostics of `{name}`"));
        }
        let dir = self.path.parent().unwrap_or(Path::new("."));
        for (file, xpr) in &self.analysis.expression_files {
            if xpr.diagnostics.is_empty() {
                continue;
            }
            let path = dir.join(file);
            let text = mimic_files::read_text(&path, &self.policy).unwrap_or_default();
            let rendered: Vec<Diagnostic> = xpr.diagnostics.iter().map(convert).collect();
            let _ = render::emit(&path.display().to_string(), &text, &rendered);
        }
        all.iter().any(|d| d.is_error())
    }

    /// Compiles the tracks when the analysis has no error, then reports
    /// every diagnostic; the program and its tracks when nothing is an
    /// error.
    pub fn compile_reporting(
        &self,
    ) -> Option<(&mimic_analysis::ResolvedProgram, mimic_tracks::Tracks)> {
        let (tracks, diagnostics) = match (&self.analysis.program, self.analysis.has_errors()) {
            (Some(program), false) => {
                let (tracks, found) =
                    mimic_tracks::report::compile_with_diagnostics(program, &self.options);
                let map = &self.analysis.source_map;
                (tracks, found.iter().map(|d| map.place_at(d)).collect())
            }
            _ => (None, Vec::new()),
        };
        let has_errors = self.report(&diagnostics);
        match (&self.analysis.program, tracks) {
            (Some(program), Some(tracks)) if !has_errors => Some((program, tracks)),
            _ => None,
        }
    }
}

/// Streams the output that `write` produces to `path` (atomically) or to
/// standard output; on an error prints it and returns the exit status.
pub fn emit_output(
    path: Option<&Path>,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Exit {
    match path {
        Some(path) => match mimic_files::write_atomically(path, write) {
            Ok(()) => Exit::Success,
            Err(error) => {
                render::emit_plain_error(&error.to_string());
                Exit::Failure
            }
        },
        None => {
            let mut stdout = io::stdout().lock();
            // Whatever was printed before goes first.
            let written = stdout.flush().and_then(|()| match unbuffered(&stdout) {
                Some(mut file) => write(&mut file).and_then(|()| file.flush()),
                None => write(&mut stdout).and_then(|()| stdout.flush()),
            });
            match written {
                Ok(()) => Exit::Success,
                Err(_) => Exit::Failure,
            }
        }
    }
}

/// Standard output without its line buffer, which would search every
/// chunk of a large output for its last newline; `None` where the
/// descriptor cannot be shared.
#[cfg(unix)]
fn unbuffered(stdout: &io::StdoutLock<'_>) -> Option<std::fs::File> {
    use std::os::fd::AsFd;
    stdout
        .as_fd()
        .try_clone_to_owned()
        .ok()
        .map(std::fs::File::from)
}

#[cfg(not(unix))]
fn unbuffered(_: &io::StdoutLock<'_>) -> Option<std::fs::File> {
    None
}
