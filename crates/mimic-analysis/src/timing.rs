//! The timing resolver (spec 5): the start and end of every action and group
//! of the expanded program, exactly.
//!
//! Timing is invariant under translation, so it runs in two passes. The
//! first lays out every lowered group once, relative to its own start
//! (children's offsets, elastic spans, the group's duration), memoised per
//! syntax node, and reports the errors of section 5 there, once. The second
//! walks the expanded program from `main`, adds the offsets up and emits the
//! timeline and the atomic actions in pre-order.

use crate::diagnostic::{Code, Diagnostic};
use crate::lines::LineIndex;
use crate::lower::{Lowered, NodeId, NodeKind};
use crate::names::{DefKind, Definitions};
use crate::params::Align;
use crate::resolved::{
    AtomicAction, Blend, Curve, EntryKind, Name, ResolvedProgram, Shape, TimelineEntry,
};
use crate::time::Time;

/// The most timeline entries the expanded program may have.
pub const MAX_ENTRIES: u64 = 2_000_000;
/// The deepest nesting of groups and macro uses once expanded.
pub const MAX_DEPTH: u32 = 512;

/// The extent of a node relative to its start.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Extent {
    /// A fixed duration.
    Fixed(Time),
    /// An oscillation without `duration`.
    Elastic,
    /// Left out of timing because of an error.
    Invalid,
}

/// Where a child of a group lies, relative to the group's start.
#[derive(Copy, Clone, Debug)]
struct Place {
    child: NodeId,
    start: Time,
    end: Time,
}

/// A group laid out relative to its start.
#[derive(Clone, Debug)]
struct Layout {
    places: Vec<Place>,
    duration: Time,
}

/// Resolves the timing of a lowered program.
pub struct Resolver<'a> {
    lowered: &'a Lowered,
    defs: &'a Definitions,
    on_cycle: &'a [bool],
    lines: &'a LineIndex,
    diagnostics: &'a mut Vec<Diagnostic>,
    extents: Vec<Option<Extent>>,
    layouts: Vec<Option<Layout>>,
    sizes: Vec<Option<(u64, u32)>>,
    program: ResolvedProgram,
    before_zero_reported: std::collections::HashSet<(u32, u32)>,
}

fn overflow(range: (u32, u32)) -> Diagnostic {
    Diagnostic::error(
        Code::TimeOutOfRange,
        range,
        "this action's times leave the representable range (about ±292 years)",
    )
}

/// The inherited defaults and position while emitting.
#[derive(Copy, Clone)]
struct Context {
    shape: Option<Shape>,
    blend: Option<Blend>,
    depth: u32,
    /// The range of the outermost macro use being expanded.
    site: Option<(u32, u32)>,
    /// Whether an enclosing entry already starts before 0.
    before_zero: bool,
}

impl<'a> Resolver<'a> {
    /// A resolver over a lowered program.
    pub fn new(
        lowered: &'a Lowered,
        defs: &'a Definitions,
        on_cycle: &'a [bool],
        lines: &'a LineIndex,
        diagnostics: &'a mut Vec<Diagnostic>,
    ) -> Self {
        let n = lowered.nodes.len();
        Resolver {
            lowered,
            defs,
            on_cycle,
            lines,
            diagnostics,
            extents: vec![None; n],
            layouts: vec![None; n],
            sizes: vec![None; n],
            program: ResolvedProgram::default(),
            before_zero_reported: Default::default(),
        }
    }

    /// Lays out every macro body (so that errors in unused definitions are
    /// reported too) and resolves `main`. `None` when there is no `main`
    /// group or it cannot be timed.
    pub fn resolve(
        mut self,
        levels_of: &dyn Fn(usize) -> Vec<(Name, f64)>,
    ) -> Option<ResolvedProgram> {
        for def in self.dependency_order() {
            if let Some(group) = self.lowered.macro_groups[def] {
                self.size(group);
                self.extent(group, 0);
            }
        }
        let main = self.lowered.main?;
        let node = &self.lowered.nodes[main];
        let (size, depth) = self.size(main);
        if depth > MAX_DEPTH {
            self.diagnostics.push(
                Diagnostic::error(
                    Code::NestingLimit,
                    node.range,
                    format!(
                        "groups and macro uses are nested {depth} levels deep once expanded, \
                         more than the limit of {MAX_DEPTH}"
                    ),
                )
                .with_help("flatten the chain of macros that use each other"),
            );
            return None;
        }
        if size > MAX_ENTRIES {
            self.diagnostics.push(
                Diagnostic::error(
                    Code::ExpansionLimit,
                    node.range,
                    format!(
                        "the program expands to {size} actions and groups, more than the limit of {MAX_ENTRIES}"
                    ),
                )
                .with_help("macros that use other macros several times grow exponentially; use fewer levels"),
            );
            return None;
        }
        let Extent::Fixed(duration) = self.extent(main, 0) else {
            return None;
        };
        let start = node.params.align.left();
        let end = start.checked_add(duration);
        let Some(end) = end else {
            self.diagnostics.push(overflow(node.range));
            return None;
        };
        if end <= Time::ZERO && !self.diagnostics.iter().any(Diagnostic::is_error) {
            self.diagnostics.push(Diagnostic::error(
                Code::EmptyProgram,
                node.range,
                format!(
                    "the program ends at {} s; it must last longer than 0 s",
                    end.short()
                ),
            ));
        }
        let context = Context {
            shape: node.params.shape,
            blend: node.params.blend,
            depth: 0,
            site: None,
            before_zero: false,
        };
        self.emit(main, start, context, levels_of);
        self.program.duration = end;
        Some(self.program)
    }

    fn too_deep(&mut self, id: NodeId) {
        self.diagnostics.push(Diagnostic::error(
            Code::NestingLimit,
            self.lowered.nodes[id].range,
            format!("actions and macro uses are nested more than {MAX_DEPTH} levels deep"),
        ));
    }

    /// The number of timeline entries node `id` expands to (saturating) and
    /// the depth of its expansion.
    fn size(&mut self, id: NodeId) -> (u64, u32) {
        if let Some(size) = self.sizes[id] {
            return size;
        }
        let mut size = (1u64, 1u32);
        let mut add = |(n, d): (u64, u32)| {
            size.0 = size.0.saturating_add(n);
            size.1 = size.1.max(d.saturating_add(1));
        };
        match &self.lowered.nodes[id].kind {
            NodeKind::Group { children, .. } => {
                for &c in children {
                    add(self.size(c));
                }
            }
            NodeKind::Macro(def) if !self.on_cycle[*def] => {
                if let Some(group) = self.lowered.macro_groups[*def] {
                    add(self.size(group));
                }
            }
            NodeKind::Expression(def) => {
                if let DefKind::Expression { levels, .. } = &self.defs.list[*def].kind {
                    add((levels.len() as u64, 1));
                }
            }
            _ => {}
        }
        self.sizes[id] = Some(size);
        size
    }

    /// The definitions in an order where every macro comes after the
    /// macros it uses, so that memoised passes never recurse from one macro
    /// body into another more than one level deep.
    fn dependency_order(&self) -> Vec<usize> {
        let n = self.defs.list.len();
        let mut edges: Vec<Vec<usize>> = vec![Vec::new(); n];
        for u in &self.lowered.uses {
            if let Some(from) = u.inside {
                edges[from].push(u.def);
            }
        }
        let mut order = Vec::with_capacity(n);
        let mut seen = vec![false; n];
        for root in 0..n {
            if seen[root] {
                continue;
            }
            seen[root] = true;
            let mut stack = vec![(root, 0usize)];
            while let Some((node, next)) = stack.last_mut() {
                let node = *node;
                if let Some(&to) = edges[node].get(*next) {
                    *next += 1;
                    if !seen[to] {
                        seen[to] = true;
                        stack.push((to, 0));
                    }
                } else {
                    order.push(node);
                    stack.pop();
                }
            }
        }
        order
    }

    /// The extent of node `id` relative to its start.
    fn extent(&mut self, id: NodeId, depth: u32) -> Extent {
        if let Some(extent) = self.extents[id] {
            return extent;
        }
        if depth > MAX_DEPTH {
            self.too_deep(id);
            self.extents[id] = Some(Extent::Invalid);
            return Extent::Invalid;
        }
        let node = &self.lowered.nodes[id];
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
                            self.diagnostics.push(overflow(node.range));
                            Extent::Invalid
                        }
                    }
                }
                NodeKind::Oscillation(_) => params.duration.map_or(Extent::Elastic, Extent::Fixed),
                NodeKind::Keyframes { times, .. } => {
                    Extent::Fixed(times.last().copied().unwrap_or_default())
                }
                NodeKind::Macro(def) => {
                    match (self.on_cycle[*def], self.lowered.macro_groups[*def]) {
                        (false, Some(group)) => self.extent(group, depth + 1),
                        _ => Extent::Invalid,
                    }
                }
                NodeKind::Group { .. } => match self.layout(id, depth) {
                    Some(layout) => Extent::Fixed(layout.duration),
                    None => Extent::Invalid,
                },
            }
        };
        self.extents[id] = Some(extent);
        extent
    }

    /// Lays out group `id` relative to its start (memoised).
    fn layout(&mut self, id: NodeId, depth: u32) -> Option<Layout> {
        if let Some(layout) = &self.layouts[id] {
            return Some(layout.clone());
        }
        let NodeKind::Group { sequence, children } = &self.lowered.nodes[id].kind else {
            return None;
        };
        let children = children.clone();
        let layout = if *sequence {
            self.layout_sequence(&children, depth)
        } else {
            self.layout_parallel(id, &children, depth)
        }?;
        self.layouts[id] = Some(layout.clone());
        Some(layout)
    }

    fn layout_sequence(&mut self, children: &[NodeId], depth: u32) -> Option<Layout> {
        let mut cursor = Time::ZERO;
        let mut end = Time::ZERO;
        let mut places = Vec::with_capacity(children.len());
        for &child in children {
            let Extent::Fixed(d) = self.extent(child, depth + 1) else {
                continue;
            };
            let range = self.lowered.nodes[child].range;
            let left = self.lowered.nodes[child].params.align.left();
            let Some((start, child_end)) = cursor
                .checked_add(left)
                .and_then(|s| s.checked_add(d).map(|e| (s, e)))
            else {
                self.diagnostics.push(overflow(range));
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
        Some(Layout {
            places,
            duration: end,
        })
    }

    fn layout_parallel(&mut self, id: NodeId, children: &[NodeId], depth: u32) -> Option<Layout> {
        let extents: Vec<Extent> = children
            .iter()
            .map(|&c| self.extent(c, depth + 1))
            .collect();
        let align = |c: NodeId| self.lowered.nodes[c].params.align;
        let range = |c: NodeId| self.lowered.nodes[c].range;
        let mut places: Vec<Option<Place>> = vec![None; children.len()];
        // 1. children without `right` start at `left`.
        let mut reference: Option<Time> = None;
        for (i, (&child, extent)) in children.iter().zip(&extents).enumerate() {
            if let (Extent::Fixed(d), Align::Default | Align::Left(_)) = (extent, align(child)) {
                let start = align(child).left();
                let Some(end) = start.checked_add(*d) else {
                    self.diagnostics.push(overflow(range(child)));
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
                    self.diagnostics.push(overflow(range(child)));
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
                Align::Right(_) => self.diagnostics.push(
                    Diagnostic::error(
                        Code::RightOnElastic,
                        range(child),
                        "an oscillation without `duration` spans to the parallel's end; it cannot be right-aligned",
                    )
                    .with_help("remove `right`, or give it a `duration`"),
                ),
                alignment => {
                    let start = alignment.left();
                    if any_fixed && start >= end {
                        self.diagnostics.push(
                            Diagnostic::error(
                                Code::ElasticStartsAtEnd,
                                range(child),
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
            self.diagnostics.push(
                Diagnostic::error(
                    Code::AllElastic,
                    self.lowered.nodes[id].range,
                    "every action of this parallel is an oscillation without `duration`, \
                     so nothing gives the parallel a length",
                )
                .with_help("give one of them a `duration`, or add an action of fixed length"),
            );
        }
        Some(Layout {
            places: places.into_iter().flatten().collect(),
            duration: end,
        })
    }

    fn push_entry(
        &mut self,
        kind: EntryKind,
        parameter: Option<Name>,
        range: (u32, u32),
        start: Time,
        end: Time,
        depth: u32,
    ) -> usize {
        self.program.timeline.push(TimelineEntry {
            kind,
            parameter,
            range,
            line_start: self.lines.line(range.0),
            line_end: self.lines.line(range.1.saturating_sub(1).max(range.0)),
            start,
            end,
            depth,
            action: None,
        });
        self.program.timeline.len() - 1
    }

    fn push_atomic(
        &mut self,
        entry: usize,
        parameter: Name,
        start: Time,
        end: Time,
        context: Context,
        curve: Curve,
    ) {
        let default_shape = match curve {
            Curve::Oscillation { .. } => Shape::Sin,
            _ => Shape::Linear,
        };
        self.program.timeline[entry].action = Some(self.program.actions.len());
        self.program.actions.push(AtomicAction {
            parameter,
            entry,
            start,
            end,
            shape: context.shape.unwrap_or(default_shape),
            blend: context.blend.unwrap_or(Blend::Add),
            curve,
            active: None,
        });
    }

    /// Emits node `id` starting at `start`, and everything inside it.
    fn emit(
        &mut self,
        id: NodeId,
        start: Time,
        outer: Context,
        levels_of: &dyn Fn(usize) -> Vec<(Name, f64)>,
    ) {
        let lowered = self.lowered;
        let node = &lowered.nodes[id];
        let extent = self.extent(id, outer.depth);
        let end = match extent {
            Extent::Fixed(d) => start.checked_add(d),
            // An elastic child is emitted by its parallel with its span.
            Extent::Elastic | Extent::Invalid => return,
        };
        let Some(end) = end else {
            self.diagnostics.push(overflow(node.range));
            return;
        };
        let mut context = Context {
            shape: node.params.shape.or(outer.shape),
            blend: node.params.blend.or(outer.blend),
            depth: outer.depth + 1,
            ..outer
        };
        self.note_start(start, node.range, &mut context);
        self.emit_with_end(id, start, end, context, levels_of);
    }

    fn note_start(&mut self, start: Time, range: (u32, u32), context: &mut Context) {
        if start < Time::ZERO && !context.before_zero {
            context.before_zero = true;
            let at = context.site.unwrap_or(range);
            if self.before_zero_reported.insert(at) {
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::StartsBeforeZero,
                        at,
                        format!(
                            "this action starts at {} s, before the program's start; \
                             its output before 0 s is dropped",
                            start.short()
                        ),
                    )
                    .with_help("shift it later with a smaller negative `left`"),
                );
            }
        }
    }

    fn emit_with_end(
        &mut self,
        id: NodeId,
        start: Time,
        end: Time,
        context: Context,
        levels_of: &dyn Fn(usize) -> Vec<(Name, f64)>,
    ) {
        let lowered = self.lowered;
        let node = &lowered.nodes[id];
        let depth = context.depth - 1;
        let params = &node.params;
        match &node.kind {
            NodeKind::Group { sequence, .. } => {
                let kind = if *sequence {
                    EntryKind::Sequence
                } else {
                    EntryKind::Parallel
                };
                self.push_entry(kind, None, node.range, start, end, depth);
                let Some(layout) = self.layout(id, depth) else {
                    return;
                };
                for place in layout.places {
                    let Some(child_start) = start.checked_add(place.start) else {
                        self.diagnostics
                            .push(overflow(lowered.nodes[place.child].range));
                        continue;
                    };
                    if lowered.is_elastic(place.child) {
                        let child = &lowered.nodes[place.child];
                        let mut child_context = Context {
                            shape: child.params.shape.or(context.shape),
                            blend: child.params.blend.or(context.blend),
                            depth: context.depth + 1,
                            ..context
                        };
                        self.note_start(child_start, child.range, &mut child_context);
                        self.emit_with_end(place.child, child_start, end, child_context, levels_of);
                    } else {
                        self.emit(place.child, child_start, context, levels_of);
                    }
                }
            }
            NodeKind::Fade(parameter) => {
                let entry = self.push_entry(
                    EntryKind::Fade,
                    Some(parameter.clone()),
                    node.range,
                    start,
                    end,
                    depth,
                );
                let curve = fade_curve(params.value.unwrap_or(0.0), params);
                self.push_atomic(entry, parameter.clone(), start, end, context, curve);
            }
            NodeKind::Oscillation(parameter) => {
                let entry = self.push_entry(
                    EntryKind::Oscillation,
                    Some(parameter.clone()),
                    node.range,
                    start,
                    end,
                    depth,
                );
                let curve = Curve::Oscillation {
                    min: params.min.unwrap_or(0.0),
                    max: params.max.unwrap_or(0.0),
                    frequency: params.frequency.unwrap_or(crate::ratio::Ratio::Approx(1.0)),
                };
                self.push_atomic(entry, parameter.clone(), start, end, context, curve);
            }
            NodeKind::Keyframes {
                parameter,
                times,
                values,
            } => {
                let entry = self.push_entry(
                    EntryKind::Keyframes,
                    Some(parameter.clone()),
                    node.range,
                    start,
                    end,
                    depth,
                );
                let curve = Curve::Keyframes {
                    times: times.clone(),
                    values: values.clone(),
                };
                self.push_atomic(entry, parameter.clone(), start, end, context, curve);
            }
            NodeKind::Macro(def) => {
                self.push_entry(EntryKind::Macro, None, node.range, start, end, depth);
                if let Some(group) = lowered.macro_groups[*def] {
                    let inner = Context {
                        site: context.site.or(Some(node.range)),
                        ..context
                    };
                    self.emit(group, start, inner, levels_of);
                }
            }
            NodeKind::Expression(def) => {
                self.push_entry(EntryKind::Expression, None, node.range, start, end, depth);
                let scale = params.value.unwrap_or(1.0);
                for (parameter, level) in levels_of(*def) {
                    let entry = self.push_entry(
                        EntryKind::Fade,
                        Some(parameter.clone()),
                        node.range,
                        start,
                        end,
                        depth + 1,
                    );
                    let curve = fade_curve(scale * level, params);
                    self.push_atomic(entry, parameter, start, end, context, curve);
                }
            }
            NodeKind::Invalid => {}
        }
    }
}

/// A fade's curve before connect resolution, which fills in its start and
/// end levels.
fn fade_curve(value: f64, params: &crate::params::Params) -> Curve {
    Curve::Fade {
        from: 0.0,
        value,
        to: 0.0,
        connect: params.connect,
        fade_in: params.fade_in.unwrap_or_default(),
        hold: params.hold.unwrap_or_default(),
        fade_out: params.fade_out.unwrap_or_default(),
        next: None,
    }
}
