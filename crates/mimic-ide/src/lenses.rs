//! Code lenses: the resolved times of every group and action, and the
//! program's length with a command to compile it.

use mimic_syntax::ast::AstNode;
use serde_json::json;

use crate::db::{SourceFile, parse};
use crate::semantics::analysis;
use crate::util::{node_range, token_range};
use crate::{CodeLens, LensCommand};

/// The lenses of a program: its length on `main`, then the times of every
/// action and group (from the timeline index, so only their places are
/// computed per request).
pub(crate) fn code_lenses(db: &dyn salsa::Database, file: SourceFile) -> Vec<CodeLens> {
    let analysis = analysis(db, file);
    let Some(program) = analysis.program() else {
        return Vec::new();
    };
    let mut lenses = Vec::new();
    let main = parse(db, file).tree().main();
    if let Some(main) = main {
        let range = main
            .main_kw()
            .map_or_else(|| node_range(main.syntax()), |t| token_range(&t));
        lenses.push(CodeLens {
            range,
            title: format!("T = {}", crate::util::secs(program.duration)),
            command: Some(LensCommand {
                name: "mimic.compile".to_string(),
                arguments: json!([{
                    "uri": null,
                    "file": file.path(db).display().to_string(),
                    "format": "json",
                }]),
            }),
        });
    }
    let index = crate::index::timeline_index(db, file);
    lenses.extend(index.texts().iter().map(|text| CodeLens {
        range: analysis.source_map.node_range(text.source),
        title: text.lens.clone(),
        command: None,
    }));
    lenses
}

#[cfg(test)]
mod tests {
    use expect_test::{Expect, expect};

    use crate::fixture::Fixture;

    fn check(spec: &str, expected: Expect) {
        let f = Fixture::new(spec);
        let lenses = f.snap().code_lenses(f.file).unwrap();
        let index = f.snap().line_index(f.file).unwrap();
        let mut out = String::new();
        for lens in lenses {
            let (line, _) = index.position(lens.range.0, crate::PositionEncoding::Utf8);
            out.push_str(&format!("line {}: {}", line + 1, lens.title));
            if let Some(command) = lens.command {
                out.push_str(&format!(" [{} {}]", command.name, command.arguments));
            }
            out.push('\n');
        }
        expected.assert_eq(&out);
    }

    #[test]
    fn table2() {
        check(
            include_str!("../../../examples/paper-table2.mimic"),
            expect![[r#"
            line 1: T = 262 s [mimic.compile [{"file":"/mimic-fixture/main.mimic","format":"json","uri":null}]]
            line 2: 0 s → 132 s
            line 3: 0 s → 132 s
            line 4: 0 s → 132 s
            line 5: 0 s → 30 s
            line 6: 30 s → 35 s
            line 8: 35 s → 72 s
            line 9: 35 s → 72 s
            line 11: 50 s → 60 s
            line 13: 45 s → 65 s
            line 15: 72 s → 97 s
            line 16: 97 s → 132 s
            line 17: 97 s → 122 s
            line 18: 107 s → 132 s
            line 19: 107 s → 117 s
            line 21: 122 s → 132 s
            line 27: 132 s → 152 s
            line 28: 132 s → 152 s
            line 29: 132 s → 152 s
            line 32: 152 s → 262 s
            line 33: 152 s → 262 s
            line 34: 152 s → 262 s
            line 35: 152 s → 182 s
            line 36: 182 s → 187 s
            line 38: 197 s → 212 s
            line 39: 212 s → 237 s
            line 40: 237 s → 262 s
            line 42: 162 s → 252 s
        "#]],
        );
    }

    #[test]
    fn macros_and_expressions() {
        check(
            "//- /smile.xpr\nmouth 1\ncheek 1\n//- /main.mimic\ndefxpr smile \"smile.xpr\"\ndef blink [ eyelid <in=0.1, out=0.1, value=1>; ]\nmain {\n  blink;\n  smile <in=1>;\n  blink;\n}\n",
            expect![[r#"
                line 3: T = 1.4 s [mimic.compile [{"file":"/mimic-fixture/main.mimic","format":"json","uri":null}]]
                line 2: 0 s → 0.2 s · 1.2 s → 1.4 s
                line 2: 0 s → 0.2 s · 1.2 s → 1.4 s
                line 4: 0 s → 0.2 s
                line 5: 0.2 s → 1.2 s
                line 6: 1.2 s → 1.4 s
            "#]],
        );
    }
}
