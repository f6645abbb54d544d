//! The item queries: each definition, `main` and each of `main`'s parts
//! (runs of the actions of its group, [`mimic_analysis::parts`]) is
//! lowered and laid out on its own, memoised per item (keyed by the file
//! and the item's [`ItemKey`]; a part keeps its key while its elements
//! do, [`ItemTree::after`]), so that an edit re-runs what it touches:
//!
//! ```text
//! parse ─▶ item_tree ─┬▶ item_keys                              (changes when the number of parts does)
//!                     ├▶ top_level_keys, name_table, definitions (equal unless definitions change)
//!                     ├▶ part_keys, part_lengths
//!                     └▶ item_green(key) ─┬▶ item_tokens(key)    (whitespace moves tokens; main: part_lengths)
//!                                         └▶ item_code(key)      (equal unless code changes)
//! item_code, name_table, project_config ─▶ lower_item(key) ─▶ item_body(key)
//!     (main: part_aligns ◀─ item_body of every part)
//! item_body, definitions ─▶ item_uses(key) ─▶ uses ─▶ recursive_macros
//! item_body, item_summary(used macros), expression_size ─▶ item_layout(key) ─▶ item_summary(key)
//!     (main: part_summaries ◀─ item_layout of every part)
//! main_context ◀─ item_body(main)                              (equal unless `main`'s defaults change)
//! item_body, item_layout (a part, the definitions it uses), main_context ─▶ part_fragments(key)
//! item_body, item_layout (every item), part_fragments (every part, unless the last edit was in a definition) ─▶ resolved (pass two, connect)
//! everything ─▶ analysis (placed diagnostics, source map; re-run on every edit, cheap)
//! ```
//!
//! Every query but `item_tree`, `resolved` and `analysis` compares its result with the
//! previous one, so a result that did not change stops the re-runs there.
//! An edit inside `main` changes the tree of the part it lies in: that
//! part is lowered and laid out again, the others compare equal (the cuts
//! depend on the content, so they stay where they were but near the
//! edit, and the parts after a cut made or removed keep their keys); `main`'s
//! own lowering and layout re-run only when an alignment or a summary of
//! a part's action changed. A key freed by a merge is taken by the next
//! new part, so editing creates no new memos: memory stays what the file
//! needs.

use std::cell::OnceCell;
use std::collections::BTreeSet;
use std::sync::Arc;

use mimic_analysis::assemble::{self, Stages};
use mimic_analysis::fragment::{PartFragments, TopContext, fragment_item};
use mimic_analysis::item::{item_id, item_index};
use mimic_analysis::layout::{Dependencies, ItemLayout, Summary};
use mimic_analysis::lower::ExpressionDef;
use mimic_analysis::lower::LowerContext;
use mimic_analysis::names::{ItemUses, UseGraph, gather_uses};
use mimic_analysis::params::Align;
use mimic_analysis::timing::{Timed, Unit};
use mimic_analysis::{
    DefId, Definition, Definitions, Diagnostic, ExpressionFile, ItemBody, ItemId, ItemKey,
    ItemKind, ItemPlace, ItemTree, LoweredItem, Name, NameTable, ResolvedProgram, SourceMap,
    SourceRef, TokenTable, Use,
};
use mimic_syntax::SyntaxNode;

use crate::db::{DbLoader, FileKind, ProjectConfig, SourceFile, file_kind, parse, project_config};
use crate::drop_later::DroppedLater;
use crate::item_syntax::{ItemCode, ItemGreen};

/// The items of a program, with their offsets: changes on nearly every
/// edit, so it is never compared.
#[salsa::tracked(returns(clone), no_eq)]
pub(crate) fn item_tree(db: &dyn salsa::Database, file: SourceFile) -> Arc<ItemTree> {
    if file_kind(file.path(db)) != FileKind::Program {
        return Arc::new(ItemTree::default());
    }
    Arc::new(ItemTree::after(
        &parse(db, file).syntax_node(),
        &file.previous_parts(db),
    ))
}

/// The keys of the items, in source order.
#[salsa::tracked(returns(clone))]
pub(crate) fn item_keys(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<ItemKey>> {
    Arc::new(item_tree(db, file).keys())
}

/// The keys of the definitions and `main`, without `main`'s parts: equal
/// across edits inside `main`, so what only looks up definitions does not
/// re-run.
#[salsa::tracked(returns(clone))]
pub(crate) fn top_level_keys(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<ItemKey>> {
    let tree = item_tree(db, file);
    Arc::new(tree.keys()[..tree.top_level_len()].to_vec())
}

/// The keys of `main`'s parts, in source order.
#[salsa::tracked(returns(clone))]
pub(crate) fn part_keys(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<ItemKey>> {
    let tree = item_tree(db, file);
    Arc::new(tree.parts().iter().map(|&p| tree[p].key.clone()).collect())
}

/// The lengths of `main`'s parts: where `main`'s own tokens are.
#[salsa::tracked(returns(clone))]
pub(crate) fn part_lengths(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<u32>> {
    Arc::new(item_tree(db, file).part_lengths())
}

/// The alignment of each action of each of `main`'s parts: what
/// `main`'s own lowering needs of them.
#[salsa::tracked(returns(clone))]
pub(crate) fn part_aligns(db: &dyn salsa::Database, file: SourceFile) -> Arc<Vec<Arc<Vec<Align>>>> {
    Arc::new(
        part_keys(db, file)
            .iter()
            .map(|k| Arc::new(item_body(db, file, k.clone()).root_aligns()))
            .collect(),
    )
}

/// The summary of each action of each of `main`'s parts: what `main`'s
/// own layout needs of them.
#[salsa::tracked(returns(clone))]
pub(crate) fn part_summaries(
    db: &dyn salsa::Database,
    file: SourceFile,
) -> Arc<Vec<Arc<Vec<Summary>>>> {
    Arc::new(
        part_keys(db, file)
            .iter()
            .map(|k| Arc::new(item_layout(db, file, k.clone()).roots.clone()))
            .collect(),
    )
}

/// What each defined name is.
#[salsa::tracked(returns(clone))]
pub(crate) fn name_table(db: &dyn salsa::Database, file: SourceFile) -> Arc<NameTable> {
    Arc::new(NameTable::new(&item_tree(db, file)))
}

/// The definitions.
#[salsa::tracked(returns(clone))]
pub(crate) fn definitions(db: &dyn salsa::Database, file: SourceFile) -> Arc<Definitions> {
    Arc::new(Definitions::new(&item_tree(db, file)))
}

/// The tree of one item, exactly.
#[salsa::tracked(returns(clone))]
pub(crate) fn item_green(db: &dyn salsa::Database, file: SourceFile, key: ItemKey) -> ItemGreen {
    let tree = item_tree(db, file);
    ItemGreen(tree.find(&key).map(|id| tree[id].green.clone()))
}

/// The tree of one item, compared without trivia.
#[salsa::tracked(returns(clone))]
pub(crate) fn item_code(db: &dyn salsa::Database, file: SourceFile, key: ItemKey) -> ItemCode {
    ItemCode(item_green(db, file, key).0)
}

/// The significant tokens of one item (they move when whitespace does;
/// `main`'s also when its parts' lengths do).
#[salsa::tracked(returns(clone))]
pub(crate) fn item_tokens(
    db: &dyn salsa::Database,
    file: SourceFile,
    key: ItemKey,
) -> Arc<TokenTable> {
    let is_main = key.kind == ItemKind::Main;
    let Some(green) = item_green(db, file, key).0 else {
        return Arc::new(TokenTable::default());
    };
    Arc::new(if is_main {
        TokenTable::with_parts(&green, &part_lengths(db, file))
    } else {
        TokenTable::new(&green)
    })
}

/// The lowering of one item: position-free, so equal after edits of
/// whitespace, comments and other items.
#[salsa::tracked(returns(clone))]
pub(crate) fn lower_item(
    db: &dyn salsa::Database,
    file: SourceFile,
    key: ItemKey,
) -> Arc<LoweredItem> {
    let Some(green) = item_code(db, file, key.clone()).0 else {
        return Arc::new(LoweredItem::default());
    };
    let config = project_config(db, file);
    let names = name_table(db, file);
    let links = file.links(db);
    let loader = DbLoader { db, links: &links };
    let parts = match key.kind {
        ItemKind::Main => part_aligns(db, file),
        _ => Arc::default(),
    };
    // Anchors count significant tokens, so `main`'s need no part lengths.
    let tokens = TokenTable::new(&green);
    let syntax = mimic_syntax::SyntaxNode::new_root(green);
    Arc::new(mimic_analysis::lower::lower_item(
        &syntax,
        key.kind,
        &tokens,
        &LowerContext {
            config: &config.config,
            names: &names,
            loader: &loader,
            parts: &parts,
        },
    ))
}

/// The body of one item: equal when only its diagnostics or source map
/// changed.
#[salsa::tracked(returns(clone))]
pub(crate) fn item_body(db: &dyn salsa::Database, file: SourceFile, key: ItemKey) -> Arc<ItemBody> {
    Arc::clone(&lower_item(db, file, key).body)
}

/// The uses of the definitions and what they tell.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Uses {
    /// Every use, the definitions' bodies first, then `main`'s.
    pub(crate) uses: Vec<Use>,
    /// Recursion, unused definitions, dependency order.
    pub(crate) graph: UseGraph,
}

/// The uses of definitions in one item: equal unless its uses or the
/// definitions change.
#[salsa::tracked(returns(clone))]
pub(crate) fn item_uses(db: &dyn salsa::Database, file: SourceFile, key: ItemKey) -> ItemUses {
    let body = item_body(db, file, key);
    mimic_analysis::names::item_uses(&body, &definitions(db, file))
}

/// The uses of a program's definitions.
#[salsa::tracked(returns(clone))]
pub(crate) fn uses(db: &dyn salsa::Database, file: SourceFile) -> Arc<Uses> {
    let keys = item_keys(db, file);
    let defs = definitions(db, file);
    let main_items = items_of_kind(&keys, &[ItemKind::Main, ItemKind::Part]);
    let uses = gather_uses(&main_items, &defs, &|item| {
        item_uses(db, file, keys[item_index(item)].clone())
    });
    let graph = UseGraph::new(&defs, &uses);
    Arc::new(Uses { uses, graph })
}

/// The macros on a cycle: their uses are not timed.
#[salsa::tracked(returns(clone))]
pub(crate) fn recursive_macros(db: &dyn salsa::Database, file: SourceFile) -> Arc<BTreeSet<Name>> {
    let defs = definitions(db, file);
    Arc::new(
        uses(db, file)
            .graph
            .recursive_names(&defs)
            .into_iter()
            .collect(),
    )
}

/// The ids of the items of these kinds, in the order of `keys`.
fn items_of_kind(keys: &[ItemKey], kinds: &[ItemKind]) -> Vec<ItemId> {
    keys.iter()
        .enumerate()
        .filter(|(_, k)| kinds.contains(&k.kind))
        .map(|(i, _)| item_id(i))
        .collect()
}

/// How many parameters an expression item sets.
#[salsa::tracked(returns(copy))]
pub(crate) fn expression_size(db: &dyn salsa::Database, file: SourceFile, key: ItemKey) -> usize {
    item_body(db, file, key).levels().len()
}

/// Pass one of one item.
#[salsa::tracked(returns(clone))]
pub(crate) fn item_layout(
    db: &dyn salsa::Database,
    file: SourceFile,
    key: ItemKey,
) -> Arc<ItemLayout> {
    let parts = match key.kind {
        ItemKind::Main => part_summaries(db, file),
        _ => Arc::default(),
    };
    let roots: Vec<&[Summary]> = parts.iter().map(|p| p.as_slice()).collect();
    let body = item_body(db, file, key);
    let defs = definitions(db, file);
    let recursive = recursive_macros(db, file);
    // Definitions are top-level items: their ids do not depend on the parts.
    let keys = top_level_keys(db, file);
    let key_of = |item: ItemId| keys[item_index(item)].clone();
    let summary = |item: ItemId| item_summary(db, file, key_of(item));
    let levels = |item: ItemId| expression_size(db, file, key_of(item));
    let (macro_summary, expression_size) =
        assemble::layout_dependencies(&defs, &recursive, &summary, &levels);
    Arc::new(mimic_analysis::layout::layout_item(
        &body,
        &Dependencies {
            macro_summary: &macro_summary,
            expression_size: &expression_size,
            part_summary: &|part, index| assemble::part_summary(&roots, part, index),
        },
    ))
}

/// What users of a macro see of its layout.
#[salsa::tracked(returns(copy))]
pub(crate) fn item_summary(
    db: &dyn salsa::Database,
    file: SourceFile,
    key: ItemKey,
) -> Option<Summary> {
    item_layout(db, file, key).summary
}

/// The defaults `main`'s group hands to its actions: equal unless they
/// change, so the parts' fragments do not re-run when `main` is lowered
/// again.
#[salsa::tracked(returns(copy))]
pub(crate) fn main_context(db: &dyn salsa::Database, file: SourceFile) -> TopContext {
    let keys = top_level_keys(db, file);
    keys.iter()
        .find(|k| k.kind == ItemKind::Main)
        .map(|main| TopContext::of_main(&item_body(db, file, main.clone())))
        .unwrap_or_default()
}

/// Pass two of one of `main`'s parts: each action emitted at start 0,
/// for `resolved` to shift and splice. Re-runs when the part, the
/// definitions it uses or `main`'s defaults change.
#[salsa::tracked(returns(clone), no_eq)]
pub(crate) fn part_fragments(
    db: &dyn salsa::Database,
    file: SourceFile,
    key: ItemKey,
) -> Arc<PartFragments> {
    let context = main_context(db, file);
    let own = (item_body(db, file, key.clone()), item_layout(db, file, key));
    let defs = definitions(db, file);
    // Definitions are top-level items; each is read when first used.
    let keys = top_level_keys(db, file);
    let read: Vec<OnceCell<(Arc<ItemBody>, Arc<ItemLayout>)>> =
        keys.iter().map(|_| OnceCell::new()).collect();
    let unit = |item: ItemId| {
        let (body, layout) = if item == fragment_item() {
            &own
        } else {
            let index = item_index(item);
            read[index].get_or_init(|| {
                (
                    item_body(db, file, keys[index].clone()),
                    item_layout(db, file, keys[index].clone()),
                )
            })
        };
        Unit { body, layout }
    };
    Arc::new(assemble::part_fragments(&unit, &defs, context))
}

/// Pass two and connect resolution: the resolved program, made of the
/// parts' fragments. Not compared with the previous one: it re-runs only
/// when a body or layout changed, which changes the program nearly
/// always, and comparing two programs of 100,000 entries costs as much
/// as a tenth of making one.
#[salsa::tracked(returns(clone), no_eq)]
pub(crate) fn resolved(db: &dyn salsa::Database, file: SourceFile) -> Resolved {
    let keys = item_keys(db, file);
    let defs = definitions(db, file);
    let config = project_config(db, file);
    // Macros first, each after those it uses, so that no layout recurses
    // through a chain of macros.
    for &def in &uses(db, file).graph.dependency_order {
        item_layout(db, file, keys[item_index(defs.list[def].item)].clone());
    }
    let bodies: Vec<Arc<ItemBody>> = keys
        .iter()
        .map(|k| item_body(db, file, k.clone()))
        .collect();
    let layouts: Vec<Arc<ItemLayout>> = keys
        .iter()
        .map(|k| item_layout(db, file, k.clone()))
        .collect();
    let fragments: Vec<Arc<PartFragments>> = if file.splice_parts(db) {
        part_keys(db, file)
            .iter()
            .map(|k| part_fragments(db, file, k.clone()))
            .collect()
    } else {
        Vec::new()
    };
    let main = items_of_kind(&keys, &[ItemKind::Main]).first().copied();
    let parts = items_of_kind(&keys, &[ItemKind::Part]);
    Arc::new(DroppedLater::new(assemble::resolve_program(
        main,
        &parts,
        &|item| Unit {
            body: &bodies[item_index(item)],
            layout: &layouts[item_index(item)],
        },
        &|part, index| fragments.get(part as usize)?.get(index),
        &defs,
        &config.config,
    )))
}

/// The resolved program, freed on another thread (it is big and replaced
/// on nearly every edit).
pub(crate) type Resolved = Arc<DroppedLater<Timed>>;

/// Everything known about one program, placed in its text.
#[derive(Debug, Default)]
pub(crate) struct ProgramAnalysis {
    /// Syntax and semantic diagnostics, sorted by range.
    pub(crate) diagnostics: Vec<Diagnostic>,
    /// Pass two: the resolved program.
    pub(crate) timed: Resolved,
    /// The items with their offsets.
    pub(crate) items: Arc<ItemTree>,
    /// Each item's body, by item.
    pub(crate) bodies: Vec<Arc<ItemBody>>,
    /// The definitions.
    pub(crate) definitions: Arc<Definitions>,
    /// The uses of definitions.
    pub(crate) uses: Arc<Uses>,
    /// Where the items, nodes and entries are.
    pub(crate) source_map: SourceMap,
    /// The expression files read.
    pub(crate) expression_files: Vec<(String, ExpressionFile)>,
    /// The configuration used.
    pub(crate) config: Arc<ProjectConfig>,
}

/// The analysis of a program (empty for other files). Runs on every edit
/// of the file: it only places what the item queries found.
#[salsa::tracked(returns(clone), no_eq)]
pub(crate) fn analysis(db: &dyn salsa::Database, file: SourceFile) -> Arc<ProgramAnalysis> {
    let config = project_config(db, file);
    if file_kind(file.path(db)) != FileKind::Program {
        return Arc::new(ProgramAnalysis {
            config,
            ..ProgramAnalysis::default()
        });
    }
    let parse = parse(db, file);
    let text = crate::db::text_of(db, file);
    let items = item_tree(db, file);
    let timed = resolved(db, file);
    let keys = item_keys(db, file);
    let lowered: Vec<Arc<LoweredItem>> = keys
        .iter()
        .map(|k| lower_item(db, file, k.clone()))
        .collect();
    let layouts: Vec<Arc<ItemLayout>> = keys
        .iter()
        .map(|k| item_layout(db, file, k.clone()))
        .collect();
    let places = items
        .iter()
        .zip(&lowered)
        .map(|((_, item), lowered)| ItemPlace {
            offset: item.offset,
            tokens: item_tokens(db, file, item.key.clone()),
            map: Arc::clone(&lowered.source_map),
        })
        .collect();
    let source_map = SourceMap::new(places);
    let definitions = definitions(db, file);
    let uses = uses(db, file);
    let lowered_refs: Vec<&LoweredItem> = lowered.iter().map(|l| &**l).collect();
    let layout_refs: Vec<&ItemLayout> = layouts.iter().map(|l| &**l).collect();
    let diagnostics = assemble::diagnostics(&Stages {
        text: &text,
        syntax_errors: parse.errors(),
        items: &items,
        lowered: &lowered_refs,
        layouts: &layout_refs,
        definitions: &definitions,
        uses: &uses.uses,
        graph: &uses.graph,
        timed: &timed,
        source_map: &source_map,
        config: &config.config,
    });
    Arc::new(ProgramAnalysis {
        diagnostics,
        timed,
        bodies: lowered.iter().map(|l| Arc::clone(&l.body)).collect(),
        expression_files: lowered
            .iter()
            .filter_map(|l| l.expression_file.clone())
            .collect(),
        items,
        definitions,
        uses,
        source_map,
        config,
    })
}

/// Whether a program has errors: equal across most edits, so that what
/// only runs on programs without errors does not re-run.
#[salsa::tracked(returns(copy))]
pub(crate) fn has_errors(db: &dyn salsa::Database, file: SourceFile) -> bool {
    let analysis = analysis(db, file);
    analysis.has_errors() || !analysis.config.problems.is_empty()
}

impl ProgramAnalysis {
    /// The resolved program.
    pub(crate) fn program(&self) -> Option<&ResolvedProgram> {
        self.timed.program.as_ref()
    }

    /// Whether any diagnostic is an error.
    pub(crate) fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

impl ProgramAnalysis {
    /// The definition called `name` (the first one of that name).
    pub(crate) fn def(&self, name: &str) -> Option<(DefId, &Definition)> {
        self.definitions.get(name)
    }

    /// The range of a definition's name.
    pub(crate) fn def_name_range(&self, def: DefId) -> (u32, u32) {
        let item = self.definitions.list[def].item;
        self.source_map.name_range(item).unwrap_or_default()
    }

    /// The range of a whole definition.
    pub(crate) fn def_range(&self, def: DefId) -> (u32, u32) {
        self.items[self.definitions.list[def].item].range()
    }

    /// The body of an item.
    pub(crate) fn body(&self, item: ItemId) -> Option<&ItemBody> {
        self.bodies.get(item_index(item)).map(|b| &**b)
    }

    /// A macro's body group.
    pub(crate) fn macro_body(&self, def: DefId) -> Option<SourceRef> {
        let item = self.definitions.list[def].item;
        let node = self.body(item)?.root?;
        Some(SourceRef { item, node })
    }

    /// An expression's file name as written, and its levels.
    pub(crate) fn expression(&self, def: DefId) -> Option<&ExpressionDef> {
        self.body(self.definitions.list[def].item)?
            .expression
            .as_ref()
    }

    /// The range of the name at a use.
    pub(crate) fn use_range(&self, u: &Use) -> (u32, u32) {
        self.source_map.use_name_range(u.at).unwrap_or_default()
    }

    /// The node lowered from a syntax node of the program.
    pub(crate) fn node_of(&self, node: &SyntaxNode) -> Option<SourceRef> {
        let range = crate::util::node_range(node);
        let item = self.items.at_offset(range.0)?;
        let id = self.source_map.node_at(item, node.kind(), range)?;
        Some(SourceRef { item, node: id })
    }

    /// The definition whose item is at `range`.
    pub(crate) fn def_with_range(&self, range: (u32, u32)) -> Option<DefId> {
        let item = self.items.at_offset(range.0)?;
        (self.items[item].range() == range)
            .then(|| self.definitions.of_item(item))
            .flatten()
    }
}
