//! Fuzzes `mimic_syntax::parse`: it must never panic, the tree must be
//! lossless, and every error range must lie inside the text.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mimic_syntax::TextSize;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let parse = mimic_syntax::parse(&text);
    assert_eq!(parse.syntax_node().to_string(), text);
    let len = TextSize::of(&*text);
    for error in parse.errors() {
        assert!(error.range.end() <= len, "{error} outside the text");
        assert!(text.is_char_boundary(error.range.start().into()));
        assert!(text.is_char_boundary(error.range.end().into()));
    }
    // The typed API must not panic either.
    let file = parse.tree();
    for definition in file.definitions() {
        let _ = definition.name();
    }
    if let Some(group) = file.main().and_then(|main| main.group()) {
        for action in group.actions() {
            let _ = action.params().map(|p| p.params().count());
        }
    }
});
