use mimic_ide::{Fold, FoldKind, LineIndex, SemanticToken, SemanticTokenKind};
use tower_lsp_server::ls_types::{self as lsp, Position, PositionEncodingKind, Range};

use super::*;

fn pos(line: u32, character: u32) -> Position {
    Position::new(line, character)
}

/// "é" is 2 bytes / 1 unit, "😀" 4 bytes / 2 units, "中" 3 bytes / 1 unit.
const TEXT: &str = "a é😀b\r\n中x\rlast\n";

#[test]
fn negotiation() {
    assert_eq!(Encoding::negotiate(None), Encoding::Utf16);
    let offered = [PositionEncodingKind::UTF16];
    assert_eq!(Encoding::negotiate(Some(&offered)), Encoding::Utf16);
    let offered = [PositionEncodingKind::UTF16, PositionEncodingKind::UTF8];
    assert_eq!(Encoding::negotiate(Some(&offered)), Encoding::Utf8);
    assert_eq!(Encoding::Utf8.kind(), PositionEncodingKind::UTF8);
    let offered = [PositionEncodingKind::UTF16, PositionEncodingKind::UTF32];
    assert_eq!(Encoding::negotiate(Some(&offered)), Encoding::Utf32);
    assert_eq!(Encoding::Utf32.kind(), PositionEncodingKind::UTF32);
}

#[test]
fn offsets_to_positions_utf32() {
    let index = LineIndex::lsp(TEXT);
    let e = Encoding::Utf32;
    assert_eq!(offset_to_position(&index, 4, e), pos(0, 3)); // 😀 is one
    assert_eq!(offset_to_position(&index, 8, e), pos(0, 4));
    assert_eq!(offset_to_position(&index, 14, e), pos(1, 1));
    assert_eq!(position_to_offset(&index, pos(0, 4), e), 8);
    assert_eq!(position_to_offset(&index, pos(1, 1), e), 14);
}

#[test]
fn tokens_delta_replaces_between_prefix_and_suffix() {
    let t = |n: u32| lsp::SemanticToken {
        delta_line: n,
        delta_start: 0,
        length: 1,
        token_type: 0,
        token_modifiers_bitset: 0,
    };
    let old = vec![t(0), t(1), t(2), t(3)];
    let new = vec![t(0), t(1), t(9), t(9), t(3)];
    let edits = tokens_delta(&old, &new);
    assert_eq!(edits.len(), 1);
    assert_eq!((edits[0].start, edits[0].delete_count), (10, 5));
    assert_eq!(edits[0].data.as_deref(), Some(&[t(9), t(9)][..]));
    assert!(tokens_delta(&old, &old).is_empty());
    // Applying the edit to the old integers gives the new ones.
    let flat = |v: &[lsp::SemanticToken]| -> Vec<u32> {
        v.iter()
            .flat_map(|t| {
                [
                    t.delta_line,
                    t.delta_start,
                    t.length,
                    t.token_type,
                    t.token_modifiers_bitset,
                ]
            })
            .collect()
    };
    let shorter = vec![t(0), t(3)];
    for target in [&new, &shorter, &vec![]] {
        let mut ints = flat(&old);
        for e in tokens_delta(&old, target) {
            let data = flat(e.data.as_deref().unwrap_or(&[]));
            let s = e.start as usize;
            ints.splice(s..s + e.delete_count as usize, data);
        }
        assert_eq!(ints, flat(target));
    }
}

#[test]
fn offsets_to_positions_utf16() {
    let index = LineIndex::lsp(TEXT);
    let e = Encoding::Utf16;
    assert_eq!(offset_to_position(&index, 0, e), pos(0, 0));
    assert_eq!(offset_to_position(&index, 2, e), pos(0, 2)); // é
    assert_eq!(offset_to_position(&index, 4, e), pos(0, 3)); // 😀
    assert_eq!(offset_to_position(&index, 8, e), pos(0, 5)); // b
    assert_eq!(offset_to_position(&index, 9, e), pos(0, 6)); // \r
    assert_eq!(offset_to_position(&index, 11, e), pos(1, 0)); // 中
    assert_eq!(offset_to_position(&index, 14, e), pos(1, 1)); // x
    assert_eq!(offset_to_position(&index, 16, e), pos(2, 0)); // after a lone CR
    assert_eq!(offset_to_position(&index, 21, e), pos(3, 0)); // end
    assert_eq!(offset_to_position(&index, 999, e), pos(3, 0)); // clamped
    // Inside the emoji: the emoji's start.
    assert_eq!(offset_to_position(&index, 6, e), pos(0, 3));
}

#[test]
fn offsets_to_positions_utf8() {
    let index = LineIndex::lsp(TEXT);
    let e = Encoding::Utf8;
    assert_eq!(offset_to_position(&index, 4, e), pos(0, 4));
    assert_eq!(offset_to_position(&index, 8, e), pos(0, 8));
    assert_eq!(offset_to_position(&index, 14, e), pos(1, 3));
    assert_eq!(offset_to_position(&index, 17, e), pos(2, 1));
}

#[test]
fn positions_to_offsets() {
    let index = LineIndex::lsp(TEXT);
    let u16 = Encoding::Utf16;
    assert_eq!(position_to_offset(&index, pos(0, 5), u16), 8);
    assert_eq!(position_to_offset(&index, pos(0, 4), u16), 4); // inside the surrogate pair
    assert_eq!(position_to_offset(&index, pos(0, 99), u16), 9); // clamped before CRLF
    assert_eq!(position_to_offset(&index, pos(1, 1), u16), 14);
    assert_eq!(position_to_offset(&index, pos(1, 9), u16), 15); // before lone CR
    assert_eq!(position_to_offset(&index, pos(2, 4), u16), 20);
    assert_eq!(position_to_offset(&index, pos(3, 0), u16), 21);
    assert_eq!(position_to_offset(&index, pos(9, 9), u16), 21);
    let u8 = Encoding::Utf8;
    assert_eq!(position_to_offset(&index, pos(0, 8), u8), 8);
    assert_eq!(position_to_offset(&index, pos(0, 6), u8), 4); // inside the emoji
    assert_eq!(position_to_offset(&index, pos(1, 3), u8), 14);
}

#[test]
fn round_trips_every_char_boundary() {
    let text = "x 😀\r\n// é 中 🎉🎉\n\r\n\rend";
    let index = LineIndex::lsp(text);
    for enc in [Encoding::Utf8, Encoding::Utf16, Encoding::Utf32] {
        for (i, _) in text.char_indices() {
            if text[..i].ends_with('\r') && text[i..].starts_with('\n') {
                continue; // inside a CRLF: not a position of its own
            }
            let p = offset_to_position(&index, i as u32, enc);
            assert_eq!(
                position_to_offset(&index, p, enc),
                i as u32,
                "{enc:?} at {i}"
            );
        }
    }
}

#[test]
fn ranges_are_ordered_and_clamped() {
    let index = LineIndex::lsp("ab\ncd");
    let r = Range::new(pos(1, 1), pos(0, 1));
    assert_eq!(offset_range(&index, r, Encoding::Utf16), (1, 4));
    assert_eq!(
        range(&index, (4, 1), Encoding::Utf8),
        Range::new(pos(0, 1), pos(1, 1))
    );
}

fn token(s: u32, e: u32, kind: SemanticTokenKind) -> SemanticToken {
    SemanticToken {
        range: (s, e),
        kind,
        declaration: false,
    }
}

#[test]
fn semantic_tokens_relative_and_split() {
    // "def 😀x" then a block comment over two lines (CRLF), then a number.
    let text = "def b {\r\n/* 😀\r\nz */ 1\r\n";
    let index = LineIndex::lsp(text);
    let tokens = vec![
        token(23, 24, SemanticTokenKind::Number),
        token(0, 3, SemanticTokenKind::Keyword),
        SemanticToken {
            range: (4, 5),
            kind: SemanticTokenKind::Macro,
            declaration: true,
        },
        token(9, 22, SemanticTokenKind::Comment),
        token(10, 11, SemanticTokenKind::Comment), // overlaps: dropped
    ];
    let got: Vec<[u32; 5]> = semantic_tokens(&index, tokens.clone(), Encoding::Utf16, None)
        .iter()
        .map(|t| {
            [
                t.delta_line,
                t.delta_start,
                t.length,
                t.token_type,
                t.token_modifiers_bitset,
            ]
        })
        .collect();
    assert_eq!(
        got,
        vec![
            [0, 0, 3, 0, 0],
            [0, 4, 1, 1, 1],
            [1, 0, 5, 7, 0], // "/* 😀" is 5 UTF-16 units
            [1, 0, 4, 7, 0], // "z */"
            [0, 5, 1, 5, 0],
        ]
    );
    let utf8: Vec<u32> = semantic_tokens(&index, tokens.clone(), Encoding::Utf8, None)
        .iter()
        .map(|t| t.length)
        .collect();
    assert_eq!(utf8, vec![3, 1, 7, 4, 1]);
    // Range: only the second line's part of the comment and what follows.
    let within = semantic_tokens(&index, tokens, Encoding::Utf16, Some((16, 30)));
    assert_eq!(within.len(), 3);
    assert_eq!((within[0].delta_line, within[0].length), (1, 5));
}

#[test]
fn folds_keep_closing_brackets_visible() {
    let text = "main {\n  [\n    jaw;\n  ]\n}\n/* a\n b */\n";
    let index = LineIndex::lsp(text);
    let main = Fold {
        range: (5, 25),
        kind: FoldKind::Region,
    };
    let f = folding_range(&index, text, &main, Encoding::Utf16).expect("fold");
    assert_eq!((f.start_line, f.end_line), (0, 3));
    let comment = Fold {
        range: (26, 37),
        kind: FoldKind::Comment,
    };
    let f = folding_range(&index, text, &comment, Encoding::Utf16).expect("fold");
    assert_eq!((f.start_line, f.end_line), (5, 6));
    let one_line = Fold {
        range: (0, 4),
        kind: FoldKind::Region,
    };
    assert!(folding_range(&index, text, &one_line, Encoding::Utf16).is_none());
}

#[test]
fn snippets_without_support() {
    assert_eq!(strip_snippet("hold=${1:0}"), "hold=0");
    assert_eq!(strip_snippet("jaw <in=$1,out=$2>;$0"), "jaw <in=,out=>;");
    assert_eq!(strip_snippet("a\\$b"), "a$b");
}

#[test]
fn selection_ranges_nest_innermost_first() {
    let index = LineIndex::lsp("main { jaw; }");
    let sel = selection_range(
        &index,
        &[(7, 10), (5, 13), (0, 13)],
        pos(0, 8),
        Encoding::Utf16,
    );
    assert_eq!(sel.range, Range::new(pos(0, 7), pos(0, 10)));
    let parent = sel.parent.expect("parent");
    assert_eq!(parent.range, Range::new(pos(0, 5), pos(0, 13)));
    assert_eq!(parent.parent.expect("grandparent").range.end, pos(0, 13));
    let empty = selection_range(&index, &[], pos(0, 2), Encoding::Utf16);
    assert_eq!(empty.range, Range::new(pos(0, 2), pos(0, 2)));
}
