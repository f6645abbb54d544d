//! Work-done progress (`$/progress`) for work that takes a while.
//!
//! [`Progress::start`] arms a timer; when the work is still running after
//! [`threshold`] (200 ms), the client is shown a progress: with the
//! request's own `workDoneToken` if it sent one, else with a token created
//! by `window/workDoneProgress/create`, which the server sends only when the
//! client announced `window.workDoneProgress`. [`Progress::finish`] ends it
//! (or disarms the timer, so fast work shows nothing). The progress runs
//! in a task of its own: the work's answer never waits for it, and a
//! progress whose create request was answered after the work ended still
//! shows its begin and end (the work did take that long). A client that
//! does not answer the create request within [`CREATE_TIMEOUT`] gets no
//! progress.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

use tokio::sync::oneshot;
use tower_lsp_server::Client;
use tower_lsp_server::ls_types::{NumberOrString, ProgressToken};

/// How long work runs before a progress is shown: 200 ms, or the
/// milliseconds of the environment variable `MIMIC_LS_PROGRESS_AFTER_MS`
/// (for tests, which cannot rely on work being slow: with 0, all work
/// shows a progress, however short).
pub fn threshold() -> Duration {
    static AFTER: OnceLock<Duration> = OnceLock::new();
    *AFTER.get_or_init(|| {
        std::env::var("MIMIC_LS_PROGRESS_AFTER_MS")
            .ok()
            .and_then(|v| v.trim().parse::<u64>().ok())
            .map_or(Duration::from_millis(200), Duration::from_millis)
    })
}

/// How long the server waits for the answer to
/// `window/workDoneProgress/create`.
pub const CREATE_TIMEOUT: Duration = Duration::from_secs(5);

/// A progress that may be showing; see the module docs.
pub struct Progress {
    stop: Option<oneshot::Sender<()>>,
}

impl Progress {
    /// Starts watching work titled `title` (for example "Compiling
    /// face.mimic"). `token` is the request's `workDoneToken`; `create` is
    /// whether the client supports server-created tokens.
    pub fn start(
        client: &Client,
        token: Option<ProgressToken>,
        create: bool,
        title: String,
    ) -> Progress {
        if token.is_none() && !create {
            return Progress { stop: None };
        }
        let (stop, stopped) = oneshot::channel();
        tokio::spawn(show(client.clone(), token, title, stopped));
        Progress { stop: Some(stop) }
    }

    /// The work is done: the progress ends if it was shown (dropping the
    /// `Progress` does the same).
    pub fn finish(mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
    }
}

async fn show(
    client: Client,
    token: Option<ProgressToken>,
    title: String,
    mut stopped: oneshot::Receiver<()>,
) {
    let after = threshold();
    if !after.is_zero() {
        tokio::select! {
            _ = &mut stopped => return,
            () = tokio::time::sleep(after) => {}
        }
    }
    let token = match token {
        Some(token) => token,
        None => {
            static NEXT: AtomicU64 = AtomicU64::new(1);
            let n = NEXT.fetch_add(1, Ordering::Relaxed);
            let token = NumberOrString::String(format!("mimic-ls/{n}"));
            let created = tokio::time::timeout(
                CREATE_TIMEOUT,
                client.create_work_done_progress(token.clone()),
            )
            .await;
            if !matches!(created, Ok(Ok(()))) {
                return;
            }
            token
        }
    };
    let ongoing = client.progress(token, title).begin().await;
    let _ = stopped.await;
    ongoing.finish().await;
}
