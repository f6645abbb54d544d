//! Publishing diagnostics: one background task.
//!
//! Every change marks documents dirty and signals [`Shared::changed`]. The
//! task waits until no change came for [`DEBOUNCE`], then runs a round on a
//! blocking thread: it applies the queued changes to the host
//! ([`Shared::sync`]: the parse), takes a snapshot with the versions of the
//! open documents, and computes all their diagnostics. If a change arrives
//! while a round runs, the task applies it at once (on another blocking
//! thread), which cancels the round's queries (salsa's cancellation), and
//! starts a new round on the new text: a burst of keystrokes analyses only
//! the last text. Diagnostics of dirty documents are published (and of any
//! whose diagnostics changed, as an edit in a `.xpr` file changes the
//! program's); a result for a version that is no longer current is
//! dropped. Only this task publishes, so publications never overtake each
//! other.
//!
//! Besides the open documents, the expression and project files that open
//! programs read are published while they exist on disk; a file that was
//! published and is gone (deleted) has its diagnostics cleared. Errors of a
//! `mimic.toml` are published there, not on each program
//! ([`crate::project_file`]). The first analysis of a newly opened document
//! shows a progress when it takes over 200 ms ([`crate::progress`]).
//!
//! A document that reads a file still being read from disk
//! ([`crate::disk_reads`]) is left out of the round and keeps what it
//! showed; the end of the read starts a new round, which publishes it.

use std::collections::HashSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::time::Duration;

use mimic_ide::{Cancellable, FileId, LineIndex};
use tower_lsp_server::Client;
use tower_lsp_server::ls_types::{MessageType, Uri};

use crate::convert::{self, PendingDiagnostic, Texts};
use crate::progress::Progress;
use crate::world::{Shared, panic_message};

/// How long the text must be still before diagnostics are computed: long
/// enough to take the changes of one message burst together.
pub const DEBOUNCE: Duration = Duration::from_millis(1);

struct Item {
    uri: Uri,
    file: FileId,
    version: Option<i32>,
    index: Option<Arc<LineIndex>>,
}

/// A round's result: the diagnostics of each document, and the documents
/// left for later because a file they read is still being read.
struct Round {
    computed: Vec<(Item, Vec<PendingDiagnostic>)>,
    waiting: Vec<Uri>,
}

/// Runs forever: publishes diagnostics after changes.
pub async fn run(client: Client, shared: Arc<Shared>) {
    loop {
        shared.changed.notified().await;
        while tokio::time::timeout(DEBOUNCE, shared.changed.notified())
            .await
            .is_ok()
        {}
        let progress = first_analysis(&client, &shared);
        loop {
            let s = shared.clone();
            let mut task = tokio::task::spawn_blocking(move || {
                catch_unwind(AssertUnwindSafe(|| compute(&s))).map_err(|p| panic_message(&*p))
            });
            let newer = tokio::select! {
                done = &mut task => {
                    finish(&client, &shared, done).await;
                    false
                }
                () = shared.changed.notified() => true,
            };
            if !newer {
                break;
            }
            // Apply the newer change now: this cancels the running round.
            let s = shared.clone();
            let _ = tokio::task::spawn_blocking(move || drop(s.sync())).await;
            // The round ends soon (cancelled, or done: only current versions
            // are published); then the next round runs on the new text.
            finish(&client, &shared, task.await).await;
        }
        if let Some(progress) = progress {
            progress.finish();
        }
    }
}

/// A progress for the first analysis of a document never published yet,
/// which may take a while for a big file.
fn first_analysis(client: &Client, shared: &Shared) -> Option<Progress> {
    let world = shared.lock();
    let path = world
        .docs
        .iter()
        .find(|(uri, _)| !world.published.contains_key(*uri))
        .map(|(_, d)| d.path.clone())?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    Some(Progress::start(
        client,
        None,
        world.caps.work_done_progress,
        format!("Analysing {name}"),
    ))
}

/// The diagnostics of every open document and of the expression files read
/// from disk, on a snapshot with every change applied. Blocking.
fn compute(shared: &Shared) -> Cancellable<Round> {
    let (snap, mut items, disk) = {
        let analysis = shared.sync();
        let items: Vec<Item> = analysis
            .open
            .iter()
            .map(|(uri, a)| Item {
                uri: uri.clone(),
                file: a.file,
                version: Some(a.version),
                index: Some(a.index.clone()),
            })
            .collect();
        (analysis.host.snapshot(), items, analysis.disk_files())
    };
    for (file, path) in disk {
        if snap.file_exists(file)?
            && let Some(uri) = Uri::from_file_path(&path)
        {
            items.push(Item {
                uri,
                file,
                version: None,
                index: None,
            });
        }
    }
    let mut texts = Texts::new(&snap, None);
    let enc = shared.lock().enc;
    let mut out = Vec::with_capacity(items.len());
    let mut waiting = Vec::new();
    for item in items {
        // Published once the read ends (it signals a new round); until
        // then the document keeps what it showed.
        if snap.is_waiting(item.file)? {
            waiting.push(item.uri);
            continue;
        }
        let index = match &item.index {
            Some(i) => i.clone(),
            None => texts.index(item.file)?,
        };
        let mut list = Vec::new();
        for d in snap.diagnostics(item.file)? {
            list.push(convert::diagnostic(&index, &d, &mut texts, enc)?);
        }
        out.push((item, list));
    }
    Ok(Round {
        computed: out,
        waiting,
    })
}

/// Publishes a round's result (what is still current).
async fn finish(
    client: &Client,
    shared: &Shared,
    joined: Result<Result<Cancellable<Round>, String>, tokio::task::JoinError>,
) {
    let Round { computed, waiting } = match joined {
        Ok(Ok(Ok(c))) => c,
        // Cancelled by a newer change, whose round publishes.
        Ok(Ok(Err(_cancelled))) => return,
        Ok(Err(msg)) => {
            let text = format!(
                "mimic-ls: diagnostics stopped on an internal error ({msg}); \
                 they are computed again on the next change"
            );
            client.log_message(MessageType::ERROR, text).await;
            return;
        }
        Err(e) => {
            let text = format!("mimic-ls: diagnostics failed: {e}");
            client.log_message(MessageType::ERROR, text).await;
            return;
        }
    };
    let mut publish = Vec::new();
    {
        let mut world = shared.lock();
        for uri in std::mem::take(&mut world.closed) {
            world.published.remove(&uri);
            publish.push((uri, Vec::new(), None));
        }
        let seen: HashSet<Uri> = (computed.iter().map(|(i, _)| i.uri.clone()))
            .chain(waiting)
            .collect();
        let mut lists = Vec::with_capacity(computed.len());
        let mut versions = Vec::with_capacity(computed.len());
        for (item, pending) in computed {
            let current = match item.version {
                Some(v) => world.is_current(&item.uri, v),
                None => world.docs.get(&item.uri).is_none(),
            };
            if !current {
                continue; // a newer change is pending; its round publishes
            }
            let mut diags: Vec<_> = pending
                .into_iter()
                .map(|p: PendingDiagnostic| p.finish(&|f| shared.uri_of(f)))
                .collect();
            convert::describe_codes(&mut diags, world.config.docs_url.as_deref());
            lists.push((item.uri, diags));
            versions.push(item.version);
        }
        crate::project_file::move_project_errors(&mut lists);
        for ((uri, diags), version) in lists.into_iter().zip(versions) {
            let dirty = world.dirty.remove(&uri);
            let before = world.published.get(&uri).map_or(&[][..], Vec::as_slice);
            if dirty || before != diags.as_slice() {
                world.published.insert(uri.clone(), diags.clone());
                publish.push((uri, diags, version));
            }
        }
        // A file published before and gone now (an expression file deleted
        // on disk, a project file removed): its diagnostics are cleared.
        let gone: Vec<Uri> = world
            .published
            .keys()
            .filter(|u| !seen.contains(*u) && world.docs.get(u).is_none())
            .cloned()
            .collect();
        for uri in gone {
            world.published.remove(&uri);
            publish.push((uri, Vec::new(), None));
        }
    }
    for (uri, diags, version) in publish {
        client.publish_diagnostics(uri, diags, version).await;
    }
}
