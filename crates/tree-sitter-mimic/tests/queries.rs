//! The editor queries compile against the grammar and capture what they
//! should: the canonical ones in syntax/tree-sitter-mimic/queries, their
//! Neovim copies, and the Helix variants.

mod common;

use std::collections::HashMap;

use common::{captures, mimic_files, query, repo_root};

const FIXTURE: &str = r#"// a comment
defxpr smile "smi\"le.xpr";
def blink { eyelid <in=0.1, bogus=2, value=LEVEL>; }
main <sin, overwrite> {
  [
    sin (0 1.5; 0.5 1;)
    blink <left>;
  ]
  /* block */
}
"#;

/// The capture names on the text of the `n`-th (1-based) occurrence of `needle`
/// in the fixture (captures of exactly that range).
fn names_at(caps: &[(String, String, usize, usize)], needle: &str, n: usize) -> Vec<String> {
    let start = FIXTURE
        .match_indices(needle)
        .nth(n - 1)
        .unwrap_or_else(|| panic!("{needle} #{n} not in fixture"))
        .0;
    let end = start + needle.len();
    caps.iter()
        .filter(|c| c.2 == start && c.3 == end)
        .map(|c| c.0.clone())
        .collect()
}

#[test]
fn highlight_query_captures_the_expected_names() {
    let q = query(tree_sitter_mimic::HIGHLIGHTS_QUERY);
    let caps = captures(&q, FIXTURE);
    let expect = [
        ("// a comment", 1, "comment"),
        ("defxpr", 1, "keyword.function"),
        ("smile", 1, "function"),
        ("\"smi\\\"le.xpr\"", 1, "string"),
        ("\\\"", 1, "string.escape"),
        (";", 1, "punctuation.delimiter"),
        ("def", 2, "keyword.function"), // the 1st "def" is part of "defxpr"
        ("blink", 1, "function"),
        ("{", 1, "punctuation.bracket"),
        ("eyelid", 1, "variable.member"),
        ("<", 1, "punctuation.bracket"),
        ("in", 2, "variable.parameter"), // the 1st "in" is part of "blink"
        ("=", 1, "operator"),
        ("0.1", 1, "number"),
        ("bogus", 1, "variable"),
        ("value", 1, "variable.parameter"),
        ("LEVEL", 1, "constant"),
        ("main", 1, "keyword"),
        ("sin", 1, "variable.parameter.builtin"),
        ("overwrite", 1, "variable.parameter.builtin"),
        ("sin", 2, "variable.member"),
        ("1.5", 1, "number"),
        ("0.5", 1, "number"),
        ("left", 1, "variable.parameter"),
        ("/* block */", 1, "comment"),
    ];
    let mut wrong = Vec::new();
    for (needle, n, name) in expect {
        let got = names_at(&caps, needle, n);
        if got != [name] {
            wrong.push(format!("`{needle}` #{n}: expected [{name}], got {got:?}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// No node gets two highlight captures, on the fixture and on every valid
/// program: the result must not depend on whether an editor lets the first
/// (Helix, tree-sitter-highlight) or the last (Neovim) pattern win.
#[test]
fn highlight_captures_do_not_overlap() {
    let mut sources = vec![FIXTURE.to_string()];
    for dir in ["examples", "tests/conformance/cases"] {
        for f in mimic_files(dir) {
            sources.push(std::fs::read_to_string(f).unwrap());
        }
    }
    for (label, text) in [
        ("canonical", tree_sitter_mimic::HIGHLIGHTS_QUERY.to_string()),
        ("helix", read("editors/helix/queries/mimic/highlights.scm")),
    ] {
        let q = query(&text);
        for source in &sources {
            let mut seen: HashMap<(usize, usize), Vec<String>> = HashMap::new();
            for (name, _, s, e) in captures(&q, source) {
                seen.entry((s, e)).or_default().push(name);
            }
            for ((s, e), names) in seen {
                assert!(
                    names.len() == 1,
                    "{label}: `{}` captured as {names:?}",
                    &source[s..e]
                );
            }
        }
    }
}

#[test]
fn every_identifier_is_highlighted() {
    let q = query(tree_sitter_mimic::HIGHLIGHTS_QUERY);
    let tree = common::parse(FIXTURE);
    let caps = captures(&q, FIXTURE);
    let mut missing = Vec::new();
    let mut stack = vec![tree.root_node()];
    while let Some(n) = stack.pop() {
        if matches!(n.kind(), "identifier" | "number" | "string")
            && !caps
                .iter()
                .any(|c| c.2 == n.start_byte() && c.3 == n.end_byte())
        {
            missing.push(FIXTURE[n.byte_range()].to_string());
        }
        let mut cursor = n.walk();
        stack.extend(n.children(&mut cursor));
    }
    assert!(missing.is_empty(), "not highlighted: {missing:?}");
}

#[test]
fn fold_indent_textobject_and_locals_queries_compile() {
    for src in [
        tree_sitter_mimic::FOLDS_QUERY,
        tree_sitter_mimic::INDENTS_QUERY,
        tree_sitter_mimic::TEXTOBJECTS_QUERY,
        tree_sitter_mimic::LOCALS_QUERY,
    ] {
        query(src);
    }
    let folds = captures(&query(tree_sitter_mimic::FOLDS_QUERY), FIXTURE);
    let folded: Vec<&str> = folds.iter().map(|c| &FIXTURE[c.2..c.3]).collect();
    assert!(
        folded.iter().any(|t| t.starts_with("<sin, overwrite> {")),
        "main's group folds: {folded:?}"
    );
    assert!(
        folded.iter().any(|t| t.starts_with('[')),
        "the parallel folds: {folded:?}"
    );
    let indents = captures(&query(tree_sitter_mimic::INDENTS_QUERY), FIXTURE);
    assert!(indents.iter().any(|c| c.0 == "indent.begin"));
    assert!(indents.iter().any(|c| c.0 == "indent.end" && c.1 == "}"));
}

fn read(path: &str) -> String {
    std::fs::read_to_string(repo_root().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// editors/nvim/queries/mimic holds copies (not symlinks, for Windows) of the
/// canonical queries.
#[test]
fn neovim_queries_are_copies_of_the_canonical_ones() {
    for name in ["highlights", "folds", "indents", "textobjects", "locals"] {
        let canonical = read(&format!("syntax/tree-sitter-mimic/queries/{name}.scm"));
        let copy = read(&format!("editors/nvim/queries/mimic/{name}.scm"));
        assert!(
            canonical == copy,
            "editors/nvim/queries/mimic/{name}.scm differs: cp syntax/tree-sitter-mimic/queries/*.scm editors/nvim/queries/mimic/"
        );
    }
}

#[test]
fn helix_queries_compile_and_use_helix_scopes() {
    let dir = repo_root().join("editors/helix/queries/mimic");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "scm") {
            query(&std::fs::read_to_string(&path).unwrap());
            n += 1;
        }
    }
    assert!(
        n >= 4,
        "expected highlights, indents, textobjects, locals in {}",
        dir.display()
    );

    let q = query(&read("editors/helix/queries/mimic/highlights.scm"));
    let caps = captures(&q, FIXTURE);
    assert_eq!(names_at(&caps, "main", 1), ["keyword"]);
    assert_eq!(names_at(&caps, "0.1", 1), ["constant.numeric"]);
    assert_eq!(names_at(&caps, "value", 1), ["variable.parameter"]);
    assert_eq!(names_at(&caps, "// a comment", 1), ["comment"]);
    // Helix theme scopes (https://docs.helix-editor.com/themes.html#scopes).
    let helix_scopes = [
        "keyword",
        "keyword.function",
        "function",
        "variable",
        "variable.builtin",
        "variable.parameter",
        "variable.other.member",
        "constant",
        "constant.numeric",
        "constant.character.escape",
        "string",
        "string.special.path",
        "comment",
        "operator",
        "punctuation.bracket",
        "punctuation.delimiter",
    ];
    for name in q.capture_names() {
        assert!(helix_scopes.contains(name), "@{name} is not a Helix scope");
    }
    let indents = query(&read("editors/helix/queries/mimic/indents.scm"));
    let names: Vec<&str> = indents.capture_names().to_vec();
    assert_eq!(names, ["indent", "outdent"]);
}
