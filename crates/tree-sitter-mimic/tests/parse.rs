//! Every valid program (the examples and the conformance suite) parses with no
//! ERROR or MISSING node, the tree is lossless, and broken input still yields a
//! tree for the rest of the file.

mod common;

use common::{mimic_files, parse, problems};

fn check_valid(dir: &str, at_least: usize) {
    let files = mimic_files(dir);
    assert!(
        files.len() >= at_least,
        "expected at least {at_least} programs in {dir}, found {}",
        files.len()
    );
    let mut failures = Vec::new();
    for path in &files {
        let source = std::fs::read_to_string(path).unwrap();
        let tree = parse(&source);
        let root = tree.root_node();
        // Lossless: the root spans the whole file.
        assert_eq!(
            root.end_byte(),
            source.len(),
            "{}: tree does not cover the file",
            path.display()
        );
        for p in problems(&tree, &source) {
            failures.push(format!("{}:{p}", path.display()));
        }
        assert!(
            root.named_child_count() > 0,
            "{}: empty tree",
            path.display()
        );
    }
    assert!(
        failures.is_empty(),
        "syntax errors in valid programs:\n{}",
        failures.join("\n")
    );
}

#[test]
fn examples_parse_without_errors() {
    check_valid("examples", 2);
}

#[test]
fn conformance_cases_parse_without_errors() {
    check_valid("tests/conformance/cases", 40);
}

#[test]
fn crlf_and_lf_give_the_same_tree() {
    let lf = "def m { jaw <in=1,\n value=2>; }\nmain {\n  m;\n  jaw (0 1;\n 0 1;)\n}\n";
    let crlf = lf.replace('\n', "\r\n");
    let a = parse(lf);
    let b = parse(&crlf);
    assert!(!b.root_node().has_error());
    assert_eq!(a.root_node().to_sexp(), b.root_node().to_sexp());
}

#[test]
fn structure_of_a_small_program() {
    let source =
        r#"defxpr s "s.xpr"; def m [ a; ] main <left=1> { m <right>; <sin> [ b (0 1; 0 2;) ] }"#;
    let tree = parse(source);
    assert_eq!(
        tree.root_node().to_sexp(),
        "(source_file \
           (expression_definition name: (identifier) file: (string (string_content))) \
           (macro_definition name: (identifier) body: (parallel (action name: (identifier)))) \
           (main body: (sequence \
             parameters: (parameters (parameter name: (identifier) value: (number))) \
             (action name: (identifier) parameters: (parameters (parameter name: (identifier)))) \
             (parallel parameters: (parameters (parameter name: (identifier))) \
               (keyframe_action name: (identifier) keyframes: (keyframes \
                 times: (times (number) (number)) values: (values (number) (number))))))))"
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    );
}

/// Broken input (spec section 2: a missing `;`, `>` or `}`, a stray token, an
/// unterminated comment, an empty file): a tree with an error where it is, and
/// the rest of the file still parsed.
#[test]
fn recovers_from_errors() {
    let cases = [
        ("missing ;", "main { jaw <in=1> eye; tail; }"),
        ("missing >", "main { jaw <in=1, out=2 ; eye; tail; }"),
        ("missing }", "def m { jaw; \nmain { tail; }"),
        ("stray token", "main { jaw ; ] eye; tail; }"),
        ("stray character", "main { jaw ; $ tail; }"),
        ("unclosed keyframes", "main { jaw (0 1; 0 1;\n tail; }"),
        ("invalid escape", "defxpr x \"a\\n.xpr\"\nmain { tail; }"),
    ];
    for (what, source) in cases {
        let tree = parse(source);
        let root = tree.root_node();
        assert!(root.has_error(), "{what}: no error reported in `{source}`");
        assert_eq!(
            root.end_byte(),
            source.len(),
            "{what}: tree is not lossless"
        );
        // The action `tail` after the error is still an action in the tree.
        let sexp_has_tail = contains_action(root, source, "tail");
        assert!(
            sexp_has_tail,
            "{what}: `tail` lost after the error: {}",
            root.to_sexp()
        );
    }
    // Errors that recovery cannot localise as well: still an error, still lossless.
    for source in [
        "main { jaw (0 1; 0 1) tail; }",
        "defxpr x
main { a; }",
        "main { jaw <in=1",
    ] {
        let tree = parse(source);
        assert!(tree.root_node().has_error(), "no error in `{source}`");
        assert_eq!(tree.root_node().end_byte(), source.len());
    }
}

#[test]
fn accepts_what_the_compiler_reports_semantically() {
    // Parsed cleanly so that the editor highlights them; the compiler reports them.
    for source in [
        "",
        "// only a comment",
        "main { }",
        "main < > [ ]",
        "main { a; } def a { b; }",
        "defxpr x x.xpr\nmain { x; }",
        "main { a; } /* unterminated\n main { }",
    ] {
        let tree = parse(source);
        assert!(
            problems(&tree, source).is_empty(),
            "`{source}`: {}",
            tree.root_node().to_sexp()
        );
    }
}

fn contains_action(node: tree_sitter::Node, source: &str, name: &str) -> bool {
    if node.kind() == "action"
        && node
            .child_by_field_name("name")
            .is_some_and(|n| &source[n.byte_range()] == name)
    {
        return true;
    }
    let mut cursor = node.walk();
    node.children(&mut cursor)
        .any(|c| contains_action(c, source, name))
}
