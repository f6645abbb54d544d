//! `mimic import livelink TAKE.csv -o take.mimic`: a captured take as an
//! editable program (`docs/pipelines.md`).

use std::path::{Path, PathBuf};

use mimic_analysis::Decimal;
use mimic_analysis::config::Config;
use mimic_export::import::{ImportOptions, import_livelink};
use mimic_tracks::report::rate_of;

use crate::Exit;
use crate::driver::emit_output;
use crate::pipelines::warn;
use crate::render;

/// The take formats `mimic import` reads.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum TakeFormat {
    /// A CSV take recorded by the Live Link Face app.
    Livelink,
}

/// Turn a captured take into a MIMIC program.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The take's format.
    #[arg(value_enum, value_name = "FORMAT")]
    pub format: TakeFormat,
    /// The take.
    #[arg(value_name = "TAKE")]
    pub file: PathBuf,
    /// Write the program here instead of standard output.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Frames per second of the take (default: read from its timecodes).
    #[arg(long, value_name = "R")]
    pub rate: Option<String>,
    /// How far the program may stray from the take's values.
    #[arg(long, value_name = "E", default_value = "1e-3")]
    pub tolerance: String,
    /// The profile whose parameters the columns become (default: mimic.toml's, else arkit).
    #[arg(long, value_name = "NAME")]
    pub profile: Option<String>,
    /// The largest take read, in bytes [default: 268435456 (256 MiB)].
    #[arg(long, value_name = "N")]
    pub max_file_bytes: Option<u64>,
}

/// The largest take read by default: 256 MiB, two hours at 60 fps with every
/// ARKit column (a take is data, larger than the 16 MiB programs may be).
pub const MAX_TAKE_BYTES: u64 = 256 << 20;

/// The project's canonical layout for a program's text.
fn format_program(text: &str) -> Option<String> {
    mimic_fmt::format_text(text)
}

fn usage(message: String) -> Exit {
    render::emit_plain_error(&message);
    Exit::Failure
}

/// Reads the take and writes the program; any problem in the take exits 1
/// with its line and writes nothing.
pub fn run(args: &Args) -> Exit {
    let TakeFormat::Livelink = args.format;
    let rate = match &args.rate {
        Some(text) => match Decimal::parse(text).as_ref().and_then(rate_of) {
            Some(rate) => Some(rate),
            None => {
                return usage(format!(
                    "--rate `{text}`: the frame rate must be a positive number"
                ));
            }
        },
        None => None,
    };
    let Some(tolerance) = args
        .tolerance
        .parse::<f64>()
        .ok()
        .filter(|t| t.is_finite() && *t >= 0.0)
    else {
        return usage(format!(
            "--tolerance `{}`: must be a number 0 or more",
            args.tolerance
        ));
    };
    // The program's project: the mimic.toml above where it is written.
    let home = args
        .output
        .as_deref()
        .and_then(Path::parent)
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut config = match Config::discover(home, &mimic_analysis::Overrides::default(), None) {
        Ok(project) => project.config,
        Err(error) => return usage(error.to_string()),
    };
    let profile = args
        .profile
        .clone()
        .or_else(|| config.profile.clone())
        .unwrap_or_else(|| "arkit".to_string());
    if let Err(error) = config.select_profile(&profile) {
        return usage(error.message);
    }
    // A take is named by the person, so it needs no grant; it is read as
    // program files are (spec §4): a regular file, opened without blocking,
    // of bounded size.
    let max_bytes = args.max_file_bytes.unwrap_or(MAX_TAKE_BYTES);
    let take = match mimic_files::read_regular_bytes(&args.file, max_bytes) {
        Ok(bytes) => bytes,
        Err(error) => return usage(crate::source::describe(&args.file, &error)),
    };
    let options = ImportOptions {
        rate,
        tolerance,
        source_name: args
            .file
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
    };
    let imported = match import_livelink(take.as_slice(), &config, &options) {
        Ok(imported) => imported,
        Err(error) => {
            let place = match error.line {
                Some(line) => format!("{}:{line}", args.file.display()),
                None => args.file.display().to_string(),
            };
            render::emit_plain_error(&format!("{place}: {}", error.message));
            return Exit::Errors;
        }
    };
    warn(&imported.warnings);
    let Some(text) = format_program(&imported.text) else {
        render::emit_plain_error(
            "the imported program could not be laid out; please report this take",
        );
        return Exit::Failure;
    };
    if imported.samples_needed > mimic_tracks::DEFAULT_MAX_SAMPLES {
        eprintln!(
            "note: compiling this program at {} fps needs {} samples, more than the default \
             limit of {}; compile it with --max-samples {}",
            imported.rate_text,
            imported.samples_needed,
            mimic_tracks::DEFAULT_MAX_SAMPLES,
            imported.samples_needed
        );
    }
    emit_output(args.output.as_deref(), |w| w.write_all(text.as_bytes()))
}
