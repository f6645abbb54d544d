//! Small helpers shared by the features: ranges, tokens at offsets, times.

use mimic_analysis::{Time, TimelineEntry};
pub(crate) use mimic_syntax::is_ident;

use mimic_syntax::SyntaxKind::{self, *};
use mimic_syntax::{SyntaxNode, SyntaxToken, TextSize};

/// The byte range of a token.
pub(crate) fn token_range(token: &SyntaxToken) -> (u32, u32) {
    let r = token.text_range();
    (r.start().into(), r.end().into())
}

/// The byte range of a node: exactly its code, since the parser attaches
/// leading and trailing trivia to the parent.
pub(crate) fn node_range(node: &SyntaxNode) -> (u32, u32) {
    mimic_analysis::params::node_range(node)
}

/// `offset` moved into `text`: at most its length, and back to the start of
/// the character it falls in.
pub(crate) fn clamp_offset(text: &str, offset: u32) -> u32 {
    let mut offset = (offset as usize).min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset as u32
}

/// A range moved into `text` (both ends clamped, start ≤ end).
pub(crate) fn clamp_range(text: &str, (a, b): (u32, u32)) -> (u32, u32) {
    let a = clamp_offset(text, a);
    let b = clamp_offset(text, b);
    (a.min(b), a.max(b))
}

/// Seconds without a trailing `.0`, with unit: `0 s`, `2.5 s`, `-1 s`.
pub(crate) fn secs(t: Time) -> String {
    let text = t.to_string();
    let text = text.strip_suffix(".0").unwrap_or(&text);
    format!("{text} s")
}

/// `0 s → 30 s`.
pub(crate) fn span(start: Time, end: Time) -> String {
    format!("{} → {}", secs(start), secs(end))
}

/// `0 s → 30 s (30 s)`.
pub(crate) fn span_with_duration(start: Time, end: Time) -> String {
    format!("{} ({})", span(start, end), secs(end.saturating_sub(start)))
}

/// Whether a token is worth pointing at: not trivia, not punctuation.
fn is_word(kind: SyntaxKind) -> bool {
    matches!(kind, IDENT | NUMBER | STRING) || kind.is_keyword()
}

/// The token at `offset`: between two tokens, the word (identifier, number,
/// string, keyword) if one touches it, else the non-trivia one.
pub(crate) fn token_at(root: &SyntaxNode, offset: u32) -> Option<SyntaxToken> {
    let offset = offset.min(u32::from(root.text_range().end()));
    let at = mimic_syntax::token_at_offset(root, TextSize::from(offset));
    let score = |t: &SyntaxToken| {
        if is_word(t.kind()) {
            2
        } else if !t.kind().is_trivia() {
            1
        } else {
            0
        }
    };
    // Ties go to the left token: the one the cursor is after.
    at.fold(None, |best: Option<SyntaxToken>, t| match best {
        Some(b) if score(&b) >= score(&t) => Some(b),
        _ => Some(t),
    })
}

/// The last non-trivia token that ends at or before `offset`.
pub(crate) fn token_before(root: &SyntaxNode, offset: u32) -> Option<SyntaxToken> {
    let offset = offset.min(u32::from(root.text_range().end()));
    let mut token = if offset == 0 {
        return None;
    } else {
        mimic_syntax::token_at_offset(root, TextSize::from(offset)).left_biased()?
    };
    loop {
        if !token.kind().is_trivia() && u32::from(token.text_range().end()) <= offset {
            return Some(token);
        }
        token = token.prev_token()?;
    }
}

/// Whether `name` is a keyword.
pub(crate) fn is_keyword(name: &str) -> bool {
    matches!(name, "main" | "def" | "defxpr")
}

/// Up to `max` spans of `entries`, with "+N more".
pub(crate) fn spans_summary(entries: &[&TimelineEntry], max: usize, sep: &str) -> String {
    let mut parts: Vec<String> = entries
        .iter()
        .take(max)
        .map(|e| span(e.start, e.end))
        .collect();
    if entries.len() > max {
        parts.push(format!("+{} more", entries.len() - max));
    }
    parts.join(sep)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_seconds() {
        assert_eq!(secs(Time::from_secs(132)), "132 s");
        assert_eq!(secs(Time::from_nanos(2_500_000_000)), "2.5 s");
        assert_eq!(secs(Time::from_nanos(-1_000_000_000)), "-1 s");
        assert_eq!(
            span_with_duration(Time::ZERO, Time::from_secs(60)),
            "0 s → 60 s (60 s)"
        );
    }

    #[test]
    fn clamps_offsets_to_char_boundaries() {
        assert_eq!(clamp_offset("aé", 2), 1);
        assert_eq!(clamp_offset("aé", 9), 3);
    }
}
