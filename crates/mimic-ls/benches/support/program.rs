//! The generated program of the latency benchmark and its edits.
//!
//! `generate(lines)`: a valid program without a profile (so no range
//! checks) of about `lines` lines: two macros, `blink` and `nod`, and one
//! `main` sequence of parallel blocks of seven lines (a fade of `jaw` with
//! a level that varies, an oscillation of `eyelid_right`, a use of
//! `blink`, keyframes of `head_rot_x`). One block in fourteen also uses
//! `nod`, so that a 100,000-line program uses it 1,000 times. A block
//! lasts 0.2 s, so the 100,000-line program is about 48 minutes long and
//! compiles under the default sample limit.

/// An edit of a text: the byte range replaced and the new text.
type Edit = fn(&str, bool) -> ((usize, usize), String);

/// One kind of edit: where it goes, and what it types and undoes.
pub struct EditKind {
    /// Its name in the report.
    pub name: &'static str,
    /// The edit (byte range of the current text, new text); `undo` gives
    /// the edit that restores the text.
    edit: Edit,
}

impl EditKind {
    /// The edit to send to `text`: the change, or (`undo`) its reversal.
    pub fn edit(&self, text: &str, undo: bool) -> ((usize, usize), String) {
        (self.edit)(text, undo)
    }
}

/// The offset just after the `n`-th (from the end when `from_end`)
/// occurrence of `needle`.
fn after(text: &str, needle: &str, n: usize, from_end: bool) -> usize {
    let found: Vec<usize> = text.match_indices(needle).map(|(i, _)| i).collect();
    let i = if from_end {
        found[found.len() - 1 - n]
    } else {
        found[n.min(found.len() - 1)]
    };
    i + needle.len()
}

/// The middle block's marker.
fn middle(text: &str) -> usize {
    let blocks = text.matches("// block ").count();
    text.find(&format!("// block {}\n", blocks / 2))
        .unwrap_or(0)
}

/// Types `5` at `at`, or deletes it again.
fn digit(at: usize, undo: bool) -> ((usize, usize), String) {
    if undo {
        ((at, at + 1), String::new())
    } else {
        ((at, at), "5".to_owned())
    }
}

const LEVEL: &str = "value=0.3";
const ADDED: &str = "    jaw <in=0.1,value=0.2>;\n";

/// The edits of the benchmark.
pub const EDITS: [EditKind; 7] = [
    EditKind {
        name: "start (a level)",
        edit: |t, undo| digit(after(t, LEVEL, 0, false) + 1, undo),
    },
    EditKind {
        name: "middle (a level)",
        edit: |t, undo| {
            let m = middle(t);
            digit(m + t[m..].find(LEVEL).unwrap_or(0) + LEVEL.len() + 1, undo)
        },
    },
    EditKind {
        name: "end (a level)",
        edit: |t, undo| digit(after(t, LEVEL, 0, true) + 1, undo),
    },
    EditKind {
        name: "inside a leaf number",
        // `0 0.1 0;` of the middle block's keyframes: `0.1` → `0.51`.
        edit: |t, undo| {
            let m = middle(t);
            digit(m + t[m..].find(" 0.").unwrap_or(0) + 3, undo)
        },
    },
    EditKind {
        name: "adding a line",
        edit: |t, undo| {
            let m = middle(t);
            let at = m + t[m..].find("    blink;\n").unwrap_or(0) + "    blink;\n".len();
            if undo {
                ((at, at + ADDED.len()), String::new())
            } else {
                ((at, at), ADDED.to_owned())
            }
        },
    },
    EditKind {
        name: "deleting a whole group",
        // The middle block's `[ … ]`, deleted, then pasted back.
        edit: |t, undo| {
            let mut deleted = DELETED.lock().unwrap_or_else(|e| e.into_inner());
            match deleted.take() {
                Some((start, group)) if undo => ((start, start), group),
                _ => {
                    let m = middle(t);
                    let end = m + t[m..].find("\n  ]\n").unwrap_or(0) + "\n  ]\n".len();
                    let start = m - "  [ ".len();
                    *deleted = Some((start, t[start..end].to_owned()));
                    ((start, end), String::new())
                }
            }
        },
    },
    EditKind {
        name: "inside `nod` (used 1,000×)",
        edit: |t, undo| {
            digit(
                after(t, "def nod { head_rot_x <in=0.2,out=0.2,value=0.", 0, false),
                undo,
            )
        },
    },
];

/// The group deleted last, with its offset.
static DELETED: std::sync::Mutex<Option<(usize, String)>> = std::sync::Mutex::new(None);

/// The text of block `i`.
pub fn block(i: usize) -> String {
    let nod = if i.is_multiple_of(14) {
        "    nod;\n"
    } else {
        ""
    };
    format!(
        "  [ // block {i}\n    jaw <in=0.05,hold=0.1,out=0.05,value=0.3{d}>;\n    \
         eyelid_right <min=0.1,max=0.2,period=2>;\n    blink;\n{nod}    \
         head_rot_x ( 0 0.1 0.2;\n                 0 0.1 0; )\n  ]\n",
        d = i % 10
    )
}

/// A valid program of about `lines` lines.
pub fn generate(lines: usize) -> String {
    let mut s = String::from(
        "// Generated for the latency benchmark.\n\
         def blink { eyelid_left <in=0.05,hold=0.05,out=0.05,value=1>; }\n\
         def nod { head_rot_x <in=0.2,out=0.2,value=0.3>; }\n\
         main {\n",
    );
    let mut count = 4;
    let mut i = 0;
    while count + 9 < lines {
        let b = block(i);
        count += b.matches('\n').count();
        s.push_str(&b);
        i += 1;
    }
    s.push_str("}\n");
    s
}
