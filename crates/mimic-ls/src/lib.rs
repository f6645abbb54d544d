//! `mimic-ls`, the language server of the MIMIC facial animation language.
//!
//! It speaks LSP over stdio (see `docs/language-server.md`). The analysis is
//! mimic-ide's; this crate is the protocol: documents and their incremental
//! edits ([`documents`]), position encodings and type conversions
//! ([`convert`]), client settings ([`config`]), capabilities ([`capabilities`]), the state and the off-thread
//! queries ([`world`]), debounced diagnostics ([`diagnostics`]), commands
//! ([`commands`], on the program of [`recent`] when they name none),
//! progress ([`progress`]), the workspace folder ([`workspace`]), log
//! texts ([`messages`]) and the `LanguageServer` glue ([`server`]).

pub mod cache;
pub mod capabilities;
pub mod commands;
pub mod config;
pub mod convert;
pub mod diagnostics;
pub mod documents;
pub mod messages;
pub mod preview;
pub mod progress;
pub mod project_file;
pub mod recent;
pub mod server;
pub mod workspace;
pub mod world;

/// The JSON-RPC error of a request that was valid but could not be
/// carried out (LSP's `RequestFailed`, -32803).
pub const REQUEST_FAILED: tower_lsp_server::jsonrpc::ErrorCode =
    tower_lsp_server::jsonrpc::ErrorCode::ServerError(-32803);

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::Ordering;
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

/// Serves LSP over stdin/stdout until `exit` (or the end of input). Exit
/// code 0 after `shutdown`, 1 without.
pub fn run_stdio() -> ExitCode {
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        // Analysis recurses once per nesting level (bounded by the parser's
        // and the expansion's limits); give every worker room for the
        // deepest program even in a debug build.
        .thread_stack_size(WORKER_STACK_SIZE)
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            eprintln!("mimic-ls: cannot start the runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    let shared = Arc::new(world::Shared::new());
    let for_service = shared.clone();
    runtime.block_on(async move {
        let watch = for_service.clone();
        let (service, socket) = LspService::build(move |client| {
            tokio::spawn(diagnostics::run(client.clone(), for_service.clone()));
            server::Server::new(client, for_service)
        })
        .custom_method(preview::CURSOR, server::Server::preview_cursor)
        .finish();
        let service = Watch {
            inner: service,
            shared: watch.clone(),
        };
        let serve = Server::new(tokio::io::stdin(), tokio::io::stdout(), socket).serve(service);
        tokio::pin!(serve);
        tokio::select! {
            () = &mut serve => {}
            () = watch.exited.notified() => {
                // Handlers still waiting for the client (a request it never
                // answered) would keep `serve` alive: give the output a moment
                // to drain, then stop.
                let _ = tokio::time::timeout(Duration::from_millis(200), serve).await;
            }
        }
    });
    let clean = shared.shutdown.load(Ordering::SeqCst);
    // Background tasks (diagnostics, blocking queries) are not waited for.
    runtime.shutdown_background();
    if clean {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// Sees `shutdown` and `exit` as they arrive (before tower-lsp-server's own
/// layers, which cancel pending requests on `exit`).
struct Watch<S> {
    inner: S,
    shared: Arc<world::Shared>,
}

impl<S: tower_service::Service<Request>> tower_service::Service<Request> for Watch<S> {
    type Response = S::Response;
    type Error = S::Error;
    type Future = S::Future;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(cx)
    }

    fn call(&mut self, req: Request) -> Self::Future {
        match req.method() {
            "shutdown" => self.shared.shutdown.store(true, Ordering::SeqCst),
            "exit" => self.shared.exited.notify_one(),
            _ => {}
        }
        self.inner.call(req)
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
