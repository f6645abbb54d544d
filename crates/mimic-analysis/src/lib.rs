//! Semantics of MIMIC programs: configuration and profiles, names, macros,
//! expression files, checks and the timing resolver.
//!
//! [`analyze`] takes a parsed program (with or without syntax errors) and
//! returns every diagnostic together with the [`ResolvedProgram`]: the
//! timeline of every action and group and the atomic actions, ready for
//! evaluation. Every well-formed part of a broken program still gets its
//! names, checks and times.
//!
//! The semantics are position-free: each item (a definition or `main`) is
//! lowered on its own tree ([`lower`]) and laid out on its own ([`layout`]);
//! timeline entries and definitions name nodes and items, and the
//! [`SourceMap`] tells where they are in the text. The stages are plain
//! functions that [`analyze`] composes for the batch tools and the editor's
//! database memoises item by item ([`assemble`]).

pub mod anchor;
pub mod assemble;
pub mod body;
pub mod config;
pub mod connect;
pub mod diagnostic;
pub mod files;
mod format_table;
pub mod fragment;
pub mod item;
pub mod layout;
pub mod lines;
pub mod lower;
pub mod names;
pub mod overrides;
pub mod params;
pub mod parts;
pub mod ratio;
pub mod resolved;
pub mod source_map;
pub mod time;
pub mod timing;
pub mod vocabulary;
pub mod xpr;

use std::sync::Arc;

use mimic_syntax::Parse;

pub use anchor::TokenTable;
pub use config::Config;
pub use diagnostic::{
    Code, Diagnostic, Fix, NodeDiagnostic, NodePart, ParamFill, Related, Severity,
};
pub use files::{FsLoader, LoadError, ProfileLoader, ProjectLoader, ReadError, ReadPolicy};
pub use item::{Item, ItemId, ItemKey, ItemKind, ItemTree, PartSlots};
pub use lines::LineIndex;
pub use lower::{ItemBody, ItemSourceMap, LoweredItem, NodeId};
pub use mimic_syntax::number::Decimal;
pub use names::{DefId, Definition, Definitions, NameTable, Use, UseGraph};
pub use overrides::{OverrideError, Overrides, Setting};
pub use ratio::Ratio;
pub use resolved::{
    AtomicAction, Blend, Curve, EntryKind, Name, ParameterInfo, ResolvedProgram, Shape,
    TimelineEntry,
};
pub use source_map::{ItemPlace, SourceMap, SourceRef};
pub use time::Time;
pub use xpr::{ExpressionFile, parse_expression_file};

/// Reads the expression files that `defxpr` names.
pub trait ExpressionLoader {
    /// The text of the file `path`, as written in the program (relative to
    /// the program's folder), or why it cannot be read (a `String` converts
    /// into a [`LoadError`] of code `E0400`).
    fn load(&self, path: &str) -> Result<Arc<str>, LoadError>;
}

/// A loader for programs that have no folder: every file is missing.
pub struct NoFiles;

impl ExpressionLoader for NoFiles {
    fn load(&self, path: &str) -> Result<Arc<str>, LoadError> {
        Err(format!("no file `{path}` is available here").into())
    }
}

/// Everything known about one program.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Analysis {
    /// Syntax and semantic diagnostics of the program, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// The resolved program, when `main` has a group that can be timed.
    pub program: Option<ResolvedProgram>,
    /// The items (definitions and `main`).
    pub items: ItemTree,
    /// Each item's body, by item.
    pub bodies: Vec<Arc<ItemBody>>,
    /// The definitions.
    pub definitions: Definitions,
    /// Every use of a definition as an action name.
    pub uses: Vec<Use>,
    /// The expression files read, with their own diagnostics.
    pub expression_files: Vec<(String, ExpressionFile)>,
    /// Where the items, nodes and entries are in the text.
    pub source_map: SourceMap,
}

impl Analysis {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// The byte range of the text a timeline entry comes from.
    pub fn entry_range(&self, entry: &TimelineEntry) -> (u32, u32) {
        self.source_map.entry_range(entry)
    }
}

/// Analyses a parsed program.
pub fn analyze(
    text: &str,
    parse: &Parse,
    config: &Config,
    loader: &dyn ExpressionLoader,
) -> Analysis {
    let items = ItemTree::new(&parse.syntax_node());
    let names = NameTable::new(&items);
    // `main` last: its lowering needs its parts' alignments.
    let mut lowered: Vec<Option<LoweredItem>> = vec![None; items.len()];
    for id in items.main_last() {
        let part_aligns: Vec<Arc<Vec<params::Align>>> = if Some(id) == items.main() {
            items
                .parts()
                .iter()
                .map(|&p| {
                    Arc::new(
                        lowered[item::item_index(p)]
                            .as_ref()
                            .map(|l| l.body.root_aligns())
                            .unwrap_or_default(),
                    )
                })
                .collect()
        } else {
            Vec::new()
        };
        let cx = lower::LowerContext {
            config,
            names: &names,
            loader,
            parts: &part_aligns,
        };
        // Anchors count significant tokens: lowering `main`'s skeleton
        // needs no part lengths (the source map below places them).
        let tokens = TokenTable::new(&items[id].green);
        let result = lower::lower_item(&items[id].syntax(), items[id].kind(), &tokens, &cx);
        lowered[item::item_index(id)] = Some(result);
    }
    let lowered: Vec<LoweredItem> = lowered.into_iter().map(Option::unwrap_or_default).collect();
    let places = items
        .iter()
        .zip(&lowered)
        .map(|((id, item), result)| ItemPlace {
            offset: item.offset,
            tokens: Arc::new(items.tokens(id)),
            map: Arc::clone(&result.source_map),
        })
        .collect();
    let source_map = SourceMap::new(places);
    let definitions = Definitions::new(&items);
    let bodies: Vec<&ItemBody> = lowered.iter().map(|l| &*l.body).collect();
    let uses = names::collect_uses(&items.main_items(), &definitions, &|item| {
        bodies[item::item_index(item)]
    });
    let graph = UseGraph::new(&definitions, &uses);
    let layouts = assemble::layout_items(&items, &bodies, &definitions, &graph);
    let units: Vec<timing::Unit<'_>> = bodies
        .iter()
        .zip(&layouts)
        .map(|(body, layout)| timing::Unit { body, layout })
        .collect();
    let timed = assemble::resolve_program(
        items.main(),
        items.parts(),
        &|item| units[item::item_index(item)],
        &|_, _| None,
        &definitions,
        config,
    );
    let lowered_refs: Vec<&LoweredItem> = lowered.iter().collect();
    let layout_refs: Vec<&layout::ItemLayout> = layouts.iter().collect();
    let diagnostics = assemble::diagnostics(&assemble::Stages {
        text,
        syntax_errors: parse.errors(),
        items: &items,
        lowered: &lowered_refs,
        layouts: &layout_refs,
        definitions: &definitions,
        uses: &uses,
        graph: &graph,
        timed: &timed,
        source_map: &source_map,
        config,
    });
    let expression_files = lowered
        .iter()
        .filter_map(|l| l.expression_file.clone())
        .collect();
    Analysis {
        diagnostics,
        program: timed.program,
        bodies: lowered.iter().map(|l| Arc::clone(&l.body)).collect(),
        items,
        definitions,
        uses,
        expression_files,
        source_map,
    }
}
