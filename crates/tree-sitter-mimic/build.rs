//! Compiles the generated tree-sitter parser (C) that lives beside the grammar
//! in `syntax/tree-sitter-mimic/src`. The parser is committed, so neither the
//! tree-sitter CLI nor node is needed to build this crate.

use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let src = manifest.join("../../syntax/tree-sitter-mimic/src");
    let parser = src.join("parser.c");
    assert!(
        parser.exists(),
        "{} is missing: run `tree-sitter generate --abi 14` in syntax/tree-sitter-mimic",
        parser.display()
    );

    cc::Build::new()
        .std("c11")
        .include(&src)
        .file(&parser)
        // Generated code: its warnings are not ours to fix.
        .warnings(false)
        .flag_if_supported("-Wno-unused-parameter")
        .compile("tree-sitter-mimic-parser");

    println!("cargo:rerun-if-changed={}", parser.display());
    println!(
        "cargo:rerun-if-changed={}",
        src.join("tree_sitter/parser.h").display()
    );
}
