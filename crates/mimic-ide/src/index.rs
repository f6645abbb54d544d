//! An index of the timeline by text range, built once per revision for the
//! features that look up the entries of many actions (lenses, inlay hints,
//! symbols, hover).

use std::collections::HashMap;
use std::sync::Arc;

use mimic_analysis::{EntryKind, ResolvedProgram, TimelineEntry};

use crate::db::{SourceFile, analysis};

/// The timeline entries of a program by the text they come from.
#[derive(Debug, Default, PartialEq, Eq)]
pub(crate) struct TimelineIndex {
    /// Entry indices by text range, in timeline order.
    by_range: HashMap<(u32, u32), Vec<usize>>,
    /// One group per action or group of the source with every expansion,
    /// in source order; the program's own group and the fades of
    /// expression uses are left out.
    by_text: Vec<Vec<usize>>,
}

impl TimelineIndex {
    /// Indexes the timeline of `program`.
    pub(crate) fn new(program: &ResolvedProgram) -> TimelineIndex {
        let mut by_range: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
        for (i, entry) in program.timeline.iter().enumerate() {
            by_range.entry(entry.range).or_default().push(i);
        }
        let mut by_text: Vec<Vec<usize>> = Vec::new();
        let mut slot: HashMap<((u32, u32), EntryKind), usize> = HashMap::new();
        let mut expression: Option<(u32, u32)> = None;
        for (i, entry) in program.timeline.iter().enumerate().skip(1) {
            if entry.kind == EntryKind::Expression {
                expression = Some(entry.range);
            } else if entry.kind == EntryKind::Fade && expression == Some(entry.range) {
                continue;
            }
            match slot.get(&(entry.range, entry.kind)) {
                Some(&s) => by_text[s].push(i),
                None => {
                    slot.insert((entry.range, entry.kind), by_text.len());
                    by_text.push(vec![i]);
                }
            }
        }
        let timeline = &program.timeline;
        by_text.sort_by_key(|g| {
            (
                timeline[g[0]].range.0,
                std::cmp::Reverse(timeline[g[0]].range.1),
            )
        });
        TimelineIndex { by_range, by_text }
    }

    /// The entries of the text `range` of `kinds`, one per expansion.
    pub(crate) fn at<'a>(
        &'a self,
        program: &'a ResolvedProgram,
        range: (u32, u32),
        kinds: &'a [EntryKind],
    ) -> impl Iterator<Item = (usize, &'a TimelineEntry)> + 'a {
        self.by_range
            .get(&range)
            .into_iter()
            .flatten()
            .map(|&i| (i, &program.timeline[i]))
            .filter(move |(_, e)| kinds.contains(&e.kind))
    }

    /// The entries grouped by text (see [`TimelineIndex::by_text`]).
    pub(crate) fn by_text<'a>(
        &'a self,
        program: &'a ResolvedProgram,
    ) -> impl Iterator<Item = Vec<&'a TimelineEntry>> + 'a {
        self.by_text
            .iter()
            .map(|g| g.iter().map(|&i| &program.timeline[i]).collect())
    }
}

/// The timeline index of a program (empty without a program).
#[salsa::tracked(returns(clone))]
pub(crate) fn timeline_index(db: &dyn salsa::Database, file: SourceFile) -> Arc<TimelineIndex> {
    let analysis = analysis(db, file);
    Arc::new(
        analysis
            .program
            .as_ref()
            .map(TimelineIndex::new)
            .unwrap_or_default(),
    )
}
