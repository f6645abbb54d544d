//! Definitions (`def`, `defxpr`): the shared namespace, duplicates, names
//! that clash with the profile, the uses of definitions, recursion and
//! unused definitions. Everything here is position-free: definitions are
//! items, uses are nodes; the source map places them.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use la_arena::{Arena, Idx};

use crate::item::{ItemId, ItemKind, ItemTree};
use crate::lower::{ItemBody, NodeId};
use crate::resolved::Name;
use crate::source_map::SourceRef;

/// The closest name to `word` among `candidates`, when one is close enough
/// to be a likely typo.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .filter(|c| *c != word)
        .map(|c| (strsim::damerau_levenshtein(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c.to_string())
}

/// What each defined name is, as lowering needs it: the first definition
/// of a name decides. Equal across edits that add, remove or rename no
/// definition.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NameTable {
    kinds: BTreeMap<Name, ItemKind>,
}

impl NameTable {
    /// The defined names of `items`.
    pub fn new(items: &ItemTree) -> NameTable {
        let mut kinds = BTreeMap::new();
        for (_, item) in items.iter() {
            if let Some(name) = item.name() {
                kinds.entry(name.clone()).or_insert(item.kind());
            }
        }
        NameTable { kinds }
    }

    /// Whether `name` is a macro or an expression.
    pub fn kind(&self, name: &str) -> Option<ItemKind> {
        self.kinds.get(name).copied()
    }

    /// Every defined name.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.kinds.keys().map(|k| &**k)
    }
}

/// The index of a definition in [`Definitions::list`].
pub type DefId = Idx<Definition>;

/// One definition.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Definition {
    /// Its name.
    pub name: Name,
    /// Its item.
    pub item: ItemId,
    /// A macro or an expression.
    pub kind: ItemKind,
    /// Whether an earlier definition has the same name (only the first one
    /// is used).
    pub duplicate: bool,
}

/// All definitions of a program.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Definitions {
    /// In source order, duplicates included.
    pub list: Arena<Definition>,
    /// The first definition of each name.
    pub by_name: HashMap<Name, DefId, rustc_hash::FxBuildHasher>,
}

impl Definitions {
    /// The definitions among `items`.
    pub fn new(items: &ItemTree) -> Definitions {
        let mut defs = Definitions::default();
        for (item, it) in items.iter() {
            let Some(name) = it.name() else { continue };
            let duplicate = defs.by_name.contains_key(name);
            let id = defs.list.alloc(Definition {
                name: name.clone(),
                item,
                kind: it.kind(),
                duplicate,
            });
            defs.by_name.entry(name.clone()).or_insert(id);
        }
        defs
    }

    /// The definition called `name` (the first one of that name).
    pub fn get(&self, name: &str) -> Option<(DefId, &Definition)> {
        self.by_name.get(name).map(|&id| (id, &self.list[id]))
    }

    /// The definition of `item`.
    pub fn of_item(&self, item: ItemId) -> Option<DefId> {
        self.list
            .iter()
            .find(|(_, d)| d.item == item)
            .map(|(id, _)| id)
    }

    /// The number of definitions.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }
}

/// A use of a definition as an action name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Use {
    /// The definition used.
    pub def: DefId,
    /// The action that uses it.
    pub at: SourceRef,
    /// The macro whose body holds the use, `None` in `main`.
    pub inside: Option<DefId>,
}

/// The uses of definitions in one body: each use's node and the
/// definition it names.
pub type ItemUses = Arc<[(NodeId, DefId)]>;

/// The [`ItemUses`] of a body (uses of undefined names left out).
pub fn item_uses(body: &ItemBody, defs: &Definitions) -> ItemUses {
    body.uses
        .iter()
        .filter_map(|&node| {
            let (def, _) = defs.get(body.use_name(node)?)?;
            Some((node, def))
        })
        .collect()
}

/// Every use of a definition: the bodies of the definitions in source
/// order, then `main`'s (`main_items`: the item `main`, then its parts).
/// `uses_of` gives the [`item_uses`] of an item.
pub fn gather_uses(
    main_items: &[ItemId],
    defs: &Definitions,
    uses_of: &dyn Fn(ItemId) -> ItemUses,
) -> Vec<Use> {
    let holders = defs
        .list
        .iter()
        .map(|(id, d)| (d.item, Some(id)))
        .chain(main_items.iter().map(|&m| (m, None)));
    let mut out = Vec::new();
    for (item, inside) in holders {
        out.extend(uses_of(item).iter().map(|&(node, def)| Use {
            def,
            at: SourceRef { item, node },
            inside,
        }));
    }
    out
}

/// Every use of a definition, as [`gather_uses`] with the bodies that
/// `body` gives.
pub fn collect_uses<'a>(
    main_items: &[ItemId],
    defs: &Definitions,
    body: &dyn Fn(ItemId) -> &'a ItemBody,
) -> Vec<Use> {
    gather_uses(main_items, defs, &|item| item_uses(body(item), defs))
}

/// A cycle of macros that use each other.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cycle {
    /// The macro where the cycle was found (reported there).
    pub head: DefId,
    /// The macros along the cycle, from the head back to it.
    pub path: Vec<DefId>,
    /// The uses along the cycle (indices into the uses), in order.
    pub via: Vec<usize>,
}

/// What the uses tell about the definitions.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct UseGraph {
    /// Per definition, whether anything uses it.
    pub used: Vec<bool>,
    /// Per definition, whether it lies on a cycle.
    pub on_cycle: Vec<bool>,
    /// Each cycle, once.
    pub cycles: Vec<Cycle>,
    /// The definitions in an order where every macro comes after the
    /// macros it uses.
    pub dependency_order: Vec<DefId>,
}

fn def_id(index: usize) -> DefId {
    DefId::from_raw(la_arena::RawIdx::from_u32(index as u32))
}

fn def_index(id: DefId) -> usize {
    u32::from(id.into_raw()) as usize
}

impl UseGraph {
    /// The graph of `uses` over `defs`: recursion by an iterative DFS that
    /// finds each cycle once, and the dependency order.
    pub fn new(defs: &Definitions, uses: &[Use]) -> UseGraph {
        let n = defs.len();
        let mut edges: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut used = vec![false; n];
        for (i, u) in uses.iter().enumerate() {
            used[def_index(u.def)] = true;
            if let Some(from) = u.inside {
                edges[def_index(from)].push(i);
            }
        }
        #[derive(Clone, Copy, PartialEq)]
        enum Mark {
            New,
            Open,
            Done,
        }
        let mut mark = vec![Mark::New; n];
        let mut on_cycle = vec![false; n];
        let mut cycles = Vec::new();
        for root in 0..n {
            if mark[root] != Mark::New {
                continue;
            }
            // (definition, next edge index, the use that led here)
            let mut stack: Vec<(usize, usize, Option<usize>)> = vec![(root, 0, None)];
            mark[root] = Mark::Open;
            while let Some(&mut (node, ref mut next, _)) = stack.last_mut() {
                let Some(&edge) = edges[node].get(*next) else {
                    mark[node] = Mark::Done;
                    stack.pop();
                    continue;
                };
                *next += 1;
                let target = def_index(uses[edge].def);
                match mark[target] {
                    Mark::New => {
                        mark[target] = Mark::Open;
                        stack.push((target, 0, Some(edge)));
                    }
                    Mark::Open => {
                        let start = stack.iter().position(|(d, _, _)| *d == target).unwrap_or(0);
                        let members: Vec<usize> =
                            stack[start..].iter().map(|(d, _, _)| *d).collect();
                        for &m in &members {
                            on_cycle[m] = true;
                        }
                        let mut via: Vec<usize> = stack[start + 1..]
                            .iter()
                            .filter_map(|(_, _, v)| *v)
                            .collect();
                        via.push(edge);
                        cycles.push(Cycle {
                            head: def_id(target),
                            path: members
                                .iter()
                                .chain(std::iter::once(&target))
                                .map(|&d| def_id(d))
                                .collect(),
                            via,
                        });
                    }
                    Mark::Done => {}
                }
            }
        }
        UseGraph {
            used,
            on_cycle,
            cycles,
            dependency_order: dependency_order(n, &edges, uses),
        }
    }

    /// Whether definition `def` is used.
    pub fn is_used(&self, def: DefId) -> bool {
        self.used.get(def_index(def)).copied().unwrap_or(false)
    }

    /// Whether definition `def` lies on a cycle.
    pub fn is_on_cycle(&self, def: DefId) -> bool {
        self.on_cycle.get(def_index(def)).copied().unwrap_or(false)
    }

    /// The names of the macros on cycles (their uses cannot be timed).
    pub fn recursive_names(&self, defs: &Definitions) -> Vec<Name> {
        let mut names: Vec<Name> = defs
            .list
            .iter()
            .filter(|(id, _)| self.is_on_cycle(*id))
            .map(|(_, d)| d.name.clone())
            .collect();
        names.sort();
        names.dedup();
        names
    }
}

/// Post-order of the use edges: every definition after those it uses.
fn dependency_order(n: usize, edges: &[Vec<usize>], uses: &[Use]) -> Vec<DefId> {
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
            if let Some(&edge) = edges[node].get(*next) {
                *next += 1;
                let to = def_index(uses[edge].def);
                if !seen[to] {
                    seen[to] = true;
                    stack.push((to, 0));
                }
            } else {
                order.push(def_id(node));
                stack.pop();
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names() {
        assert_eq!(did_you_mean("jwa", ["jaw", "eyelid"]), Some("jaw".into()));
        assert_eq!(
            did_you_mean("eyelid_rigth", ["eyelid_right", "jaw"]),
            Some("eyelid_right".into())
        );
        assert_eq!(did_you_mean("zzz", ["jaw"]), None);
    }
}
