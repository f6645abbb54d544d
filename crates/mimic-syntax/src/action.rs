//! Grammar of actions and keyframes (spec §2).

use crate::SyntaxKind::{self, *};
use crate::code::Code;
use crate::error::SyntaxError;
use crate::grammar::{KEYWORDS, param_list, params_then_group, stray_run};
use crate::parser::Parser;
use crate::token_set::TokenSet;

/// Tokens after `NAME [params]` that begin something else: the `;` is missing.
const ACTION_FOLLOW: TokenSet = KEYWORDS.union(TokenSet::new(&[
    IDENT, L_ANGLE, L_BRACE, L_BRACK, R_BRACE, R_BRACK, EOF,
]));

/// Where a named action goes on after its name and parameters.
const NAMED_ACTION_END: TokenSet = ACTION_FOLLOW.union(TokenSet::new(&[L_PAREN, SEMICOLON]));

/// Tokens that cannot be inside keyframes and start something else (an
/// IDENT does too when an action's `<` or `(` follows it).
const KEYFRAMES_END: TokenSet = KEYWORDS.union(TokenSet::new(&[
    L_BRACE, R_BRACE, L_BRACK, R_BRACK, L_ANGLE, EOF,
]));

/// Tokens after an IDENT that make it the next action's name.
const ACTION_NAME_FOLLOW: TokenSet = TokenSet::new(&[L_ANGLE, L_PAREN]);

/// Where a section of keyframes goes on after a stray token.
const SECTION_RECOVERY: TokenSet = TokenSet::new(&[NUMBER, SEMICOLON, R_PAREN]);

/// `action = IDENT [params] "(" keyframes ")" | IDENT [params] ";" | [params] group`.
///
/// Called at IDENT, `<`, `{`, `[` or `(`; always consumes a token.
pub(crate) fn action(p: &mut Parser<'_>) {
    match p.current() {
        IDENT => named_or_keyframe_action(p),
        L_PAREN => {
            p.start(KEYFRAME_ACTION);
            p.error(
                SyntaxError::new(
                    Code::MissingKeyframeName,
                    "keyframes without a parameter name",
                    p.current_range(),
                )
                .with_help("write the animation parameter before `(`, as in `jaw ( 0 1; 0 0.5; )`"),
            );
            keyframes(p);
            p.finish();
        }
        _ => group_action(p),
    }
}

fn named_or_keyframe_action(p: &mut Parser<'_>) {
    let checkpoint = p.checkpoint();
    let name = p.current_text();
    p.bump();
    let params_closed = !p.at(L_ANGLE) || param_list(p);
    if !p.at_any(NAMED_ACTION_END) {
        stray_run(
            p,
            |p| p.at_any(NAMED_ACTION_END),
            Code::UnexpectedToken,
            "expected `;` or keyframes `( ... )` after the action",
        );
    }
    if p.at(L_PAREN) {
        p.start_at(checkpoint, KEYFRAME_ACTION);
        keyframes(p);
    } else {
        p.start_at(checkpoint, NAMED_ACTION);
        // After an unclosed `<`, the missing `>` is the one error reported.
        if !p.eat(SEMICOLON) && params_closed {
            p.error(
                SyntaxError::new(
                    Code::MissingSemicolon,
                    format!("expected `;` after the action `{name}`"),
                    p.after_prev(),
                )
                .with_help("end the action with `;`, or give it keyframes `( times ; values ; )`"),
            );
        }
    }
    p.finish();
}

/// `[params] group`; at `<`, `{` or `[`.
fn group_action(p: &mut Parser<'_>) {
    p.start(GROUP_ACTION);
    params_then_group(
        p,
        "expected `{` or `[` after the parameters of a group",
        "parameters of a single action go after its name: `NAME <...>;`",
    );
    p.finish();
}

/// How a section of keyframes ended.
enum Section {
    /// With its `;`.
    Done,
    /// At `)` without `;`.
    MissingSemicolon,
    /// At a token that ends the keyframes without `)`.
    Unclosed,
}

/// True at a token that cannot be inside keyframes and starts something else.
fn ends_keyframes(p: &Parser<'_>) -> bool {
    p.at_any(KEYFRAMES_END) || (p.at(IDENT) && ACTION_NAME_FOLLOW.contains(p.nth(1)))
}

/// `keyframes = "(" { NUMBER } ";" { NUMBER } ";" ")"`; at `(`.
pub(crate) fn keyframes(p: &mut Parser<'_>) {
    p.start(KEYFRAMES);
    p.bump();
    match section(p, KEY_TIMES) {
        Section::Done => match section(p, KEY_VALUES) {
            Section::Done => close_keyframes(p),
            Section::MissingSemicolon => {
                missing_semicolon(p, "values");
                p.bump();
            }
            Section::Unclosed => missing_r_paren(p),
        },
        Section::MissingSemicolon => {
            missing_semicolon(p, "times");
            p.bump();
        }
        Section::Unclosed => missing_r_paren(p),
    }
    p.finish();
}

fn section(p: &mut Parser<'_>, kind: SyntaxKind) -> Section {
    p.start(kind);
    let result = loop {
        match p.current() {
            _ if ends_keyframes(p) => break Section::Unclosed,
            NUMBER => p.bump(),
            SEMICOLON => {
                p.bump();
                break Section::Done;
            }
            R_PAREN => break Section::MissingSemicolon,
            _ => stray_run(
                p,
                |p| p.at_any(SECTION_RECOVERY) || ends_keyframes(p),
                Code::UnexpectedInKeyframes,
                "keyframes hold only numbers: `( times ; values ; )`",
            ),
        }
    };
    p.finish();
    result
}

fn close_keyframes(p: &mut Parser<'_>) {
    loop {
        if p.eat(R_PAREN) {
            return;
        }
        if p.at(IDENT) || ends_keyframes(p) {
            missing_r_paren(p);
            return;
        }
        stray_run(
            p,
            |p| p.at(R_PAREN) || p.at(IDENT) || ends_keyframes(p),
            Code::UnexpectedInKeyframes,
            "expected `)` after the keyframe values",
        );
    }
}

fn missing_semicolon(p: &mut Parser<'_>, what: &str) {
    p.error(
        SyntaxError::new(
            Code::MissingKeyframeSemicolon,
            format!("expected `;` after the keyframe {what}"),
            p.after_prev(),
        )
        .with_help("keyframes are written `( times ; values ; )`"),
    );
}

fn missing_r_paren(p: &mut Parser<'_>) {
    p.error(
        SyntaxError::new(
            Code::MissingRParen,
            "expected `)` to close the keyframes",
            p.after_prev(),
        )
        .with_help("keyframes are written `( times ; values ; )`"),
    );
}
