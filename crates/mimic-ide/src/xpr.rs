//! Hover in an expression file: the level on the line under the cursor,
//! the parameter's range and rest in the profile of the file's folder, and
//! which programs use the file, under which `defxpr` name.

use std::fmt::Write as _;

use crate::db::{FileKind, SourceFile, expression_file, file_kind, project_config, text_of};
use crate::hover::num;
use crate::{Cancellable, FileId, Hover, Snapshot};

impl Snapshot {
    /// The hover at `offset` of the expression file `file`; `programs` are
    /// the programs that may use it (the open ones).
    pub fn xpr_hover(
        &self,
        file: FileId,
        offset: u32,
        programs: &[FileId],
    ) -> Cancellable<Option<Hover>> {
        let Some(mut hover) = self.with(
            file,
            || None,
            |db, f| {
                let offset = crate::util::clamp_offset(&text_of(db, f), offset);
                level_hover(db, f, offset)
            },
        )?
        else {
            return Ok(None);
        };
        let mut users = Vec::new();
        for &program in programs {
            users.extend(self.with(program, Vec::new, |db, p| users_in(db, p, file))?);
        }
        if users.is_empty() {
            hover.markdown.push_str("\n\nused by no open program");
        } else {
            hover.markdown.push_str("\n\nused by ");
            hover.markdown.push_str(&users.join(", "));
        }
        Ok(Some(hover))
    }
}

/// The level on the line of `offset`.
fn level_hover(db: &dyn salsa::Database, file: SourceFile, offset: u32) -> Option<Hover> {
    if file_kind(file.path(db)) != FileKind::Expression {
        return None;
    }
    let text = text_of(db, file);
    let line_start = text[..offset as usize].rfind('\n').map_or(0, |i| i + 1) as u32;
    let line_end = text[offset as usize..]
        .find('\n')
        .map_or(text.len(), |i| offset as usize + i) as u32;
    let xpr = expression_file(db, file);
    let level = xpr
        .levels
        .iter()
        .find(|l| line_start <= l.name_range.0 && l.name_range.0 <= line_end)?;
    let mut out = format!("**level** `{}` = {}", level.parameter, num(level.level));
    let config = project_config(db, file);
    match config.config.parameters.get(&*level.parameter) {
        Some(info) => {
            let bound = |b: Option<f64>, none: &str| b.map_or(none.to_string(), num);
            let range = match (info.min, info.max) {
                (None, None) => "no range".to_string(),
                (min, max) => format!("range {} … {}", bound(min, "−∞"), bound(max, "+∞")),
            };
            let _ = write!(
                out,
                "\n\n`{}`: {range}, rest {}",
                level.parameter,
                num(info.rest)
            );
        }
        None if config.config.has_profile() => {
            let _ = write!(out, "\n\nnot a parameter of the profile");
        }
        None => {}
    }
    Some(Hover {
        range: (line_start, line_end),
        markdown: out,
    })
}

/// `` `main.mimic` as `smile` `` for each `defxpr` of `program` naming `xpr`.
fn users_in(db: &dyn salsa::Database, program: SourceFile, xpr: FileId) -> Vec<String> {
    if file_kind(program.path(db)) != FileKind::Program {
        return Vec::new();
    }
    let analysis = crate::semantics::analysis(db, program);
    let links = program.links(db);
    let name = program
        .path(db)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    analysis
        .definitions
        .list
        .iter()
        .filter_map(|(id, d)| {
            let written = &analysis.expression(id)?.path;
            let target = links.xprs.get(written.as_str())?;
            (target.id(db) == xpr).then(|| format!("`{name}` as `{}`", d.name))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use expect_test::expect;

    use crate::fixture::{Fixture, path};

    #[test]
    fn level_profile_range_and_users() {
        let f = Fixture::new(
            "//- /mimic.toml\nprofile = \"paper\"\n//- /smile.xpr\n# a smile\njaw 0.2\neyelid_left 0.1\n//- /main.mimic\ndefxpr smile \"smile.xpr\"\ndefxpr grin \"smile.xpr\"\nmain { smile; grin; }\n",
        );
        let xpr = f.host.file_id(&path("smile.xpr")).unwrap();
        let snap = f.snap();
        let text = snap.file_text(xpr).unwrap();
        let at = text.find("0.2").unwrap() as u32;
        let hover = snap.xpr_hover(xpr, at, &[f.file]).unwrap().unwrap();
        expect![[r#"
            **level** `jaw` = 0.2

            `jaw`: no range, rest 0

            used by `main.mimic` as `smile`, `main.mimic` as `grin`"#]]
        .assert_eq(&hover.markdown);
        assert_eq!(
            &text[hover.range.0 as usize..hover.range.1 as usize],
            "jaw 0.2"
        );
        let none = snap.xpr_hover(xpr, 3, &[]).unwrap();
        assert_eq!(none, None, "a comment line has no level");
        let alone = snap.xpr_hover(xpr, at, &[]).unwrap().unwrap();
        assert!(alone.markdown.ends_with("used by no open program"));
    }
}
