//! A green tree builder tuned for MIMIC: like rowan's `GreenNodeBuilder`,
//! but tokens of fixed text (keywords, punctuation) are built once per
//! thread and shared, other short tokens are interned through a small
//! direct-mapped cache keyed by their zero-padded text words (the first
//! word read straight from the source), and small nodes made
//! of tokens only are deduplicated the same way by the identity of their
//! tokens. A cache miss only costs an allocation, never correctness.

use rowan::{GreenNode, GreenToken, GreenTokenData, NodeOrToken};

use crate::SyntaxKind;

type Element = NodeOrToken<GreenNode, GreenToken>;

/// Token texts longer than this are not interned (long comments, strings).
const INTERN_MAX: usize = 8 * INTERN_WORDS;
const INTERN_WORDS: usize = 3;

/// Nodes of at most this many tokens (and no nodes) are deduplicated.
const DEDUP_MAX: usize = 3;

/// Bounds of log2 of the number of slots of each cache (sized by the input:
/// a small file must not pay for a big cache).
const MIN_CACHE_BITS: u32 = 6;
const MAX_CACHE_BITS: u32 = 12;

/// A position where a node can be started later (see [`TreeBuilder::start_node_at`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Checkpoint(usize);

struct TokenSlot {
    kind: SyntaxKind,
    len: usize,
    /// The text, zero-padded: compared word by word instead of `memcmp`.
    words: [u64; INTERN_WORDS],
    token: GreenToken,
}

struct NodeSlot {
    kind: SyntaxKind,
    children: [usize; DEDUP_MAX],
    node: GreenNode,
}

pub(crate) struct TreeBuilder {
    children: Vec<Element>,
    parents: Vec<(SyntaxKind, usize)>,
    fixed: Vec<Option<GreenToken>>,
    tokens: Vec<Option<TokenSlot>>,
    nodes: Vec<Option<NodeSlot>>,
    cache_bits: u32,
}

const MUL: u64 = 0x517c_c1b7_2722_0a95;

fn slot_of(hash: u64, bits: u32) -> usize {
    (hash.wrapping_mul(MUL) >> (64 - bits)) as usize
}

/// A short text as zero-padded little-endian words.
fn words(text: &[u8]) -> [u64; INTERN_WORDS] {
    let mut buf = [0u8; INTERN_MAX];
    buf[..text.len()].copy_from_slice(text);
    let mut words = [0u64; INTERN_WORDS];
    for (word, bytes) in words.iter_mut().zip(buf.chunks_exact(8)) {
        let mut b = [0u8; 8];
        b.copy_from_slice(bytes);
        *word = u64::from_le_bytes(b);
    }
    words
}

/// A mask of the low `len` bytes of a word (`len` at most 8).
fn low_bytes(len: usize) -> u64 {
    match len {
        0 => 0,
        1..=7 => (1 << (8 * len)) - 1,
        _ => u64::MAX,
    }
}

fn token_hash(kind: SyntaxKind, len: usize, words: &[u64; INTERN_WORDS]) -> u64 {
    let h = (kind as u64) << 8 | len as u64;
    // Most tokens fit in the first word: mix the others in only if used.
    let h = (h.rotate_left(5) ^ words[0]).wrapping_mul(MUL);
    if len <= 8 {
        return h;
    }
    words[1..]
        .iter()
        .fold(h, |h, &w| (h.rotate_left(5) ^ w).wrapping_mul(MUL))
}

thread_local! {
    /// The tokens of the keywords and punctuation, indexed by kind: built
    /// once per thread, so a parse, however small, does not build them, and
    /// parses on other threads do not share their reference counts.
    static FIXED: Vec<Option<GreenToken>> = (0..=SyntaxKind::ERROR_TOKEN as u16)
        .map(|raw| {
            let kind = SyntaxKind::from_raw(raw)?;
            Some(GreenToken::new(kind.into(), kind.fixed_text()?))
        })
        .collect();
}

/// The address of a token: equal addresses mean the same interned token.
fn token_id(token: &GreenToken) -> usize {
    let data: &GreenTokenData = token;
    data as *const GreenTokenData as usize
}

impl TreeBuilder {
    /// A builder for a text of about `text_len` bytes.
    pub(crate) fn new(text_len: usize) -> TreeBuilder {
        let cache_bits = (text_len / 16)
            .max(1)
            .ilog2()
            .clamp(MIN_CACHE_BITS, MAX_CACHE_BITS);
        let slots = 1 << cache_bits;
        TreeBuilder {
            children: Vec::with_capacity(64),
            parents: Vec::with_capacity(64),
            fixed: FIXED.with(Vec::clone),
            tokens: (0..slots).map(|_| None).collect(),
            nodes: (0..slots).map(|_| None).collect(),
            cache_bits,
        }
    }

    /// Adds a keyword or punctuation token, or returns false for other kinds.
    #[inline]
    pub(crate) fn try_fixed_token(&mut self, kind: SyntaxKind) -> bool {
        match self.fixed.get(kind as usize) {
            Some(Some(token)) => {
                self.children.push(NodeOrToken::Token(token.clone()));
                true
            }
            _ => false,
        }
    }

    /// Adds the token `source[start..end]` of `kind` to the open node.
    #[inline]
    pub(crate) fn token(&mut self, kind: SyntaxKind, source: &str, start: usize, end: usize) {
        if self.try_fixed_token(kind) {
            return;
        }
        let len = end - start;
        // Short tokens (most whitespace, names, numbers) are read as one
        // word straight from the text when 8 bytes are left there.
        let short = match source.as_bytes().get(start..).and_then(<[u8]>::first_chunk) {
            Some(chunk) if len <= 8 => Some(u64::from_le_bytes(*chunk) & low_bytes(len)),
            _ => None,
        };
        let token = match short {
            Some(word) => self.interned(kind, [word, 0, 0], len, || &source[start..end]),
            None if len <= INTERN_MAX => {
                let text = &source[start..end];
                self.interned(kind, words(text.as_bytes()), len, || text)
            }
            None => GreenToken::new(kind.into(), &source[start..end]),
        };
        self.children.push(NodeOrToken::Token(token));
    }

    /// The interned token of `kind` whose text of `len` bytes is `words`
    /// (zero-padded), made from `text` if the cache does not hold it.
    #[inline]
    fn interned<'s>(
        &mut self,
        kind: SyntaxKind,
        words: [u64; INTERN_WORDS],
        len: usize,
        text: impl FnOnce() -> &'s str,
    ) -> GreenToken {
        let slot = &mut self.tokens[slot_of(token_hash(kind, len, &words), self.cache_bits)];
        match slot {
            Some(hit) if hit.kind == kind && hit.len == len && hit.words == words => {
                hit.token.clone()
            }
            _ => {
                let token = GreenToken::new(kind.into(), text());
                *slot = Some(TokenSlot {
                    kind,
                    len,
                    words,
                    token: token.clone(),
                });
                token
            }
        }
    }

    /// Opens a node.
    pub(crate) fn start_node(&mut self, kind: SyntaxKind) {
        self.parents.push((kind, self.children.len()));
    }

    /// The current position, to open a node there later.
    pub(crate) fn checkpoint(&self) -> Checkpoint {
        Checkpoint(self.children.len())
    }

    /// Opens a node that starts at `checkpoint` (taken inside the current node).
    pub(crate) fn start_node_at(&mut self, checkpoint: Checkpoint, kind: SyntaxKind) {
        let lower = self.parents.last().map_or(0, |&(_, first)| first);
        let first = checkpoint.0.clamp(lower, self.children.len());
        self.parents.push((kind, first));
    }

    /// The identities of `children` if they are few tokens only.
    fn leaf_key(children: &[Element]) -> Option<[usize; DEDUP_MAX]> {
        if children.len() > DEDUP_MAX {
            return None;
        }
        let mut key = [0usize; DEDUP_MAX];
        for (slot, child) in key.iter_mut().zip(children) {
            match child {
                NodeOrToken::Token(token) => *slot = token_id(token),
                NodeOrToken::Node(_) => return None,
            }
        }
        Some(key)
    }

    /// Closes the innermost open node.
    pub(crate) fn finish_node(&mut self) {
        let Some((kind, first)) = self.parents.pop() else {
            return;
        };
        let node = match Self::leaf_key(&self.children[first..]) {
            Some(key) => {
                let hash = key.iter().fold(kind as u64, |h, &id| {
                    (h.rotate_left(5) ^ id as u64).wrapping_mul(MUL)
                });
                let slot = &mut self.nodes[slot_of(hash, self.cache_bits)];
                match slot {
                    Some(hit) if hit.kind == kind && hit.children == key => {
                        self.children.truncate(first);
                        hit.node.clone()
                    }
                    _ => {
                        let node = GreenNode::new(kind.into(), self.children.drain(first..));
                        // The slot keeps the node, so its tokens stay alive
                        // and their addresses are not reused.
                        *slot = Some(NodeSlot {
                            kind,
                            children: key,
                            node: node.clone(),
                        });
                        node
                    }
                }
            }
            None => GreenNode::new(kind.into(), self.children.drain(first..)),
        };
        self.children.push(NodeOrToken::Node(node));
    }

    /// The finished fragment: its single node, if the grammar built exactly one.
    pub(crate) fn finish_fragment(self) -> Option<GreenNode> {
        match self.children.as_slice() {
            [NodeOrToken::Node(node)] if self.parents.is_empty() => Some(node.clone()),
            _ => None,
        }
    }

    /// The finished tree: the single root node.
    pub(crate) fn finish(mut self) -> GreenNode {
        while !self.parents.is_empty() {
            self.finish_node();
        }
        if let [NodeOrToken::Node(root)] = self.children.as_slice() {
            return root.clone();
        }
        // Unbalanced use (never by this crate's parser): wrap what is there.
        GreenNode::new(SyntaxKind::SOURCE_FILE.into(), self.children.drain(..))
    }
}

#[cfg(test)]
mod tests {
    /// The address of the first token (`main`) of a parse of `text`.
    fn main_token(parse: &crate::Parse) -> usize {
        let token = parse.syntax_node().first_token().expect("a token");
        assert_eq!(token.kind(), crate::SyntaxKind::MAIN_KW);
        token.green() as *const rowan::GreenTokenData as usize
    }

    #[test]
    fn keyword_tokens_are_shared_by_the_parses_of_a_thread_only() {
        let text = "main { jaw <in=1>; }";
        let (a, b) = (crate::parse(text), crate::parse(text));
        assert_eq!(main_token(&a), main_token(&b));
        let other = std::thread::spawn(move || crate::parse(text))
            .join()
            .expect("the other thread parses");
        assert_ne!(main_token(&a), main_token(&other));
        assert_eq!(other, a);
    }
}
