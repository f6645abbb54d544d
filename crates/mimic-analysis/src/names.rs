//! Definitions (`def`, `defxpr`): the shared namespace, duplicates, names
//! that clash with the profile, recursion and unused definitions.

use std::collections::HashMap;

use mimic_syntax::ast::{self, AstNode};

use crate::diagnostic::{Code, Diagnostic};
use crate::params::node_range;
use crate::resolved::Name;
use crate::xpr::Level;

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

/// Index of a definition in [`Definitions::list`].
pub type DefId = usize;

/// What a definition defines.
#[derive(Clone, Debug, PartialEq)]
pub enum DefKind {
    /// `def NAME { ... }`; the range of its group's brackets, if any.
    Macro {
        /// The definition's group.
        group: Option<ast::Group>,
    },
    /// `defxpr NAME "file"`.
    Expression {
        /// The file name as written.
        path: Option<String>,
        /// Byte range of the file name.
        path_range: Option<(u32, u32)>,
        /// The levels read from the file (empty when it could not be read).
        levels: Vec<Level>,
    },
}

/// One definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Definition {
    /// Its name.
    pub name: Name,
    /// Byte range of the name.
    pub name_range: (u32, u32),
    /// Byte range of the whole definition.
    pub range: (u32, u32),
    /// What it defines.
    pub kind: DefKind,
    /// Whether a second definition of the same name exists (only the first
    /// one is used).
    pub duplicate: bool,
}

/// All definitions of a program.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Definitions {
    /// In source order, duplicates included.
    pub list: Vec<Definition>,
    /// The first definition of each name.
    pub by_name: HashMap<Name, DefId>,
}

impl Definitions {
    /// The definition called `name`.
    pub fn get(&self, name: &str) -> Option<(DefId, &Definition)> {
        self.by_name.get(name).map(|&id| (id, &self.list[id]))
    }
}

/// Collects the definitions of `file`, reporting duplicates and clashes with
/// profile parameters. `load` reads the levels of an expression file and
/// reports its problems.
pub fn collect_definitions(
    file: &ast::SourceFile,
    is_profile_parameter: &dyn Fn(&str) -> bool,
    load: &mut dyn FnMut(&ast::XprDef, &mut Vec<Diagnostic>) -> Vec<Level>,
    diagnostics: &mut Vec<Diagnostic>,
) -> Definitions {
    let mut defs = Definitions::default();
    for definition in file.definitions() {
        let Some(name_token) = definition.name() else {
            continue;
        };
        let r = name_token.text_range();
        let name_range = (r.start().into(), r.end().into());
        let name: Name = name_token.text().into();
        let kind = match &definition {
            ast::Definition::Macro(m) => DefKind::Macro { group: m.group() },
            ast::Definition::Xpr(x) => DefKind::Expression {
                path: x.path(),
                path_range: x.file().map(|t| {
                    let r = t.text_range();
                    (r.start().into(), r.end().into())
                }),
                levels: load(x, diagnostics),
            },
        };
        let id = defs.list.len();
        let mut duplicate = false;
        if let Some(&first) = defs.by_name.get(&name) {
            duplicate = true;
            diagnostics.push(
                Diagnostic::error(
                    Code::DuplicateDefinition,
                    name_range,
                    format!("`{name}` is defined twice; rename one of the definitions"),
                )
                .with_related(defs.list[first].name_range, "first defined here"),
            );
        } else {
            if is_profile_parameter(&name) {
                diagnostics.push(Diagnostic::error(
                    Code::DefinitionShadowsParameter,
                    name_range,
                    format!(
                        "`{name}` is an animation parameter of the profile; choose another name"
                    ),
                ));
            }
            defs.by_name.insert(name.clone(), id);
        }
        defs.list.push(Definition {
            name,
            name_range,
            range: node_range(definition.syntax()),
            kind,
            duplicate,
        });
    }
    defs
}

/// A use of a definition as an action name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Use {
    /// The definition used.
    pub def: DefId,
    /// Byte range of the name at the use.
    pub range: (u32, u32),
    /// The macro whose body holds the use, `None` in `main`.
    pub inside: Option<DefId>,
}

/// Reports recursive macros (each cycle once, at its first definition, with
/// the uses along the cycle) and unused definitions. Returns, per
/// definition, whether it lies on a cycle.
pub fn check_uses(
    defs: &Definitions,
    uses: &[Use],
    diagnostics: &mut Vec<Diagnostic>,
) -> Vec<bool> {
    let n = defs.list.len();
    let mut edges: Vec<Vec<&Use>> = vec![Vec::new(); n];
    let mut used = vec![false; n];
    for u in uses {
        used[u.def] = true;
        if let Some(from) = u.inside {
            edges[from].push(u);
        }
    }
    for (id, def) in defs.list.iter().enumerate() {
        if !used[id] && !def.duplicate {
            diagnostics.push(
                Diagnostic::new(
                    Code::UnusedDefinition,
                    def.name_range,
                    format!("`{}` is defined but never used", def.name),
                )
                .with_help("use it as an action, or remove the definition"),
            );
        }
    }
    // Iterative depth-first search; a back edge closes a cycle.
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    let mut mark = vec![Mark::New; n];
    let mut on_cycle = vec![false; n];
    for root in 0..n {
        if mark[root] != Mark::New {
            continue;
        }
        // (definition, next edge index, the use that led here)
        let mut stack: Vec<(DefId, usize, Option<&Use>)> = vec![(root, 0, None)];
        mark[root] = Mark::Open;
        while let Some(&mut (node, ref mut next, _)) = stack.last_mut() {
            let Some(edge) = edges[node].get(*next).copied() else {
                mark[node] = Mark::Done;
                stack.pop();
                continue;
            };
            *next += 1;
            match mark[edge.def] {
                Mark::New => {
                    mark[edge.def] = Mark::Open;
                    stack.push((edge.def, 0, Some(edge)));
                }
                Mark::Open => {
                    let start = stack
                        .iter()
                        .position(|(d, _, _)| *d == edge.def)
                        .unwrap_or(0);
                    let members: Vec<DefId> = stack[start..].iter().map(|(d, _, _)| *d).collect();
                    for &m in &members {
                        on_cycle[m] = true;
                    }
                    let names: Vec<&str> = members
                        .iter()
                        .chain(std::iter::once(&edge.def))
                        .map(|&d| &*defs.list[d].name)
                        .collect();
                    let head = &defs.list[edge.def];
                    let mut d = Diagnostic::error(
                        Code::RecursiveMacro,
                        head.name_range,
                        format!("macro `{}` is recursive: {}", head.name, names.join(" → ")),
                    )
                    .with_help("a macro cannot use itself, directly or through other macros");
                    for (_, _, via) in &stack[start + 1..] {
                        if let Some(via) = via {
                            d = d.with_related(
                                via.range,
                                format!("uses `{}` here", defs.list[via.def].name),
                            );
                        }
                    }
                    d = d.with_related(edge.range, format!("uses `{}` here", head.name));
                    diagnostics.push(d);
                }
                Mark::Done => {}
            }
        }
    }
    on_cycle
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
