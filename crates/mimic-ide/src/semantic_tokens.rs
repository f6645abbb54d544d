//! Semantic tokens: keywords, macro, expression and animation parameter
//! names, parameter names and constants inside `< >`, numbers, strings and
//! comments. Comments over several lines are split into one token a line.

use mimic_syntax::SyntaxKind::{self, *};

use mimic_analysis::{ItemKind, NameTable};

use crate::db::{FileKind, SourceFile, file_kind, parse};
use crate::semantics::name_table;
use crate::{SemanticToken, SemanticTokenKind};

/// The kind of a name: its definition's, or an animation parameter.
fn name_kind(names: &NameTable, name: &str) -> SemanticTokenKind {
    match names.kind(name) {
        Some(ItemKind::Macro) => SemanticTokenKind::Macro,
        Some(ItemKind::Expression) => SemanticTokenKind::Expression,
        _ => SemanticTokenKind::AnimationParameter,
    }
}

/// The classification of a token of kind `kind` and text `text` directly
/// in a node of kind `parent` (`after_eq`: an `=` precedes it there).
fn classify(
    names: &NameTable,
    parent: SyntaxKind,
    kind: SyntaxKind,
    text: &str,
    after_eq: bool,
) -> Option<(SemanticTokenKind, bool)> {
    use SemanticTokenKind as K;
    let kind = match kind {
        MAIN_KW | DEF_KW | DEFXPR_KW => K::Keyword,
        NUMBER => K::Number,
        STRING => K::String,
        LINE_COMMENT | BLOCK_COMMENT => K::Comment,
        IDENT => match parent {
            MACRO_DEF => return Some((K::Macro, true)),
            XPR_DEF => return Some((K::Expression, true)),
            NAMED_ACTION | KEYFRAME_ACTION => name_kind(names, text),
            PARAM if after_eq => K::Constant,
            PARAM => K::ParameterName,
            _ => return None,
        },
        _ => return None,
    };
    Some((kind, false))
}

/// Appends the token(s) of one classified token; comments are split at
/// line breaks.
fn push(
    out: &mut Vec<SemanticToken>,
    start: u32,
    text: &str,
    (kind, declaration): (SemanticTokenKind, bool),
) {
    if kind == SemanticTokenKind::Comment && text.contains('\n') {
        let mut at = start;
        for line in text.split_inclusive('\n') {
            let content = line.trim_end_matches(['\n', '\r']);
            if !content.is_empty() {
                out.push(SemanticToken {
                    range: (at, at + content.len() as u32),
                    kind,
                    declaration,
                });
            }
            at += line.len() as u32;
        }
    } else {
        out.push(SemanticToken {
            range: (start, start + text.len() as u32),
            kind,
            declaration,
        });
    }
}

/// The semantic tokens of a program that touch `range` (the whole file
/// when `None`), in order. Walks the green tree without building cursor
/// nodes, and skips the subtrees outside `range`.
pub(crate) fn semantic_tokens(
    db: &dyn salsa::Database,
    file: SourceFile,
    range: Option<(u32, u32)>,
) -> Vec<SemanticToken> {
    let (from, to) = range.unwrap_or((0, u32::MAX));
    let touches = |start: u32, len: u32| start <= to && start + len >= from;
    match file_kind(file.path(db)) {
        FileKind::Program => {}
        FileKind::Expression => {
            let mut tokens = xpr_tokens(&crate::db::text_of(db, file));
            tokens.retain(|t| touches(t.range.0, t.range.1 - t.range.0));
            return tokens;
        }
        FileKind::Project => return Vec::new(),
    }
    let names = name_table(db, file);
    let parse = parse(db, file);
    let kind_of = |raw: rowan::SyntaxKind| SyntaxKind::from_raw(raw.0).unwrap_or(ERROR);
    let mut out = Vec::new();
    // Nodes still to visit, with their start offsets, in source order from
    // the top of the stack.
    let mut stack: Vec<(&rowan::GreenNodeData, u32)> = vec![(&**parse.green(), 0)];
    let mut nested = Vec::new();
    while let Some((node, start)) = stack.pop() {
        let parent = kind_of(node.kind());
        let mut at = start;
        let mut after_eq = false;
        for child in node.children() {
            match child {
                rowan::NodeOrToken::Node(n) => {
                    if touches(at, u32::from(n.text_len())) {
                        nested.push((n, at));
                    }
                    at += u32::from(n.text_len());
                }
                rowan::NodeOrToken::Token(t) => {
                    let kind = kind_of(t.kind());
                    let class = classify(&names, parent, kind, t.text(), after_eq);
                    if let Some(class) = class
                        && touches(at, u32::from(t.text_len()))
                    {
                        push(&mut out, at, t.text(), class);
                    }
                    after_eq |= kind == EQ;
                    at += u32::from(t.text_len());
                }
            }
        }
        stack.extend(nested.drain(..).rev());
    }
    out.sort_by_key(|t| t.range);
    out
}

/// The tokens of an expression file: `NAME NUMBER` lines and comments.
fn xpr_tokens(text: &str) -> Vec<SemanticToken> {
    let mut out = Vec::new();
    let mut offset = if text.starts_with('\u{feff}') { 3 } else { 0 };
    for line in text[offset..].split_inclusive('\n') {
        let content = line.trim_end_matches(['\n', '\r']);
        let comment = [content.find('#'), content.find("//")]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(content.len());
        let mut words = 0;
        let mut at = 0;
        for word in content[..comment].split([' ', '\t', '\r']) {
            if !word.is_empty() {
                let kind = if words == 0 {
                    SemanticTokenKind::AnimationParameter
                } else {
                    SemanticTokenKind::Number
                };
                let start = (offset + at) as u32;
                out.push(SemanticToken {
                    range: (start, start + word.len() as u32),
                    kind,
                    declaration: false,
                });
                words += 1;
            }
            at += word.len() + 1;
        }
        if comment < content.len() {
            out.push(SemanticToken {
                range: ((offset + comment) as u32, (offset + content.len()) as u32),
                kind: SemanticTokenKind::Comment,
                declaration: false,
            });
        }
        offset += line.len();
    }
    out
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::Fixture;

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let tokens = if f.offsets.len() == 2 {
            f.snap().semantic_tokens_in(f.file, f.range()).unwrap()
        } else {
            f.snap().semantic_tokens(f.file).unwrap()
        };
        let out: String = tokens
            .iter()
            .map(|t| {
                format!(
                    "{:?}{} {:?}\n",
                    t.kind,
                    if t.declaration { " (declaration)" } else { "" },
                    &f.text[t.range.0 as usize..t.range.1 as usize]
                )
            })
            .collect();
        expected.assert_eq(&out);
    }

    #[test]
    fn expression_files() {
        check(
            "//- /smile.xpr\n# a smile\nmouth  0.8 // wide\n\ncheek\t-0.2\n",
            expect![[r##"
            Comment "# a smile"
            AnimationParameter "mouth"
            Number "0.8"
            Comment "// wide"
            AnimationParameter "cheek"
            Number "-0.2"
        "##]],
        );
    }

    #[test]
    fn only_the_tokens_of_a_range() {
        check(
            "def wave { sin <in=1, value=1>; }\nmain {\n  wave;\n  $0jaw <in=1, value=1>;$0\n  wave;\n}\n",
            expect![[r#"
                AnimationParameter "jaw"
                ParameterName "in"
                Number "1"
                ParameterName "value"
                Number "1"
            "#]],
        );
    }

    #[test]
    fn classifies_names() {
        check(
            "//- /mimic.toml\n[constants]\nk = 1\n//- /main.mimic\n// a comment\ndefxpr smile \"smile.xpr\"\ndef wave { sin <in=1, value=k>; }\n/* two\n   lines */\nmain <linear> { wave; smile; jaw (0 1; 0 1;) }\n",
            expect![[r#"
                Comment "// a comment"
                Keyword "defxpr"
                Expression (declaration) "smile"
                String "\"smile.xpr\""
                Keyword "def"
                Macro (declaration) "wave"
                AnimationParameter "sin"
                ParameterName "in"
                Number "1"
                ParameterName "value"
                Constant "k"
                Comment "/* two"
                Comment "   lines */"
                Keyword "main"
                ParameterName "linear"
                Macro "wave"
                Expression "smile"
                AnimationParameter "jaw"
                Number "0"
                Number "1"
                Number "0"
                Number "1"
            "#]],
        );
    }
}
