//! The grammar of spec §2 as resilient recursive descent.
//!
//! A stack of loops: each loop (items, actions of a group, parameters,
//! keyframes) consumes a token or leaves, and stops at the tokens of its
//! recovery set — the tokens that an enclosing loop knows what to do with.
//! Tokens no loop can place become one ERROR node per run with one error.
//! Recursion only goes through [`group`], which refuses to nest deeper than
//! [`MAX_NESTING`] and then consumes the rest of the too-deep group flatly.

use rowan::TextRange;

use crate::SyntaxKind::*;
use crate::action::action;
use crate::code::Code;
use crate::error::SyntaxError;
use crate::parser::{MAX_NESTING, Parser, describe};
use crate::token_set::TokenSet;

/// The keywords, which start definitions and `main` and so end any construct.
pub(crate) const KEYWORDS: TokenSet = TokenSet::new(&[MAIN_KW, DEF_KW, DEFXPR_KW]);

/// Tokens that start a top-level item (a group without `main` is one too).
const ITEM_FIRST: TokenSet = KEYWORDS.union(TokenSet::new(&[L_BRACE, L_BRACK, L_ANGLE]));

/// Tokens after a keyword that show it is used as a definition's name.
const DEFINITION_BODY_FIRST: TokenSet = TokenSet::new(&[L_BRACE, L_BRACK, STRING]);

/// Raw tokens that end a bare file name.
const BARE_NAME_END: TokenSet = KEYWORDS.union(TokenSet::new(&[
    SEMICOLON, STRING, L_BRACE, R_BRACE, L_BRACK, R_BRACK, EOF,
]));

/// Tokens that start a group.
pub(crate) const GROUP_FIRST: TokenSet = TokenSet::new(&[L_BRACE, L_BRACK]);

/// Tokens that start an action.
const ACTION_FIRST: TokenSet = TokenSet::new(&[IDENT, L_ANGLE, L_BRACE, L_BRACK, L_PAREN]);

/// Tokens that end the actions of a group.
const GROUP_END: TokenSet = KEYWORDS.union(TokenSet::new(&[R_BRACE, R_BRACK, EOF]));

/// Tokens that cannot be in a parameter list and so end it.
const PARAM_LIST_END: TokenSet = KEYWORDS.union(TokenSet::new(&[
    SEMICOLON, L_PAREN, R_PAREN, L_BRACE, R_BRACE, L_BRACK, R_BRACK, EOF,
]));

/// Tokens that start a parameter.
const PARAM_FIRST: TokenSet = TokenSet::new(&[IDENT, EQ]);

/// Where a parameter list goes on after a stray token.
const PARAM_RECOVERY: TokenSet = PARAM_LIST_END.union(TokenSet::new(&[IDENT, COMMA, R_ANGLE]));

/// Tokens after an IDENT that make it the next parameter (a `,` is missing)...
const PARAM_CONTINUES: TokenSet = TokenSet::new(&[EQ, COMMA, R_ANGLE]);
/// ...and those that make it the next action (a `>` is missing).
const ACTION_CONTINUES: TokenSet = TokenSet::new(&[L_ANGLE, L_PAREN, SEMICOLON, L_BRACE, L_BRACK]);

/// The values a parameter can have after `=`.
const PARAM_VALUE: TokenSet = TokenSet::new(&[NUMBER, IDENT]);

/// `program = { definition } "main" [ params ] group`, recovering from anything.
pub(crate) fn source_file(p: &mut Parser<'_>) {
    p.start_here(SOURCE_FILE);
    let mut seen_main = false;
    while !p.at_eof() {
        match p.current() {
            DEF_KW => macro_def(p, seen_main),
            DEFXPR_KW => xpr_def(p, seen_main),
            MAIN_KW => {
                if seen_main {
                    p.error(
                        SyntaxError::new(
                            Code::SecondMain,
                            "a second `main`: a program has exactly one",
                            p.current_range(),
                        )
                        .with_help(
                            "merge its actions into the first `main`, or make it a macro with `def NAME`",
                        ),
                    );
                }
                main(p);
                seen_main = true;
            }
            L_BRACE | L_BRACK | L_ANGLE if !seen_main => {
                p.error(
                    SyntaxError::new(
                        Code::MissingMainKw,
                        "expected `main` before the program's group",
                        p.current_range(),
                    )
                    .with_help("write `main` before it"),
                );
                main(p);
                seen_main = true;
            }
            L_BRACE | L_BRACK | L_ANGLE => {
                p.error(
                    SyntaxError::new(
                        Code::UnexpectedToken,
                        "unexpected group after `main`: `main` has exactly one group",
                        p.current_range(),
                    )
                    .with_help("move these actions into the group of `main`"),
                );
                p.start(ERROR);
                if p.at(L_ANGLE) {
                    param_list(p);
                }
                if p.at_any(GROUP_FIRST) {
                    group(p);
                }
                p.finish();
            }
            _ => stray_run(
                p,
                |p| p.at_any(ITEM_FIRST),
                Code::UnexpectedToken,
                "expected a definition (`def`, `defxpr`) or `main`",
            ),
        }
    }
    if !seen_main {
        let error = if p.prev_end() == 0.into() {
            SyntaxError::new(
                Code::NoMain,
                "no `main`: the program is empty",
                TextRange::empty(p.text_len()),
            )
        } else {
            SyntaxError::new(
                Code::NoMain,
                "no `main`: a program ends with `main` and its group",
                TextRange::empty(p.text_len()),
            )
        };
        p.error(error.with_help("add `main { ... }` with the actions of the program"));
    }
    p.bump_rest();
    p.finish();
}

/// Consumes a non-empty run of tokens up to one for which `stop` holds (a
/// token of the loop's recovery set), as one ERROR node with one error
/// "unexpected X; {expected}".
pub(crate) fn stray_run(
    p: &mut Parser<'_>,
    stop: impl Fn(&Parser<'_>) -> bool,
    code: Code,
    expected: &str,
) {
    let start = p.current_range();
    let what = describe(p.current(), p.current_text());
    p.start(ERROR);
    p.bump();
    while !p.at_eof() && !stop(p) {
        p.bump();
    }
    p.finish();
    let range = start.cover(TextRange::empty(p.prev_end()));
    p.error(SyntaxError::new(
        code,
        format!("unexpected {what}; {expected}"),
        range,
    ));
}

/// Reports a definition after `main` at `def NAME`.
fn check_after_main(p: &mut Parser<'_>, after_main: bool, keyword: TextRange) {
    if !after_main {
        return;
    }
    let range = if p.at(IDENT) {
        keyword.cover(p.current_range())
    } else {
        keyword
    };
    p.error(
        SyntaxError::new(
            Code::DefinitionAfterMain,
            "definition after `main`: definitions must come before `main`",
            range,
        )
        .with_help("move this definition above `main`"),
    );
}

/// Expects the name of a definition.
fn definition_name(p: &mut Parser<'_>, keyword: &str) {
    if p.at_any(KEYWORDS) && DEFINITION_BODY_FIRST.contains(p.nth(1)) {
        // `def main { ... }`: a reserved word used as the name.
        p.error(
            SyntaxError::new(
                Code::MissingName,
                format!(
                    "`{}` is a keyword and cannot be the name of a definition",
                    p.current_text()
                ),
                p.current_range(),
            )
            .with_help("choose another name"),
        );
        p.bump_error();
        return;
    }
    if !p.eat(IDENT) {
        let found = describe(p.current(), p.current_text());
        p.error(SyntaxError::new(
            Code::MissingName,
            format!("expected a name after `{keyword}`, found {found}"),
            p.after_prev(),
        ));
    }
}

/// `def IDENT group`
pub(crate) fn macro_def(p: &mut Parser<'_>, after_main: bool) {
    p.start(MACRO_DEF);
    let keyword = p.current_range();
    p.bump();
    check_after_main(p, after_main, keyword);
    definition_name(p, "def");
    if p.at(L_ANGLE) {
        p.error(
            SyntaxError::new(
                Code::UnexpectedToken,
                "unexpected parameters: a macro definition takes none",
                p.current_range(),
            )
            .with_help("put parameters on the uses of the macro instead"),
        );
        p.start(ERROR);
        param_list(p);
        p.finish();
    }
    if p.at_any(GROUP_FIRST) {
        group(p);
    } else {
        p.error(
            SyntaxError::new(
                Code::MissingGroup,
                "expected `{` or `[` after the macro name: a macro is a group of actions",
                p.after_prev(),
            )
            .with_help("write `def NAME { action; ... }`"),
        );
    }
    p.finish();
}

/// `defxpr IDENT STRING [ ";" ]`, with recovery for a bare file name.
pub(crate) fn xpr_def(p: &mut Parser<'_>, after_main: bool) {
    p.start(XPR_DEF);
    let keyword = p.current_range();
    p.bump();
    check_after_main(p, after_main, keyword);
    definition_name(p, "defxpr");
    let (first, _) = p.next_raw_non_trivia(p.raw_pos());
    if p.at(STRING) {
        // Possibly after unlexable characters, already reported.
        p.bump();
    } else if !BARE_NAME_END.contains(p.raw_kind(first)) {
        bare_file_name(p, first);
    } else {
        p.error(
            SyntaxError::new(
                Code::MissingFileName,
                "expected the expression file name in double quotes after the name",
                p.after_prev(),
            )
            .with_help("write `defxpr NAME \"file.xpr\";`"),
        );
    }
    p.eat(SEMICOLON);
    p.finish();
}

/// The unquoted run from raw token `first` to the end of the line, `;` or the
/// next definition: one ERROR node, one error with the quoting fix.
fn bare_file_name(p: &mut Parser<'_>, first: usize) {
    let mut last = first;
    let mut i = first + 1;
    loop {
        let (next, newline) = p.next_raw_non_trivia(i);
        if newline || BARE_NAME_END.contains(p.raw_kind(next)) {
            break;
        }
        last = next;
        i = next + 1;
    }
    let range = p.raw_range(first).cover(p.raw_range(last));
    let mut name = String::new();
    for i in first..=last {
        name.push_str(p.raw_text(i));
    }
    let quoted: String = name
        .chars()
        .flat_map(|c| match c {
            '"' => vec!['\\', '"'],
            '\\' => vec!['\\', '\\'],
            c => vec![c],
        })
        .collect();
    // Emit the trivia before the run, then the run inside an ERROR node.
    if first > 0 {
        p.bump_raw_through(first - 1);
    }
    p.start_here(ERROR);
    p.bump_raw_through(last);
    p.finish();
    p.error_replacing_lexer_errors(
        SyntaxError::new(
            Code::BareFileName,
            "the expression file name must be in double quotes",
            range,
        )
        .with_help(format!("quote the file name: \"{quoted}\"")),
    );
}

/// `"main" [ params ] group` (the keyword may be missing after an error).
pub(crate) fn main(p: &mut Parser<'_>) {
    p.start(MAIN);
    p.eat(MAIN_KW);
    params_then_group(
        p,
        "expected `{` or `[` after `main`: the program is a group of actions",
        "write `main { action; ... }`",
    );
    p.finish();
}

/// `[ params ] group`, as after `main` and in a group action; a missing
/// group is reported with `message` and `help` (unless the parameter list
/// is unclosed: then its missing `>` is the one error).
pub(crate) fn params_then_group(p: &mut Parser<'_>, message: &str, help: &str) {
    let params_closed = !p.at(L_ANGLE) || param_list(p);
    if p.at_any(GROUP_FIRST) {
        group(p);
    } else if params_closed {
        p.error(SyntaxError::new(Code::MissingGroup, message, p.after_prev()).with_help(help));
    }
}

/// `"{" action { action } "}"` or `"[" action { action } "]"`; at `{` or `[`.
pub(crate) fn group(p: &mut Parser<'_>) {
    let (kind, closer, name) = if p.at(L_BRACE) {
        (SEQUENCE, R_BRACE, "sequence")
    } else {
        (PARALLEL, R_BRACK, "parallel")
    };
    if !p.enter_group(closer) {
        too_deep(p);
        return;
    }
    let other_closer = if closer == R_BRACE { R_BRACK } else { R_BRACE };
    p.start(kind);
    let open_range = p.current_range();
    p.bump();
    let mut actions = 0usize;
    while !p.at_any(GROUP_END) {
        if p.at_any(ACTION_FIRST) {
            action(p);
            actions += 1;
        } else {
            stray_run(
                p,
                |p| p.at_any(ACTION_FIRST.union(GROUP_END)),
                Code::UnexpectedToken,
                "expected an action",
            );
        }
    }
    p.leave_group();
    let closer_text = if closer == R_BRACE { "}" } else { "]" };
    if p.at(closer) {
        let close_range = p.current_range();
        p.bump();
        if actions == 0 {
            p.error(
                SyntaxError::new(
                    Code::EmptyGroup,
                    format!("empty {name}: a group needs at least one action"),
                    open_range.cover(close_range),
                )
                .with_help("add an action or remove the group"),
            );
        }
    } else if p.at(other_closer) && !p.is_open(other_closer) {
        // `{ ... ]` with no enclosing `[`: take it as this group's closer.
        p.error(SyntaxError::new(
            Code::UnclosedGroup,
            format!(
                "mismatched bracket: this {name} opened with `{}` must close with `{closer_text}`",
                if closer == R_BRACE { "{" } else { "[" }
            ),
            p.current_range(),
        ));
        p.bump();
    } else {
        p.error(
            SyntaxError::new(
                Code::UnclosedGroup,
                format!("expected `{closer_text}` to close the {name}"),
                p.after_prev(),
            )
            .with_help(format!(
                "add `{closer_text}` after the last action of the {name}"
            )),
        );
    }
    p.finish();
}

/// A group too deep to nest: one error, then its tokens flat in an ERROR node.
fn too_deep(p: &mut Parser<'_>) {
    p.error(
        SyntaxError::new(
            Code::NestingTooDeep,
            format!("nesting too deep: groups may nest at most {MAX_NESTING} levels"),
            p.current_range(),
        )
        .with_help("flatten the program or split it into macros"),
    );
    p.start(ERROR);
    let mut level = 0u64;
    while !p.at_eof() {
        match p.current() {
            L_BRACE | L_BRACK => level += 1,
            R_BRACE | R_BRACK => level = level.saturating_sub(1),
            _ => {}
        }
        p.bump();
        if level == 0 {
            break;
        }
    }
    p.finish();
}

/// `params = "<" param { "," param } ">"`; at `<`. Returns false if the
/// `>` is missing (already reported).
pub(crate) fn param_list(p: &mut Parser<'_>) -> bool {
    p.start(PARAM_LIST);
    let open_range = p.current_range();
    p.bump();
    if p.at(R_ANGLE) {
        let range = open_range.cover(p.current_range());
        p.bump();
        p.error(
            SyntaxError::new(Code::EmptyParams, "empty parameter list `< >`", range)
                .with_help("remove `< >` or write parameters inside it"),
        );
        p.finish();
        return true;
    }
    let mut expect_param = true;
    let mut closed = true;
    loop {
        if p.at_any(PARAM_LIST_END) {
            missing_r_angle(p);
            closed = false;
            break;
        }
        let k = p.current();
        if expect_param {
            match k {
                _ if PARAM_FIRST.contains(k) => {
                    param(p);
                    expect_param = false;
                }
                COMMA => {
                    p.error(SyntaxError::new(
                        Code::MissingParamName,
                        "expected a parameter name before `,`",
                        p.current_range(),
                    ));
                    p.bump();
                }
                R_ANGLE => {
                    p.error(
                        SyntaxError::new(
                            Code::MissingParamName,
                            "expected a parameter name after `,`",
                            p.after_prev(),
                        )
                        .with_help("remove the trailing `,`"),
                    );
                    p.bump();
                    break;
                }
                _ => {
                    let what = describe(k, p.current_text());
                    p.error(SyntaxError::new(
                        Code::MissingParamName,
                        format!("expected a parameter name, found {what}"),
                        p.current_range(),
                    ));
                    p.bump_error();
                    expect_param = false;
                }
            }
        } else {
            match k {
                COMMA => {
                    p.bump();
                    expect_param = true;
                }
                R_ANGLE => {
                    p.bump();
                    break;
                }
                IDENT if ends_params_at_ident(p) => {
                    missing_r_angle(p);
                    closed = false;
                    break;
                }
                IDENT => {
                    p.error(SyntaxError::new(
                        Code::MissingComma,
                        "expected `,` between parameters",
                        p.after_prev(),
                    ));
                    expect_param = true;
                }
                _ => stray_run(
                    p,
                    |p| p.at_any(PARAM_RECOVERY),
                    Code::UnexpectedToken,
                    "expected `,` or `>`",
                ),
            }
        }
    }
    p.finish();
    closed
}

fn missing_r_angle(p: &mut Parser<'_>) {
    p.error(
        SyntaxError::new(
            Code::MissingRAngle,
            "expected `>` to close the parameter list",
            p.after_prev(),
        )
        .with_help("add `>` after the last parameter"),
    );
}

/// After a parameter, at an IDENT: true if it rather starts the next action
/// (the `>` is missing) than the next parameter (the `,` is missing).
fn ends_params_at_ident(p: &Parser<'_>) -> bool {
    let next = p.nth(1);
    if PARAM_CONTINUES.contains(next) {
        false
    } else if ACTION_CONTINUES.contains(next) {
        true
    } else {
        p.newline_before_current()
    }
}

/// `param = IDENT [ "=" ( NUMBER | IDENT ) ]`; at IDENT or `=`.
fn param(p: &mut Parser<'_>) {
    p.start(PARAM);
    if !p.eat(IDENT) {
        p.error(SyntaxError::new(
            Code::MissingParamName,
            "expected a parameter name before `=`",
            p.current_range(),
        ));
    }
    if p.at(EQ) {
        let eq_range = p.current_range();
        p.bump();
        if p.at_any(PARAM_VALUE) {
            p.bump();
        } else {
            p.error(
                SyntaxError::new(
                    Code::MissingValue,
                    "`=` without a value: expected a number or a name after it",
                    eq_range,
                )
                .with_help("write a value such as `value=0.5`, or remove `=`"),
            );
        }
    }
    p.finish();
}
