//! The generated program of the IDE benchmarks and of the `edit_cost`
//! example, with the three edits they measure.

/// The paper's Table 2 program, the unit the generated program repeats.
const TABLE2: &str = include_str!("../../../../examples/paper-table2.mimic");

/// A valid program of about `lines` lines: two macros, then a `main`
/// parallel of copies of Table 2's group with comments and macro uses (in
/// parallel, so that the program lasts minutes, not hours, and stays under
/// the sample limit).
pub fn program(lines: usize) -> String {
    let body = TABLE2.split_once("main").map_or(TABLE2, |(_, b)| b);
    let body = body.split_once("\n\n//").map_or(body, |(b, _)| b).trim();
    let mut text = String::from(
        "def blink { eyelid_left <in=0.1, hold=0, out=0.1, value=1>; }\n\
         def nod {\n  jaw <in=0.2, hold=0.1, out=0.2, value=0.3>;\n  brow <in=0.1, out=0.1, value=0.5>;\n}\n\
         main [\n",
    );
    let mut copy = 0;
    while text.lines().count() < lines {
        copy += 1;
        text.push_str(&format!("  // copy {copy}\n  <left={}.5> ", copy % 7));
        text.push_str(body);
        text.push_str("\n  blink;\n  nod;\n");
    }
    text.push_str("]\n");
    text
}

/// Where an edit falls.
#[derive(Copy, Clone, Debug)]
pub enum Edit {
    /// A digit of a level inside the definition `nod`: `value=0.3` ↔ `0.4`.
    InDef,
    /// A digit of a level in the middle of `main`: `value=0.1` ↔ `0.2`.
    InMain,
    /// A space added after a `;` in the middle of `main`.
    Whitespace,
}

impl Edit {
    /// Every kind of edit.
    pub const ALL: [Edit; 3] = [Edit::InDef, Edit::InMain, Edit::Whitespace];

    /// The name used in benchmark ids.
    pub fn name(self) -> &'static str {
        match self {
            Edit::InDef => "def",
            Edit::InMain => "main",
            Edit::Whitespace => "whitespace",
        }
    }

    /// `text` with this edit applied.
    pub fn apply(self, text: &str) -> String {
        let middle = text.len() / 2;
        let mut edited = text.to_string();
        match self {
            Edit::InDef => {
                let at = text.find("value=0.3").map_or(0, |i| i + "value=0.".len());
                edited.replace_range(at..at + 1, "4");
            }
            Edit::InMain => {
                let at = text[middle..]
                    .find("value=0.1")
                    .map_or(middle, |i| middle + i + "value=0.".len());
                edited.replace_range(at..at + 1, "2");
            }
            Edit::Whitespace => {
                let at = text[middle..]
                    .find(";\n")
                    .map_or(middle, |i| middle + i + 1);
                edited.insert(at, ' ');
            }
        }
        edited
    }
}
