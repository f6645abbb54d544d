//! Semantic tokens: the legend and the relative encoding.

use mimic_ide::{LineIndex, SemanticToken, SemanticTokenKind};
use tower_lsp_server::ls_types::{
    self as lsp, SemanticTokenModifier, SemanticTokenType, SemanticTokensEdit, SemanticTokensLegend,
};

use super::Encoding;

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
/// block comment, or a lone CR inside a comment) becomes one token per
/// line, without the line breaks. With `within` only the tokens
/// intersecting that byte range are kept.
pub fn semantic_tokens(
    index: &LineIndex,
    mut tokens: Vec<SemanticToken>,
    enc: Encoding,
    within: Option<(u32, u32)>,
) -> Vec<lsp::SemanticToken> {
    tokens.sort_by_key(|t| (t.range.0, t.range.1));
    let len = index.len();
    let enc = enc.ide();
    let mut out = Vec::with_capacity(tokens.len());
    let (mut prev_line, mut prev_col) = (0u32, 0u32);
    let mut last_end = 0u32;
    for token in &tokens {
        let (s, e) = token.range;
        if e <= s || s < last_end || s >= len {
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
        let e = e.min(len);
        for line in index.line(s)..=index.line(e) {
            let (Some(ls), Some(le)) = (index.line_start(line), index.line_end(line)) else {
                continue;
            };
            let (from, to) = (s.max(ls), e.min(le));
            if to <= from {
                continue;
            }
            let (_, col) = index.position(from, enc);
            let length = index.units(from, to, enc);
            let delta_line = line - prev_line;
            let delta_start = if delta_line == 0 { col - prev_col } else { col };
            out.push(lsp::SemanticToken {
                delta_line,
                delta_start,
                length,
                token_type: ty,
                token_modifiers_bitset: mods,
            });
            prev_line = line;
            prev_col = col;
        }
    }
    out
}

/// The edit that turns the encoded tokens `old` into `new`: one
/// replacement between their common prefix and suffix (in the integers of
/// the protocol, five per token); none when they are equal.
pub fn tokens_delta(
    old: &[lsp::SemanticToken],
    new: &[lsp::SemanticToken],
) -> Vec<SemanticTokensEdit> {
    let prefix = old.iter().zip(new).take_while(|(a, b)| a == b).count();
    let rest = (old.len() - prefix).min(new.len() - prefix);
    let suffix = old[prefix..]
        .iter()
        .rev()
        .zip(new[prefix..].iter().rev())
        .take(rest)
        .take_while(|(a, b)| a == b)
        .count();
    if prefix == old.len() && prefix == new.len() {
        return Vec::new();
    }
    let data = new[prefix..new.len() - suffix].to_vec();
    vec![SemanticTokensEdit {
        start: (prefix * 5) as u32,
        delete_count: ((old.len() - prefix - suffix) * 5) as u32,
        data: Some(data),
    }]
}
