//! The workspace folder and the paths of documents that are not files.
//!
//! A `file:` document is known to the analysis by its path. A document
//! without one (VS Code's `untitled:Untitled-1`, a scratch buffer) gets a
//! path in the workspace folder, so that its `defxpr "smile.xpr"` and its
//! `mimic.toml` are those of the project the user has open, as they would
//! be once the document is saved there. The workspace folder is the first
//! of `workspaceFolders` at `initialize`, else `rootUri`; without either,
//! the server's working directory. The path's file name is the URI with
//! its slashes replaced (`untitled:Untitled-1`), a name no saved file has.

use std::path::{Path, PathBuf};

use tower_lsp_server::ls_types::{InitializeParams, Uri};

use crate::documents::uri_to_path;

/// The workspace folder, from `initialize`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Roots {
    folder: Option<PathBuf>,
    /// Every `file:` workspace folder (the first is `folder`).
    folders: Vec<PathBuf>,
}

fn file_path(uri: &Uri) -> Option<PathBuf> {
    let is_file = uri.scheme().as_str().eq_ignore_ascii_case("file");
    if is_file {
        uri.to_file_path().map(|p| p.into_owned())
    } else {
        None
    }
}

impl Roots {
    /// The first `file:` workspace folder, else the `file:` root URI.
    pub fn from_initialize(params: &InitializeParams) -> Roots {
        let folders: Vec<PathBuf> = (params.workspace_folders.iter().flatten())
            .filter_map(|f| file_path(&f.uri))
            .collect();
        #[allow(deprecated)] // `rootUri`: what clients without folders send
        let from_root = || params.root_uri.as_ref().and_then(file_path);
        let folder = folders.first().cloned().or_else(from_root);
        Roots {
            folders: if folders.is_empty() {
                folder.iter().cloned().collect()
            } else {
                folders
            },
            folder,
        }
    }

    /// A workspace whose folder is `folder`.
    pub fn with_folder(folder: PathBuf) -> Roots {
        Roots {
            folders: vec![folder.clone()],
            folder: Some(folder),
        }
    }

    /// Every workspace folder (where the walk up for `mimic.toml` stops,
    /// what the `root` and `allowRead` settings are relative to).
    pub fn folders(&self) -> &[PathBuf] {
        &self.folders
    }

    /// The workspace folder, if the client named one.
    pub fn folder(&self) -> Option<&Path> {
        self.folder.as_deref()
    }

    /// The path the analysis knows the document at `uri` by: a file's own
    /// path, else a path in the workspace folder (see the module docs).
    pub fn document_path(&self, uri: &Uri) -> PathBuf {
        if let Some(path) = file_path(uri) {
            return path;
        }
        let name: String = uri
            .as_str()
            .chars()
            .map(|c| if c == '/' || c == '\\' { '_' } else { c })
            .collect();
        match &self.folder {
            Some(folder) => folder.join(name),
            None => std::env::current_dir()
                .map(|d| d.join(&name))
                .unwrap_or_else(|_| uri_to_path(uri)),
        }
    }

    /// Whether `uri` names a file (the other documents' paths are made up).
    pub fn is_file(uri: &Uri) -> bool {
        file_path(uri).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn init(v: serde_json::Value) -> InitializeParams {
        serde_json::from_value(v).expect("initialize params")
    }

    #[test]
    fn folder_from_initialize() {
        let p = init(json!({
            "processId": null,
            "capabilities": {},
            "rootUri": "file:///root",
            "workspaceFolders": [
                { "uri": "untitled:x", "name": "x" },
                { "uri": "file:///work/face", "name": "face" },
                { "uri": "file:///work/other", "name": "other" }
            ]
        }));
        assert_eq!(
            Roots::from_initialize(&p).folder(),
            Some(Path::new("/work/face"))
        );
        assert_eq!(
            Roots::from_initialize(&p).folders(),
            [PathBuf::from("/work/face"), PathBuf::from("/work/other")]
        );
        let p = init(json!({ "processId": null, "capabilities": {}, "rootUri": "file:///root" }));
        assert_eq!(
            Roots::from_initialize(&p).folder(),
            Some(Path::new("/root"))
        );
        assert_eq!(
            Roots::from_initialize(&p).folders(),
            [PathBuf::from("/root")]
        );
        let p = init(json!({ "processId": null, "capabilities": {}, "rootUri": null }));
        assert_eq!(Roots::from_initialize(&p).folder(), None);
    }

    #[test]
    fn untitled_documents_live_in_the_folder() {
        let roots = Roots::with_folder(PathBuf::from("/work/face"));
        let untitled: Uri = "untitled:Untitled-1".parse().expect("uri");
        assert_eq!(
            roots.document_path(&untitled),
            PathBuf::from("/work/face/untitled:Untitled-1")
        );
        let nested: Uri = "untitled:/tmp/a.mimic".parse().expect("uri");
        assert_eq!(
            roots.document_path(&nested),
            PathBuf::from("/work/face/untitled:_tmp_a.mimic")
        );
        let file: Uri = "file:///tmp/a%20b/x.mimic".parse().expect("uri");
        assert_eq!(
            roots.document_path(&file),
            PathBuf::from("/tmp/a b/x.mimic")
        );
        assert!(Roots::is_file(&file) && !Roots::is_file(&untitled));
        let cwd = std::env::current_dir().expect("cwd");
        assert_eq!(
            Roots::default().document_path(&untitled),
            cwd.join("untitled:Untitled-1")
        );
    }
}
