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

use std::sync::Arc;
use std::time::Duration;

use mimic_ide::FileId;
use ropey::Rope;
use tower_lsp_server::Client;
use tower_lsp_server::ls_types::{MessageType, Uri};

use crate::convert::{self, PendingDiagnostic, Texts};
use crate::world::{QueryError, Shared, blocking};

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

async fn round(client: &Client, shared: &Shared) {
    let (snap, items, enc, open) = {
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
        items.extend(world.disk_xprs().into_iter().map(|(uri, file)| Item {
            uri,
            file,
            version: None,
            rope: None,
        }));
        (world.host.snapshot(), items, world.enc, world.open_ropes())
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
    let computed = match computed {
        Ok(c) => c,
        Err(QueryError::Cancelled) => {
            // A newer change cancelled this round and signalled the next one.
            shared.changed.notify_one();
            return;
        }
        Err(QueryError::Panic(msg)) => {
            let text = format!("mimic-ls: diagnostics failed (panic: {msg})");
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
            let dirty = world.dirty.remove(&item.uri);
            let before = world
                .published
                .get(&item.uri)
                .map_or(&[][..], Vec::as_slice);
            if dirty || before != diags.as_slice() {
                world.published.insert(item.uri.clone(), diags.clone());
                publish.push((item.uri, diags, item.version));
            }
        }
    }
    for (uri, diags, version) in publish {
        client.publish_diagnostics(uri, diags, version).await;
    }
}
