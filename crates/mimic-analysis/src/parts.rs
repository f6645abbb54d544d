//! `main`'s parts: the actions of `main`'s group, cut into runs that are
//! analysed as items of their own, so that an edit inside `main` re-lowers
//! and re-lays-out one run, not all of `main`.
//!
//! The runs are cut where the content says, not by position, so that
//! adding or deleting an action moves no boundary but the ones next to it
//! ([`cut_points`]): each action gets the hash of the code of the last
//! [`WINDOW`] actions up to it, and a run ends after an action whose hash
//! is the smallest of its neighbourhood (the [`REACH`] actions on either
//! side) once the run holds [`MIN_ACTIONS`], and after [`MAX_ACTIONS`] in
//! any case. Hashes of several actions tell apart the places of a program
//! written as a few repeated blocks, and the smallest of a neighbourhood
//! always exists: such a program is still cut by its content, once per
//! repetition, where a one-in-N rule might find no hash to cut at.
//! Everything between the group's brackets (whitespace, comments, stray
//! tokens) belongs to the run it lies in, so the runs cover that text
//! without a gap.
//!
//! `main` itself is kept as a *skeleton*: its tree with each run replaced
//! by an empty [`SyntaxKind::PART`] node. The skeleton's significant
//! tokens are `main`'s own (its keyword, parameters and brackets), in the
//! same order as in the file, so anchors into it mean the same in both.
//!
//! The hash of an action's code is kept per tree node (by address, with
//! the node held so that the address cannot be reused): the reparse shares
//! every subtree an edit did not touch, so after an edit only the new
//! nodes are hashed.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Mutex, PoisonError};

use mimic_syntax::SyntaxKind::{self, *};
use rowan::{GreenNode, GreenNodeData, GreenToken, GreenTokenData, NodeOrToken};
use rustc_hash::{FxBuildHasher, FxHasher};

use crate::body::{ItemBody, NodeKind};
use crate::item::ItemId;
use crate::source_map::SourceRef;

/// The fewest actions a run holds before it may end at a cut.
pub const MIN_ACTIONS: usize = 8;
/// The most actions a run holds.
pub const MAX_ACTIONS: usize = 512;

/// How many actions' code hashes make the hash of a place.
pub const WINDOW: usize = 4;
/// How many places on either side a cut's hash is the smallest of.
pub const REACH: usize = 24;

/// One run of `main`'s actions, as an item's tree.
#[derive(Clone)]
pub(crate) struct Piece {
    /// A node of the kind of `main`'s group, holding the run's elements.
    pub(crate) green: GreenNode,
    /// Its byte offset from `main`'s start.
    pub(crate) offset: u32,
    /// The hash of its elements' identities (their addresses): equal for
    /// the same run of a tree whose reparse left it untouched.
    pub(crate) hash: u64,
}

/// `main` cut into its skeleton and its runs.
#[derive(Clone)]
pub(crate) struct Split {
    /// `main`'s tree with every run replaced by an empty `PART` node.
    pub(crate) skeleton: GreenNode,
    /// The runs, in source order.
    pub(crate) pieces: Vec<Piece>,
}

type Element = NodeOrToken<GreenNode, GreenToken>;

/// The node `at` stands for: for a stand-in in `main`'s body
/// ([`NodeKind::Part`]), the action in its part; else `at` itself.
/// `body_of` gives an item's body.
pub(crate) fn stood_for<'a>(
    at: SourceRef,
    main: Option<ItemId>,
    parts: &[ItemId],
    body_of: impl Fn(ItemId) -> &'a ItemBody,
) -> SourceRef {
    if Some(at.item) == main
        && let NodeKind::Part { part, index } = body_of(at.item).nodes[at.node].kind
        && let Some(&item) = parts.get(part as usize)
        && let Some(&node) = body_of(item).roots.get(index as usize)
    {
        return SourceRef { item, node };
    }
    at
}

fn kind_of(raw: rowan::SyntaxKind) -> SyntaxKind {
    SyntaxKind::from_raw(raw.0).unwrap_or(ERROR)
}

fn is_action(kind: SyntaxKind) -> bool {
    matches!(kind, NAMED_ACTION | KEYFRAME_ACTION | GROUP_ACTION)
}

/// Cuts the `MAIN` node `main`; `None` when its group has no action. The
/// last few `main`s cut are kept with their cuts: an edit outside `main`
/// leaves its node alone, and then its cut is not made again.
pub(crate) fn split_main(main: &GreenNodeData) -> Option<Split> {
    let address = std::ptr::from_ref::<GreenNodeData>(main) as usize;
    let mut recent = RECENT_SPLITS.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(at) = recent
        .iter()
        .position(|(node, _)| std::ptr::from_ref::<GreenNodeData>(node) as usize == address)
    {
        let entry = recent.remove(at);
        let split = entry.1.clone();
        recent.insert(0, entry);
        return split;
    }
    drop(recent);
    let split = split_group(main);
    let mut recent = RECENT_SPLITS.lock().unwrap_or_else(PoisonError::into_inner);
    recent.insert(0, (main.to_owned(), split.clone()));
    recent.truncate(RECENT);
    split
}

/// How many `main`s [`split_main`] keeps the cuts of.
const RECENT: usize = 4;

/// The `main`s cut lately (held, so that an address stays their own),
/// the latest first.
static RECENT_SPLITS: Mutex<Vec<(GreenNode, Option<Split>)>> = Mutex::new(Vec::new());

/// Cuts `main`'s group (see [`split_main`]).
fn split_group(main: &GreenNodeData) -> Option<Split> {
    let mut group_offset = 0u32;
    let mut group_index = None;
    for (i, child) in main.children().enumerate() {
        if let NodeOrToken::Node(node) = child
            && matches!(kind_of(node.kind()), SEQUENCE | PARALLEL)
        {
            group_index = Some(i);
            break;
        }
        group_offset += u32::from(child.text_len());
    }
    let group_index = group_index?;
    let group = main.children().nth(group_index)?.into_node()?;
    let elements: Vec<ElementRef<'_>> = group.children().collect();
    let is_token = |e: Option<&ElementRef<'_>>, kinds: [SyntaxKind; 2]| {
        e.and_then(|e| e.as_token())
            .is_some_and(|t| kinds.contains(&kind_of(t.kind())))
    };
    let first = usize::from(is_token(elements.first(), [L_BRACE, L_BRACK]));
    let last = if elements.len() > first && is_token(elements.last(), [R_BRACE, R_BRACK]) {
        elements.len() - 1
    } else {
        elements.len()
    };
    let pieces = cut(&elements[first..last], group.kind(), {
        let open: u32 = elements[..first]
            .iter()
            .map(|e| u32::from(e.text_len()))
            .sum();
        group_offset + open
    });
    if pieces.is_empty() {
        return None;
    }
    let placeholder = GreenNode::new(PART.into(), std::iter::empty());
    let skeleton_elements: Vec<Element> = elements[..first]
        .iter()
        .map(|&e| owned(e))
        .chain(
            pieces
                .iter()
                .map(|_| NodeOrToken::Node(placeholder.clone())),
        )
        .chain(elements[last..].iter().map(|&e| owned(e)))
        .collect();
    let skeleton_group = GreenNode::new(group.kind(), skeleton_elements);
    let skeleton = GreenNode::new(
        main.kind(),
        main.children().enumerate().map(|(i, child)| {
            if i == group_index {
                NodeOrToken::Node(skeleton_group.clone())
            } else {
                child.to_owned()
            }
        }),
    );
    Some(Split { skeleton, pieces })
}

/// Cuts the elements of a group between its brackets into runs; `offset`
/// is the first element's offset from `main`'s start.
fn cut(elements: &[ElementRef<'_>], kind: rowan::SyntaxKind, mut offset: u32) -> Vec<Piece> {
    let mut cache = HASHES.lock().unwrap_or_else(PoisonError::into_inner);
    let hashes: Vec<u64> = elements
        .iter()
        .filter_map(|e| e.as_node().filter(|n| is_action(kind_of(n.kind()))))
        .map(|&node| cache.hash_of(node))
        .collect();
    cache.prune(hashes.len());
    drop(cache);
    let ends = cut_points(&hashes);
    let mut runs = RUNS.lock().unwrap_or_else(PoisonError::into_inner);
    let mut pieces = Vec::new();
    let mut run_start = 0usize;
    let mut run_offset = offset;
    let mut action = 0usize;
    let mut close = |run: &[ElementRef<'_>], start: u32| {
        let mut identity = FxHasher::default();
        for element in run {
            address_of(*element).hash(&mut identity);
        }
        let hash = identity.finish();
        let green = runs.run(hash, kind, run);
        pieces.push(Piece {
            green,
            offset: start,
            hash,
        });
    };
    for (i, element) in elements.iter().enumerate() {
        if let NodeOrToken::Node(node) = element
            && is_action(kind_of(node.kind()))
        {
            if action > 0 && ends[action - 1] {
                close(&elements[run_start..i], run_offset);
                run_start = i;
                run_offset = offset;
            }
            action += 1;
        }
        offset += u32::from(element.text_len());
    }
    if action > 0 {
        close(&elements[run_start..], run_offset);
    }
    runs.prune(pieces.len());
    pieces
}

/// An element of a tree, borrowed.
type ElementRef<'a> = NodeOrToken<&'a GreenNodeData, &'a GreenTokenData>;

/// An element, held.
fn owned(element: ElementRef<'_>) -> Element {
    element.to_owned()
}

/// The address of an element: its identity while the tree is held.
fn address_of(element: ElementRef<'_>) -> usize {
    match element {
        NodeOrToken::Node(n) => std::ptr::from_ref::<GreenNodeData>(n) as usize,
        NodeOrToken::Token(t) => std::ptr::from_ref::<GreenTokenData>(t) as usize,
    }
}

/// The runs made lately, by the hash of their elements' identities: a
/// run whose elements an edit left alone is the same node as before, so
/// it is neither built again nor compared but by address.
struct RunCache {
    /// Identity hash → the run's node, with the generation that last used it.
    map: HashMap<u64, (GreenNode, u64), FxBuildHasher>,
    generation: u64,
}

static RUNS: Mutex<RunCache> = Mutex::new(RunCache {
    map: HashMap::with_hasher(FxBuildHasher),
    generation: 0,
});

impl RunCache {
    /// The node of kind `kind` holding `elements`: the one made before
    /// if it holds exactly these, else a new one.
    fn run(
        &mut self,
        hash: u64,
        kind: rowan::SyntaxKind,
        elements: &[ElementRef<'_>],
    ) -> GreenNode {
        let generation = self.generation;
        if let Some((green, used)) = self.map.get_mut(&hash)
            && green.kind() == kind
            && green.children().len() == elements.len()
            && green
                .children()
                .zip(elements)
                .all(|(held, &element)| address_of(held) == address_of(element))
        {
            *used = generation;
            return green.clone();
        }
        let green = GreenNode::new(kind, elements.iter().map(|&e| owned(e)));
        self.map.insert(hash, (green.clone(), generation));
        green
    }

    /// Ends a generation; forgets the runs not used lately once the cache
    /// holds many more than one tree uses.
    fn prune(&mut self, used: usize) {
        if self.map.len() > 2 * used + 1024 {
            let generation = self.generation;
            self.map.retain(|_, entry| entry.1 == generation);
        }
        self.generation += 1;
    }
}

/// For the code hashes of a group's actions, whether a run ends after
/// each (see the module's documentation).
pub(crate) fn cut_points(hashes: &[u64]) -> Vec<bool> {
    let places: Vec<u64> = (0..hashes.len())
        .map(|i| {
            let window = &hashes[i.saturating_sub(WINDOW - 1)..=i];
            let mut h = window.iter().fold(0u64, |acc, &x| {
                (acc ^ x)
                    .wrapping_mul(0x9e37_79b9_7f4a_7c15)
                    .rotate_left(29)
            });
            // The finaliser of MurmurHash3: every bit counts.
            h ^= h >> 33;
            h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
            h ^= h >> 33;
            h
        })
        .collect();
    let before = window_minima(places.iter().copied());
    let mut after = window_minima(places.iter().rev().copied());
    after.reverse();
    let mut ends = Vec::with_capacity(places.len());
    let mut run = 0usize;
    for (i, &place) in places.iter().enumerate() {
        run += 1;
        let smallest = place <= before[i] && place <= after[i];
        let end = run >= MAX_ACTIONS || (run >= MIN_ACTIONS && smallest);
        if end {
            run = 0;
        }
        ends.push(end);
    }
    ends
}

/// For each value, the smallest of it and the [`REACH`] before it.
fn window_minima(values: impl Iterator<Item = u64>) -> Vec<u64> {
    // Indices of increasing values, the front the smallest in reach.
    let mut queue: std::collections::VecDeque<(usize, u64)> = std::collections::VecDeque::new();
    let mut minima = Vec::new();
    for (i, v) in values.enumerate() {
        while queue.back().is_some_and(|&(_, b)| b >= v) {
            queue.pop_back();
        }
        queue.push_back((i, v));
        while queue.front().is_some_and(|&(j, _)| j + REACH < i) {
            queue.pop_front();
        }
        minima.push(queue.front().map_or(v, |&(_, m)| m));
    }
    minima
}

/// The hashes of the code of the action nodes seen lately, by address.
struct HashCache {
    /// Node address → the node (held, so the address stays its own) and
    /// the hash of its code, with the generation that last used it.
    map: HashMap<usize, (GreenNode, u64, u64), FxBuildHasher>,
    generation: u64,
}

static HASHES: Mutex<HashCache> = Mutex::new(HashCache {
    map: HashMap::with_hasher(FxBuildHasher),
    generation: 0,
});

impl HashCache {
    fn hash_of(&mut self, node: &GreenNodeData) -> u64 {
        let generation = self.generation;
        let key = std::ptr::from_ref::<GreenNodeData>(node) as usize;
        let entry = self
            .map
            .entry(key)
            .or_insert_with(|| (node.to_owned(), code_hash(node), generation));
        entry.2 = generation;
        entry.1
    }

    /// Ends a generation; forgets the nodes not used lately once the cache
    /// holds many more than one tree uses.
    fn prune(&mut self, used: usize) {
        if self.map.len() > 2 * used + 4096 {
            let generation = self.generation;
            self.map.retain(|_, entry| entry.2 == generation);
        }
        self.generation += 1;
    }
}

/// The hash of a tree's code: its nodes' kinds and its significant
/// tokens, whatever whitespace and comments lie between them.
pub(crate) fn code_hash(node: &GreenNodeData) -> u64 {
    let mut hasher = FxHasher::default();
    let mut stack = vec![node.children()];
    node.kind().0.hash(&mut hasher);
    while let Some(children) = stack.last_mut() {
        match children.next() {
            None => {
                stack.pop();
                u16::MAX.hash(&mut hasher);
            }
            Some(NodeOrToken::Node(n)) => {
                n.kind().0.hash(&mut hasher);
                stack.push(n.children());
            }
            Some(NodeOrToken::Token(t)) => {
                if !kind_of(t.kind()).is_trivia() {
                    t.kind().0.hash(&mut hasher);
                    t.text().hash(&mut hasher);
                }
            }
        }
    }
    hasher.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn main_of(text: &str) -> GreenNode {
        let parse = mimic_syntax::parse(text);
        let node = parse
            .syntax_node()
            .children()
            .find(|n| n.kind() == MAIN)
            .expect("a main");
        node.green().into_owned()
    }

    fn program(actions: usize) -> String {
        let mut text = String::from("main <left=1> {\n");
        for i in 0..actions {
            text.push_str(&format!("  jaw <in=0.1, value=0.{i}>; // action {i}\n"));
        }
        text.push_str("}\n");
        text
    }

    #[test]
    fn runs_cover_the_group_between_its_brackets() {
        let text = program(200);
        let main = main_of(&text);
        let split = split_main(&main).expect("actions");
        assert!(split.pieces.len() > 1, "{} runs", split.pieces.len());
        let open = text.find('{').unwrap() + 1;
        let close = text.rfind('}').unwrap();
        let mut at = open as u32;
        for piece in &split.pieces {
            assert_eq!(piece.offset, at);
            at += u32::from(piece.green.text_len());
        }
        assert_eq!(at as usize, close);
        // The skeleton keeps `main`'s own tokens and nothing of the runs.
        let skeleton = mimic_syntax::SyntaxNode::new_root(split.skeleton.clone()).to_string();
        assert_eq!(skeleton, "main <left=1> {}\n".trim_end());
    }

    #[test]
    fn a_main_cut_again_gets_the_same_runs_and_another_main_its_own() {
        let first_text = program(200);
        let other_text = program(150);
        let first = split_main(&main_of(&first_text)).expect("actions");
        let main = main_of(&first_text);
        let cut = split_main(&main).expect("actions");
        let other = split_main(&main_of(&other_text)).expect("actions");
        let again = split_main(&main).expect("actions");
        let nodes = |split: &Split| -> Vec<usize> {
            split
                .pieces
                .iter()
                .map(|p| std::ptr::from_ref::<GreenNodeData>(&p.green) as usize)
                .collect()
        };
        assert_eq!(nodes(&cut), nodes(&again));
        let length = |split: &Split| -> u32 {
            split
                .pieces
                .iter()
                .map(|p| u32::from(p.green.text_len()))
                .sum()
        };
        assert_eq!(length(&again), length(&first));
        assert_eq!(nodes(&first).len(), nodes(&again).len());
        assert!(length(&other) < length(&first));
    }

    #[test]
    fn an_edit_moves_only_the_boundaries_next_to_it() {
        let text = program(2000);
        let before = split_main(&main_of(&text)).expect("actions");
        // Delete the 1000th action.
        let start = text.find("  jaw <in=0.1, value=0.1000>").unwrap();
        let end = start + text[start..].find('\n').unwrap() + 1;
        let edited = format!("{}{}", &text[..start], &text[end..]);
        let after = split_main(&main_of(&edited)).expect("actions");
        let (same, all) = runs_kept(&before, &after);
        assert!(
            same + 3 >= all,
            "{same} of {all} runs kept after deleting one action"
        );
        let sizes = action_counts(&before);
        assert!(sizes.iter().all(|&n| n <= MAX_ACTIONS));
        assert!(sizes[..sizes.len() - 1].iter().all(|&n| n >= MIN_ACTIONS));
    }

    /// How many runs of `before` have the code of a run of `after`, and
    /// how many runs `before` has.
    fn runs_kept(before: &Split, after: &Split) -> (usize, usize) {
        let hashes = |s: &Split| {
            s.pieces
                .iter()
                .map(|p| code_hash(&p.green))
                .collect::<Vec<_>>()
        };
        let (a, b) = (hashes(before), hashes(after));
        (a.iter().filter(|h| b.contains(h)).count(), a.len())
    }

    /// The number of actions of each run.
    fn action_counts(split: &Split) -> Vec<usize> {
        split
            .pieces
            .iter()
            .map(|p| p.green.children().filter(|c| c.as_node().is_some()).count())
            .collect()
    }

    /// A program of a few repeated blocks has only a few hashes, maybe no
    /// one-in-32 cut among them: it is still cut by its content, so
    /// deleting one block keeps the runs after it.
    #[test]
    fn repeated_blocks_are_cut_by_their_content() {
        let block = |i: usize| {
            format!(
                "  [ // block {i}\n    jaw <in=0.05,value=0.3{}>;\n    blink;\n  ]\n",
                i % 7
            )
        };
        let text: String = std::iter::once("main {\n".to_string())
            .chain((0..3000).map(block))
            .chain(std::iter::once("}\n".to_string()))
            .collect();
        let before = split_main(&main_of(&text)).expect("actions");
        let sizes = action_counts(&before);
        assert!(sizes.iter().all(|&n| n < MAX_ACTIONS), "{sizes:?}");
        let start = text.find("  [ // block 1500\n").unwrap();
        let end = text.find("  [ // block 1501\n").unwrap();
        let edited = format!("{}{}", &text[..start], &text[end..]);
        let after = split_main(&main_of(&edited)).expect("actions");
        let (same, all) = runs_kept(&before, &after);
        assert!(same + 3 >= all, "{same} of {all} runs kept");
    }

    #[test]
    fn code_hash_ignores_trivia() {
        let a = main_of("main { jaw <in=1, value=1>; }");
        let b = main_of("main {\n  // note\n  jaw <in=1,value=1>;\n}");
        let c = main_of("main { jaw <in=1, value=2>; }");
        assert_eq!(code_hash(&a), code_hash(&b));
        assert_ne!(code_hash(&a), code_hash(&c));
    }

    #[test]
    fn a_group_without_actions_is_not_cut() {
        assert!(split_main(&main_of("main { }")).is_none());
        assert!(split_main(&main_of("main")).is_none());
    }
}
