//! `mimic-ls`, the language server of the MIMIC facial animation language.
//!
//! It speaks LSP over stdio (see `docs/language-server.md`). The analysis is
//! mimic-ide's; this crate is the protocol: documents and their incremental
//! edits ([`documents`]), position encodings and type conversions
//! ([`convert`]), client settings ([`config`]), capabilities ([`capabilities`]), the state and the off-thread
//! queries ([`world`]), debounced diagnostics ([`diagnostics`]), commands
//! ([`commands`], on the program of [`recent`] when they name none),
//! progress ([`progress`]), the workspace folder ([`workspace`]), log
//! texts ([`messages`]), the `LanguageServer` glue ([`server`]), the
//! input's framing and validation before tower-lsp-server sees it
//! ([`transport`]) and the answers written past it ([`direct`]).

pub mod cache;
pub mod capabilities;
pub mod commands;
pub mod config;
pub mod convert;
pub mod diagnostics;
pub mod direct;
pub mod disk_reads;
pub mod documents;
pub mod memory;
pub mod messages;
pub mod preview;
pub mod progress;
pub mod project_file;
pub mod recent;
pub mod server;
pub mod transport;
pub mod workspace;
pub mod world;

/// The JSON-RPC error of a request that was valid but could not be
/// carried out (LSP's `RequestFailed`, -32803).
pub const REQUEST_FAILED: tower_lsp_server::jsonrpc::ErrorCode =
    tower_lsp_server::jsonrpc::ErrorCode::ServerError(-32803);

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::task::{Context, Poll};
use std::time::Duration;

use tower_lsp_server::jsonrpc::Request;
use tower_lsp_server::{LspService, Server};

/// The usage text of `mimic-ls --help`.
pub const USAGE: &str = "\
mimic-ls: language server for the MIMIC facial animation language

Usage: mimic-ls [--stdio]

Speaks the Language Server Protocol over stdin/stdout (the default).

Options:
  --stdio      communicate over stdin/stdout (default)
  --version    print the version and exit
  -h, --help   print this help and exit
";

/// What the command line asks for.
#[derive(Debug, PartialEq, Eq)]
pub enum Cli {
    /// Serve over stdio.
    Stdio,
    /// Print the version.
    Version,
    /// Print the usage.
    Help,
}

/// Parses the arguments (without the program name).
pub fn parse_args(args: &[String]) -> Result<Cli, String> {
    let mut cli = Cli::Stdio;
    for arg in args {
        cli = match arg.as_str() {
            "--stdio" => cli,
            "--version" | "-V" => Cli::Version,
            "--help" | "-h" => Cli::Help,
            other => return Err(format!("unknown argument {other:?}")),
        };
    }
    Ok(cli)
}

/// Stack size of the runtime's threads, which parse and analyse.
pub const WORKER_STACK_SIZE: usize = 32 << 20;

/// How long requests still running when the input ends may take to be
/// answered before the server stops anyway.
pub const DRAIN: Duration = Duration::from_secs(5);

/// How long the output may take to drain after `exit`.
pub const EXIT_DRAIN: Duration = Duration::from_millis(200);

/// Bytes buffered in each in-memory pipe to and from tower-lsp-server.
const PIPE_BYTES: usize = 1 << 16;

/// Messages waiting to be written to the client.
const OUTPUT_QUEUE: usize = 64;

/// How a [`serve`] ended.
#[derive(Debug, PartialEq, Eq)]
pub enum Ended {
    /// An `exit` notification arrived.
    Exit,
    /// The input ended.
    EndOfInput,
    /// A message announced more than [`transport::MAX_MESSAGE_BYTES`]; the
    /// input was not read further.
    TooLarge,
    /// Reading the input or writing the output failed.
    Io,
    /// The runtime could not be started.
    NoRuntime,
}

/// Serves LSP over stdin/stdout until `exit` (or the end of input). Exit
/// code 0 after `shutdown`, 1 without (or after an oversized message).
pub fn run_stdio() -> ExitCode {
    let shared = Arc::new(world::Shared::new());
    let ended = serve(
        tokio::io::stdin(),
        tokio::io::stdout(),
        shared.clone(),
        transport::stderr_log(),
    );
    let clean = shared.shutdown.load(Ordering::SeqCst);
    if clean && matches!(ended, Ended::Exit | Ended::EndOfInput) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Serves one LSP session: reads messages from `input` (see [`transport`]:
/// framing and validation before tower-lsp-server), writes answers and
/// notifications to `output`, and returns once `exit` arrived or the input
/// ended and the answers are written (within [`DRAIN`]).
///
/// The session runs on a runtime of its own, shut down on return: every
/// task it started (diagnostics, previews, requests to the client) ends with
/// it and its threads exit, so a process may serve many sessions in turn.
/// `log` receives the transport's complaints (the server's stderr).
pub fn serve<I, O>(input: I, output: O, shared: Arc<world::Shared>, log: transport::Log) -> Ended
where
    I: tokio::io::AsyncRead + Unpin + Send + 'static,
    O: tokio::io::AsyncWrite + Unpin + Send + 'static,
{
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        // Analysis recurses once per nesting level (bounded by the parser's
        // and the expansion's limits); give every worker room for the
        // deepest program even in a debug build.
        .thread_stack_size(WORKER_STACK_SIZE)
        .thread_name("mimic-ls")
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            log(&format!("cannot start the runtime: {e}"));
            return Ended::NoRuntime;
        }
    };
    let ended = runtime.block_on(session(input, output, shared, log));
    // Tasks still waiting (on a client that never answers, on a stdin read)
    // are dropped; blocking queries finish on their own and their threads
    // exit.
    runtime.shutdown_background();
    ended
}

/// The tasks of one session: the transport's reader (client → validated
/// messages → tower-lsp-server), tower-lsp-server, and the writer (its
/// output and the transport's error answers → client).
async fn session<I, O>(
    input: I,
    output: O,
    shared: Arc<world::Shared>,
    log: transport::Log,
) -> Ended
where
    I: tokio::io::AsyncRead + Unpin + Send + 'static,
    O: tokio::io::AsyncWrite + Unpin + Send + 'static,
{
    let (to_lsp, lsp_input) = tokio::io::duplex(PIPE_BYTES);
    let (lsp_output, from_lsp) = tokio::io::duplex(PIPE_BYTES);
    let (out, out_rx) = tokio::sync::mpsc::channel(OUTPUT_QUEUE);
    let for_service = shared.clone();
    let (service, socket) = LspService::build(move |client| {
        tokio::spawn(diagnostics::run(client.clone(), for_service.clone()));
        tokio::spawn(disk_reads::run(for_service.clone()));
        server::Server::new(client, for_service)
    })
    .custom_method(preview::CURSOR, server::Server::preview_cursor)
    .finish();
    let exit = Arc::new(AtomicBool::new(false));
    let service = Watch {
        inner: service,
        shared: shared.clone(),
        exit: exit.clone(),
        out: out.clone(),
    };
    let mut lsp = tokio::spawn(Server::new(lsp_input, lsp_output, socket).serve(service));
    let writer = tokio::spawn(write_output(output, out_rx, log.clone()));
    tokio::spawn(pump_output(from_lsp, out.clone(), log.clone()));
    let mut reader = tokio::spawn(read_input(input, to_lsp, out, log));
    let (ended, drain, lsp_done) = tokio::select! {
        read = &mut reader => (read.unwrap_or(Ended::Io), DRAIN, false),
        _ = &mut lsp => {
            if exit.load(Ordering::SeqCst) {
                (Ended::Exit, EXIT_DRAIN, true)
            } else {
                // tower-lsp-server saw the end of its input: the reader ended.
                let read = tokio::time::timeout(EXIT_DRAIN, &mut reader).await;
                (read.ok().and_then(Result::ok).unwrap_or(Ended::Io), DRAIN, true)
            }
        }
        () = shared.exited.notified() => (Ended::Exit, EXIT_DRAIN, false),
    };
    // Handlers still waiting for the client (a request it never answered)
    // would keep tower-lsp-server alive: give it a moment, then stop.
    if !lsp_done && tokio::time::timeout(drain, &mut lsp).await.is_err() {
        lsp.abort();
    }
    reader.abort();
    // The writer ends once tower-lsp-server's output is pumped through and
    // the reader is gone; a client that stopped reading cannot hold it.
    let _ = tokio::time::timeout(drain, writer).await;
    ended
}

/// Reads the client's messages, answers the invalid ones and passes the
/// others on to tower-lsp-server.
async fn read_input<I: tokio::io::AsyncRead + Unpin>(
    input: I,
    mut to_lsp: tokio::io::DuplexStream,
    out: tokio::sync::mpsc::Sender<Vec<u8>>,
    log: transport::Log,
) -> Ended {
    use tokio::io::AsyncWriteExt;
    let mut frames = transport::FrameReader::new(input, log.clone());
    loop {
        let body = match frames.next().await {
            Ok(body) => body,
            Err(transport::Stop::End) => return Ended::EndOfInput,
            Err(transport::Stop::TooLarge(length)) => {
                log(&format!(
                    "a message announces Content-Length: {length}, more than the limit of {} MiB; \
                     the input cannot be followed past it, stopping",
                    transport::MAX_MESSAGE_BYTES >> 20
                ));
                return Ended::TooLarge;
            }
            Err(transport::Stop::Io(e)) => {
                log(&format!("cannot read the input: {e}"));
                return Ended::Io;
            }
        };
        match transport::classify(&body) {
            transport::Verdict::Forward => {
                let header = format!("Content-Length: {}\r\n\r\n", body.len());
                let sent = async {
                    to_lsp.write_all(header.as_bytes()).await?;
                    to_lsp.write_all(&body).await
                };
                if sent.await.is_err() {
                    // tower-lsp-server stopped reading (after `exit`).
                    return Ended::Exit;
                }
            }
            transport::Verdict::Reply(answer, why) => {
                log(&format!("refused a message: {why}"));
                if out.send(answer).await.is_err() {
                    return Ended::Io;
                }
            }
            transport::Verdict::Drop(why) => log(&why),
        }
    }
}

/// Passes tower-lsp-server's messages on to the writer.
async fn pump_output(
    from_lsp: tokio::io::DuplexStream,
    out: tokio::sync::mpsc::Sender<Vec<u8>>,
    log: transport::Log,
) {
    let mut frames = transport::FrameReader::new(from_lsp, log);
    while let Ok(body) = frames.next().await {
        if out.send(body).await.is_err() {
            return;
        }
    }
}

/// Writes messages to the client, one whole frame at a time.
async fn write_output<O: tokio::io::AsyncWrite + Unpin>(
    mut output: O,
    mut messages: tokio::sync::mpsc::Receiver<Vec<u8>>,
    log: transport::Log,
) {
    use tokio::io::AsyncWriteExt;
    while let Some(body) = messages.recv().await {
        let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        frame.extend_from_slice(&body);
        let written = async {
            output.write_all(&frame).await?;
            output.flush().await
        };
        if let Err(e) = written.await {
            log(&format!("cannot write to the client: {e}"));
            return;
        }
    }
}

/// Sees `shutdown` and `exit` as they arrive (before tower-lsp-server's own
/// layers, which cancel pending requests on `exit`), and answers the
/// requests of [`direct`] itself.
struct Watch<S> {
    inner: S,
    shared: Arc<world::Shared>,
    /// Set when `exit` arrives.
    exit: Arc<AtomicBool>,
    /// The writer's queue, for the answers of [`direct`].
    out: tokio::sync::mpsc::Sender<Vec<u8>>,
}

/// The future of a request through [`Watch`].
type WatchFuture<R, E> = std::pin::Pin<Box<dyn Future<Output = Result<R, E>> + Send>>;

impl<S> tower_service::Service<Request> for Watch<S>
where
    S: tower_service::Service<Request, Response = Option<tower_lsp_server::jsonrpc::Response>>,
    S::Future: Send + 'static,
{
    type Response = S::Response;
    type Error = S::Error;
    type Future = WatchFuture<S::Response, S::Error>;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(cx)
    }

    fn call(&mut self, req: Request) -> Self::Future {
        match req.method() {
            "shutdown" => self.shared.shutdown.store(true, Ordering::SeqCst),
            "exit" => {
                self.exit.store(true, Ordering::SeqCst);
                self.shared.exited.notify_one();
            }
            _ => {}
        }
        if let Some((id, uri)) = direct::takes(&self.shared, &req) {
            let (shared, out) = (self.shared.clone(), self.out.clone());
            return Box::pin(async move {
                for body in direct::code_lens(shared, id, uri).await {
                    // A closed queue: the client is gone.
                    let _ = out.send(body).await;
                }
                Ok(None)
            });
        }
        Box::pin(self.inner.call(req))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn cli() {
        assert_eq!(parse_args(&args(&[])), Ok(Cli::Stdio));
        assert_eq!(parse_args(&args(&["--stdio"])), Ok(Cli::Stdio));
        assert_eq!(parse_args(&args(&["--version"])), Ok(Cli::Version));
        assert_eq!(parse_args(&args(&["--stdio", "-h"])), Ok(Cli::Help));
        assert!(parse_args(&args(&["--tcp"])).is_err());
    }
}
