//! The generated MIMIC program of the parse benchmarks: shared by
//! `crates/mimic-syntax/benches/parse.rs` and the comparison with taplo's
//! TOML parser (`crates/mimic-parse-bench`), so both measure the same text.

/// The paper's Table 2 program, the unit the generated programs repeat.
const TABLE2: &str = include_str!("../../../../examples/paper-table2.mimic");

/// A valid program of at least `size` bytes: definitions, then a `main`
/// whose parallel holds copies of Table 2's group with comments.
pub fn program(size: usize) -> String {
    let body = TABLE2
        .split_once("main")
        .map_or(TABLE2, |(_, body)| body)
        .trim();
    let mut text = String::with_capacity(size + TABLE2.len());
    text.push_str("defxpr smile \"smile.xpr\";\ndef blink { eyelid_left <in=0.1,hold=0,out=0.1,value=1>; }\nmain [\n");
    let mut copy = 0u32;
    while text.len() < size {
        copy += 1;
        text.push_str("  // copy ");
        text.push_str(&copy.to_string());
        text.push_str("\n  <left=");
        text.push_str(&(copy % 7).to_string());
        text.push_str(".5> ");
        text.push_str(body);
        text.push_str("\n  blink; smile <in=1,hold=2,out=1>;\n");
    }
    text.push_str("]\n");
    text
}
