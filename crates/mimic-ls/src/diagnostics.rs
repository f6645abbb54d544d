//! Publishing diagnostics: one background task, debounced.
//!
//! Every change marks documents dirty and signals [`Shared::changed`]. The
//! task waits until no change came for [`DEBOUNCE`], takes a snapshot with the
//! versions of the open documents, computes all their diagnostics on a
//! blocking thread and publishes those of dirty documents (and of any whose
//! diagnostics changed, as an edit in a `.xpr` file changes the program's).
//! A round cancelled by a newer change is dropped (that change signalled a
//! new round); a result for a version that is no longer current is dropped
//! too. Only this task publishes, so publications never overtake each other.
//!
//! Besides the open documents, the expression and project files that open
//! programs read are published while they exist on disk; a file that was
//! published and is gone (deleted) has its diagnostics cleared. Errors of a
//! `mimic.toml` are published there, not on each program
//! ([`crate::project_file`]). The first analysis of a newly opened document
//! shows a progress when it takes over 200 ms ([`crate::progress`]).

use std::collections::HashSet;
use std::sync::Arc;
use std::time::Duration;

use mimic_ide::FileId;
use ropey::Rope;
use tower_lsp_server::Client;
use tower_lsp_server::ls_types::{MessageType, Uri};

use crate::convert::{self, PendingDiagnostic, Texts};
use crate::progress::Progress;
use crate::world::{QueryError, Shared, World, blocking};

/// The file name of a project file.
const PROJECT_FILE: &str = "mimic.toml";

/// How long the text must be still before diagnostics are computed.
pub const DEBOUNCE: Duration = Duration::from_millis(5);

struct Item {
    uri: Uri,
    file: FileId,
    version: Option<i32>,
    rope: Option<Rope>,
}

/// Runs forever: publishes diagnostics after changes.
pub async fn run(client: Client, shared: Arc<Shared>) {
    loop {
        shared.changed.notified().await;
        while tokio::time::timeout(DEBOUNCE, shared.changed.notified())
            .await
            .is_ok()
        {}
        round(&client, &shared).await;
    }
}

/// Files the server publishes without the editor having them open: the
/// expression files an open program reads and the project files
/// (`mimic.toml`) of open documents, when they exist on disk.
fn disk_files(world: &World) -> Vec<(Uri, FileId)> {
    let mut files = world.disk_xprs();
    for file in world.host.files() {
        if world.host.is_open(file) {
            continue;
        }
        let path = world.host.path(file);
        let project = path.file_name().is_some_and(|n| n == PROJECT_FILE);
        if project
            && path.is_file()
            && let Some(uri) = Uri::from_file_path(&path)
        {
            files.push((uri, file));
        }
    }
    files
}

async fn round(client: &Client, shared: &Shared) {
    let (snap, items, enc, open, progress) = {
        let world = shared.lock();
        let mut items: Vec<Item> = world
            .docs
            .iter()
            .map(|(uri, d)| Item {
                uri: uri.clone(),
                file: d.file,
                version: Some(d.version),
                rope: Some(d.rope.clone()),
            })
            .collect();
        // A document never published yet is analysed for the first time:
        // that may take a while for a big file.
        let first = items
            .iter()
            .filter(|i| !world.published.contains_key(&i.uri))
            .map(|i| world.docs.get(&i.uri).map(|d| d.path.clone()))
            .next()
            .flatten();
        let progress = first.map(|path| {
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            Progress::start(
                client,
                None,
                world.caps.work_done_progress,
                format!("Analysing {name}"),
            )
        });
        items.extend(disk_files(&world).into_iter().map(|(uri, file)| Item {
            uri,
            file,
            version: None,
            rope: None,
        }));
        (
            world.host.snapshot(),
            items,
            world.enc,
            world.open_ropes(),
            progress,
        )
    };
    let computed = blocking(move || {
        let mut texts = Texts::new(&snap, open);
        let mut out = Vec::with_capacity(items.len());
        for item in items {
            let rope = match &item.rope {
                Some(r) => r.clone(),
                None => texts.rope(item.file)?,
            };
            let mut list = Vec::new();
            for d in snap.diagnostics(item.file)? {
                list.push(convert::diagnostic(&rope, &d, &mut texts, enc)?);
            }
            out.push((item, list));
        }
        Ok(out)
    })
    .await;
    if let Some(progress) = progress {
        progress.finish();
    }
    let computed = match computed {
        Ok(c) => c,
        Err(QueryError::Cancelled) => {
            // A newer change cancelled this round and signalled the next one.
            shared.changed.notify_one();
            return;
        }
        Err(QueryError::Panic(msg)) => {
            let text = format!(
                "mimic-ls: diagnostics stopped on an internal error ({msg}); \
                 they are computed again on the next change"
            );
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
        let seen: HashSet<Uri> = computed.iter().map(|(i, _)| i.uri.clone()).collect();
        let mut lists = Vec::with_capacity(computed.len());
        let mut versions = Vec::with_capacity(computed.len());
        for (item, pending) in computed {
            let current = match item.version {
                Some(v) => world.docs.get(&item.uri).map(|d| d.version) == Some(v),
                None => world.docs.get(&item.uri).is_none(),
            };
            if !current {
                continue; // a newer change is pending; its round publishes
            }
            let mut diags: Vec<_> = pending
                .into_iter()
                .map(|p: PendingDiagnostic| p.finish(&|f| world.uri_of(f)))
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
