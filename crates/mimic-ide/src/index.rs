//! An index of the timeline by the node each entry comes from, built once
//! per resolved program for the features that look up the entries of many
//! actions (lenses, inlay hints, symbols, hover). Position-free like the
//! program: it is not rebuilt when an edit only moves text.

use std::collections::HashMap;
use std::sync::Arc;

use mimic_analysis::item::item_index;
use mimic_analysis::{EntryKind, ResolvedProgram, SourceMap, SourceRef, TimelineEntry};

use crate::db::SourceFile;
use crate::semantics::{item_keys, lower_item, resolved};
use crate::util::spans_summary;

/// At most this many expansions of one text are listed, in its lens and in
/// its inlay hint alike (then `+N more`).
pub(crate) const SPANS: usize = 2;

/// The entries of one action or group of the source, with every
/// expansion, and their summaries.
#[derive(Debug, PartialEq, Eq)]
pub(crate) struct TextEntries {
    /// The node.
    pub(crate) source: SourceRef,
    /// The entries' kind.
    pub(crate) kind: EntryKind,
    /// The entries, in timeline order.
    pub(crate) entries: Vec<usize>,
    /// The spans of its expansions: `0 s → 10 s · 20 s → 30 s · +2 more`.
    pub(crate) spans: String,
    /// The inlay hint label: ` ⟨0 s → 10 s · +1 more⟩`.
    pub(crate) hint: String,
}

/// The timeline entries of a program by the node they come from.
#[derive(Debug, Default, PartialEq, Eq)]
pub(crate) struct TimelineIndex {
    /// Entry indices of each node's own entries (an expression use's, not
    /// its fades'), in timeline order.
    by_node: HashMap<SourceRef, Vec<usize>>,
    /// Every node but the program's own group, in source order.
    texts: Vec<TextEntries>,
    /// The texts of atomic actions and uses (never nested in each other,
    /// so their ends are in source order too), by index into `texts`.
    leaves: Vec<usize>,
}

impl TimelineIndex {
    /// Indexes the timeline of `program`; `order` gives each node's place
    /// in the source (item, then anchors).
    pub(crate) fn new(
        program: &ResolvedProgram,
        order: &dyn Fn(SourceRef) -> (usize, u32, std::cmp::Reverse<u32>),
    ) -> TimelineIndex {
        let mut by_node: HashMap<SourceRef, Vec<usize>> = HashMap::new();
        let mut slot: HashMap<SourceRef, usize> = HashMap::new();
        let mut groups: Vec<(SourceRef, EntryKind, Vec<usize>)> = Vec::new();
        let mut expression: Option<SourceRef> = None;
        for (i, entry) in program.timeline.iter().enumerate() {
            if entry.kind == EntryKind::Expression {
                expression = Some(entry.source);
            } else if entry.kind == EntryKind::Fade && expression == Some(entry.source) {
                continue;
            }
            by_node.entry(entry.source).or_default().push(i);
            if i == 0 {
                continue;
            }
            match slot.get(&entry.source) {
                Some(&s) => groups[s].2.push(i),
                None => {
                    slot.insert(entry.source, groups.len());
                    groups.push((entry.source, entry.kind, vec![i]));
                }
            }
        }
        groups.sort_by_cached_key(|g| order(g.0));
        let entries = |ids: &[usize]| -> Vec<&TimelineEntry> {
            ids.iter().map(|&i| &program.timeline[i]).collect()
        };
        let texts: Vec<TextEntries> = groups
            .into_iter()
            .map(|(source, kind, ids)| {
                let list = entries(&ids);
                let spans = spans_summary(&list, SPANS, " · ");
                TextEntries {
                    source,
                    kind,
                    hint: format!(" ⟨{spans}⟩"),
                    spans,
                    entries: ids,
                }
            })
            .collect();
        let leaves = (0..texts.len())
            .filter(|&i| !texts[i].kind.is_group())
            .collect();
        TimelineIndex {
            by_node,
            texts,
            leaves,
        }
    }

    /// The entries of node `at` (an expression use's own, not its fades),
    /// one per expansion.
    pub(crate) fn entries(&self, at: SourceRef) -> &[usize] {
        self.by_node.get(&at).map_or(&[], Vec::as_slice)
    }

    /// Every node but the program's group, in source order.
    pub(crate) fn texts(&self) -> &[TextEntries] {
        &self.texts
    }

    /// The atomic actions and uses whose text ends within `range`.
    pub(crate) fn leaves_ending_in<'a>(
        &'a self,
        map: &'a SourceMap,
        range: (u32, u32),
    ) -> impl Iterator<Item = (&'a TextEntries, u32)> + 'a {
        let end = |i: usize| map.node_range(self.texts[i].source).1;
        let first = self.leaves.partition_point(|&i| end(i) < range.0);
        self.leaves[first..]
            .iter()
            .map(move |&i| (&self.texts[i], end(i)))
            .take_while(move |&(_, e)| e <= range.1)
    }
}

/// The timeline index of a program (empty without a program).
#[salsa::tracked(returns(clone))]
pub(crate) fn timeline_index(db: &dyn salsa::Database, file: SourceFile) -> Arc<TimelineIndex> {
    let timed = resolved(db, file);
    let Some(program) = &timed.program else {
        return Arc::new(TimelineIndex::default());
    };
    let keys = item_keys(db, file);
    let maps: Vec<_> = keys
        .iter()
        .map(|k| Arc::clone(&lower_item(db, file, k.clone()).source_map))
        .collect();
    let order = |at: SourceRef| {
        let index = item_index(at.item);
        let (a, b) = maps
            .get(index)
            .and_then(|m| m.nodes.get(at.node).copied())
            .unwrap_or_default();
        (index, a, std::cmp::Reverse(b))
    };
    Arc::new(TimelineIndex::new(program, &order))
}
