//! Semantic tokens: the legend and the relative encoding.

use mimic_ide::{SemanticToken, SemanticTokenKind};
use ropey::Rope;
use tower_lsp_server::ls_types::{
    self as lsp, SemanticTokenModifier, SemanticTokenType, SemanticTokensLegend,
};

use super::{Encoding, line_end_char, to_u32, units};

/// Token types of the legend, in the order of [`type_index`].
pub const LEGEND_TYPES: [SemanticTokenType; 9] = [
    SemanticTokenType::KEYWORD,
    SemanticTokenType::MACRO,
    SemanticTokenType::FUNCTION,
    SemanticTokenType::PROPERTY,
    SemanticTokenType::PARAMETER,
    SemanticTokenType::NUMBER,
    SemanticTokenType::STRING,
    SemanticTokenType::COMMENT,
    SemanticTokenType::VARIABLE,
];

/// Token modifiers of the legend: bit 0 `declaration`, bit 1 `readonly`.
pub const LEGEND_MODIFIERS: [SemanticTokenModifier; 2] = [
    SemanticTokenModifier::DECLARATION,
    SemanticTokenModifier::READONLY,
];

/// The legend advertised in the server capabilities.
pub fn legend() -> SemanticTokensLegend {
    SemanticTokensLegend {
        token_types: LEGEND_TYPES.to_vec(),
        token_modifiers: LEGEND_MODIFIERS.to_vec(),
    }
}

/// The index of a kind in [`LEGEND_TYPES`]: keywords are `keyword`, `def`
/// macros `macro`, `defxpr` expressions `function`, animation parameters
/// `property`, parameter names (`in`, `hold` ...) `parameter`, numbers,
/// strings and comments themselves, symbolic constants `variable.readonly`.
fn type_index(kind: SemanticTokenKind) -> u32 {
    match kind {
        SemanticTokenKind::Keyword => 0,
        SemanticTokenKind::Macro => 1,
        SemanticTokenKind::Expression => 2,
        SemanticTokenKind::AnimationParameter => 3,
        SemanticTokenKind::ParameterName => 4,
        SemanticTokenKind::Number => 5,
        SemanticTokenKind::String => 6,
        SemanticTokenKind::Comment => 7,
        SemanticTokenKind::Constant => 8,
    }
}

fn modifiers(token: &SemanticToken) -> u32 {
    let mut bits = 0;
    if token.declaration {
        bits |= 1;
    }
    if token.kind == SemanticTokenKind::Constant {
        bits |= 2;
    }
    bits
}

/// Encodes tokens relative to each other in `enc` units. Tokens are sorted;
/// one that overlaps its predecessor is dropped; a token spanning lines (a
/// block comment) becomes one token per line, without the line breaks. With
/// `within` only the tokens intersecting that byte range are kept.
pub fn semantic_tokens(
    rope: &Rope,
    mut tokens: Vec<SemanticToken>,
    enc: Encoding,
    within: Option<(u32, u32)>,
) -> Vec<lsp::SemanticToken> {
    tokens.sort_by_key(|t| (t.range.0, t.range.1));
    let len = rope.len_bytes();
    let mut out = Vec::with_capacity(tokens.len());
    let (mut prev_line, mut prev_col) = (0usize, 0usize);
    let mut last_end = 0u32;
    for token in &tokens {
        let (s, e) = token.range;
        if e <= s || s < last_end || s as usize >= len {
            continue;
        }
        if let Some((ws, we)) = within
            && (e <= ws || s >= we)
        {
            continue;
        }
        last_end = e;
        let ty = type_index(token.kind);
        let mods = modifiers(token);
        let sc = rope.byte_to_char(s as usize);
        let ec = rope.byte_to_char((e as usize).min(len));
        let first = rope.char_to_line(sc);
        let last = rope.char_to_line(ec);
        for line in first..=last {
            let ls = rope.line_to_char(line);
            let from = sc.max(ls);
            let to = ec.min(line_end_char(rope, line));
            if to <= from {
                continue;
            }
            let col = units(rope, ls, from, enc);
            let length = units(rope, from, to, enc);
            let delta_line = line - prev_line;
            let delta_start = if delta_line == 0 { col - prev_col } else { col };
            out.push(lsp::SemanticToken {
                delta_line: to_u32(delta_line),
                delta_start: to_u32(delta_start),
                length: to_u32(length),
                token_type: ty,
                token_modifiers_bitset: mods,
            });
            prev_line = line;
            prev_col = col;
        }
    }
    out
}
