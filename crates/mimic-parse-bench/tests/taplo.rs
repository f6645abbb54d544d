//! The generated TOML document is valid for taplo, and its tree is lossless.

use mimic_parse_bench::toml_document;

#[test]
fn taplo_parses_the_document_without_errors() {
    let text = toml_document(50_000);
    let parse = taplo::parser::parse(&text);
    assert!(
        parse.errors.is_empty(),
        "{:?}",
        &parse.errors[..parse.errors.len().min(3)]
    );
    let root = parse.into_syntax();
    assert_eq!(root.to_string(), text);
    let tables = root
        .descendants()
        .filter(|node| node.kind() == taplo::syntax::SyntaxKind::TABLE_ARRAY_HEADER)
        .count();
    assert!(tables > 10, "{tables} array-of-tables headers");
}

#[test]
fn the_document_means_what_it_says() {
    // taplo's DOM checks the values: every service is a table with its keys.
    let text = toml_document(5_000);
    let dom = taplo::parser::parse(&text).into_dom();
    assert!(dom.validate().is_ok());
    let services = dom.get("services");
    let services = services.as_table().expect("a table of services");
    assert!(services.entries().read().len() >= 4);
}
