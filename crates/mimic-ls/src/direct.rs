//! Answers written straight to the client, past tower-lsp-server.
//!
//! tower-lsp-server turns every answer into a `serde_json::Value` and
//! then into text. For the code lenses of a long program (14,143 lenses,
//! 2.4 MB of JSON at 100,000 lines) building and writing that tree costs
//! about 100 ms, for an answer the client asks for after every edit. So
//! [`crate::Watch`] hands `textDocument/codeLens` requests to
//! [`code_lens`] instead of tower-lsp-server: the typed answer is
//! serialised once, straight into the message's bytes, and queued for the
//! writer with the other messages. Only requests on an open document
//! before `shutdown` take this path ([`takes`]; a document is open only
//! after `initialize`), so every other case (not initialised, shut down,
//! invalid parameters, a closed document) is still answered by
//! tower-lsp-server and [`crate::server`] as any request is.

use std::sync::Arc;
use std::sync::atomic::Ordering;

use serde::{Deserialize as _, Serialize};
use tower_lsp_server::jsonrpc::{Id, Request, Response};
use tower_lsp_server::ls_types::notification::{LogMessage, Notification};
use tower_lsp_server::ls_types::{CodeLens, CodeLensParams, LogMessageParams, MessageType, Uri};

use crate::world::{Ctx, QueryError, Shared};

/// The code lenses of a document, from the cache when the host has not
/// changed since they were computed.
pub fn lenses_of(shared: &Shared, cx: &mut Ctx<'_>) -> mimic_ide::Cancellable<Arc<Vec<CodeLens>>> {
    if let Some(lenses) = shared.cache.lenses(&cx.uri, cx.revision) {
        return Ok(lenses);
    }
    let lenses = cx.snap.code_lenses(cx.file)?;
    let lenses: Arc<Vec<CodeLens>> = Arc::new(
        lenses
            .iter()
            .map(|l| crate::convert::code_lens(&cx.index, l, &cx.uri, cx.enc))
            .collect(),
    );
    shared
        .cache
        .store_lenses(&cx.uri, cx.revision, lenses.clone());
    Ok(lenses)
}

/// The request's id and document when this module answers it: a
/// `textDocument/codeLens` request with valid parameters, on an open
/// document, before `shutdown`.
pub fn takes(shared: &Shared, req: &Request) -> Option<(Id, Uri)> {
    if req.method() != "textDocument/codeLens" || shared.shutdown.load(Ordering::SeqCst) {
        return None;
    }
    let id = req.id()?.clone();
    let params = CodeLensParams::deserialize(req.params()?).ok()?;
    let uri = params.text_document.uri;
    shared.lock().docs.get(&uri)?;
    Some((id, uri))
}

/// A JSON-RPC answer with a borrowed result.
#[derive(Serialize)]
struct Answer<'a, T> {
    jsonrpc: &'static str,
    result: &'a T,
    id: &'a Id,
}

/// Answers a `textDocument/codeLens` request that [`takes`] accepted: the
/// message bodies to write, in order (a log line for a panic, then the
/// answer).
pub async fn code_lens(shared: Arc<Shared>, id: Id, uri: Uri) -> Vec<Vec<u8>> {
    let for_query = shared.clone();
    let result = shared
        .query("codeLens", &uri, move |cx| lenses_of(&for_query, cx))
        .await;
    let mut bodies = Vec::new();
    let answer = match result {
        Ok(lenses) => serde_json::to_vec(&Answer {
            jsonrpc: "2.0",
            result: &lenses.as_deref(),
            id: &id,
        }),
        Err(e) => {
            if let QueryError::Panic(msg) = &e {
                let params = LogMessageParams {
                    typ: MessageType::ERROR,
                    message: crate::messages::query_panicked("codeLens", &uri, msg),
                };
                let log = serde_json::to_value(params).map(|params| {
                    Request::build(<LogMessage as Notification>::METHOD)
                        .params(params)
                        .finish()
                });
                bodies.extend(log.and_then(|log| serde_json::to_vec(&log)).ok());
            }
            serde_json::to_vec(&Response::from_error(id, e.into_rpc("codeLens")))
        }
    };
    bodies.extend(answer.ok());
    bodies
}

#[cfg(test)]
mod tests {
    use std::str::FromStr;

    use serde_json::json;

    use super::*;
    use crate::documents::{Document, Language};

    fn request(method: &'static str, uri: &str) -> Request {
        Request::build(method)
            .id(3)
            .params(json!({ "textDocument": { "uri": uri } }))
            .finish()
    }

    /// Only code lens requests on open documents before `shutdown`.
    #[test]
    fn takes_code_lenses_of_open_documents() {
        let shared = Shared::new();
        let uri = "file:///p.mimic";
        assert!(takes(&shared, &request("textDocument/codeLens", uri)).is_none());
        let open = Uri::from_str(uri).expect("uri");
        shared.lock().docs.open(
            open.clone(),
            Document::new("/p.mimic".into(), 1, "main".into(), Language::Mimic),
        );
        let (id, taken) = takes(&shared, &request("textDocument/codeLens", uri)).expect("taken");
        assert_eq!((id, taken), (Id::Number(3), open));
        assert!(takes(&shared, &request("textDocument/hover", uri)).is_none());
        let no_id = Request::build("textDocument/codeLens")
            .params(json!({ "textDocument": { "uri": uri } }))
            .finish();
        assert!(takes(&shared, &no_id).is_none());
        shared.shutdown.store(true, Ordering::SeqCst);
        assert!(takes(&shared, &request("textDocument/codeLens", uri)).is_none());
    }
}
