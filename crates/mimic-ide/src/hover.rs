//! Hover: what the group, action, name or parameter under the cursor is,
//! with its resolved times. Blanks and comments have no hover (not the one
//! of the group around them).
//!
//! Numbers: a number with at most six significant digits — every number a
//! user writes, in practice — is shown as written (`0.325`, `2.5`, `1`);
//! a longer one, which only a computation makes (the frequency of
//! `period=3`, a blended level), is rounded to three significant digits,
//! keeping every digit before the point (`0.333`, `1.33`, `33333`).

use std::fmt::Write as _;

use mimic_analysis::params::{ParamName, ParamSpec};
use mimic_analysis::{
    Curve, DefId, EntryKind, ItemKind, LineIndex, ResolvedProgram, SourceRef, TimelineEntry,
};
use mimic_syntax::SyntaxKind::*;
use mimic_syntax::ast::{self, AstNode};
use mimic_syntax::{SyntaxNode, SyntaxToken};

use crate::Hover;
use crate::db::{FileKind, SourceFile, file_kind, parse, text_of};
use crate::index::TimelineIndex;
use crate::semantics::{ProgramAnalysis, analysis};
use crate::util::{node_range, secs, span, span_with_duration, token_at, token_range};

/// At most this many expansions are listed.
const MAX_EXPANSIONS: usize = 5;

/// What hovers need.
struct Ctx<'a> {
    db: &'a dyn salsa::Database,
    file: SourceFile,
    analysis: &'a ProgramAnalysis,
    text: &'a str,
    index: &'a TimelineIndex,
}

/// The hover at `offset`.
pub(crate) fn hover(db: &dyn salsa::Database, file: SourceFile, offset: u32) -> Option<Hover> {
    if file_kind(file.path(db)) != FileKind::Program {
        return None;
    }
    let root = parse(db, file).syntax_node();
    let token = token_at(&root, offset)?;
    let between_actions = token.parent().is_some_and(|p| {
        matches!(
            p.kind(),
            SEQUENCE | PARALLEL | GROUP_ACTION | MAIN | MACRO_DEF | XPR_DEF | SOURCE_FILE
        )
    });
    if matches!(token.kind(), LINE_COMMENT | BLOCK_COMMENT)
        || (token.kind().is_trivia() && between_actions)
    {
        return None;
    }
    let analysis = analysis(db, file);
    let text = text_of(db, file);
    let index = crate::index::timeline_index(db, file);
    let ctx = Ctx {
        index: &index,
        db,
        file,
        analysis: &analysis,
        text: &text,
    };
    let parent = token.parent()?;
    match (token.kind(), parent.kind()) {
        (IDENT, PARAM) => return param_hover(&ctx, &token, &parent),
        (STRING, XPR_DEF) => return file_hover(&ctx, &token),
        (IDENT, MACRO_DEF | XPR_DEF) => return def_hover(&ctx, &parent, token_range(&token)),
        (IDENT, NAMED_ACTION) if ctx.analysis.def(token.text()).is_some() => {
            return use_hover(&ctx, &token, &parent);
        }
        (MAIN_KW, _) => return main_hover(&ctx, &parent),
        _ => {}
    }
    for node in token.parent_ancestors() {
        match node.kind() {
            NAMED_ACTION | KEYFRAME_ACTION | GROUP_ACTION | SEQUENCE | PARALLEL => {
                return node_hover(&ctx, &node);
            }
            MAIN => return main_hover(&ctx, &node),
            MACRO_DEF | XPR_DEF => return def_hover(&ctx, &node, node_range(&node)),
            _ => {}
        }
    }
    None
}

/// A number as the module's documentation says: as written up to six
/// significant digits, else rounded to three (never in the integer part).
pub(crate) fn num(v: f64) -> String {
    let shortest = format!("{v}");
    let significant = shortest
        .chars()
        .filter(char::is_ascii_digit)
        .skip_while(|&c| c == '0')
        .count();
    if significant <= 6 || !v.is_finite() || v == 0.0 {
        return shortest;
    }
    let magnitude = v.abs().log10().floor() as i32 + 1;
    let decimals = (3 - magnitude).max(0) as usize;
    let rounded: f64 = format!("{v:.decimals$}").parse().unwrap_or(v);
    format!("{rounded}")
}

/// `1 parameter`, `2 parameters`.
fn count(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

/// `**fade** `jaw``.
fn entry_label(entry: &TimelineEntry, name: Option<&str>) -> String {
    let kind = entry.kind.as_str();
    match (&entry.parameter, name) {
        (Some(p), _) => format!("**{kind}** `{p}`"),
        (None, Some(n)) => format!("**{kind}** `{n}`"),
        (None, None) => format!("**{kind}**"),
    }
}

/// The list of expansions of a text that is expanded several times.
fn expansions(out: &mut String, entries: &[&TimelineEntry]) {
    if entries.len() < 2 {
        return;
    }
    let _ = write!(out, "\n\nexpanded {} times:", entries.len());
    for e in entries.iter().take(MAX_EXPANSIONS) {
        let _ = write!(out, "\n- {}", span_with_duration(e.start, e.end));
    }
    if entries.len() > MAX_EXPANSIONS {
        let _ = write!(out, "\n- … and {} more", entries.len() - MAX_EXPANSIONS);
    }
}

/// The hover of an action or group node.
fn node_hover(ctx: &Ctx<'_>, node: &SyntaxNode) -> Option<Hover> {
    let at = ctx.analysis.node_of(node);
    let range = at.map_or_else(
        || node_range(node),
        |at| ctx.analysis.source_map.node_range(at),
    );
    let name = ast::Action::cast(node.clone())
        .and_then(|a| a.name())
        .map(|t| t.text().to_string());
    let (Some(program), Some(at)) = (ctx.analysis.program(), at) else {
        return Some(untimed(ctx, range));
    };
    let entries = ctx.index.entries(at);
    let Some(&first_index) = entries.first() else {
        return Some(untimed(ctx, range));
    };
    let first = &program.timeline[first_index];
    let list: Vec<&TimelineEntry> = entries.iter().map(|&i| &program.timeline[i]).collect();
    let mut out = format!(
        "{} · {}",
        entry_label(first, name.as_deref()),
        span_with_duration(first.start, first.end)
    );
    match first.kind {
        EntryKind::Fade | EntryKind::Oscillation | EntryKind::Keyframes => {
            atomic_details(ctx, &mut out, program, first, at);
        }
        EntryKind::Expression => {
            expression_details(&mut out, program, first_index);
        }
        _ => {}
    }
    expansions(&mut out, &list);
    Some(Hover {
        range,
        markdown: out,
    })
}

/// The hover of an action the timeline does not hold: the first error
/// inside it, else the unused definition around it.
fn untimed(ctx: &Ctx<'_>, range: (u32, u32)) -> Hover {
    let diagnostics = crate::diagnostics::diagnostics(ctx.db, ctx.file);
    let error = diagnostics.iter().find(|d| {
        d.severity == crate::Severity::Error && d.range.0 >= range.0 && d.range.1 <= range.1
    });
    let unused = ctx
        .analysis
        .definitions
        .list
        .iter()
        .find(|(id, _)| {
            let def = ctx.analysis.def_range(*id);
            def.0 <= range.0 && range.1 <= def.1
        })
        .map(|(_, d)| d.name.clone());
    let markdown = match (error, unused) {
        (Some(d), _) => format!("not in the timeline: {} {}", d.code.as_str(), d.message),
        (None, Some(name)) => {
            format!("not in the timeline: it is in `{name}`, which is never used")
        }
        (None, None) => {
            let first = diagnostics
                .iter()
                .find(|d| d.severity == crate::Severity::Error);
            match first {
                Some(d) => format!(
                    "not in the timeline: the program has errors, the first {} {}",
                    d.code.as_str(),
                    d.message
                ),
                None => "not in the timeline".to_string(),
            }
        }
    };
    Hover { range, markdown }
}

/// Shape, blend, profile range, curve and connect of an atomic action.
fn atomic_details(
    ctx: &Ctx<'_>,
    out: &mut String,
    program: &ResolvedProgram,
    entry: &TimelineEntry,
    at: SourceRef,
) {
    let Some(index) = entry.action else {
        return;
    };
    let action = &program.actions[index];
    let info = program
        .parameters
        .get(&action.parameter)
        .copied()
        .unwrap_or_default();
    let range = match (info.min, info.max) {
        (None, None) => "no range".to_string(),
        (min, max) => format!(
            "range {} … {}",
            min.map_or("−∞".to_string(), num),
            max.map_or("+∞".to_string(), num)
        ),
    };
    let _ = write!(
        out,
        "\n\nshape `{}` · blend `{}` · `{}`: {range}, rest {}",
        action.shape.keyword(),
        action.blend.keyword(),
        action.parameter,
        num(info.rest)
    );
    match &action.curve {
        Curve::Fade {
            from,
            value,
            to,
            fade_in,
            hold,
            fade_out,
            connect,
            next,
        } => {
            let _ = write!(
                out,
                "\n\nfade in {} · hold {} · fade out {} · level {} → {} → {}",
                secs(*fade_in),
                secs(*hold),
                secs(*fade_out),
                num(*from),
                num(*value),
                num(*to)
            );
            if program
                .actions
                .iter()
                .any(|a| matches!(a.curve, Curve::Fade { next: Some(n), .. } if n == index))
            {
                out.push_str("\n\nconnect target (flat fade-in)");
            }
            match (connect, next) {
                (true, Some(n)) => {
                    let target = &program.timeline[program.actions[*n].entry];
                    let lines = LineIndex::new(ctx.text);
                    let (line, _) = ctx.analysis.source_map.entry_lines(target, &lines);
                    let _ = write!(out, "\n\nconnect → line {line}, fades out to {}", num(*to));
                }
                (true, None) => {
                    let _ = write!(
                        out,
                        "\n\nconnect: no next action, fades out to rest {}",
                        num(*to)
                    );
                }
                _ => {}
            }
        }
        Curve::Oscillation {
            min,
            max,
            frequency,
        } => {
            let f = frequency.to_f64();
            let _ = write!(
                out,
                "\n\nbetween {} and {} · {} Hz (period {} s)",
                num(*min),
                num(*max),
                num(f),
                num(1.0 / f)
            );
            let elastic = ctx
                .analysis
                .body(at.item)
                .is_some_and(|body| body.is_elastic(at.node));
            if elastic {
                out.push_str(" · elastic: spans to the end of its parallel");
            }
        }
        Curve::Keyframes { times, values } => {
            let _ = write!(out, "\n\n{} keyframes", times.len().min(values.len()));
            if let Some((act, end)) = action.active {
                let _ = write!(out, " · active {}", span(act, end));
            }
        }
    }
}

/// The fades of an expression use (they follow its entry).
fn expression_details(out: &mut String, program: &ResolvedProgram, index: usize) {
    let fades: Vec<&TimelineEntry> = program.timeline[index + 1..]
        .iter()
        .take_while(|e| e.kind == EntryKind::Fade && e.source == program.timeline[index].source)
        .collect();
    if fades.is_empty() {
        out.push_str("\n\nthe expression sets no parameter");
        return;
    }
    out.push_str("\n\n| parameter | level |\n| --- | --- |");
    for entry in fades {
        let level = entry
            .action
            .and_then(|i| match &program.actions[i].curve {
                Curve::Fade { value, .. } => Some(*value),
                _ => None,
            })
            .unwrap_or_default();
        let _ = write!(
            out,
            "\n| `{}` | {} |",
            entry.parameter.as_deref().unwrap_or(""),
            num(level)
        );
    }
}

/// The text of a definition (up to 8 lines).
pub(crate) fn def_text(text: &str, range: (u32, u32)) -> String {
    let body = text.get(range.0 as usize..range.1 as usize).unwrap_or("");
    let lines: Vec<&str> = body.lines().collect();
    let mut shown = lines.iter().take(8).copied().collect::<Vec<_>>().join("\n");
    if lines.len() > 8 {
        shown.push_str("\n…");
    }
    format!("```mimic\n{shown}\n```")
}

/// The timeline entries of the expansions of definition `id`.
fn def_expansions<'a>(
    ctx: &Ctx<'a>,
    program: &'a ResolvedProgram,
    id: DefId,
) -> Vec<&'a TimelineEntry> {
    let analysis = ctx.analysis;
    let entries = |at: SourceRef| ctx.index.entries(at).iter().map(|&i| &program.timeline[i]);
    match analysis.definitions.list[id].kind {
        ItemKind::Expression => {
            let mut out: Vec<&TimelineEntry> = analysis
                .uses
                .uses
                .iter()
                .filter(|u| u.def == id)
                .flat_map(|u| entries(u.at))
                .collect();
            out.sort_by_key(|e| (e.start, e.end));
            out
        }
        _ => analysis
            .macro_body(id)
            .map_or_else(Vec::new, |at| entries(at).collect()),
    }
}

/// The hover of a definition (its name, or its text outside any action).
fn def_hover(ctx: &Ctx<'_>, node: &SyntaxNode, range: (u32, u32)) -> Option<Hover> {
    let id = ctx.analysis.def_with_range(node_range(node))?;
    let def = &ctx.analysis.definitions.list[id];
    let uses = ctx
        .analysis
        .uses
        .uses
        .iter()
        .filter(|u| u.def == id)
        .count();
    let kind = match def.kind {
        ItemKind::Expression => "expression",
        _ => "macro",
    };
    let mut out = format!("**{kind}** `{}`", def.name);
    let entries = ctx
        .analysis
        .program()
        .map(|p| def_expansions(ctx, p, id))
        .unwrap_or_default();
    if let Some(first) = entries.first() {
        let _ = write!(out, " · {}", secs(first.end.saturating_sub(first.start)));
    }
    let _ = write!(
        out,
        " · {}",
        match uses {
            0 => "never used".to_string(),
            1 => "used once".to_string(),
            n => format!("used {n} times"),
        }
    );
    if let Some(expression) = ctx.analysis.expression(id) {
        levels_table(
            &mut out,
            expression
                .levels
                .iter()
                .map(|l| (l.parameter.as_str(), l.level)),
        );
    } else if def.kind == ItemKind::Expression {
        levels_table(&mut out, std::iter::empty());
    }
    if entries.len() == 1 {
        let _ = write!(
            out,
            "\n\nexpanded at {}",
            span(entries[0].start, entries[0].end)
        );
    }
    expansions(&mut out, &entries);
    Some(Hover {
        range,
        markdown: out,
    })
}

/// A table of expression levels.
fn levels_table<'a>(out: &mut String, levels: impl Iterator<Item = (&'a str, f64)>) {
    let mut any = false;
    for (parameter, level) in levels {
        if !any {
            out.push_str("\n\n| parameter | level |\n| --- | --- |");
            any = true;
        }
        let _ = write!(out, "\n| `{parameter}` | {} |", num(level));
    }
    if !any {
        out.push_str("\n\nthe expression sets no parameter");
    }
}

/// The hover of a macro or expression use.
fn use_hover(ctx: &Ctx<'_>, name: &SyntaxToken, action: &SyntaxNode) -> Option<Hover> {
    let (id, def) = ctx.analysis.def(name.text())?;
    let mut hover = node_hover(ctx, action)?;
    hover.range = token_range(name);
    let _ = write!(
        hover.markdown,
        "\n\n{}",
        def_text(ctx.text, ctx.analysis.def_range(id))
    );
    if def.kind == ItemKind::Expression && ctx.analysis.program().is_none() {
        let levels = ctx.analysis.expression(id).map_or(&[][..], |e| &e.levels);
        levels_table(
            &mut hover.markdown,
            levels.iter().map(|l| (l.parameter.as_str(), l.level)),
        );
    }
    Some(hover)
}

/// The hover text of a parameter name, from the vocabulary's table.
fn param_markdown(spec: &ParamSpec) -> String {
    format!(
        "**{}** (parameter)\n\n{}\n\n{}\n\nAllowed on {}.",
        spec.word, spec.docs.summary, spec.docs.usage, spec.docs.allowed
    )
}

/// The hover of a parameter name or a constant inside `< >`.
fn param_hover(ctx: &Ctx<'_>, token: &SyntaxToken, param: &SyntaxNode) -> Option<Hover> {
    let param = ast::Param::cast(param.clone())?;
    let range = token_range(token);
    if param.name().as_ref() == Some(token) {
        let markdown = match ParamName::from_word(token.text()) {
            Some(name) => param_markdown(name.spec()),
            None => format!("`{}` is not a parameter name", token.text()),
        };
        return Some(Hover { range, markdown });
    }
    let name = token.text();
    let markdown = match ctx.analysis.config.config.constants.get(name) {
        Some(value) => format!(
            "**constant** `{name}` = {}\n\nfrom the project file or the `defines` setting",
            num(value.to_f64())
        ),
        None => format!(
            "**constant** `{name}` is not defined\n\nadd it under `[constants]` in mimic.toml"
        ),
    };
    Some(Hover { range, markdown })
}

/// The hover of a `defxpr` file name: the resolved path and the levels.
fn file_hover(ctx: &Ctx<'_>, token: &SyntaxToken) -> Option<Hover> {
    let written = ast::unescape_string(token.text());
    let links = ctx.file.links(ctx.db);
    let mut out = match links.xprs.get(&written) {
        Some(target) => format!("`{}`", target.path(ctx.db).display()),
        None => format!("`{written}`"),
    };
    match ctx
        .analysis
        .expression_files
        .iter()
        .find(|(p, _)| *p == written)
    {
        Some((_, file)) => {
            levels_table(
                &mut out,
                file.levels.iter().map(|l| (l.parameter.as_str(), l.level)),
            );
            if !file.diagnostics.is_empty() {
                let _ = write!(out, "\n\n{} problem(s) in the file", file.diagnostics.len());
            }
        }
        None => out.push_str("\n\nthe file cannot be read"),
    }
    Some(Hover {
        range: token_range(token),
        markdown: out,
    })
}

/// The hover of `main`: the program's length.
fn main_hover(ctx: &Ctx<'_>, main: &SyntaxNode) -> Option<Hover> {
    let range = ast::Main::cast(main.clone())
        .and_then(|m| m.main_kw())
        .map_or_else(|| node_range(main), |t| token_range(&t));
    let markdown = match ctx.analysis.program() {
        Some(program) => {
            let mut out = format!("**main** · T = {}", secs(program.duration));
            if let Some(group) = program.timeline.first() {
                let _ = write!(
                    out,
                    "\n\n{} · {}",
                    group.kind.as_str(),
                    span_with_duration(group.start, group.end)
                );
            }
            let _ = write!(
                out,
                "\n\n{} on {}",
                count(program.actions.len(), "atomic action", "atomic actions"),
                count(program.parameters.len(), "parameter", "parameters")
            );
            out
        }
        None => "**main** · the program cannot be timed".to_string(),
    };
    Some(Hover { range, markdown })
}

#[cfg(test)]
#[path = "hover_tests.rs"]
mod tests;
