//! The stages put together: each item's lowering and layout, the uses of
//! the definitions, pass two, and the diagnostics of them all placed by
//! the source map. The batch [`crate::analyze`] and the editor's queries
//! (which memoise each stage per item) both call these functions, so a
//! program gets the same results in both.

use std::collections::BTreeSet;

use crate::config::Config;
use crate::diagnostic::{Code, Diagnostic, Fix, NodeDiagnostic};
use crate::fragment::{Fragment, PartFragments, PartInputs, TopContext};
use crate::item::{ItemId, ItemKind, ItemTree, item_index};
use crate::layout::{Dependencies, ItemLayout, Summary};
use crate::lower::{ItemBody, LoweredItem};
use crate::names::{Definitions, Use, UseGraph};
use crate::resolved::Name;
use crate::source_map::{SourceMap, SourceRef};
use crate::timing::{ProgramParts, Timed, Unit};

/// The [`Dependencies`] of a layout: the summaries of the macros and the
/// sizes of the expressions, as `summary` and `body` give them per item.
/// A macro on a cycle (in `recursive`) gets no summary: its uses are not
/// timed.
pub fn layout_dependencies<'a>(
    defs: &'a Definitions,
    recursive: &'a BTreeSet<Name>,
    summary: &'a dyn Fn(ItemId) -> Option<Summary>,
    levels: &'a dyn Fn(ItemId) -> usize,
) -> (
    impl Fn(&str) -> Option<Summary> + 'a,
    impl Fn(&str) -> usize + 'a,
) {
    let macro_summary = move |name: &str| {
        if recursive.contains(name) {
            return None;
        }
        let (_, def) = defs.get(name)?;
        (def.kind == ItemKind::Macro)
            .then(|| summary(def.item))
            .flatten()
    };
    let expression_size = move |name: &str| defs.get(name).map_or(0, |(_, d)| levels(d.item));
    (macro_summary, expression_size)
}

/// The summary of root `index` of part `part` of `main`, as `roots` gives
/// each part's root summaries.
pub fn part_summary(roots: &[&[Summary]], part: u32, index: u32) -> Option<Summary> {
    roots.get(part as usize)?.get(index as usize).copied()
}

/// Lays out every item in an order where each macro comes after the
/// macros it uses (so that a layout finds the summaries it needs), `main`
/// last, after its parts.
pub fn layout_items(
    items: &ItemTree,
    bodies: &[&ItemBody],
    defs: &Definitions,
    graph: &UseGraph,
) -> Vec<ItemLayout> {
    let recursive: BTreeSet<Name> = graph.recursive_names(defs).into_iter().collect();
    let mut layouts: Vec<Option<ItemLayout>> = vec![None; items.len()];
    let order = graph
        .dependency_order
        .iter()
        .map(|&def| defs.list[def].item)
        .chain(items.main_last());
    for item in order {
        let index = item_index(item);
        if layouts[index].is_some() {
            continue;
        }
        let layout = {
            let summary = |id: ItemId| layouts[item_index(id)].as_ref().and_then(|l| l.summary);
            let levels = |id: ItemId| bodies[item_index(id)].levels().len();
            let (macro_summary, expression_size) =
                layout_dependencies(defs, &recursive, &summary, &levels);
            let roots: Vec<&[Summary]> = if Some(item) == items.main() {
                items
                    .parts()
                    .iter()
                    .map(|&p| {
                        layouts[item_index(p)]
                            .as_ref()
                            .map_or(&[][..], |l| &l.roots)
                    })
                    .collect()
            } else {
                Vec::new()
            };
            crate::layout::layout_item(
                bodies[index],
                &Dependencies {
                    macro_summary: &macro_summary,
                    expression_size: &expression_size,
                    part_summary: &|part, index| part_summary(&roots, part, index),
                },
            )
        };
        layouts[index] = Some(layout);
    }
    layouts.into_iter().map(Option::unwrap_or_default).collect()
}

/// How pass two finds the macros and expressions: the item of the macro
/// named so, and the levels of the expression named so.
#[allow(clippy::type_complexity)]
pub fn definition_lookups<'a, 'u: 'a>(
    defs: &'a Definitions,
    unit: &'a dyn Fn(ItemId) -> Unit<'u>,
) -> (
    impl Fn(&str) -> Option<ItemId> + 'a,
    impl Fn(&str) -> Vec<(Name, f64)> + 'a,
) {
    let macro_item = move |name: &str| defs.get(name).map(|(_, d)| d.item);
    let levels = move |name: &str| {
        defs.get(name).map_or_else(Vec::new, |(_, d)| {
            unit(d.item)
                .body
                .levels()
                .iter()
                .map(|l| (Name::from(l.parameter.as_str()), l.level))
                .collect()
        })
    };
    (macro_item, levels)
}

/// The fragments of one of `main`'s parts ([`crate::fragment`]): `unit`
/// gives the part's body and layout for [`crate::fragment::fragment_item`].
pub fn part_fragments<'u>(
    unit: &dyn Fn(ItemId) -> Unit<'u>,
    defs: &Definitions,
    context: TopContext,
) -> PartFragments {
    let (macro_item, levels) = definition_lookups(defs, unit);
    crate::fragment::emit_part(
        &PartInputs {
            unit,
            macro_item: &macro_item,
            levels: &levels,
        },
        context,
    )
}

/// Pass two, connect resolution and the profile entries of the
/// parameters: the program of the laid-out items. `fragment` gives the
/// actions of the parts emitted beforehand, if any.
pub fn resolve_program<'u>(
    main: Option<ItemId>,
    parts: &[ItemId],
    unit: &dyn Fn(ItemId) -> Unit<'u>,
    fragment: &dyn Fn(u32, u32) -> Option<&'u Fragment>,
    defs: &Definitions,
    config: &Config,
) -> Timed {
    let Some(main) = main else {
        return Timed::default();
    };
    let (macro_item, levels) = definition_lookups(defs, unit);
    let mut timed = crate::timing::resolve(&ProgramParts {
        unit,
        main,
        parts,
        macro_item: &macro_item,
        levels: &levels,
        fragment,
    });
    if let Some(program) = &mut timed.program {
        let groups = program.actions_by_parameter();
        timed.connect =
            crate::connect::resolve_levels(program, &groups, &|p| config.parameter_info(p).rest);
        for (name, _) in &groups {
            let info = config.parameter_info(name);
            program.parameters.entry(name.clone()).or_insert(info);
        }
        timed.by_parameter = groups;
    }
    timed
}

/// Everything the diagnostics of a program come from.
pub struct Stages<'a> {
    /// The program's text.
    pub text: &'a str,
    /// Its syntax errors.
    pub syntax_errors: &'a [mimic_syntax::SyntaxError],
    /// Its items.
    pub items: &'a ItemTree,
    /// Each item's lowering, by item.
    pub lowered: &'a [&'a LoweredItem],
    /// Each item's layout, by item.
    pub layouts: &'a [&'a ItemLayout],
    /// The definitions.
    pub definitions: &'a Definitions,
    /// The uses of definitions.
    pub uses: &'a [Use],
    /// What the uses tell.
    pub graph: &'a UseGraph,
    /// Pass two.
    pub timed: &'a Timed,
    /// Where everything is.
    pub source_map: &'a SourceMap,
    /// The configuration (a definition may not take a parameter's name).
    pub config: &'a Config,
}

/// Every diagnostic of a program, placed and sorted by range. Diagnostics
/// at the same range keep the order of the stages that report them.
pub fn diagnostics(stages: &Stages<'_>) -> Vec<Diagnostic> {
    let map = stages.source_map;
    let defs = stages.definitions;
    let mut out: Vec<Diagnostic> = stages
        .syntax_errors
        .iter()
        .map(|e| Diagnostic::from_syntax(e, stages.text))
        .collect();
    // The definitions: an expression file's problems, duplicates, clashes.
    for (_, def) in defs.list.iter() {
        if def.kind == ItemKind::Expression {
            let lowered = stages.lowered[item_index(def.item)];
            out.extend(lowered.diagnostics.iter().map(|d| map.place(def.item, d)));
        }
        let name_range = map.name_range(def.item).unwrap_or_default();
        let first = defs.get(&def.name).map(|(_, d)| d.item);
        if def.duplicate {
            let first_range = first.and_then(|f| map.name_range(f)).unwrap_or_default();
            out.push(
                Diagnostic::error(
                    Code::DuplicateDefinition,
                    name_range,
                    format!(
                        "`{}` is defined twice; rename one of the definitions",
                        def.name
                    ),
                )
                .with_related(first_range, "first defined here"),
            );
        } else if stages.config.parameters.contains_key(&def.name) {
            out.push(Diagnostic::error(
                Code::DefinitionShadowsParameter,
                name_range,
                format!(
                    "`{}` is an animation parameter of the profile; choose another name",
                    def.name
                ),
            ));
        }
    }
    // Lowering: the macros' bodies, then `main`.
    let bodies = defs
        .list
        .values()
        .filter(|d| d.kind == ItemKind::Macro)
        .map(|d| d.item)
        .chain(stages.items.main_items());
    for item in bodies {
        let lowered = stages.lowered[item_index(item)];
        out.extend(lowered.diagnostics.iter().map(|d| map.place(item, d)));
    }
    uses_diagnostics(stages, &mut out);
    // Pass one: the macros in dependency order, then `main`.
    for &def in &stages.graph.dependency_order {
        let item = defs.list[def].item;
        place_layout(stages, item, &mut out);
    }
    let timed = stages.timed;
    match &timed.limit {
        Some(limit) => out.push(map.place_node(limit)),
        None => {
            // A part's layout is done before `main`'s, which reports on
            // the part's actions after what lies inside them.
            for &part in stages.items.parts() {
                place_layout(stages, part, &mut out);
            }
            if let Some(main) = stages.items.main() {
                place_layout(stages, main, &mut out);
            }
        }
    }
    out.extend(timed.overflow.iter().map(|d| map.place_node(d)));
    if let Some((at, end)) = timed.empty_end
        && !out.iter().any(Diagnostic::is_error)
    {
        out.push(map.place_node(&NodeDiagnostic::new(
            Code::EmptyProgram,
            at,
            format!(
                "the program ends at {} s; it must last longer than 0 s",
                end.short()
            ),
        )));
    }
    out.extend(timed.diagnostics.iter().map(|d| map.place_node(d)));
    out.extend(timed.connect.iter().map(|d| map.place_node(d)));
    out.sort_by_key(|d| d.range);
    out
}

/// The layout errors of `item`, placed (those on a stand-in of `main`'s
/// group at the action in its part).
fn place_layout(stages: &Stages<'_>, item: ItemId, out: &mut Vec<Diagnostic>) {
    let layout = stages.layouts[item_index(item)];
    let real = |node| {
        crate::parts::stood_for(
            SourceRef { item, node },
            stages.items.main(),
            stages.items.parts(),
            |i| &stages.lowered[item_index(i)].body,
        )
    };
    out.extend(
        layout
            .diagnostics
            .iter()
            .map(|d| stages.source_map.place_node(&d.clone().map_at(real))),
    );
}

/// Unused definitions, then recursive macros.
fn uses_diagnostics(stages: &Stages<'_>, out: &mut Vec<Diagnostic>) {
    let map = stages.source_map;
    let defs = stages.definitions;
    for (id, def) in defs.list.iter() {
        if !stages.graph.is_used(id) && !def.duplicate {
            let range = stages.items[def.item].range();
            out.push(
                Diagnostic::new(
                    Code::UnusedDefinition,
                    map.name_range(def.item).unwrap_or_default(),
                    format!("`{}` is defined but never used", def.name),
                )
                .with_help("use it as an action, or remove the definition")
                .with_fix(Fix::RemoveDefinition { range }),
            );
        }
    }
    for cycle in &stages.graph.cycles {
        let head = &defs.list[cycle.head];
        let names: Vec<&str> = cycle.path.iter().map(|&d| &*defs.list[d].name).collect();
        let mut d = Diagnostic::error(
            Code::RecursiveMacro,
            map.name_range(head.item).unwrap_or_default(),
            format!("macro `{}` is recursive: {}", head.name, names.join(" → ")),
        )
        .with_help("a macro cannot use itself, directly or through other macros");
        for &via in &cycle.via {
            let u = &stages.uses[via];
            d = d.with_related(
                map.use_name_range(u.at).unwrap_or_default(),
                format!("uses `{}` here", defs.list[u.def].name),
            );
        }
        out.push(d);
    }
}
