//! Pass two of the timing resolver (spec 5): walks the expanded program
//! from `main`, adds up the offsets that pass one ([`crate::layout`]) laid
//! out item by item, and emits the timeline (pre-order, as `mimic
//! timeline` prints it) and the atomic actions. Position-free: entries and
//! diagnostics point at nodes ([`SourceRef`]).

use std::collections::HashSet;

use crate::diagnostic::{Code, NodeDiagnostic, NodePart};
use crate::fragment::Fragment;
use crate::item::ItemId;
use crate::layout::{Extent, ItemLayout, MAX_DEPTH, MAX_ENTRIES, overflow};
use crate::lower::{ItemBody, NodeId, NodeKind};
use crate::params::{Align, Params};
use crate::resolved::{
    AtomicAction, Blend, Curve, EntryKind, Name, ResolvedProgram, Shape, TimelineEntry,
};
use crate::source_map::SourceRef;
use crate::time::Time;

/// One item as pass two reads it.
#[derive(Copy, Clone)]
pub struct Unit<'a> {
    /// Its body.
    pub body: &'a ItemBody,
    /// Its layout.
    pub layout: &'a ItemLayout,
}

/// What pass two reads: `'u` is the life of the items' bodies and
/// layouts, `'a` that of the lookups.
pub struct ProgramParts<'a, 'u> {
    /// The body and layout of an item.
    pub unit: &'a dyn Fn(ItemId) -> Unit<'u>,
    /// `main`'s item.
    pub main: ItemId,
    /// `main`'s parts, in source order.
    pub parts: &'a [ItemId],
    /// The item of the macro named so (the first definition of the name).
    pub macro_item: &'a dyn Fn(&str) -> Option<ItemId>,
    /// The levels of the expression named so.
    pub levels: &'a dyn Fn(&str) -> Vec<(Name, f64)>,
    /// The emission made beforehand of action `index` of part `part`
    /// ([`crate::fragment`]), if there is one: spliced in where it fits.
    pub fragment: &'a dyn Fn(u32, u32) -> Option<&'u Fragment>,
}

/// The result of pass two.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timed {
    /// The program, when `main` can be timed.
    pub program: Option<ResolvedProgram>,
    /// The expansion of `main` exceeds a limit (then `main`'s own layout
    /// errors are not reported: this one explains it).
    pub limit: Option<NodeDiagnostic>,
    /// `main` ends outside the representable range.
    pub overflow: Option<NodeDiagnostic>,
    /// The program's end, when it is 0 or before (an error unless others
    /// explain it, see [`crate::Code::EmptyProgram`]).
    pub empty_end: Option<(SourceRef, Time)>,
    /// The problems found while emitting.
    pub diagnostics: Vec<NodeDiagnostic>,
    /// The problems of connect resolution ([`crate::connect`]).
    pub connect: Vec<NodeDiagnostic>,
    /// The atomic actions of each parameter
    /// ([`ResolvedProgram::actions_by_parameter`]), for what reads them
    /// by parameter after pass two (the clamping check).
    pub by_parameter: Vec<(Name, Vec<usize>)>,
}

/// The inherited defaults and position while emitting.
#[derive(Copy, Clone, PartialEq)]
pub(crate) struct Context {
    pub(crate) shape: Option<Shape>,
    pub(crate) blend: Option<Blend>,
    pub(crate) depth: u32,
    /// The outermost macro use being expanded.
    pub(crate) site: Option<SourceRef>,
    /// Whether an enclosing entry already starts before 0.
    pub(crate) before_zero: bool,
}

/// Emits the program of `parts`.
pub fn resolve(parts: &ProgramParts<'_, '_>) -> Timed {
    let mut timed = Timed::default();
    let main = (parts.unit)(parts.main);
    let Some(root) = main.body.root else {
        return timed;
    };
    let at = SourceRef {
        item: parts.main,
        node: root,
    };
    let size = main.layout.size(root);
    if size.depth > MAX_DEPTH {
        timed.limit = Some(
            NodeDiagnostic::new(
                Code::NestingLimit,
                at,
                format!(
                    "groups and macro uses are nested {} levels deep once expanded, \
                     more than the limit of {MAX_DEPTH}",
                    size.depth
                ),
            )
            .with_help("flatten the chain of macros that use each other"),
        );
        return timed;
    }
    if size.entries > MAX_ENTRIES {
        timed.limit = Some(
            NodeDiagnostic::new(
                Code::ExpansionLimit,
                at,
                format!(
                    "the program expands to {} actions and groups, more than the limit of {MAX_ENTRIES}",
                    size.entries
                ),
            )
            .with_help("macros that use other macros several times grow exponentially; use fewer levels"),
        );
        return timed;
    }
    let Extent::Fixed(duration) = main.layout.extent(root) else {
        return timed;
    };
    let params = &main.body.nodes[root].params;
    let start = params.align.left();
    let Some(end) = start.checked_add(duration) else {
        timed.overflow = Some(overflow(at));
        return timed;
    };
    if end <= Time::ZERO {
        timed.empty_end = Some((at, end));
    }
    // The sizes are known (and under the limit): no vector grows.
    let program = ResolvedProgram {
        timeline: Vec::with_capacity(size.entries as usize),
        actions: Vec::with_capacity(size.atomic as usize),
        ..ResolvedProgram::default()
    };
    let mut emitter = Emitter::new(parts, program);
    let context = Context {
        shape: params.shape,
        blend: params.blend,
        depth: 0,
        site: None,
        before_zero: false,
    };
    emitter.emit(at, start, context);
    emitter.program.duration = end;
    timed.program = Some(emitter.program);
    timed.diagnostics = emitter.diagnostics;
    timed
}

/// Emits the timeline and atomic actions of a node and what is inside it.
pub(crate) struct Emitter<'a, 'u> {
    parts: &'a ProgramParts<'a, 'u>,
    /// What was emitted.
    pub(crate) program: ResolvedProgram,
    /// The problems found.
    pub(crate) diagnostics: Vec<NodeDiagnostic>,
    before_zero_reported: HashSet<SourceRef>,
    /// The earliest and latest instants computed, starts and ends.
    pub(crate) reach: Option<(Time, Time)>,
}

impl<'a, 'u> Emitter<'a, 'u> {
    /// An emitter that appends to `program`.
    pub(crate) fn new(
        parts: &'a ProgramParts<'a, 'u>,
        program: ResolvedProgram,
    ) -> Emitter<'a, 'u> {
        Emitter {
            parts,
            program,
            diagnostics: Vec::new(),
            before_zero_reported: HashSet::new(),
            reach: None,
        }
    }

    fn unit(&self, item: ItemId) -> Unit<'u> {
        (self.parts.unit)(item)
    }

    /// Notes that an instant was computed.
    fn reached(&mut self, time: Time) {
        self.reach = Some(match self.reach {
            Some((earliest, latest)) => (earliest.min(time), latest.max(time)),
            None => (time, time),
        });
    }

    /// The node `at` stands for: the action in its part for a stand-in in
    /// `main`'s group, else `at` itself.
    fn real(&self, at: SourceRef) -> SourceRef {
        crate::parts::stood_for(at, Some(self.parts.main), self.parts.parts, |item| {
            self.unit(item).body
        })
    }

    fn push_entry(
        &mut self,
        kind: EntryKind,
        parameter: Option<Name>,
        source: SourceRef,
        (start, end): (Time, Time),
        depth: u32,
    ) -> usize {
        self.program.timeline.push(TimelineEntry {
            kind,
            parameter,
            source,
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
        (start, end): (Time, Time),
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

    /// Emits node `at` starting at `start`, and everything inside it.
    pub(crate) fn emit(&mut self, at: SourceRef, start: Time, outer: Context) {
        self.reached(start);
        let unit = self.unit(at.item);
        let node = &unit.body.nodes[at.node];
        let end = match unit.layout.extent(at.node) {
            Extent::Fixed(d) => start.checked_add(d),
            // An elastic child is emitted by its parallel with its span.
            Extent::Elastic | Extent::Invalid => return,
        };
        let Some(end) = end else {
            self.diagnostics.push(overflow(at));
            return;
        };
        let mut context = Context {
            shape: node.params.shape.or(outer.shape),
            blend: node.params.blend.or(outer.blend),
            depth: outer.depth + 1,
            ..outer
        };
        self.note_start(start, at, &mut context);
        self.emit_with_end(at, start, end, context);
    }

    fn note_start(&mut self, start: Time, at: SourceRef, context: &mut Context) {
        if start < Time::ZERO && !context.before_zero {
            context.before_zero = true;
            let site = context.site.unwrap_or(at);
            if self.before_zero_reported.insert(site) {
                // Inside a macro the use is reported; its own `left` or
                // `right` is the cause only when the use itself starts
                // before 0 because of it.
                let align = match context.site {
                    None => self.unit(at.item).body.nodes[at.node].params.align,
                    Some(_) => Align::Default,
                };
                let (part, help) = match align {
                    Align::Left(d) if d < Time::ZERO && start.saturating_sub(d) >= Time::ZERO => (
                        NodePart::Align,
                        "shift it later with a smaller negative `left`",
                    ),
                    Align::Right(d) if d < Time::ZERO && start.saturating_sub(d) >= Time::ZERO => (
                        NodePart::Align,
                        "shift it later with a smaller negative `right`",
                    ),
                    _ => (NodePart::Whole, "shift it, or what comes before it, later"),
                };
                self.diagnostics.push(
                    NodeDiagnostic::new(
                        Code::StartsBeforeZero,
                        site,
                        format!(
                            "this action starts at {} s, before the program's start; \
                             its output before 0 s is dropped",
                            start.short()
                        ),
                    )
                    .on_part(part)
                    .with_help(help),
                );
            }
        }
    }

    fn emit_with_end(&mut self, at: SourceRef, start: Time, end: Time, context: Context) {
        self.reached(start);
        self.reached(end);
        let unit = self.unit(at.item);
        let node = &unit.body.nodes[at.node];
        let depth = context.depth - 1;
        let params = &node.params;
        let child = |node: NodeId| SourceRef {
            item: at.item,
            node,
        };
        match &node.kind {
            NodeKind::Group { sequence, .. } => {
                let kind = if *sequence {
                    EntryKind::Sequence
                } else {
                    EntryKind::Parallel
                };
                self.push_entry(kind, None, at, (start, end), depth);
                let Some(layout) = unit.layout.group(at.node) else {
                    return;
                };
                // `main`'s group at the top, where actions emitted beforehand fit.
                let top = at.item == self.parts.main && !context.before_zero;
                for place in &layout.places {
                    // A stand-in of `main`'s group is emitted as its action.
                    let placed = self.real(child(place.child));
                    let Some(child_start) = start.checked_add(place.start) else {
                        self.diagnostics.push(overflow(placed));
                        continue;
                    };
                    if top
                        && let NodeKind::Part { part, index } = unit.body.nodes[place.child].kind
                        && let Some(fragment) = (self.parts.fragment)(part, index)
                        && fragment.splice_into(&mut self.program, placed, child_start, context)
                    {
                        continue;
                    }
                    let placed_body = self.unit(placed.item).body;
                    if placed_body.is_elastic(placed.node) {
                        let elastic = &placed_body.nodes[placed.node];
                        let mut child_context = Context {
                            shape: elastic.params.shape.or(context.shape),
                            blend: elastic.params.blend.or(context.blend),
                            depth: context.depth + 1,
                            ..context
                        };
                        self.note_start(child_start, placed, &mut child_context);
                        self.emit_with_end(placed, child_start, end, child_context);
                    } else {
                        self.emit(placed, child_start, context);
                    }
                }
            }
            NodeKind::Fade(parameter) => {
                let entry = self.push_entry(
                    EntryKind::Fade,
                    Some(parameter.clone()),
                    at,
                    (start, end),
                    depth,
                );
                let curve = fade_curve(params.value.unwrap_or(0.0), params);
                self.push_atomic(entry, parameter.clone(), (start, end), context, curve);
            }
            NodeKind::Oscillation(parameter) => {
                let entry = self.push_entry(
                    EntryKind::Oscillation,
                    Some(parameter.clone()),
                    at,
                    (start, end),
                    depth,
                );
                let curve = Curve::Oscillation {
                    min: params.min.unwrap_or(0.0),
                    max: params.max.unwrap_or(0.0),
                    frequency: params.frequency.unwrap_or(crate::ratio::Ratio::Approx(1.0)),
                };
                self.push_atomic(entry, parameter.clone(), (start, end), context, curve);
            }
            NodeKind::Keyframes {
                parameter,
                times,
                values,
            } => {
                let entry = self.push_entry(
                    EntryKind::Keyframes,
                    Some(parameter.clone()),
                    at,
                    (start, end),
                    depth,
                );
                let curve = Curve::Keyframes {
                    times: times.clone(),
                    values: values.clone(),
                };
                self.push_atomic(entry, parameter.clone(), (start, end), context, curve);
            }
            NodeKind::Macro(name) => {
                self.push_entry(EntryKind::Macro, None, at, (start, end), depth);
                let body = (self.parts.macro_item)(name).and_then(|item| {
                    self.unit(item)
                        .body
                        .root
                        .map(|node| SourceRef { item, node })
                });
                if let Some(body) = body {
                    let inner = Context {
                        site: context.site.or(Some(at)),
                        ..context
                    };
                    self.emit(body, start, inner);
                }
            }
            NodeKind::Expression(name) => {
                self.push_entry(EntryKind::Expression, None, at, (start, end), depth);
                let scale = params.value.unwrap_or(1.0);
                for (parameter, level) in (self.parts.levels)(name) {
                    let entry = self.push_entry(
                        EntryKind::Fade,
                        Some(parameter.clone()),
                        at,
                        (start, end),
                        depth + 1,
                    );
                    let curve = fade_curve(scale * level, params);
                    self.push_atomic(entry, parameter, (start, end), context, curve);
                }
            }
            NodeKind::Invalid | NodeKind::Part { .. } => {}
        }
    }
}

/// A fade's curve before connect resolution, which fills in its start and
/// end levels.
fn fade_curve(value: f64, params: &Params) -> Curve {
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
