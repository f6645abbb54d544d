//! Pass one of the timing resolver (spec 5), one item at a time: every
//! group of the item's body laid out relative to its own start (children's
//! offsets, elastic spans, the group's duration), the extent and the
//! expansion size of every node, and the §5 errors, reported here once.
//!
//! Timing is invariant under translation, so a layout depends only on the
//! item's body and on the [`Summary`] of each macro it uses: an edit that
//! does not change them leaves the layout equal.

use la_arena::ArenaMap;

use crate::diagnostic::{Code, NodeDiagnostic};
use crate::lower::{ItemBody, NodeId, NodeKind};
use crate::params::Align;
use crate::time::Time;

/// The most timeline entries the expanded program may have.
pub const MAX_ENTRIES: u64 = 2_000_000;
/// The deepest nesting of groups and macro uses once expanded.
pub const MAX_DEPTH: u32 = 512;

/// The extent of a node relative to its start.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Extent {
    /// A fixed duration.
    Fixed(Time),
    /// An oscillation without `duration`.
    Elastic,
    /// Left out of timing because of an error.
    Invalid,
}

/// Where a child of a group lies, relative to the group's start.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Place {
    /// The child.
    pub child: NodeId,
    /// Its start.
    pub start: Time,
    /// Its end.
    pub end: Time,
}

/// A group laid out relative to its start.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GroupLayout {
    /// The children that are timed, in source order.
    pub places: Vec<Place>,
    /// The group's duration.
    pub duration: Time,
}

/// The expansion of a node: how many timeline entries it gives (saturating)
/// and how deep they nest.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Size {
    /// Timeline entries.
    pub entries: u64,
    /// Atomic actions among them (what pass two reserves room for).
    pub atomic: u64,
    /// Nesting depth.
    pub depth: u32,
}

/// What the items that use a macro need of its layout.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Summary {
    /// The extent of the macro's body.
    pub extent: Extent,
    /// The expansion of the macro's body.
    pub size: Size,
}

/// What a layout needs from other items.
pub struct Dependencies<'a> {
    /// The summary of the macro named so, `None` when its uses cannot be
    /// timed (no such macro, no body, or a recursive one).
    pub macro_summary: &'a dyn Fn(&str) -> Option<Summary>,
    /// The number of parameters the expression named so sets.
    pub expression_size: &'a dyn Fn(&str) -> usize,
    /// For `main`: the summary of root `index` of part `part`.
    pub part_summary: &'a dyn Fn(u32, u32) -> Option<Summary>,
}

/// The layout of one item's body.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ItemLayout {
    extents: ArenaMap<NodeId, Extent>,
    groups: ArenaMap<NodeId, GroupLayout>,
    sizes: ArenaMap<NodeId, Size>,
    /// The §5 errors of the item.
    pub diagnostics: Vec<NodeDiagnostic<NodeId>>,
    /// What users of the item see: its root's summary.
    pub summary: Option<Summary>,
    /// A part's: the summary of each of its roots, in order.
    pub roots: Vec<Summary>,
}

impl ItemLayout {
    /// The extent of node `id` (invalid when it was not laid out).
    pub fn extent(&self, id: NodeId) -> Extent {
        self.extents.get(id).copied().unwrap_or(Extent::Invalid)
    }

    /// The layout of group `id`.
    pub fn group(&self, id: NodeId) -> Option<&GroupLayout> {
        self.groups.get(id)
    }

    /// The expansion of node `id`.
    pub fn size(&self, id: NodeId) -> Size {
        self.sizes.get(id).copied().unwrap_or_default()
    }
}

/// A diagnostic of a time that leaves the representable range.
pub(crate) fn overflow<At>(at: At) -> NodeDiagnostic<At> {
    NodeDiagnostic::new(
        Code::TimeOutOfRange,
        at,
        "this action's times leave the representable range (about ±292 years)",
    )
}

/// Lays out the body of an item.
pub fn layout_item(body: &ItemBody, deps: &Dependencies<'_>) -> ItemLayout {
    let mut layouter = Layouter {
        body,
        deps,
        out: ItemLayout::default(),
    };
    if let Some(root) = body.root {
        let size = layouter.size(root);
        let extent = layouter.extent(root, 0);
        layouter.out.summary = Some(Summary { extent, size });
    }
    for &root in &body.roots {
        // A part's roots stand directly in `main`'s group, one level in.
        let size = layouter.size(root);
        let extent = layouter.extent(root, 1);
        layouter.out.roots.push(Summary { extent, size });
    }
    layouter.out
}

struct Layouter<'a> {
    body: &'a ItemBody,
    deps: &'a Dependencies<'a>,
    out: ItemLayout,
}

impl Layouter<'_> {
    fn report(&mut self, diagnostic: NodeDiagnostic<NodeId>) {
        self.out.diagnostics.push(diagnostic);
    }

    /// The expansion of node `id` (memoised).
    fn size(&mut self, id: NodeId) -> Size {
        if let Some(&size) = self.out.sizes.get(id) {
            return size;
        }
        if let NodeKind::Part { part, index } = self.body.nodes[id].kind {
            // The stand-in is its action: no entry of its own.
            let size = (self.deps.part_summary)(part, index).map_or_else(Size::default, |s| s.size);
            self.out.sizes.insert(id, size);
            return size;
        }
        let atomic = matches!(
            self.body.nodes[id].kind,
            NodeKind::Fade(_) | NodeKind::Oscillation(_) | NodeKind::Keyframes { .. }
        );
        let mut size = Size {
            entries: 1,
            atomic: u64::from(atomic),
            depth: 1,
        };
        let mut add = |inner: Size| {
            size.entries = size.entries.saturating_add(inner.entries);
            size.atomic = size.atomic.saturating_add(inner.atomic);
            size.depth = size.depth.max(inner.depth.saturating_add(1));
        };
        match &self.body.nodes[id].kind {
            NodeKind::Group { children, .. } => {
                for &c in children {
                    add(self.size(c));
                }
            }
            NodeKind::Macro(name) => {
                if let Some(summary) = (self.deps.macro_summary)(name) {
                    add(summary.size);
                }
            }
            NodeKind::Expression(name) => {
                let levels = (self.deps.expression_size)(name) as u64;
                add(Size {
                    entries: levels,
                    atomic: levels,
                    depth: 1,
                });
            }
            _ => {}
        }
        self.out.sizes.insert(id, size);
        size
    }

    /// The extent of node `id` relative to its start (memoised).
    fn extent(&mut self, id: NodeId, depth: u32) -> Extent {
        if let Some(&extent) = self.out.extents.get(id) {
            return extent;
        }
        if depth > MAX_DEPTH {
            self.report(NodeDiagnostic::new(
                Code::NestingLimit,
                id,
                format!("actions and macro uses are nested more than {MAX_DEPTH} levels deep"),
            ));
            self.out.extents.insert(id, Extent::Invalid);
            return Extent::Invalid;
        }
        let node = &self.body.nodes[id];
        let params = &node.params;
        let extent = if params.invalid {
            Extent::Invalid
        } else {
            match &node.kind {
                NodeKind::Invalid => Extent::Invalid,
                NodeKind::Fade(_) | NodeKind::Expression(_) => {
                    let d = params
                        .fade_in
                        .unwrap_or_default()
                        .checked_add(params.hold.unwrap_or_default())
                        .and_then(|d| d.checked_add(params.fade_out.unwrap_or_default()));
                    match d {
                        Some(d) => Extent::Fixed(d),
                        None => {
                            self.report(overflow(id));
                            Extent::Invalid
                        }
                    }
                }
                NodeKind::Oscillation(_) => params.duration.map_or(Extent::Elastic, Extent::Fixed),
                NodeKind::Keyframes { times, .. } => {
                    Extent::Fixed(times.last().copied().unwrap_or_default())
                }
                NodeKind::Macro(name) => {
                    (self.deps.macro_summary)(name).map_or(Extent::Invalid, |s| s.extent)
                }
                NodeKind::Part { part, index } => {
                    (self.deps.part_summary)(*part, *index).map_or(Extent::Invalid, |s| s.extent)
                }
                NodeKind::Group { .. } => match self.layout(id, depth) {
                    Some(duration) => Extent::Fixed(duration),
                    None => Extent::Invalid,
                },
            }
        };
        self.out.extents.insert(id, extent);
        extent
    }

    /// Lays out group `id` relative to its start; its duration.
    fn layout(&mut self, id: NodeId, depth: u32) -> Option<Time> {
        if let Some(layout) = self.out.groups.get(id) {
            return Some(layout.duration);
        }
        let NodeKind::Group { sequence, children } = &self.body.nodes[id].kind else {
            return None;
        };
        let layout = if *sequence {
            self.layout_sequence(children, depth)
        } else {
            self.layout_parallel(id, children, depth)
        }?;
        let duration = layout.duration;
        self.out.groups.insert(id, layout);
        Some(duration)
    }

    fn layout_sequence(&mut self, children: &[NodeId], depth: u32) -> Option<GroupLayout> {
        let mut cursor = Time::ZERO;
        let mut end = Time::ZERO;
        let mut places = Vec::with_capacity(children.len());
        for &child in children {
            let Extent::Fixed(d) = self.extent(child, depth + 1) else {
                continue;
            };
            let left = self.body.nodes[child].params.align.left();
            let Some((start, child_end)) = cursor
                .checked_add(left)
                .and_then(|s| s.checked_add(d).map(|e| (s, e)))
            else {
                self.report(overflow(child));
                return None;
            };
            places.push(Place {
                child,
                start,
                end: child_end,
            });
            cursor = child_end;
            end = end.max(child_end);
        }
        Some(GroupLayout {
            places,
            duration: end,
        })
    }

    fn layout_parallel(
        &mut self,
        id: NodeId,
        children: &[NodeId],
        depth: u32,
    ) -> Option<GroupLayout> {
        let extents: Vec<Extent> = children
            .iter()
            .map(|&c| self.extent(c, depth + 1))
            .collect();
        let body = self.body;
        let align = |c: NodeId| body.nodes[c].params.align;
        let mut places: Vec<Option<Place>> = vec![None; children.len()];
        // 1. children without `right` start at `left`.
        let mut reference: Option<Time> = None;
        for (i, (&child, extent)) in children.iter().zip(&extents).enumerate() {
            if let (Extent::Fixed(d), Align::Default | Align::Left(_)) = (extent, align(child)) {
                let start = align(child).left();
                let Some(end) = start.checked_add(*d) else {
                    self.report(overflow(child));
                    return None;
                };
                places[i] = Some(Place { child, start, end });
                reference = Some(reference.map_or(end, |e: Time| e.max(end)));
            }
        }
        // 2. the reference end: the latest of those, else the longest
        // right-aligned duration.
        let reference = reference.unwrap_or_else(|| {
            children
                .iter()
                .zip(&extents)
                .filter_map(|(&c, e)| match (e, align(c)) {
                    (Extent::Fixed(d), Align::Right(_)) => Some(*d),
                    _ => None,
                })
                .max()
                .unwrap_or_default()
        });
        // 3. right-aligned children end at `E + d`.
        for (i, (&child, extent)) in children.iter().zip(&extents).enumerate() {
            if let (Extent::Fixed(d), Align::Right(shift)) = (extent, align(child)) {
                let Some((start, end)) = reference
                    .checked_add(shift)
                    .and_then(|e| e.checked_sub(*d).map(|s| (s, e)))
                else {
                    self.report(overflow(child));
                    return None;
                };
                places[i] = Some(Place { child, start, end });
            }
        }
        // 4. the parallel's end.
        let fixed = places.iter().flatten().map(|p| p.end);
        let any_fixed = places.iter().any(Option::is_some);
        let end = fixed.fold(Time::ZERO, Time::max);
        // 5. elastic children span `[left, end]`.
        let mut any_elastic = false;
        for (i, (&child, extent)) in children.iter().zip(&extents).enumerate() {
            if *extent != Extent::Elastic {
                continue;
            }
            any_elastic = true;
            match align(child) {
                Align::Right(_) => self.report(
                    NodeDiagnostic::new(
                        Code::RightOnElastic,
                        child,
                        "an oscillation without `duration` spans to the parallel's end; it cannot be right-aligned",
                    )
                    .with_help("remove `right`, or give it a `duration`"),
                ),
                alignment => {
                    let start = alignment.left();
                    if any_fixed && start >= end {
                        self.report(
                            NodeDiagnostic::new(
                                Code::ElasticStartsAtEnd,
                                child,
                                format!(
                                    "this oscillation starts {} s into the parallel, \
                                     which already ends at {} s; it would never run",
                                    start.short(),
                                    end.short()
                                ),
                            )
                            .with_help("lower its `left`, or give it a `duration`"),
                        );
                    } else if any_fixed {
                        places[i] = Some(Place { child, start, end });
                    }
                }
            }
        }
        if any_elastic && !any_fixed {
            self.report(
                NodeDiagnostic::new(
                    Code::AllElastic,
                    id,
                    "every action of this parallel is an oscillation without `duration`, \
                     so nothing gives the parallel a length",
                )
                .with_help("give one of them a `duration`, or add an action of fixed length"),
            );
        }
        Some(GroupLayout {
            places: places.into_iter().flatten().collect(),
            duration: end,
        })
    }
}
