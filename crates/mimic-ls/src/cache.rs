//! Results kept per document for the host revision they were computed at:
//! the semantic tokens (with the result id `semanticTokens/full/delta`
//! refers to) and the code lenses, so that asking again without an edit
//! costs nothing and a delta is computed against what the client has.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use tower_lsp_server::ls_types::{CodeLens, SemanticToken, Uri};

/// The encoded semantic tokens of a document at one revision.
#[derive(Clone, Debug)]
pub struct Tokens {
    /// The host revision.
    pub revision: u64,
    /// The result id sent with them.
    pub result_id: String,
    /// The tokens, encoded.
    pub data: Arc<Vec<SemanticToken>>,
}

/// The code lenses of a document at one revision.
type Lenses = (u64, Arc<Vec<CodeLens>>);

/// The caches (each behind a lock of its own, held only to look up or store).
#[derive(Default)]
pub struct Caches {
    tokens: Mutex<HashMap<Uri, Tokens>>,
    lenses: Mutex<HashMap<Uri, Lenses>>,
    next_id: AtomicU64,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Caches {
    /// The last tokens sent for `uri`.
    pub fn tokens(&self, uri: &Uri) -> Option<Tokens> {
        lock(&self.tokens).get(uri).cloned()
    }

    /// Keeps `data` as the tokens of `uri` at `revision`, under a new result id.
    pub fn store_tokens(&self, uri: &Uri, revision: u64, data: Vec<SemanticToken>) -> Tokens {
        let id = self.next_id.fetch_add(1, Ordering::Relaxed);
        let tokens = Tokens {
            revision,
            result_id: id.to_string(),
            data: Arc::new(data),
        };
        let mut map = lock(&self.tokens);
        // A slower request of an older revision must not replace a newer one.
        if map.get(uri).is_none_or(|t| t.revision <= revision) {
            map.insert(uri.clone(), tokens.clone());
        }
        tokens
    }

    /// The code lenses of `uri` at `revision`, if kept.
    pub fn lenses(&self, uri: &Uri, revision: u64) -> Option<Arc<Vec<CodeLens>>> {
        match lock(&self.lenses).get(uri) {
            Some((r, lenses)) if *r == revision => Some(lenses.clone()),
            _ => None,
        }
    }

    /// Keeps the code lenses of `uri` at `revision`.
    pub fn store_lenses(&self, uri: &Uri, revision: u64, lenses: Arc<Vec<CodeLens>>) {
        let mut map = lock(&self.lenses);
        if map.get(uri).is_none_or(|(r, _)| *r <= revision) {
            map.insert(uri.clone(), (revision, lenses));
        }
    }

    /// Forgets a closed document.
    pub fn forget(&self, uri: &Uri) {
        lock(&self.tokens).remove(uri);
        lock(&self.lenses).remove(uri);
    }
}
