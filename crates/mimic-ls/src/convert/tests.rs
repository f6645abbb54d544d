use mimic_ide::{Fold, FoldKind, SemanticToken, SemanticTokenKind};
use ropey::Rope;
use tower_lsp_server::ls_types::{Position, PositionEncodingKind, Range};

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
}

#[test]
fn offsets_to_positions_utf16() {
    let rope = Rope::from_str(TEXT);
    let e = Encoding::Utf16;
    assert_eq!(offset_to_position(&rope, 0, e), pos(0, 0));
    assert_eq!(offset_to_position(&rope, 2, e), pos(0, 2)); // é
    assert_eq!(offset_to_position(&rope, 4, e), pos(0, 3)); // 😀
    assert_eq!(offset_to_position(&rope, 8, e), pos(0, 5)); // b
    assert_eq!(offset_to_position(&rope, 9, e), pos(0, 6)); // \r
    assert_eq!(offset_to_position(&rope, 11, e), pos(1, 0)); // 中
    assert_eq!(offset_to_position(&rope, 14, e), pos(1, 1)); // x
    assert_eq!(offset_to_position(&rope, 16, e), pos(2, 0)); // after a lone CR
    assert_eq!(offset_to_position(&rope, 21, e), pos(3, 0)); // end
    assert_eq!(offset_to_position(&rope, 999, e), pos(3, 0)); // clamped
    // Inside the emoji: the emoji's start.
    assert_eq!(offset_to_position(&rope, 6, e), pos(0, 3));
}

#[test]
fn offsets_to_positions_utf8() {
    let rope = Rope::from_str(TEXT);
    let e = Encoding::Utf8;
    assert_eq!(offset_to_position(&rope, 4, e), pos(0, 4));
    assert_eq!(offset_to_position(&rope, 8, e), pos(0, 8));
    assert_eq!(offset_to_position(&rope, 14, e), pos(1, 3));
    assert_eq!(offset_to_position(&rope, 17, e), pos(2, 1));
}

#[test]
fn positions_to_offsets() {
    let rope = Rope::from_str(TEXT);
    let u16 = Encoding::Utf16;
    assert_eq!(position_to_offset(&rope, pos(0, 5), u16), 8);
    assert_eq!(position_to_offset(&rope, pos(0, 4), u16), 4); // inside the surrogate pair
    assert_eq!(position_to_offset(&rope, pos(0, 99), u16), 9); // clamped before CRLF
    assert_eq!(position_to_offset(&rope, pos(1, 1), u16), 14);
    assert_eq!(position_to_offset(&rope, pos(1, 9), u16), 15); // before lone CR
    assert_eq!(position_to_offset(&rope, pos(2, 4), u16), 20);
    assert_eq!(position_to_offset(&rope, pos(3, 0), u16), 21);
    assert_eq!(position_to_offset(&rope, pos(9, 9), u16), 21);
    let u8 = Encoding::Utf8;
    assert_eq!(position_to_offset(&rope, pos(0, 8), u8), 8);
    assert_eq!(position_to_offset(&rope, pos(0, 6), u8), 4); // inside the emoji
    assert_eq!(position_to_offset(&rope, pos(1, 3), u8), 14);
}

#[test]
fn round_trips_every_char_boundary() {
    let text = "x 😀\r\n// é 中 🎉🎉\n\r\n\rend";
    let rope = Rope::from_str(text);
    for enc in [Encoding::Utf8, Encoding::Utf16] {
        for (i, _) in text.char_indices() {
            if text[..i].ends_with('\r') && text[i..].starts_with('\n') {
                continue; // inside a CRLF: not a position of its own
            }
            let p = offset_to_position(&rope, i as u32, enc);
            assert_eq!(
                position_to_offset(&rope, p, enc),
                i as u32,
                "{enc:?} at {i}"
            );
        }
    }
}

#[test]
fn ranges_are_ordered_and_clamped() {
    let rope = Rope::from_str("ab\ncd");
    let r = Range::new(pos(1, 1), pos(0, 1));
    assert_eq!(offset_range(&rope, r, Encoding::Utf16), (1, 4));
    assert_eq!(char_range(&rope, r, Encoding::Utf16), 1..4);
    assert_eq!(
        range(&rope, (4, 1), Encoding::Utf8),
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
    let rope = Rope::from_str(text);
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
    let got: Vec<[u32; 5]> = semantic_tokens(&rope, tokens.clone(), Encoding::Utf16, None)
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
    let utf8: Vec<u32> = semantic_tokens(&rope, tokens.clone(), Encoding::Utf8, None)
        .iter()
        .map(|t| t.length)
        .collect();
    assert_eq!(utf8, vec![3, 1, 7, 4, 1]);
    // Range: only the second line's part of the comment and what follows.
    let within = semantic_tokens(&rope, tokens, Encoding::Utf16, Some((16, 30)));
    assert_eq!(within.len(), 3);
    assert_eq!((within[0].delta_line, within[0].length), (1, 5));
}

#[test]
fn folds_keep_closing_brackets_visible() {
    let text = "main {\n  [\n    jaw;\n  ]\n}\n/* a\n b */\n";
    let rope = Rope::from_str(text);
    let main = Fold {
        range: (5, 25),
        kind: FoldKind::Region,
    };
    let f = folding_range(&rope, &main, Encoding::Utf16).expect("fold");
    assert_eq!((f.start_line, f.end_line), (0, 3));
    let comment = Fold {
        range: (26, 37),
        kind: FoldKind::Comment,
    };
    let f = folding_range(&rope, &comment, Encoding::Utf16).expect("fold");
    assert_eq!((f.start_line, f.end_line), (5, 6));
    let one_line = Fold {
        range: (0, 4),
        kind: FoldKind::Region,
    };
    assert!(folding_range(&rope, &one_line, Encoding::Utf16).is_none());
}

#[test]
fn snippets_without_support() {
    assert_eq!(strip_snippet("hold=${1:0}"), "hold=0");
    assert_eq!(strip_snippet("jaw <in=$1,out=$2>;$0"), "jaw <in=,out=>;");
    assert_eq!(strip_snippet("a\\$b"), "a$b");
}

#[test]
fn selection_ranges_nest_innermost_first() {
    let rope = Rope::from_str("main { jaw; }");
    let sel = selection_range(
        &rope,
        &[(7, 10), (5, 13), (0, 13)],
        pos(0, 8),
        Encoding::Utf16,
    );
    assert_eq!(sel.range, Range::new(pos(0, 7), pos(0, 10)));
    let parent = sel.parent.expect("parent");
    assert_eq!(parent.range, Range::new(pos(0, 5), pos(0, 13)));
    assert_eq!(parent.parent.expect("grandparent").range.end, pos(0, 13));
    let empty = selection_range(&rope, &[], pos(0, 2), Encoding::Utf16);
    assert_eq!(empty.range, Range::new(pos(0, 2), pos(0, 2)));
}
