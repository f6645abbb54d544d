//! One fixture per diagnostic code: `test_data/diagnostics/CODE-name.mimic`
//! (with any `.xpr` files beside it) and its expected diagnostics in
//! `CODE-name.txt`. Refresh with `UPDATE_EXPECT=1 cargo test -p mimic-tracks --test diagnostics`.
//!
//! Header comments set up a fixture: `// profile: NAME`, `// define: N=V`,
//! `// max-samples: N`, `// max-file-bytes: N`, `// mimic.toml: TOML`.

use std::path::{Path, PathBuf};

use expect_test::expect_file;
use mimic_analysis::{Code, Config, Diagnostic, LineIndex, ProjectLoader, ReadPolicy, analyze};
use mimic_tracks::Options;
use mimic_tracks::report::compile_with_diagnostics;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("test_data/diagnostics")
}

/// Runs a fixture as `mimic check` would and renders its diagnostics.
fn run(path: &Path) -> (String, Vec<Diagnostic>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut config = Config::default();
    let mut options = Options::default();
    let mut diagnostics = Vec::new();
    let mut policy = ReadPolicy::new(&fixtures()).unwrap();
    for line in text.lines().take_while(|l| l.starts_with("// ")) {
        let (key, value) = line[3..].split_once(": ").unwrap();
        match key {
            "profile" => config.select_profile(value).unwrap(),
            "define" => {
                let (name, number) = value.split_once('=').unwrap();
                config
                    .constants
                    .insert(name.into(), mimic_analysis::Decimal::parse(number).unwrap());
            }
            "max-samples" => options.max_samples = value.parse().unwrap(),
            "max-file-bytes" => policy = policy.with_max_bytes(value.parse().unwrap()),
            "mimic.toml" => match Config::from_project_toml(value, None) {
                Ok(c) => config = c,
                Err(e) => diagnostics.push(e.to_diagnostic()),
            },
            _ => panic!("unknown fixture header {key}"),
        }
    }
    let analysis = analyze(
        &text,
        &mimic_syntax::parse(&text),
        &config,
        &ProjectLoader {
            dir: fixtures(),
            policy,
        },
    );
    diagnostics.extend(analysis.diagnostics.iter().cloned());
    if !analysis.has_errors()
        && let Some(program) = &analysis.program
    {
        diagnostics.extend(
            compile_with_diagnostics(program, &options)
                .1
                .iter()
                .map(|d| analysis.source_map.place_at(d)),
        );
    }
    let lines = LineIndex::new(&text);
    let pos = |offset: u32| {
        let (l, c) = lines.line_col(offset);
        format!("{}:{}", l + 1, c + 1)
    };
    let mut out = String::new();
    for d in &diagnostics {
        out += &format!(
            "{} {:?} {}-{}: {}\n",
            d.code,
            d.severity,
            pos(d.range.0),
            pos(d.range.1),
            d.message
        );
        if let Some(help) = &d.help {
            out += &format!("    help: {help}\n");
        }
        for r in &d.related {
            let at = match &r.file {
                Some(file) => format!("{file}@{}..{}", r.range.0, r.range.1),
                None => pos(r.range.0),
            };
            out += &format!("    related {at}: {}\n", r.message);
        }
    }
    for (file, xpr) in &analysis.expression_files {
        let xpr_lines = LineIndex::new(&std::fs::read_to_string(fixtures().join(file)).unwrap());
        for d in &xpr.diagnostics {
            let (l, c) = xpr_lines.line_col(d.range.0);
            out += &format!(
                "in {file}: {} {:?} {}:{}: {}\n",
                d.code,
                d.severity,
                l + 1,
                c + 1,
                d.message
            );
        }
        diagnostics.extend(xpr.diagnostics.iter().cloned());
    }
    (out, diagnostics)
}

#[test]
fn every_code_has_a_fixture_that_produces_it() {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(fixtures())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "mimic"))
        .collect();
    paths.sort();
    let mut produced = Vec::new();
    for path in &paths {
        let (rendered, diagnostics) = {
            // Deep macro chains need a deeper stack than the test thread's.
            let path = path.clone();
            std::thread::Builder::new()
                .stack_size(16 << 20)
                .spawn(move || run(&path))
                .unwrap()
                .join()
                .unwrap()
        };
        let code = path.file_name().unwrap().to_string_lossy()[..5].to_string();
        assert!(
            diagnostics.iter().any(|d| d.code.as_str() == code),
            "{} does not produce {code}:\n{rendered}",
            path.display()
        );
        expect_file![path.with_extension("txt")].assert_eq(&rendered);
        produced.push(code);
    }
    for code in Code::ALL
        .iter()
        .filter(|c| !c.is_syntax() && !c.is_editor_command() && !c.needs_a_stuck_file_system())
    {
        assert!(
            produced.iter().any(|c| c == code.as_str()),
            "no fixture for {}",
            code.as_str()
        );
    }
}

#[test]
fn every_code_is_documented() {
    let docs = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/diagnostics.md"),
    )
    .unwrap();
    // Syntax codes are a table of their own, checked by mimic-syntax.
    for code in Code::ALL.iter().filter(|c| !c.is_syntax()) {
        let heading = format!("#### {} — {}", code.as_str(), code.summary());
        assert!(
            docs.contains(&heading),
            "docs/diagnostics.md lacks `{heading}`"
        );
    }
}
