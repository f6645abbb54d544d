//! Random edits of the examples through the host, then every feature at
//! random offsets (past the end and inside multi-byte characters too): no
//! panic, and offsets given back are on character boundaries.

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use mimic_ide::{AnalysisHost, FileId, PositionEncoding, Snapshot};
use mimic_tracks::output::Format;
use proptest::prelude::*;

/// The examples and conformance programs, each with a line of wide
/// characters in front.
fn corpus() -> &'static [String] {
    static CORPUS: OnceLock<Vec<String>> = OnceLock::new();
    CORPUS.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mut out = Vec::new();
        for dir in ["examples", "tests/conformance/cases"] {
            let mut paths: Vec<PathBuf> = std::fs::read_dir(root.join(dir))
                .into_iter()
                .flatten()
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|e| e == "mimic"))
                .collect();
            paths.sort();
            for path in paths {
                if let Ok(text) = std::fs::read_to_string(&path) {
                    out.push(format!("// é😀 ü\n{text}"));
                }
            }
        }
        out.push("defxpr x \"a.xpr\"\ndef m { jaw <in=1, value=k>; }\nmain <left=1> [ m <right>; x; jaw <min=0,max=1>; ]".into());
        out
    })
}

fn boundary(text: &str, offset: u32) -> bool {
    text.is_char_boundary(offset as usize)
}

/// Calls every feature of `snap` on `file` at `offsets`.
fn exercise(snap: &Snapshot, file: FileId, text: &str, offsets: &[u32]) {
    let len = text.len() as u32;
    let ok = |r: (u32, u32)| r.0 <= r.1 && r.1 <= len && boundary(text, r.0) && boundary(text, r.1);
    let index = snap.line_index(file).unwrap();
    for d in snap.diagnostics(file).unwrap() {
        assert!(ok(d.range), "{d:?}");
    }
    for t in snap.semantic_tokens(file).unwrap() {
        assert!(ok(t.range), "{t:?}");
    }
    for l in snap.code_lenses(file).unwrap() {
        assert!(ok(l.range));
    }
    snap.document_symbols(file).unwrap();
    for f in snap.folding_ranges(file).unwrap() {
        assert!(ok(f.range));
    }
    if let Some(edits) = snap.format(file, &Default::default()).unwrap() {
        for e in &edits {
            assert!(ok(e.range));
        }
    }
    snap.timeline(file, true).unwrap().ok();
    snap.timeline(file, false).unwrap().ok();
    snap.compile(file, Format::Json).unwrap().ok();
    snap.plot_svg(file).unwrap().ok();
    for (i, &raw) in offsets.iter().enumerate() {
        let offset = raw % (len + 8);
        let other = offsets[(i + 1) % offsets.len()] % (len + 8);
        for enc in [
            PositionEncoding::Utf8,
            PositionEncoding::Utf16,
            PositionEncoding::Utf32,
        ] {
            let (line, col) = index.position(offset, enc);
            let back = index.offset(line, col, enc).unwrap();
            assert!(boundary(text, back) && back <= len);
        }
        if let Some(h) = snap.hover(file, offset).unwrap() {
            assert!(ok(h.range), "{h:?}");
        }
        snap.completions(file, offset).unwrap();
        snap.goto_definition(file, offset).unwrap();
        snap.references(file, offset, true).unwrap();
        snap.document_highlights(file, offset).unwrap();
        if let Ok(range) = snap.prepare_rename(file, offset).unwrap() {
            assert!(ok(range));
        }
        snap.rename(file, offset, "renamed").unwrap().ok();
        snap.inlay_hints(file, (offset, other)).unwrap();
        snap.format_range(file, (offset, other), &Default::default())
            .unwrap();
        for a in snap
            .code_actions(file, (offset.min(other), offset.max(other)))
            .unwrap()
        {
            for (_, edits) in a.change.edits {
                for e in edits {
                    assert!(ok(e.range), "{e:?}");
                }
            }
        }
        for ranges in snap.selection_ranges(file, &[offset]).unwrap() {
            for r in ranges {
                assert!(ok(r));
            }
        }
    }
}

/// One edit: insert, delete or replace a few characters.
fn apply(text: &mut String, (at, op, piece): &(u32, u8, String)) {
    let mut at = (*at as usize) % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let mut end = at;
    for _ in 0..(op % 4) {
        match text[end..].chars().next() {
            Some(c) => end += c.len_utf8(),
            None => break,
        }
    }
    let replacement = if *op >= 4 { "" } else { piece.as_str() };
    text.replace_range(at..end, replacement);
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(96),
        ..ProptestConfig::default()
    })]

    #[test]
    fn features_never_panic(
        pick in any::<prop::sample::Index>(),
        edits in prop::collection::vec((any::<u32>(), 0u8..8, "[a-z<>{}\\[\\]();,=0-9 \"/*é😀\n\r.+-]{0,4}"), 0..8),
        offsets in prop::collection::vec(any::<u32>(), 6),
    ) {
        let programs = corpus();
        let mut text = pick.get(programs).clone();
        let mut host = AnalysisHost::new();
        let dir = PathBuf::from("/mimic-robustness");
        host.set_file_text(&dir.join("a.xpr"), Arc::from("jaw 0.5\n"));
        let path = dir.join("p.mimic");
        let file = host.set_file_text(&path, Arc::from(text.as_str()));
        // Some edits one after the other, with snapshots in between.
        for edit in &edits {
            apply(&mut text, edit);
            host.set_file_text(&path, Arc::from(text.as_str()));
        }
        let snap = host.snapshot();
        exercise(&snap, file, &text, &offsets);

        // Edits of the expression file and the project file.
        let mut xpr = String::from("jaw 0.5\n# c\nbrow 1\n");
        let mut toml = String::from("profile = \"paper\"\n[constants]\nk = 1\n");
        for edit in &edits {
            apply(&mut xpr, edit);
            apply(&mut toml, edit);
        }
        let xpr_file = host.set_file_text(&dir.join("a.xpr"), Arc::from(xpr.as_str()));
        let toml_file = host.set_file_text(&dir.join("mimic.toml"), Arc::from(toml.as_str()));
        let snap = host.snapshot();
        exercise(&snap, file, &text, &offsets);
        exercise(&snap, xpr_file, &xpr, &offsets);
        exercise(&snap, toml_file, &toml, &offsets);
    }
}
