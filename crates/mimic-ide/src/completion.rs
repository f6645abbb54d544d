//! Completion: parameter names inside `< >` (only those valid for the
//! action and not yet written), constants after `=`, names of animation
//! parameters, macros and expressions where an action starts, keywords at
//! the top level, and parameter names at the start of a `.xpr` line.
//!
//! Every item has documentation (a parameter's rules, a macro's or an
//! expression's text, an animation parameter's range) and replaces the
//! whole word being typed. Inside a `def`, neither the macro itself nor a
//! macro that uses it (directly or through others) is offered: using one
//! there would be a recursion (E0104).

use std::collections::BTreeSet;

use mimic_analysis::params::{
    Holder, ListClass, ParamName, Position, VOCABULARY, ValueRule, classify, read_list,
};
use mimic_analysis::{DefId, ItemKind};
use mimic_syntax::SyntaxKind::*;
use mimic_syntax::ast::{AstNode, ParamList};
use mimic_syntax::{SyntaxNode, SyntaxToken, TextSize};

use crate::db::{FileKind, SourceFile, file_kind, parse, project_config, text_of};
use crate::semantics::{ProgramAnalysis, analysis};
use crate::util::{token_before, token_range};
use crate::{CompletionItem, CompletionKind};

/// Where the cursor is.
enum Context {
    /// Inside `< >`, where a parameter name goes.
    ParamName(SyntaxNode),
    /// After `name=`.
    ParamValue(String),
    /// Where an action starts.
    Action,
    /// Between top-level items.
    TopLevel,
    /// Nothing to complete.
    None,
}

/// The completions at `offset`.
pub(crate) fn completions(
    db: &dyn salsa::Database,
    file: SourceFile,
    offset: u32,
) -> Vec<CompletionItem> {
    match file_kind(file.path(db)) {
        FileKind::Program => {}
        FileKind::Expression => return xpr_completions(db, file, offset),
        FileKind::Project => return Vec::new(),
    }
    let root = parse(db, file).syntax_node();
    let analysis = analysis(db, file);
    let (word, context) = context(&root, offset);
    let mut items = match context {
        Context::ParamName(list) => param_names(&analysis, &list, word.as_ref()),
        Context::ParamValue(name) => constants(&analysis, &name),
        Context::Action => {
            let text = text_of(db, file);
            action_names(db, file, &analysis, &root, word.as_ref(), &text, offset)
        }
        Context::TopLevel => keywords(&root),
        Context::None => Vec::new(),
    };
    let replace = word.as_ref().map_or((offset, offset), token_range);
    for item in &mut items {
        item.replace = replace;
    }
    items
}

/// The macros whose use at `offset` would be a recursion: the `def`
/// around it and every macro that uses that one, directly or not.
fn recursive_here(analysis: &ProgramAnalysis, offset: u32) -> BTreeSet<DefId> {
    let mut out = BTreeSet::new();
    let Some(current) = analysis
        .items
        .at_offset(offset)
        .and_then(|item| analysis.definitions.of_item(item))
    else {
        return out;
    };
    out.insert(current);
    loop {
        let before = out.len();
        for u in &analysis.uses.uses {
            if let Some(inside) = u.inside
                && out.contains(&u.def)
            {
                out.insert(inside);
            }
        }
        if out.len() == before {
            return out;
        }
    }
}

/// The word being typed at `offset` and the context around it.
fn context(root: &SyntaxNode, offset: u32) -> (Option<SyntaxToken>, Context) {
    let touching = if offset == 0 {
        None
    } else {
        mimic_syntax::token_at_offset(root, TextSize::from(offset)).left_biased()
    };
    if let Some(t) = &touching {
        let (start, end) = token_range(t);
        let within = start < offset && (offset < end || !closed(t));
        let stop = match t.kind() {
            LINE_COMMENT | NUMBER => start < offset,
            BLOCK_COMMENT | STRING => within,
            _ => false,
        };
        if stop {
            return (None, Context::None);
        }
    }
    let word = touching.filter(|t| {
        (t.kind() == IDENT || t.kind().is_keyword()) && u32::from(t.text_range().start()) < offset
    });
    let before = match &word {
        Some(w) => token_before(root, token_range(w).0),
        None => token_before(root, offset),
    };
    if let Some(w) = &word
        && let Some(parent) = w.parent()
    {
        match parent.kind() {
            PARAM => {
                let after_eq = parent
                    .children_with_tokens()
                    .filter_map(|e| e.into_token())
                    .take_while(|t| t != w)
                    .any(|t| t.kind() == EQ);
                return if after_eq {
                    (word.clone(), Context::ParamValue(param_name(&parent)))
                } else {
                    let list = parent.parent().filter(|l| l.kind() == PARAM_LIST);
                    (word.clone(), list.map_or(Context::None, Context::ParamName))
                };
            }
            NAMED_ACTION | KEYFRAME_ACTION => return (word, Context::Action),
            MACRO_DEF | XPR_DEF if !w.kind().is_keyword() => return (word, Context::None),
            _ => {}
        }
    }
    let Some(before) = before else {
        return (word, Context::TopLevel);
    };
    let parent = before.parent();
    let parent_kind = parent.as_ref().map_or(SOURCE_FILE, |p| p.kind());
    let context = match (before.kind(), parent_kind) {
        (L_ANGLE | COMMA, PARAM_LIST) => parent.map_or(Context::None, Context::ParamName),
        (COMMA, PARAM) | (L_ANGLE, _) => Context::None,
        (EQ, PARAM) => parent.map_or(Context::None, |p| Context::ParamValue(param_name(&p))),
        (L_BRACE | L_BRACK, SEQUENCE | PARALLEL) => Context::Action,
        (SEMICOLON, NAMED_ACTION) | (R_PAREN, KEYFRAMES) => Context::Action,
        (R_BRACE | R_BRACK, SEQUENCE | PARALLEL) => {
            let holder = parent.as_ref().and_then(|p| p.parent()).map(|p| p.kind());
            if holder == Some(GROUP_ACTION) {
                Context::Action
            } else {
                Context::TopLevel
            }
        }
        (STRING | SEMICOLON, XPR_DEF) => Context::TopLevel,
        _ if is_top_level_error(&before) => Context::TopLevel,
        _ => Context::None,
    };
    (word, context)
}

/// Whether a comment or string token has its closing delimiter.
fn closed(token: &SyntaxToken) -> bool {
    let text = token.text();
    match token.kind() {
        BLOCK_COMMENT => text.len() >= 4 && text.ends_with("*/"),
        STRING => text.len() >= 2 && text.ends_with('"'),
        _ => true,
    }
}

/// Whether `token` is a stray token at the top level (after which a
/// definition or `main` may follow).
fn is_top_level_error(token: &SyntaxToken) -> bool {
    token
        .parent()
        .is_some_and(|p| p.kind() == ERROR && p.parent().is_some_and(|g| g.kind() == SOURCE_FILE))
}

/// The name of a PARAM node.
fn param_name(param: &SyntaxNode) -> String {
    mimic_syntax::ast::Param::cast(param.clone())
        .and_then(|p| p.name())
        .map(|t| t.text().to_string())
        .unwrap_or_default()
}

/// The names written in a parameter list, except the one being typed.
pub(crate) fn written(list: &SyntaxNode, word: Option<&SyntaxToken>) -> Vec<ParamName> {
    let typed = word.map(|w| w.text_range());
    read_list(ParamList::cast(list.clone()).as_ref())
        .params
        .iter()
        .filter_map(|p| {
            let name = p.name.as_ref()?;
            if Some(name.range) == typed {
                return None;
            }
            ParamName::from_word(name.text())
        })
        .collect()
}

/// The position of a parameter list, by the classification lowering uses;
/// `None` for an atomic action whose kind is not known yet (fade or
/// oscillation). A list mixing both is completed as a fade.
pub(crate) fn position(
    analysis: &ProgramAnalysis,
    list: &SyntaxNode,
    names: &[ParamName],
) -> Option<Option<Position>> {
    let holder = list.parent()?;
    let holder = match holder.kind() {
        MAIN => Holder::Main,
        GROUP_ACTION => Holder::Group,
        KEYFRAME_ACTION => Holder::Keyframes,
        NAMED_ACTION => {
            let name = holder
                .children_with_tokens()
                .filter_map(|e| e.into_token())
                .find(|t| t.kind() == IDENT)?;
            match analysis.def(name.text()).map(|(_, d)| d.kind) {
                Some(ItemKind::Expression) => Holder::Expression,
                Some(_) => Holder::Macro,
                None => Holder::Parameter,
            }
        }
        _ => return None,
    };
    Some(match classify(holder, names) {
        ListClass::At(position) => Some(position),
        ListClass::Mixed => Some(Position::Fade),
        ListClass::Unclassified => None,
    })
}

/// Whether `candidate` would repeat or conflict with a written name.
fn taken(candidate: ParamName, names: &[ParamName]) -> bool {
    names.iter().any(|&n| n.conflicts_with(candidate))
}

/// Parameter names (and snippets) for a parameter list.
fn param_names(
    analysis: &ProgramAnalysis,
    list: &SyntaxNode,
    word: Option<&SyntaxToken>,
) -> Vec<CompletionItem> {
    let names = written(list, word);
    let Some(position) = position(analysis, list, &names) else {
        return Vec::new();
    };
    let in_sequence = list
        .parent()
        .and_then(|action| action.parent())
        .is_some_and(|group| group.kind() == SEQUENCE);
    let allowed = |n: ParamName| match position {
        Some(p) => n.allowed_on(p),
        None => n.allowed_on(Position::Fade) || n.allowed_on(Position::Oscillation),
    };
    let mut items = Vec::new();
    let fade_like = matches!(position, None | Some(Position::Fade | Position::Expression));
    let fade_written = names
        .iter()
        .any(|&n| n.is_fade() && n != ParamName::Connect);
    if fade_like && !fade_written {
        let value = if position == Some(Position::Expression) {
            "1"
        } else {
            "0.5"
        };
        items.push(snippet(
            "fade",
            "in, hold, out, value",
            &format!("in=${{1:1}},hold=${{2:1}},out=${{3:1}},value=${{4:{value}}}"),
            "A fade: in `in` seconds to `value`, held `hold` seconds, out in `out` seconds.",
        ));
    }
    let oscillation_like = matches!(position, None | Some(Position::Oscillation));
    let oscillation_written = names
        .iter()
        .any(|&n| n.is_oscillation() && n != ParamName::Duration);
    if oscillation_like && !oscillation_written {
        items.push(snippet(
            "oscillation",
            "min, max, period",
            "min=${1},max=${2},period=${3}",
            "An oscillation between `min` and `max`, one cycle every `period` seconds.",
        ));
    }
    for spec in &VOCABULARY {
        let name = spec.name;
        if !allowed(name) || taken(name, &names) || (name == ParamName::Right && in_sequence) {
            continue;
        }
        let insert_text = match spec.value {
            ValueRule::Required => format!("{}=", spec.word),
            ValueRule::Optional | ValueRule::None => spec.word.to_string(),
        };
        items.push(CompletionItem {
            label: spec.word.to_string(),
            kind: CompletionKind::ParameterName,
            detail: Some(spec.docs.short.to_string()),
            insert_text,
            is_snippet: false,
            documentation: Some(format!(
                "{}\n\n{}\n\nAllowed on {}.",
                spec.docs.summary, spec.docs.usage, spec.docs.allowed
            )),
            replace: (0, 0),
        });
    }
    items
}

/// A snippet item.
fn snippet(label: &str, detail: &str, body: &str, documentation: &str) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind: CompletionKind::Snippet,
        detail: Some(detail.to_string()),
        insert_text: body.to_string(),
        is_snippet: true,
        documentation: Some(documentation.to_string()),
        replace: (0, 0),
    }
}

/// The constants, after `name=` for a numeric parameter.
fn constants(analysis: &ProgramAnalysis, name: &str) -> Vec<CompletionItem> {
    let numeric = ParamName::from_word(name).is_some_and(|n| n.value_rule() != ValueRule::None);
    if !numeric {
        return Vec::new();
    }
    analysis
        .config
        .config
        .constants
        .iter()
        .map(|(name, value)| CompletionItem {
            label: name.to_string(),
            kind: CompletionKind::Constant,
            detail: Some(format!("= {}", value.to_f64())),
            insert_text: name.to_string(),
            is_snippet: false,
            documentation: Some(format!(
                "**constant** `{name}` = {}, from the project file or the `defines` setting",
                value.to_f64()
            )),
            replace: (0, 0),
        })
        .collect()
}

/// `range 0 … 1 · rest 0`.
fn parameter_detail(info: &mimic_analysis::ParameterInfo) -> String {
    let bound = |b: Option<f64>, none: &str| b.map_or(none.to_string(), |v| v.to_string());
    let range = if info.min.is_none() && info.max.is_none() {
        "no range".to_string()
    } else {
        format!(
            "range {} … {}",
            bound(info.min, "−∞"),
            bound(info.max, "+∞")
        )
    };
    format!("{range} · rest {}", info.rest)
}

/// Animation parameters, macros and expressions, where an action starts.
fn action_names(
    db: &dyn salsa::Database,
    file: SourceFile,
    analysis: &ProgramAnalysis,
    root: &SyntaxNode,
    word: Option<&SyntaxToken>,
    text: &str,
    offset: u32,
) -> Vec<CompletionItem> {
    let config = &analysis.config.config;
    let mut items = Vec::new();
    let mut seen = BTreeSet::new();
    let index = crate::index::timeline_index(db, file);
    let recursive = recursive_here(analysis, offset);
    for (id, def) in analysis.definitions.list.iter() {
        if def.duplicate || !seen.insert(def.name.to_string()) || recursive.contains(&id) {
            continue;
        }
        let (kind, detail) = match def.kind {
            ItemKind::Expression => (
                CompletionKind::Expression,
                format!(
                    "expression · {}",
                    analysis.expression(id).map_or("?", |e| e.path.as_str())
                ),
            ),
            _ => {
                let duration = analysis.program().and_then(|p| {
                    let body = analysis.macro_body(id)?;
                    index.entries(body).first().map(|&i| &p.timeline[i])
                });
                let detail = match duration {
                    Some(e) => format!(
                        "macro · {}",
                        crate::util::secs(e.end.saturating_sub(e.start))
                    ),
                    None => "macro".to_string(),
                };
                (CompletionKind::Macro, detail)
            }
        };
        let mut it = item(&def.name, kind, Some(detail));
        it.documentation = Some(crate::hover::def_text(text, analysis.def_range(id)));
        items.push(it);
    }
    for (name, info) in &config.parameters {
        if seen.insert(name.to_string()) {
            items.push(parameter_item(name, info));
        }
    }
    if !config.has_profile() {
        // Without a profile, the parameters this program already uses.
        for token in root
            .descendants_with_tokens()
            .filter_map(|e| e.into_token())
        {
            if token.kind() == IDENT
                && Some(&token) != word
                && token
                    .parent()
                    .is_some_and(|p| matches!(p.kind(), NAMED_ACTION | KEYFRAME_ACTION))
                && seen.insert(token.text().to_string())
            {
                let mut it = item(
                    token.text(),
                    CompletionKind::AnimationParameter,
                    Some("used in this program".to_string()),
                );
                it.documentation = Some(format!(
                    "animation parameter `{}`, already driven in this program (no profile is chosen)",
                    token.text()
                ));
                items.push(it);
            }
        }
    }
    items
}

/// A plain item; its documentation is its detail until set otherwise.
fn item(label: &str, kind: CompletionKind, detail: Option<String>) -> CompletionItem {
    CompletionItem {
        label: label.to_string(),
        kind,
        documentation: detail.clone(),
        detail,
        insert_text: label.to_string(),
        is_snippet: false,
        replace: (0, 0),
    }
}

/// An animation parameter of the profile.
fn parameter_item(name: &str, info: &mimic_analysis::ParameterInfo) -> CompletionItem {
    let mut it = item(
        name,
        CompletionKind::AnimationParameter,
        Some(parameter_detail(info)),
    );
    it.documentation = Some(format!(
        "animation parameter `{name}` of the profile: {}",
        parameter_detail(info)
    ));
    it
}

/// The keywords, at the top level (`main` only while there is none).
fn keywords(root: &SyntaxNode) -> Vec<CompletionItem> {
    let has_main = root.children().any(|n| n.kind() == MAIN);
    let mut items = vec![
        item(
            "def",
            CompletionKind::Keyword,
            Some("def NAME { ... }: a macro".to_string()),
        ),
        item(
            "defxpr",
            CompletionKind::Keyword,
            Some("defxpr NAME \"file.xpr\": an expression".to_string()),
        ),
    ];
    if !has_main {
        items.push(item(
            "main",
            CompletionKind::Keyword,
            Some("main { ... }: the program".to_string()),
        ));
    }
    items
}

/// In an expression file, the profile's parameters at the start of a line.
fn xpr_completions(db: &dyn salsa::Database, file: SourceFile, offset: u32) -> Vec<CompletionItem> {
    let text = text_of(db, file);
    let line_start = text[..offset as usize].rfind('\n').map_or(0, |i| i + 1);
    let typed = &text[line_start..offset as usize];
    if !typed
        .trim_start()
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return Vec::new();
    }
    let config = project_config(db, file);
    let start = (offset as usize - typed.trim_start().len()) as u32;
    config
        .config
        .parameters
        .iter()
        .map(|(name, info)| {
            let mut it = parameter_item(name, info);
            it.replace = (start, offset);
            it
        })
        .collect()
}

#[cfg(test)]
#[path = "completion_tests.rs"]
mod tests;
