//! Folding ranges: groups, parameter lists and keyframes over several
//! lines, block comments and runs of line comments.
//!
//! Walks the green tree in source order (no cursor nodes): nodes start at
//! their first token and end at their last, so their ranges need no trim.

use mimic_syntax::SyntaxKind::{self, *};

use crate::db::{SourceFile, line_index, parse};
use crate::{Fold, FoldKind};

/// A run of line comments on consecutive lines: start, end, count.
type Run = Option<(u32, u32, u32)>;

/// The folds of a program.
pub(crate) fn folding_ranges(db: &dyn salsa::Database, file: SourceFile) -> Vec<Fold> {
    let parse = parse(db, file);
    let lines = line_index(db, file);
    let multiline = |(a, b): (u32, u32)| lines.line(a) < lines.line(b);
    let kind_of = |raw: rowan::SyntaxKind| SyntaxKind::from_raw(raw.0).unwrap_or(ERROR);
    let mut out = Vec::new();
    let mut run: Run = None;
    let flush = |run: &mut Run, out: &mut Vec<Fold>| {
        if let Some((start, end, count)) = run.take()
            && count > 1
        {
            out.push(Fold {
                range: (start, end),
                kind: FoldKind::Comment,
            });
        }
    };
    let mut stack = vec![parse.green().children()];
    let mut at = 0u32;
    while let Some(children) = stack.last_mut() {
        let Some(child) = children.next() else {
            stack.pop();
            continue;
        };
        match child {
            rowan::NodeOrToken::Node(node) => {
                let range = (at, at + u32::from(node.text_len()));
                if matches!(
                    kind_of(node.kind()),
                    SEQUENCE | PARALLEL | PARAM_LIST | KEYFRAMES
                ) && multiline(range)
                {
                    out.push(Fold {
                        range,
                        kind: FoldKind::Region,
                    });
                }
                stack.push(node.children());
            }
            rowan::NodeOrToken::Token(token) => {
                let range = (at, at + u32::from(token.text_len()));
                at = range.1;
                match kind_of(token.kind()) {
                    LINE_COMMENT => {
                        run = match run {
                            Some((s, e, n)) if lines.line(range.0) == lines.line(e) + 1 => {
                                Some((s, range.1, n + 1))
                            }
                            _ => {
                                flush(&mut run, &mut out);
                                Some((range.0, range.1, 1))
                            }
                        };
                    }
                    WHITESPACE => {}
                    BLOCK_COMMENT => {
                        flush(&mut run, &mut out);
                        if multiline(range) {
                            out.push(Fold {
                                range,
                                kind: FoldKind::Comment,
                            });
                        }
                    }
                    _ => flush(&mut run, &mut out),
                }
            }
        }
    }
    flush(&mut run, &mut out);
    out.sort_by_key(|f| f.range);
    out
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::Fixture;

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let index = f.snap().line_index(f.file).unwrap();
        let out: String = f
            .snap()
            .folding_ranges(f.file)
            .unwrap()
            .iter()
            .map(|fold| {
                format!(
                    "{:?} lines {}-{} {:?}\n",
                    fold.kind,
                    index.line(fold.range.0) + 1,
                    index.line(fold.range.1) + 1,
                    &f.text[fold.range.0 as usize..fold.range.0 as usize + 3]
                )
            })
            .collect();
        expected.assert_eq(&out);
    }

    #[test]
    fn groups_lists_keyframes_comments() {
        check(
            "// one\n// two\n/* block\n   comment */\nmain {\n  jaw <in=1,\n       value=1>;\n  jaw ( 0 1;\n        0 1; )\n  // lone\n  [ jaw <in=1, value=1>; ]\n}\n",
            expect![[r#"
                Comment lines 1-2 "// "
                Comment lines 3-4 "/* "
                Region lines 5-12 "{\n "
                Region lines 6-7 "<in"
                Region lines 8-9 "( 0"
            "#]],
        );
    }
}
