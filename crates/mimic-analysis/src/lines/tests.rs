use super::*;
use LineBreaks::*;
use PositionEncoding::*;

#[test]
fn spec_counts_lf_and_crlf_once_and_keeps_lone_cr() {
    let index = LineIndex::new("a\r\nb\rc\nd");
    assert_eq!(index.line_number(0), 1);
    assert_eq!(index.line_number(3), 2);
    assert_eq!(index.line_number(5), 2); // after the lone CR
    assert_eq!(index.line_number(7), 3);
    assert_eq!(index.line_col(7), (2, 0));
    assert_eq!(index.line_col(1), (0, 1)); // the CR of CRLF is not a column
    assert_eq!(index.line_col(2), (0, 1));
    assert_eq!(index.line_col(5), (1, 2)); // a lone CR is a column
    assert_eq!(index.line_count(), 3);
}

#[test]
fn lsp_ends_lines_at_lf_crlf_and_lone_cr() {
    let index = LineIndex::lsp("a\r\nb\rc\nd");
    assert_eq!(index.line_count(), 4);
    assert_eq!(index.position(2, Utf16), (0, 1)); // between CR and LF
    assert_eq!(index.position(3, Utf16), (1, 0));
    assert_eq!(index.position(5, Utf16), (2, 0)); // after the lone CR
    assert_eq!(index.position(7, Utf16), (3, 0));
    assert_eq!(index.offset(1, 9, Utf16), Some(4)); // before the lone CR
    assert_eq!(index.offset(4, 0, Utf16), None);
    assert_eq!(index.position(100, Utf16), (3, 1));
}

#[test]
fn wide_characters_in_every_encoding() {
    // é: 2 bytes, 1 UTF-16 unit; 😀: 4 bytes, 2 units; 中: 3 bytes, 1 unit.
    let text = "aé😀b\t中\n😀";
    for breaks in [Spec, Lsp] {
        let index = LineIndex::with_breaks(text, breaks);
        assert_eq!(index.position(3, Utf8), (0, 3));
        assert_eq!(index.position(3, Utf16), (0, 2));
        assert_eq!(index.position(3, Utf32), (0, 2));
        assert_eq!(index.position(7, Utf16), (0, 4));
        assert_eq!(index.position(7, Utf32), (0, 3));
        assert_eq!(index.position(9, Utf32), (0, 5)); // after the tab
        assert_eq!(index.position(2, Utf8), (0, 1)); // inside é
        assert_eq!(index.position(5, Utf16), (0, 2)); // inside 😀
        assert_eq!(index.offset(0, 4, Utf16), Some(7));
        assert_eq!(index.offset(0, 3, Utf16), Some(3)); // inside the pair
        assert_eq!(index.offset(0, 3, Utf32), Some(7));
        assert_eq!(index.offset(0, 2, Utf8), Some(1));
        assert_eq!(index.offset(1, 2, Utf16), Some(17));
        assert_eq!(index.offset(1, 1, Utf32), Some(17));
        assert_eq!(index.units(3, 9, Utf16), 4);
        assert_eq!(index.units(3, 9, Utf32), 3);
        for offset in 0..=text.len() as u32 {
            for enc in [Utf8, Utf16, Utf32] {
                let (line, col) = index.position(offset, enc);
                let back = index.offset(line, col, enc).expect("line");
                assert!(text.is_char_boundary(back as usize));
                assert!(back <= offset);
                if text.is_char_boundary(offset as usize) {
                    assert_eq!(back, offset, "{breaks:?} {enc:?} {offset}");
                }
            }
        }
    }
}

/// xorshift64*: deterministic and dependency-free.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn boundary(&mut self, text: &str) -> usize {
        let mut at = self.below(text.len() + 1);
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        at
    }
}

const PIECES: &[&str] = &[
    "\n", "\r", "\r\n", "\n\r", "a", "bc", "é", "😀", "中文", "\t", " ", "main {", "}\r",
];

#[test]
fn edits_give_the_index_of_the_new_text() {
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    for breaks in [Spec, Lsp] {
        let mut text = String::from("main {\r\n  jaw;\r😀\n}\n");
        let mut index = LineIndex::with_breaks(&text, breaks);
        for step in 0..5000 {
            let a = rng.boundary(&text);
            let b = if rng.below(3) == 0 {
                let mut b = (a + rng.below(6)).min(text.len());
                while !text.is_char_boundary(b) {
                    b += 1;
                }
                b
            } else {
                a
            };
            let insert: String = (0..rng.below(3))
                .map(|_| PIECES[rng.below(PIECES.len())])
                .collect();
            text.replace_range(a..b, &insert);
            index.edit((a as u32, b as u32), &text);
            assert_eq!(
                index,
                LineIndex::with_breaks(&text, breaks),
                "{breaks:?} step {step}: {text:?}"
            );
            if text.len() > 400 {
                let mut cut = 200;
                while !text.is_char_boundary(cut) {
                    cut -= 1;
                }
                text.replace_range(..cut, "");
                index.edit((0, cut as u32), &text);
                assert_eq!(index, LineIndex::with_breaks(&text, breaks));
            }
        }
    }
}

#[test]
fn empty_text_and_clamping() {
    let index = LineIndex::lsp("");
    assert_eq!(index.line_count(), 1);
    assert_eq!(index.position(5, Utf16), (0, 0));
    assert_eq!(index.offset(0, 5, Utf32), Some(0));
    assert_eq!(index.offset(0, u32::MAX, Utf8), Some(0));
    let mut index = LineIndex::lsp("");
    index.edit((0, 0), "x\r");
    assert_eq!(index, LineIndex::lsp("x\r"));
}
