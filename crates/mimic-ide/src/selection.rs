//! Selection ranges: from the token at each offset out through every
//! enclosing node (without surrounding trivia) to the whole file.

use crate::db::{SourceFile, parse, text_of};
use crate::util::{clamp_offset, node_range, token_at, token_range};

/// For each offset, the ranges around it, innermost first.
pub(crate) fn selection_ranges(
    db: &dyn salsa::Database,
    file: SourceFile,
    offsets: &[u32],
) -> Vec<Vec<(u32, u32)>> {
    let text = text_of(db, file);
    let root = parse(db, file).syntax_node();
    offsets
        .iter()
        .map(|&offset| {
            let offset = clamp_offset(&text, offset);
            let mut ranges: Vec<(u32, u32)> = Vec::new();
            let mut push = |range: (u32, u32)| {
                let contains = range.0 <= offset && offset <= range.1;
                if contains && ranges.last().is_none_or(|last| *last != range) {
                    ranges.push(range);
                }
            };
            if let Some(token) = token_at(&root, offset) {
                if !token.kind().is_trivia() || token.kind() != mimic_syntax::SyntaxKind::WHITESPACE
                {
                    push(token_range(&token));
                }
                for node in token.parent_ancestors() {
                    push(node_range(&node));
                }
            }
            push((0, text.len() as u32));
            ranges
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::Fixture;

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let ranges = f.snap().selection_ranges(f.file, &[f.offset()]).unwrap();
        let out: String = ranges[0]
            .iter()
            .map(|&(a, b)| format!("{:?}\n", &f.text[a as usize..b as usize]))
            .collect();
        expected.assert_eq(&out);
    }

    #[test]
    fn from_value_to_file() {
        check(
            "main {\n  [ jaw <in=1, val$0ue=0.5>; ]\n}\n",
            expect![[r#"
            "value"
            "value=0.5"
            "<in=1, value=0.5>"
            "jaw <in=1, value=0.5>;"
            "[ jaw <in=1, value=0.5>; ]"
            "{\n  [ jaw <in=1, value=0.5>; ]\n}"
            "main {\n  [ jaw <in=1, value=0.5>; ]\n}"
            "main {\n  [ jaw <in=1, value=0.5>; ]\n}\n"
        "#]],
        );
    }
}
