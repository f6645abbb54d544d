//! `workspace/executeCommand`: `mimic.compile`, `mimic.timeline`, `mimic.plot`
//! (and `mimic.preview`, in [`crate::preview`]).
//!
//! | command | arguments | result |
//! | --- | --- | --- |
//! | `mimic.compile` | `[{"uri"?, "format": "json"\|"csv"\|"text"\|"livelink"\|"gltf", "output"?}]` | `{"text"}` or `{"written": path}` (a `.glb` only to a file) |
//! | `mimic.timeline` | `[{"uri"?, "format": "json"\|"text"}]` | `{"text"}` |
//! | `mimic.plot` | `[{"uri"?}]` | `{"svg"}` |
//!
//! The argument may also be the object itself or a bare URI string; without
//! an argument (or with `null`, or an object without `uri`) a command acts
//! on the program last opened, changed or asked about ([`crate::recent`]).
//! Work over 200 ms shows a progress ([`crate::progress`]). A program with
//! errors gives a `RequestFailed` error whose message lists the
//! diagnostics (`data.diagnostics` holds them as LSP diagnostics).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use mimic_ide::IdeDiagnostic;
use mimic_tracks::output::Format;
use serde_json::{Value, json};
use tower_lsp_server::Client;
use tower_lsp_server::jsonrpc::{self, ErrorCode};
use tower_lsp_server::ls_types::{ExecuteCommandParams, MessageType, Uri};

use crate::convert;
use crate::progress::Progress;
use crate::workspace::Roots;
use crate::world::{Ctx, QueryError, Shared};

/// The commands the server executes.
pub const COMMANDS: [&str; 4] = [
    "mimic.compile",
    "mimic.timeline",
    "mimic.plot",
    crate::preview::COMMAND,
];

/// A parsed command.
#[derive(Debug, PartialEq)]
pub enum Command {
    /// Compile to tracks; write to `output` if given.
    Compile {
        /// The program.
        uri: Uri,
        /// The tracks' format.
        format: Format,
        /// The file to write, if any.
        output: Option<PathBuf>,
    },
    /// Export as a Live Link Face take or a glTF; write to `output` if
    /// given (a binary `.glb` only so).
    Export {
        /// The program.
        uri: Uri,
        /// Live Link Face, glTF or binary glTF.
        format: mimic_ide::ExportFormat,
        /// The file to write, if any.
        output: Option<PathBuf>,
    },
    /// The timeline, as JSON or text.
    Timeline {
        /// The program.
        uri: Uri,
        /// JSON rather than text.
        json: bool,
    },
    /// The curves as SVG.
    Plot {
        /// The program.
        uri: Uri,
    },
}

/// An invalid-params error.
pub fn invalid(msg: impl Into<String>) -> jsonrpc::Error {
    jsonrpc::Error {
        code: ErrorCode::InvalidParams,
        message: msg.into().into(),
        data: None,
    }
}

fn field<'a>(obj: &'a Value, key: &str) -> Option<&'a str> {
    obj.get(key).and_then(Value::as_str)
}

impl Command {
    /// Parses `command` with its `arguments`. The argument names the
    /// document (see [`crate::recent::document_argument`]); without one,
    /// `recent` gives the program last used.
    pub fn parse(
        command: &str,
        arguments: &[Value],
        recent: impl FnOnce() -> Option<Uri>,
    ) -> Result<Command, jsonrpc::Error> {
        if !COMMANDS.contains(&command) || command == crate::preview::COMMAND {
            return Err(jsonrpc::Error {
                code: ErrorCode::MethodNotFound,
                message: format!(
                    "unknown command {command:?} (mimic.compile, mimic.timeline, mimic.plot)"
                )
                .into(),
                data: None,
            });
        }
        let (uri, fields) = crate::recent::document_argument(command, arguments)?;
        let arg = Value::Object(fields);
        let uri = match uri {
            Some(uri) => uri,
            None => recent().ok_or_else(|| crate::recent::no_program(command))?,
        };
        let format = field(&arg, "format");
        match command {
            "mimic.compile" if matches!(format, Some("livelink" | "gltf")) => {
                let output = field(&arg, "output")
                    .filter(|s| !s.is_empty())
                    .map(PathBuf::from);
                let glb = output
                    .as_deref()
                    .and_then(Path::extension)
                    .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
                let format = match format {
                    Some("livelink") => mimic_ide::ExportFormat::Livelink,
                    _ if glb => mimic_ide::ExportFormat::Glb,
                    _ => mimic_ide::ExportFormat::Gltf,
                };
                Ok(Command::Export {
                    uri,
                    format,
                    output,
                })
            }
            "mimic.compile" => {
                let format = match format.unwrap_or("json") {
                    "json" => Format::Json,
                    "csv" => Format::Csv,
                    "text" => Format::Text,
                    f => {
                        return Err(invalid(format!(
                            "mimic.compile: unknown format {f:?} (json, csv, text, livelink, gltf)"
                        )));
                    }
                };
                let output = field(&arg, "output")
                    .filter(|s| !s.is_empty())
                    .map(PathBuf::from);
                Ok(Command::Compile {
                    uri,
                    format,
                    output,
                })
            }
            "mimic.timeline" => match format.unwrap_or("json") {
                "json" => Ok(Command::Timeline { uri, json: true }),
                "text" => Ok(Command::Timeline { uri, json: false }),
                f => Err(invalid(format!(
                    "mimic.timeline: unknown format {f:?} (json, text)"
                ))),
            },
            _ => Ok(Command::Plot { uri }),
        }
    }

    /// The document the command works on.
    pub fn uri(&self) -> &Uri {
        match self {
            Command::Compile { uri, .. }
            | Command::Export { uri, .. }
            | Command::Timeline { uri, .. }
            | Command::Plot { uri } => uri,
        }
    }

    /// The command's name.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Compile { .. } | Command::Export { .. } => "mimic.compile",
            Command::Timeline { .. } => "mimic.timeline",
            Command::Plot { .. } => "mimic.plot",
        }
    }
}

/// `workspace/executeCommand` for the commands of this module: finds the
/// document (the recent program without an argument), runs the command off
/// the async threads with a progress for slow work, writes the output file.
pub async fn execute(
    client: &Client,
    shared: &Arc<Shared>,
    params: ExecuteCommandParams,
) -> jsonrpc::Result<Option<Value>> {
    let cmd = Arc::new(Command::parse(&params.command, &params.arguments, || {
        shared.lock().recent_program()
    })?);
    let uri = cmd.uri().clone();
    let (path, create) = {
        let world = shared.lock();
        let Some(doc) = world.docs.get(&uri) else {
            return Err(invalid(format!(
                "{}: {} is not open; open it first (the server compiles the editor's text)",
                cmd.name(),
                uri.as_str()
            )));
        };
        (doc.path.clone(), world.caps.work_done_progress)
    };
    let name = path.file_name().map_or_else(
        || uri.as_str().to_owned(),
        |n| n.to_string_lossy().into_owned(),
    );
    let verb = match &*cmd {
        Command::Compile { .. } | Command::Export { .. } => "Compiling",
        Command::Timeline { .. } => "Laying out",
        Command::Plot { .. } => "Plotting",
    };
    let token = params.work_done_progress_params.work_done_token;
    let progress = Progress::start(client, token, create, format!("{verb} {name}"));
    let task = cmd.clone();
    let query = shared
        .query(cmd.name(), &uri, move |cx| run(&task, cx, &path))
        .await;
    let answer = match query {
        Ok(Some(Outcome::Write { path, text })) => {
            let target = path.clone();
            let result = tokio::task::spawn_blocking(move || write_atomically(&path, &text)).await;
            match result {
                Ok(Ok(())) => Ok(Some(json!({ "written": target.display().to_string() }))),
                Ok(Err(e)) => Err(cannot_write(&target, &e)),
                Err(e) => Err(cannot_write(&target, &e)),
            }
        }
        Ok(None) => Err(invalid(format!(
            "{}: {} was closed before the command ran",
            cmd.name(),
            uri.as_str()
        ))),
        Ok(Some(Outcome::Value(v))) => Ok(Some(v)),
        Ok(Some(Outcome::Failed(e))) => Err(e),
        Err(e) => {
            if let QueryError::Panic(msg) = &e {
                let text = format!(
                    "mimic-ls: {} stopped on an internal error with {}: {msg}",
                    cmd.name(),
                    uri.as_str()
                );
                client.log_message(MessageType::ERROR, text).await;
            }
            Err(e.into_rpc(cmd.name()))
        }
    };
    progress.finish();
    answer
}

fn cannot_write(path: &Path, e: &dyn std::fmt::Display) -> jsonrpc::Error {
    jsonrpc::Error {
        code: crate::REQUEST_FAILED,
        message: format!("mimic.compile: cannot write {}: {e}", path.display()).into(),
        data: None,
    }
}

/// What a command produced, before any file is written.
pub enum Outcome {
    /// The result object.
    Value(Value),
    /// Text to write to a file.
    Write {
        /// The file.
        path: PathBuf,
        /// Its new contents.
        text: String,
    },
    /// The program has errors: the error to answer.
    Failed(jsonrpc::Error),
}

/// Runs the command's query (on the blocking thread); `path` is the
/// document's path (a made-up one in the workspace folder for an untitled
/// document, see [`crate::workspace`]): relative outputs are resolved
/// against its folder.
pub fn run(cmd: &Command, cx: &mut Ctx<'_>, path: &Path) -> mimic_ide::Cancellable<Outcome> {
    let result = match cmd {
        Command::Compile { format, .. } => cx.snap.compile(cx.file, *format)?,
        Command::Timeline { json, .. } => cx.snap.timeline(cx.file, *json)?,
        Command::Export { format, output, .. } => {
            return export(*format, output.as_deref(), cx, path);
        }
        Command::Plot { .. } => cx.snap.plot_svg(cx.file)?,
    };
    let text = match result {
        Ok(text) => text,
        Err(diags) => return Ok(Outcome::Failed(failure(cmd.name(), &diags, cx, path)?)),
    };
    Ok(match cmd {
        Command::Compile {
            output: Some(out), ..
        } => Outcome::Write {
            path: beside(path, out),
            text,
        },
        Command::Compile { .. } | Command::Timeline { .. } | Command::Export { .. } => {
            Outcome::Value(json!({ "text": text }))
        }
        Command::Plot { .. } => Outcome::Value(json!({ "svg": text })),
    })
}

/// `mimic.compile` to a Live Link Face take or a glTF: the text, or the
/// file written (here, on the blocking thread: a `.glb` is not text).
fn export(
    format: mimic_ide::ExportFormat,
    output: Option<&Path>,
    cx: &mut Ctx<'_>,
    base: &Path,
) -> mimic_ide::Cancellable<Outcome> {
    let name = base
        .file_stem()
        .map_or_else(|| "mimic".to_string(), |s| s.to_string_lossy().into_owned());
    let bytes = match cx.snap.export(cx.file, format, &name)? {
        Ok(bytes) => bytes,
        Err(diags) => {
            return Ok(Outcome::Failed(failure("mimic.compile", &diags, cx, base)?));
        }
    };
    let Some(out) = output else {
        return Ok(Outcome::Value(
            json!({ "text": String::from_utf8_lossy(&bytes) }),
        ));
    };
    let path = beside(base, out);
    Ok(match write_atomically(&path, &bytes) {
        Ok(()) => Outcome::Value(json!({ "written": path.display().to_string() })),
        Err(e) => Outcome::Failed(jsonrpc::Error {
            code: crate::REQUEST_FAILED,
            message: format!("mimic.compile: cannot write {}: {e}", path.display()).into(),
            data: None,
        }),
    })
}

/// The error listing a failed program's diagnostics, `path:line:col: code: message`.
fn failure(
    name: &str,
    diags: &[IdeDiagnostic],
    cx: &mut Ctx<'_>,
    path: &Path,
) -> mimic_ide::Cancellable<jsonrpc::Error> {
    // An untitled document is named by its URI, not its made-up path.
    let shown = if Roots::is_file(&cx.uri) {
        path.display().to_string()
    } else {
        cx.uri.as_str().to_owned()
    };
    let mut lines = Vec::with_capacity(diags.len());
    let mut data = Vec::with_capacity(diags.len());
    // `path:line:col` as `mimic check` prints it: spec 8 lines (LF only),
    // columns in characters, both 1-based.
    let spec_lines = mimic_ide::LineIndex::new(&cx.snap.file_text(cx.file)?);
    for d in diags {
        let (line, col) = spec_lines.position(d.range.0, mimic_ide::PositionEncoding::Utf32);
        let sev = match d.severity {
            mimic_ide::Severity::Error => "error",
            mimic_ide::Severity::Warning => "warning",
            mimic_ide::Severity::Hint => "hint",
        };
        lines.push(format!(
            "{}:{}:{}: {sev}[{}]: {}",
            shown,
            line + 1,
            col + 1,
            d.code,
            d.message
        ));
        let index = cx.index.clone();
        let pending = convert::diagnostic(&index, d, &mut cx.texts, cx.enc)?;
        data.push(serde_json::to_value(pending.diagnostic).unwrap_or(Value::Null));
    }
    let errors = diags
        .iter()
        .filter(|d| d.severity == mimic_ide::Severity::Error)
        .count();
    let message = format!("{name} failed: {errors} error(s)\n{}", lines.join("\n"));
    Ok(jsonrpc::Error {
        code: crate::REQUEST_FAILED,
        message: message.into(),
        data: Some(json!({ "diagnostics": data })),
    })
}

/// `out` as given, or relative to the folder of the document at `document`.
fn beside(document: &Path, out: &Path) -> PathBuf {
    if out.is_absolute() {
        out.to_path_buf()
    } else {
        document.parent().unwrap_or(Path::new(".")).join(out)
    }
}

/// Writes `text` to `path` atomically: a temporary file in the same folder,
/// then a rename over the target.
pub fn write_atomically(path: &Path, text: impl AsRef<[u8]>) -> std::io::Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("output");
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
    let result = std::fs::write(&tmp, text.as_ref()).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_compile() {
        let args = [json!({"uri": "file:///a/b.mimic", "format": "csv", "output": "/tmp/x.csv"})];
        let cmd =
            Command::parse("mimic.compile", &args, || None).map_err(|e| e.message.to_string());
        assert!(matches!(
            cmd,
            Ok(Command::Compile { format: Format::Csv, output: Some(ref p), .. }) if p == Path::new("/tmp/x.csv")
        ));
        let glb = [json!({"uri": "file:///a/b.mimic", "format": "gltf", "output": "face.GLB"})];
        assert!(matches!(
            Command::parse("mimic.compile", &glb, || None),
            Ok(Command::Export {
                format: mimic_ide::ExportFormat::Glb,
                ..
            })
        ));
        let text = [json!({"uri": "file:///a/b.mimic", "format": "gltf"})];
        assert!(matches!(
            Command::parse("mimic.compile", &text, || None),
            Ok(Command::Export {
                format: mimic_ide::ExportFormat::Gltf,
                output: None,
                ..
            })
        ));
        let take = [json!({"uri": "file:///a/b.mimic", "format": "livelink"})];
        assert!(matches!(
            Command::parse("mimic.compile", &take, || None),
            Ok(Command::Export {
                format: mimic_ide::ExportFormat::Livelink,
                ..
            })
        ));
        let bare =
            Command::parse("mimic.plot", &[json!("file:///a.mimic")], || None).map_err(|e| e.code);
        assert!(matches!(bare, Ok(Command::Plot { .. })));
    }

    #[test]
    fn parse_errors() {
        let e = Command::parse("mimic.compile", &[], || None)
            .map(|_| ())
            .map_err(|e| e.code);
        assert_eq!(e, Err(ErrorCode::InvalidParams));
        let e = Command::parse(
            "mimic.compile",
            &[json!({"uri": "file:///a", "format": "xml"})],
            || None,
        );
        assert!(e.is_err());
        let e = Command::parse(
            "mimic.timeline",
            &[json!({"uri": "file:///a", "format": "csv"})],
            || None,
        );
        assert!(e.is_err());
        let e = Command::parse("mimic.nope", &[json!({"uri": "file:///a"})], || None)
            .map(|_| ())
            .map_err(|e| e.code);
        assert_eq!(e, Err(ErrorCode::MethodNotFound));
        assert!(Command::parse("mimic.plot", &[json!(3)], || None).is_err());
        // `null` used to get a serde message; now it means "the recent program".
        let e = Command::parse("mimic.compile", &[Value::Null], || None)
            .map(|_| ())
            .map_err(|e| e.message.to_string());
        assert_eq!(
            e,
            Err("mimic.compile: no MIMIC program is open; open one, or pass its URI as the argument".into())
        );
    }

    #[test]
    fn without_an_argument_the_recent_program() {
        let recent = || "file:///r.mimic".parse::<Uri>().ok();
        for args in [vec![], vec![Value::Null], vec![json!({"format": "csv"})]] {
            let cmd = Command::parse("mimic.compile", &args, recent).map_err(|e| e.message);
            let uri = cmd.as_ref().map(|c| c.uri().as_str().to_owned());
            assert_eq!(uri.as_deref(), Ok("file:///r.mimic"), "{args:?}");
        }
        let given = Command::parse("mimic.plot", &[json!("file:///g.mimic")], recent)
            .map(|c| c.uri().as_str().to_owned())
            .map_err(|e| e.message);
        assert_eq!(given.as_deref(), Ok("file:///g.mimic"));
        let timeline = Command::parse("mimic.timeline", &[], recent).map_err(|e| e.message);
        assert!(matches!(timeline, Ok(Command::Timeline { json: true, .. })));
    }

    #[test]
    fn atomic_write() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("out.json");
        write_atomically(&path, "{}").expect("write");
        write_atomically(&path, "[1]").expect("overwrite");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "[1]");
        let leftovers = std::fs::read_dir(dir.path()).expect("dir").count();
        assert_eq!(leftovers, 1);
        assert!(write_atomically(&dir.path().join("no/such/dir/x"), "x").is_err());
    }
}
