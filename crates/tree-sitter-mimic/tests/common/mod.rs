//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use streaming_iterator::StreamingIterator;
use tree_sitter::{Node, Parser, Query, QueryCursor, Tree};

/// The repository root (two levels above this crate).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn parse(source: &str) -> Tree {
    let mut parser = Parser::new();
    parser
        .set_language(&tree_sitter_mimic::language())
        .expect("language loads");
    parser.parse(source, None).expect("parser returns a tree")
}

/// Every ERROR or MISSING node, as "line:col KIND `text`" (1-based).
pub fn problems(tree: &Tree, source: &str) -> Vec<String> {
    let mut out = Vec::new();
    collect(tree.root_node(), source, &mut out);
    out
}

fn collect(node: Node, source: &str, out: &mut Vec<String>) {
    if node.is_error() || node.is_missing() {
        let p = node.start_position();
        let what = if node.is_missing() {
            "MISSING"
        } else {
            "ERROR"
        };
        let text = &source[node.byte_range()];
        out.push(format!(
            "{}:{} {what} {} `{text}`",
            p.row + 1,
            p.column + 1,
            node.kind()
        ));
    }
    let mut cursor = node.walk();
    for child in node.children(&mut cursor) {
        collect(child, source, out);
    }
}

/// The `.mimic` files of a folder of the repository, sorted.
pub fn mimic_files(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo_root().join(dir))
        .unwrap_or_else(|e| panic!("cannot read {dir}: {e}"))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "mimic"))
        .collect();
    files.sort();
    files
}

pub fn query(source: &str) -> Query {
    Query::new(&tree_sitter_mimic::language(), source)
        .unwrap_or_else(|e| panic!("query does not compile: {e}\n{source}"))
}

/// All captures of `query` on `source`, in document order:
/// (capture name, captured text, byte range start, byte range end).
pub fn captures(query: &Query, source: &str) -> Vec<(String, String, usize, usize)> {
    let tree = parse(source);
    let mut cursor = QueryCursor::new();
    let mut it = cursor.captures(query, tree.root_node(), source.as_bytes());
    let mut out = Vec::new();
    while let Some((m, i)) = it.next() {
        let c = m.captures()[*i];
        let name = query.capture_names()[c.index as usize].to_string();
        let r = c.node.byte_range();
        out.push((name, source[r.clone()].to_string(), r.start, r.end));
    }
    out
}
