//! Every quick fix offered on every diagnostic fixture (the syntax
//! fixtures of mimic-syntax and the one-per-code fixtures of mimic-tracks),
//! applied and analysed again as `mimic check` would: the diagnostic it
//! targets is gone and no new error appears.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::fixture::{Fixture, apply_edits, path};
use crate::{Code, IdeDiagnostic, Severity};

/// The fixture folders.
fn folders() -> [PathBuf; 2] {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    [
        crates.join("mimic-syntax/test_data/err"),
        crates.join("mimic-tracks/test_data/diagnostics"),
    ]
}

/// The files beside the program: a `mimic.toml` made of its header
/// comments (`// profile:`, `// define:`, `// mimic.toml:`, as the
/// diagnostics test reads them) and every `.xpr` of its folder.
fn others(dir: &Path, program: &str) -> String {
    let mut toml = String::new();
    let mut constants = String::new();
    for line in program.lines().take_while(|l| l.starts_with("// ")) {
        match line[3..].split_once(": ") {
            Some(("profile", v)) => writeln!(toml, "profile = {v:?}").unwrap(),
            Some(("mimic.toml", v)) => writeln!(toml, "{v}").unwrap(),
            Some(("define", v)) => {
                let (name, value) = v.split_once('=').unwrap();
                writeln!(constants, "{name} = {value}").unwrap();
            }
            _ => {}
        }
    }
    if !constants.is_empty() {
        write!(toml, "[constants]\n{constants}").unwrap();
    }
    let mut out = String::new();
    if !toml.is_empty() {
        write!(out, "//- /mimic.toml\n{toml}").unwrap();
    }
    let mut xprs: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "xpr"))
        .collect();
    xprs.sort();
    for xpr in xprs {
        let name = xpr.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&xpr).unwrap();
        write!(out, "//- /{name}\n{text}").unwrap();
    }
    out
}

/// The diagnostics of `program` beside `others`.
fn check(others: &str, program: &str) -> (Fixture, Vec<IdeDiagnostic>) {
    let f = Fixture::new(&format!("{others}//- /main.mimic\n{program}"));
    assert_eq!(f.host.file_id(&path("main.mimic")), Some(f.file));
    let diagnostics = f.snap().diagnostics(f.file).unwrap();
    (f, diagnostics)
}

/// How many diagnostics of each code, of errors only when `errors`.
fn counts(diagnostics: &[IdeDiagnostic], errors: bool) -> BTreeMap<Code, usize> {
    let mut out = BTreeMap::new();
    for d in diagnostics {
        if !errors || d.severity == Severity::Error {
            *out.entry(d.code).or_default() += 1;
        }
    }
    out
}

/// On a thread with the stack the server gives its workers (the fixture
/// of E0024 nests as deep as the parser allows).
#[test]
fn every_fix_of_every_fixture_fixes_and_adds_no_error() {
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(apply_every_fix)
        .unwrap()
        .join()
        .unwrap();
}

fn apply_every_fix() {
    let mut applied = BTreeMap::<Code, usize>::new();
    let mut failures = String::new();
    for dir in folders() {
        let mut programs: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "mimic"))
            .collect();
        programs.sort();
        for program in programs {
            let text = std::fs::read_to_string(&program).unwrap();
            let others = others(&dir, &text);
            let (f, before) = check(&others, &text);
            let assists = f
                .snap()
                .code_actions(f.file, (0, text.len() as u32))
                .unwrap();
            let name = program.file_name().unwrap().to_string_lossy().into_owned();
            for assist in assists {
                let code = assist.diagnostic_code.unwrap();
                let [(file, edits)] = assist.change.edits.as_slice() else {
                    panic!("{name}: {} edits more than one file", assist.title);
                };
                assert_eq!(*file, f.file);
                let fixed = apply_edits(&f.text, edits);
                let (_, after) = check(&others, &fixed);
                let (all_before, all_after) = (counts(&before, false), counts(&after, false));
                if all_after.get(&code) >= all_before.get(&code) {
                    writeln!(
                        failures,
                        "{name}: `{}` leaves {code:?}:\n{fixed}",
                        assist.title
                    )
                    .unwrap();
                }
                let errors_before = counts(&before, true);
                for (new, n) in counts(&after, true) {
                    // A quoted file name reaches the loader, which then
                    // says that the fixture's file does not exist, or that
                    // it lies outside the program's folder (its root).
                    let revealed = code == Code::BareFileName
                        && matches!(new, Code::XprUnreadable | Code::FileOutsideRoot);
                    if n > errors_before.get(&new).copied().unwrap_or(0) && !revealed {
                        writeln!(
                            failures,
                            "{name}: `{}` adds {new:?}:\n{fixed}",
                            assist.title
                        )
                        .unwrap();
                    }
                }
                *applied.entry(code).or_default() += 1;
            }
        }
    }
    assert!(failures.is_empty(), "{failures}");
    // Every kind of fix met at least once.
    let codes: Vec<&str> = applied.keys().map(|c| c.as_str()).collect();
    expect_test::expect![[r#"
        ["E0010", "E0015", "E0101", "W0105", "E0107", "E0201", "E0208", "E0212", "E0213"]
    "#]]
    .assert_eq(&format!("{codes:?}\n"));
}
