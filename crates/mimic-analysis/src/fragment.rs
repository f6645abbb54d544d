//! Pass two a part at a time: each action of one of `main`'s parts
//! ([`crate::parts`]) emitted on its own at start 0, to be shifted to
//! where `main`'s group places it and spliced into the program. An
//! editor keeps these per part, so an edit re-emits the actions of the
//! part it changed and copies the others.
//!
//! Times are whole nanoseconds, so a shifted emission is exactly the
//! emission at the shifted start, as long as nothing overflows and
//! nothing starts before 0 (which produce diagnostics that depend on
//! the start). An action whose emission at 0 had any diagnostic is not
//! kept, and one that would reach outside the representable range or
//! before 0 once shifted is not spliced: pass two emits those directly.

use crate::item::{ItemId, item_id};
use crate::layout::Extent;
use crate::lower::ItemBody;
use crate::resolved::{AtomicAction, Blend, Name, ResolvedProgram, Shape, TimelineEntry};
use crate::source_map::SourceRef;
use crate::time::Time;
use crate::timing::{Context, Emitter, ProgramParts, Unit};

/// The item that stands for the part in the entries of its fragments:
/// a part's place among the items moves when parts are cut before it,
/// its fragments do not.
pub fn fragment_item() -> ItemId {
    item_id(u32::MAX as usize)
}

/// The defaults `main`'s group hands to its actions: what a fragment
/// is emitted with.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct TopContext {
    /// The inherited shape.
    pub shape: Option<Shape>,
    /// The inherited blending mode.
    pub blend: Option<Blend>,
}

impl TopContext {
    /// The defaults of `main`'s group, from `main`'s body.
    pub fn of_main(main: &ItemBody) -> TopContext {
        let params = main.root.map(|root| &main.nodes[root].params);
        TopContext {
            shape: params.and_then(|p| p.shape),
            blend: params.and_then(|p| p.blend),
        }
    }

    /// The context of an action of `main`'s group.
    fn context(self) -> Context {
        Context {
            shape: self.shape,
            blend: self.blend,
            depth: 1,
            site: None,
            before_zero: false,
        }
    }
}

/// One action of a part emitted at start 0: its timeline entries and
/// atomic actions, indices counted from its first.
#[derive(Clone, Debug, PartialEq)]
pub struct Fragment {
    context: TopContext,
    timeline: Vec<TimelineEntry>,
    actions: Vec<AtomicAction>,
    /// The earliest and latest instants the emission computed.
    reach: (Time, Time),
}

/// The fragments of each action of a part, `None` for those that pass
/// two emits directly (elastic ones, and those with diagnostics).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PartFragments {
    roots: Vec<Option<Fragment>>,
}

impl PartFragments {
    /// How many of the part's actions have a fragment.
    pub fn kept(&self) -> usize {
        self.roots.iter().flatten().count()
    }

    /// The fragment of the part's action `index`.
    pub fn get(&self, index: u32) -> Option<&Fragment> {
        self.roots.get(index as usize)?.as_ref()
    }
}

/// What emitting a part reads: as [`ProgramParts`], without `main`.
pub struct PartInputs<'a, 'u> {
    /// The body and layout of an item, the part's for [`fragment_item`].
    pub unit: &'a dyn Fn(ItemId) -> Unit<'u>,
    /// The item of the macro named so.
    pub macro_item: &'a dyn Fn(&str) -> Option<ItemId>,
    /// The levels of the expression named so.
    pub levels: &'a dyn Fn(&str) -> Vec<(Name, f64)>,
}

/// Emits each action of a part, with the defaults `context` of `main`'s
/// group.
pub fn emit_part(inputs: &PartInputs<'_, '_>, context: TopContext) -> PartFragments {
    let parts = ProgramParts {
        unit: inputs.unit,
        // No item is `main`: the part's groups hold no stand-ins.
        main: item_id(u32::MAX as usize - 1),
        parts: &[],
        macro_item: inputs.macro_item,
        levels: inputs.levels,
        fragment: &|_, _| None,
    };
    let part = (parts.unit)(fragment_item());
    let roots = part
        .body
        .roots
        .iter()
        .map(|&node| {
            if part.body.is_elastic(node) || !matches!(part.layout.extent(node), Extent::Fixed(_)) {
                return None;
            }
            let mut emitter = Emitter::new(&parts, ResolvedProgram::default());
            let at = SourceRef {
                item: fragment_item(),
                node,
            };
            emitter.emit(at, Time::ZERO, context.context());
            if !emitter.diagnostics.is_empty() {
                return None;
            }
            Some(Fragment {
                context,
                reach: emitter.reach?,
                timeline: emitter.program.timeline,
                actions: emitter.program.actions,
            })
        })
        .collect();
    PartFragments { roots }
}

impl Fragment {
    /// Appends this fragment to `program` as the emission of `placed`
    /// at `start` with `context` would; `false` (appending nothing) when
    /// that emission could differ: another context, an instant outside
    /// the representable range, or one before 0.
    pub(crate) fn splice_into(
        &self,
        program: &mut ResolvedProgram,
        placed: SourceRef,
        start: Time,
        context: Context,
    ) -> bool {
        let (Some(earliest), Some(_)) = (
            start.checked_add(self.reach.0),
            start.checked_add(self.reach.1),
        ) else {
            return false;
        };
        if earliest < Time::ZERO || context != self.context.context() {
            return false;
        }
        // Every instant lies between the two checked above.
        let shift = |time: Time| Time::from_nanos(time.nanos() + start.nanos());
        let first_entry = program.timeline.len();
        let first_action = program.actions.len();
        program
            .timeline
            .extend(self.timeline.iter().map(|entry| TimelineEntry {
                kind: entry.kind,
                parameter: entry.parameter.clone(),
                source: if entry.source.item == fragment_item() {
                    SourceRef {
                        item: placed.item,
                        node: entry.source.node,
                    }
                } else {
                    entry.source
                },
                start: shift(entry.start),
                end: shift(entry.end),
                depth: entry.depth,
                action: entry.action.map(|a| a + first_action),
            }));
        program
            .actions
            .extend(self.actions.iter().map(|action| AtomicAction {
                parameter: action.parameter.clone(),
                entry: action.entry + first_entry,
                start: shift(action.start),
                end: shift(action.end),
                shape: action.shape,
                blend: action.blend,
                curve: action.curve.clone(),
                active: action.active,
            }));
        true
    }
}
