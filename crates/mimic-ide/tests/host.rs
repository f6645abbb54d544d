//! The host: incrementality (counted query executions), files on disk and
//! the file watcher, settings, project files, snapshots and cancellation.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use mimic_ide::{AnalysisHost, Decimal, Overrides, Settings};
use mimic_tracks::output::Format;

/// A fresh folder under the target directory.
fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("host-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn codes(host: &AnalysisHost, path: &Path) -> Vec<String> {
    let file = host.file_id(path).unwrap();
    host.snapshot()
        .diagnostics(file)
        .unwrap()
        .into_iter()
        .map(|d| format!("{} {}", d.code, d.message))
        .collect()
}

fn executed(host: &mut AnalysisHost, query: &str) -> usize {
    host.take_query_log()
        .iter()
        .filter(|q| q.starts_with(query))
        .count()
}

#[test]
fn an_edit_reruns_only_its_program() {
    let dir = temp_dir("incremental");
    std::fs::write(dir.join("smile.xpr"), "jaw 0.5\n").unwrap();
    let mut host = AnalysisHost::new();
    let a = dir.join("a.mimic");
    let b = dir.join("b.mimic");
    let c = dir.join("c.mimic");
    let fa = host.set_file_text(&a, Arc::from("main { jaw <in=1, value=1>; }"));
    let fb = host.set_file_text(&b, Arc::from("defxpr smile \"smile.xpr\"\nmain { smile; }"));
    let fc = host.set_file_text(&c, Arc::from("main { brow <in=1, value=1>; }"));
    for f in [fa, fb, fc] {
        host.snapshot().diagnostics(f).unwrap();
    }
    host.set_query_logging(true);

    // Editing a re-runs a's parse and analysis, nothing of b and c.
    host.set_file_text(&a, Arc::from("main { jaw <in=2, value=1>; }"));
    for f in [fa, fb, fc] {
        host.snapshot().diagnostics(f).unwrap();
    }
    let log = host.take_query_log();
    let count = |q: &str| log.iter().filter(|l| l.starts_with(q)).count();
    assert_eq!(count("parse("), 1, "{log:?}");
    assert_eq!(count("analysis("), 1, "{log:?}");
    assert_eq!(count("diagnostics("), 1, "{log:?}");

    // Editing the expression file re-runs only b, which uses it.
    let xpr = host.set_file_text(&dir.join("smile.xpr"), Arc::from("jaw 0.7\n"));
    for f in [fa, fb, fc] {
        host.snapshot().diagnostics(f).unwrap();
    }
    host.snapshot().diagnostics(xpr).unwrap();
    let log = host.take_query_log();
    let analyses: Vec<&String> = log.iter().filter(|l| l.starts_with("analysis(")).collect();
    assert_eq!(analyses.len(), 1, "b only: {log:?}");
    assert_eq!(
        log.iter()
            .filter(|l| l.starts_with("expression_file("))
            .count(),
        1,
        "{log:?}"
    );
    assert_eq!(
        log.iter().filter(|l| l.starts_with("parse(")).count(),
        0,
        "{log:?}"
    );

    // Nothing changed: nothing runs.
    for f in [fa, fb, fc] {
        host.snapshot().diagnostics(f).unwrap();
    }
    assert_eq!(executed(&mut host, ""), 0);
}

/// A program of three macros and a `main` that uses them.
const ITEMS: &str = "def blink { eyelid <in=0.1, out=0.1, value=1>; }\n\
                     def nod {\n  jaw <in=0.2, out=0.2, value=0.3>;\n}\n\
                     def both [ blink; nod; ]\n\
                     main {\n  blink;\n  both;\n  jaw <in=1, value=0.5>;\n}\n";

/// The host with `ITEMS` analysed, logging queries from now on.
fn items_host() -> (AnalysisHost, PathBuf, mimic_ide::FileId) {
    let mut host = AnalysisHost::new();
    let path = PathBuf::from("/mimic-host-test/items.mimic");
    let file = host.set_file_text(&path, Arc::from(ITEMS));
    assert!(host.snapshot().diagnostics(file).unwrap().is_empty());
    host.snapshot().code_lenses(file).unwrap();
    host.set_query_logging(true);
    (host, path, file)
}

/// Applies `edit` to the program, computes diagnostics, lenses and hints,
/// checks them against a fresh host, and returns how many times each
/// query ran.
fn after_edit(
    host: &mut AnalysisHost,
    path: &Path,
    file: mimic_ide::FileId,
    text: &str,
) -> impl Fn(&str) -> usize + use<> {
    host.set_file_text(path, Arc::from(text));
    let snap = host.snapshot();
    let diagnostics = snap.diagnostics(file).unwrap();
    let lenses = snap.code_lenses(file).unwrap();
    let hints = snap.inlay_hints(file, (0, text.len() as u32)).unwrap();
    let log = host.take_query_log();
    let mut fresh = AnalysisHost::new();
    let fresh_file = fresh.set_file_text(path, Arc::from(text));
    let fresh_snap = fresh.snapshot();
    assert_eq!(diagnostics, fresh_snap.diagnostics(fresh_file).unwrap());
    assert_eq!(lenses, fresh_snap.code_lenses(fresh_file).unwrap());
    assert_eq!(
        hints,
        fresh_snap
            .inlay_hints(fresh_file, (0, text.len() as u32))
            .unwrap()
    );
    move |query: &str| log.iter().filter(|l| l.starts_with(query)).count()
}

#[test]
fn an_edit_inside_a_definition_reruns_only_its_lowering_and_layout() {
    let (mut host, path, file) = items_host();
    let edited = ITEMS.replace("value=0.3", "value=0.4");
    let count = after_edit(&mut host, &path, file, &edited);
    assert_eq!(count("lower_item("), 1);
    assert_eq!(count("item_layout("), 1);
    // The level changed, so the atomic actions are emitted again.
    assert_eq!(count("resolved("), 1);
    // A change of the macro's length lays out its users again, not the
    // others.
    let longer = ITEMS.replace("in=0.2", "in=0.5");
    let count = after_edit(&mut host, &path, file, &longer);
    assert_eq!(count("lower_item("), 1);
    assert_eq!(
        count("item_layout("),
        4,
        "nod, both, the part of main that uses both, and main"
    );
}

#[test]
fn whitespace_and_comment_edits_rerun_no_lowering_or_layout() {
    let (mut host, path, file) = items_host();
    let edits = [
        // Between items, inside a definition, inside `main`.
        ITEMS.replace("}\ndef both", "}\n\n// both at once\ndef both"),
        ITEMS.replace("  jaw <in=0.2", "    jaw   <in=0.2"),
        ITEMS.replace("  both;\n", "  both; /* the two */\n\n"),
        ITEMS.replace(",", ",\t"),
    ];
    for text in &edits {
        let count = after_edit(&mut host, &path, file, text);
        assert_eq!(count("lower_item("), 0, "{text}");
        assert_eq!(count("item_layout("), 0, "{text}");
        assert_eq!(count("resolved("), 0, "{text}");
        assert_eq!(count("timeline_index("), 0, "{text}");
        assert_eq!(count("track_check("), 0, "{text}");
    }
}

#[test]
fn an_edit_of_main_reruns_no_definition() {
    let (mut host, path, file) = items_host();
    let edited = ITEMS.replace("value=0.5", "value=0.6");
    let count = after_edit(&mut host, &path, file, &edited);
    assert_eq!(count("lower_item("), 1, "main's one part only");
    assert_eq!(count("item_layout("), 1, "main's one part only");
    // A new use of a macro in `main`: still no definition re-lowered.
    let edited = ITEMS.replace("  blink;\n", "  blink;\n  nod;\n");
    let count = after_edit(&mut host, &path, file, &edited);
    assert_eq!(
        count("lower_item("),
        2,
        "main's part, and main, which has one more action"
    );
}

/// A `main` of `n` actions, each on its own line.
fn long_main(n: usize) -> String {
    let mut text = String::from("def blink { eyelid <in=0.1, out=0.1, value=1>; }\nmain {\n");
    for i in 0..n {
        match i % 3 {
            0 => text.push_str(&format!("  jaw <in=0.5, out=0.5, value=0.{}>;\n", i % 10)),
            1 => text.push_str("  [ blink; brow <in=0.2, value=0.4>; ]\n"),
            _ => text.push_str(&format!("  smile <in=0.{}, value=1>;\n", 1 + i % 9)),
        }
    }
    text.push_str("}\n");
    text
}

/// A host with `long_main(900)` open as `name`, analysed without
/// diagnostics: the text, the host, the path and the file.
fn long_main_open(name: &str) -> (String, AnalysisHost, PathBuf, mimic_ide::FileId) {
    let text = long_main(900);
    let mut host = AnalysisHost::new();
    let path = PathBuf::from("/mimic-host-test").join(name);
    let file = host.set_file_text(&path, Arc::from(text.as_str()));
    assert!(host.snapshot().diagnostics(file).unwrap().is_empty());
    (text, host, path, file)
}

/// Applies one edit through the incremental reparse, checks diagnostics
/// and lenses against a fresh host and returns the query counts.
fn after_incremental_edit(
    host: &mut AnalysisHost,
    path: &Path,
    file: mimic_ide::FileId,
    text: &mut String,
    range: std::ops::Range<usize>,
    new_text: &str,
) -> impl Fn(&str) -> usize + use<> {
    host.edit_file(
        path,
        &[mimic_ide::TextEdit {
            range: (range.start as u32, range.end as u32),
            new_text: new_text.to_string(),
        }],
    );
    text.replace_range(range, new_text);
    let snap = host.snapshot();
    let diagnostics = snap.diagnostics(file).unwrap();
    let lenses = snap.code_lenses(file).unwrap();
    let log = host.take_query_log();
    let timeline = snap.timeline(file, true).unwrap();
    let tracks = snap.compile(file, Format::Json).unwrap();
    let mut fresh = AnalysisHost::new();
    let fresh_file = fresh.set_file_text(path, Arc::from(text.as_str()));
    let fresh_snap = fresh.snapshot();
    assert_eq!(diagnostics, fresh_snap.diagnostics(fresh_file).unwrap());
    assert_eq!(lenses, fresh_snap.code_lenses(fresh_file).unwrap());
    // The program, spliced from the parts' fragments, with every entry
    // at its line.
    assert_eq!(timeline, fresh_snap.timeline(fresh_file, true).unwrap());
    assert_eq!(
        tracks,
        fresh_snap.compile(fresh_file, Format::Json).unwrap()
    );
    move |query: &str| log.iter().filter(|l| l.starts_with(query)).count()
}

#[test]
fn after_an_edit_of_a_definition_main_is_emitted_directly() {
    let (mut text, mut host, path, file) = long_main_open("definition.mimic");
    host.snapshot().code_lenses(file).unwrap();
    host.set_query_logging(true);
    // In `blink`, which a third of the actions use: every part that uses
    // it would need its fragments again, so none is made.
    let at = text.find("value=1>").unwrap() + "value=".len();
    let count = after_incremental_edit(&mut host, &path, file, &mut text, at..at + 1, "0.5");
    assert_eq!(count("part_fragments("), 0);
    assert_eq!(count("resolved("), 1);

    // Back in `main`: the parts are spliced again, from fragments made
    // anew with the new `blink`.
    let middle = text.len() / 2;
    let at = middle + text[middle..].find("value=0.").unwrap() + "value=0.".len();
    let count = after_incremental_edit(&mut host, &path, file, &mut text, at..at + 1, "7");
    assert!(
        count("part_fragments(") > 10,
        "{}",
        count("part_fragments(")
    );

    // And the next edit of `main` makes one part's fragments.
    let count = after_incremental_edit(&mut host, &path, file, &mut text, at..at + 1, "3");
    assert_eq!(count("part_fragments("), 1);
}

#[test]
fn an_edit_inside_a_long_main_relowers_one_part() {
    let (mut text, mut host, path, file) = long_main_open("long.mimic");
    host.snapshot().code_lenses(file).unwrap();
    host.set_query_logging(true);
    let middle = text.len() / 2;
    let at = middle + text[middle..].find("value=0.").unwrap() + "value=0.".len();

    // A digit of a value: one part lowered and laid out, `main` not.
    let count = after_incremental_edit(&mut host, &path, file, &mut text, at..at + 1, "7");
    assert_eq!(count("lower_item("), 1);
    assert_eq!(count("item_layout("), 1);
    assert_eq!(count("part_fragments("), 1);
    assert_eq!(count("resolved("), 1);

    // A new line with an action: its part, a neighbour at most, and
    // `main`, which has one more action.
    let line = at + text[at..].find('\n').unwrap() + 1;
    let count = after_incremental_edit(
        &mut host,
        &path,
        file,
        &mut text,
        line..line,
        "  jaw <in=0.3, value=0.2>;\n",
    );
    assert!(
        (2..=3).contains(&count("lower_item(")),
        "{}",
        count("lower_item(")
    );

    // A comment inside `main`: nothing lowered, laid out or timed.
    let count = after_incremental_edit(&mut host, &path, file, &mut text, line..line, "  // x\n");
    assert_eq!(count("lower_item("), 0);
    assert_eq!(count("item_layout("), 0);
    assert_eq!(count("resolved("), 0);

    // Deleting a whole group and a broken edit: still equal to a fresh
    // analysis (checked by `after_incremental_edit`).
    let group = text.find("  [ blink;").unwrap();
    let end = group + text[group..].find('\n').unwrap() + 1;
    let count = after_incremental_edit(&mut host, &path, file, &mut text, group..end, "");
    assert!(count("lower_item(") <= 4, "{}", count("lower_item("));
    let brace = text.rfind('}').unwrap();
    let _counts = after_incremental_edit(
        &mut host,
        &path,
        file,
        &mut text,
        brace - 10..brace - 9,
        "<",
    );
}

/// An edit that makes or removes a cut between `main`'s parts keeps the
/// other parts' keys: only the parts around it and `main` are lowered
/// (with keys by place, every part after it would be).
#[test]
fn an_edit_that_adds_a_part_relowers_only_its_neighbours() {
    let (mut text, mut host, path, file) = long_main_open("cuts.mimic");
    host.set_query_logging(true);
    let parts = |t: &str| {
        mimic_analysis::ItemTree::new(&mimic_syntax::parse(t).syntax_node())
            .parts()
            .len()
    };
    let before = parts(&text);
    assert!(before > 10, "{before} parts");
    // Digits typed into numbers in the first half that change the
    // number of parts.
    let mut found = Vec::new();
    let numbers: Vec<usize> = text.match_indices("0.").map(|(i, _)| i + 2).collect();
    'search: for &at in numbers[..numbers.len() / 2].iter().step_by(7) {
        for digit in ["1", "4", "7"] {
            let mut typed = text.clone();
            typed.insert_str(at, digit);
            if parts(&typed) != before {
                found.push((at, digit));
                if found.len() == 3 {
                    break 'search;
                }
            }
        }
    }
    assert!(!found.is_empty(), "no digit changes the number of parts");
    for (at, digit) in found {
        for (range, new_text) in [(at..at, digit), (at..at + 1, "")] {
            let count = after_incremental_edit(&mut host, &path, file, &mut text, range, new_text);
            // The runs around the edit (a cut made, a neighbour's moved)
            // and `main`, whose skeleton has one stand-in more or less.
            assert!(
                count("lower_item(") <= 4,
                "{} lowered",
                count("lower_item(")
            );
        }
    }
}

#[test]
fn expression_files_come_from_disk_and_the_watcher() {
    let dir = temp_dir("watcher");
    let program = dir.join("p.mimic");
    let mut host = AnalysisHost::new();
    host.set_file_text(
        &program,
        Arc::from("defxpr smile \"faces/smile.xpr\"\nmain { smile <in=1>; }"),
    );
    assert!(
        codes(&host, &program)[0].starts_with("E0400"),
        "{:?}",
        codes(&host, &program)
    );

    std::fs::create_dir_all(dir.join("faces")).unwrap();
    std::fs::write(dir.join("faces/smile.xpr"), "jaw 0.5\n").unwrap();
    host.file_changed_on_disk(&dir.join("faces/smile.xpr"));
    assert_eq!(codes(&host, &program), Vec::<String>::new());

    // Open in the editor with an error, then closed: back to the disk.
    let xpr = dir.join("faces/./smile.xpr");
    host.set_file_text(&xpr, Arc::from("jaw\n"));
    assert!(codes(&host, &program)[0].starts_with("E0404"));
    assert!(codes(&host, &xpr)[0].starts_with("E0401"));
    host.file_changed_on_disk(&xpr); // open: the editor's text wins
    assert!(codes(&host, &program)[0].starts_with("E0404"));
    host.close_file(&xpr);
    assert_eq!(codes(&host, &program), Vec::<String>::new());
    assert_eq!(
        host.path(host.file_id(&xpr).unwrap()),
        dir.join("faces/smile.xpr")
    );
}

#[test]
fn project_file_and_settings() {
    let dir = temp_dir("project");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let program = dir.join("sub/p.mimic");
    let mut host = AnalysisHost::new();
    host.set_file_text(&program, Arc::from("main { jaw <in=1, value=k>; }"));
    assert!(codes(&host, &program)[0].starts_with("E0107"));

    // A project file appears on disk above the program.
    std::fs::write(dir.join("mimic.toml"), "[constants]\nk = 0.5\n").unwrap();
    host.file_changed_on_disk(&dir.join("mimic.toml"));
    assert_eq!(codes(&host, &program), Vec::<String>::new());

    // Edited in the editor: the profile makes `jaw` unknown.
    let toml = dir.join("mimic.toml");
    host.set_file_text(
        &toml,
        Arc::from("profile = \"arkit\"\n[constants]\nk = 0.5\n"),
    );
    assert!(
        codes(&host, &program)[0].starts_with("E0101"),
        "{:?}",
        codes(&host, &program)
    );
    host.set_file_text(&toml, Arc::from("profile = 3\n"));
    assert!(codes(&host, &program)[0].starts_with("E0701"));
    assert!(codes(&host, &toml)[0].starts_with("E0701"));

    // Settings override the project file.
    host.set_file_text(&toml, Arc::from("profile = \"arkit\"\n"));
    host.set_settings(Settings {
        overrides: Overrides {
            profile: Some("paper".into()),
            defines: [("k".into(), Decimal::parse("1").unwrap())].into(),
            ..Overrides::default()
        },
        ..Settings::default()
    });
    assert_eq!(codes(&host, &program), Vec::<String>::new());
    host.set_settings(Settings {
        overrides: Overrides {
            profile: Some("nope".into()),
            ..Overrides::default()
        },
        ..Settings::default()
    });
    assert!(codes(&host, &program)[0].contains("unknown profile `nope`"));
}

#[test]
fn clamping_warnings() {
    let dir = temp_dir("clamp");
    std::fs::write(dir.join("mimic.toml"), "[parameters.jaw]\nmax = 1\n").unwrap();
    let program = dir.join("p.mimic");
    let mut host = AnalysisHost::new();
    host.set_file_text(&program, Arc::from("main [ jaw <in=1, hold=1, value=0.7>; jaw <in=1, hold=1, value=0.7>; brow <in=1, value=5>; ]"));
    let found = codes(&host, &program);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("W0602 `jaw` is clamped to its maximum 1"),
        "{found:?}"
    );
}

#[test]
fn snapshots_are_cancelled_by_changes() {
    let mut host = AnalysisHost::new();
    let path = Path::new("/mimic-host-test/p.mimic");
    let file = host.set_file_text(path, Arc::from("main { jaw <in=1, value=1>; }"));
    let old = host.snapshot();
    assert!(old.diagnostics(file).is_ok());
    // A snapshot kept alive does not block the host, and is cancelled.
    host.set_file_text(path, Arc::from("main { jaw <in=2, value=1>; }"));
    assert!(old.diagnostics(file).is_err());
    assert!(old.hover(file, 8).is_err());
    let new = host.snapshot();
    assert_eq!(
        new.file_text(file).unwrap().as_ref(),
        "main { jaw <in=2, value=1>; }"
    );

    // Requests on other threads while the host changes.
    let snapshots: Vec<_> = (0..4).map(|_| host.snapshot()).collect();
    let threads: Vec<_> = snapshots
        .into_iter()
        .map(|snap| {
            std::thread::spawn(move || {
                let mut ok = 0;
                for i in 0..200u32 {
                    match snap.hover(file, i % 20) {
                        Ok(_) => ok += 1,
                        Err(_) => break,
                    }
                }
                ok
            })
        })
        .collect();
    for i in 0..20 {
        host.set_file_text(
            path,
            Arc::from(format!("main {{ jaw <in={i}, value=1>; }}")),
        );
    }
    for t in threads {
        t.join().unwrap();
    }
    assert!(host.snapshot().diagnostics(file).unwrap().is_empty());
}

#[test]
fn snapshot_is_send_and_static() {
    fn assert_send<T: Send + 'static>() {}
    assert_send::<mimic_ide::Snapshot>();
}

/// Everything an editor shows of `file`, for comparing two hosts.
fn views(host: &AnalysisHost, file: mimic_ide::FileId, len: u32) -> String {
    let snap = host.snapshot();
    let hovers: Vec<_> = (0..len)
        .step_by(7)
        .map(|offset| snap.hover(file, offset).unwrap())
        .collect();
    format!(
        "{:?}\n{:?}\n{:?}\n{:?}",
        snap.diagnostics(file).unwrap(),
        hovers,
        snap.code_lenses(file).unwrap(),
        snap.inlay_hints(file, (0, len)).unwrap()
    )
}

/// An edit replacing `range` by `text`.
fn text_edit(range: (u32, u32), text: &str) -> mimic_ide::TextEdit {
    mimic_ide::TextEdit {
        range,
        new_text: text.to_string(),
    }
}

#[test]
fn edits_give_what_the_final_text_gives() {
    let (mut host, path, file) = items_host();
    let mut text = ITEMS.to_string();
    // Typing, deleting, pasting, breaking and mending the program; some
    // edits in one call (each in the text the one before left).
    let steps: Vec<Vec<(&str, usize, &str)>> = vec![
        vec![("value=0.3", 9, "value=0.35")],
        vec![("eyelid", 0, "jaw; "), ("blink;", 0, "nod; ")],
        vec![("in=1,", 0, "out=2, ")],
        vec![("def nod {", 9, "def nod ["), ("0.35>;\n}", 8, "0.35>;\n]")],
        vec![("main {", 6, "main { /* "), ("both;", 0, "*/ ")],
        vec![("jaw <out", 0, "\"")],
        vec![("\"jaw", 1, "")],
        vec![("both;", 5, "")],
        vec![("def both", 0, "def late { x; }\r\n")],
    ];
    for step in steps {
        let mut edits = Vec::new();
        for (anchor, delete, insert) in step {
            let start = text.find(anchor).expect("anchor") as u32;
            let edit = text_edit((start, start + delete as u32), insert);
            text.replace_range(start as usize..(start as usize + delete), insert);
            edits.push(edit);
        }
        // `edits` apply in order, so their ranges refer to successive texts.
        assert_eq!(host.edit_file(&path, &edits), file);
        assert_eq!(&*host.snapshot().file_text(file).unwrap(), text.as_str());
        let mut fresh = AnalysisHost::new();
        let fresh_file = fresh.set_file_text(&path, Arc::from(text.as_str()));
        let len = text.len() as u32;
        assert_eq!(
            views(&host, file, len),
            views(&fresh, fresh_file, len),
            "{text}"
        );
    }
    // Out-of-range and mid-character offsets are clamped, never a panic.
    host.edit_file(
        &path,
        &[text_edit((u32::MAX, u32::MAX), "é"), text_edit((5, 2), "")],
    );
    let end = host.snapshot().file_text(file).unwrap().len() as u32;
    host.edit_file(&path, &[text_edit((end - 1, end), "x")]);
    let final_text = host.snapshot().file_text(file).unwrap();
    assert!(final_text.ends_with('x'), "{final_text:?}");
}

#[test]
fn an_edit_inside_a_definition_through_edit_file_relowers_only_it() {
    let (mut host, _path, file) = items_host();
    let path = host.path(file);
    let start = ITEMS.find("value=0.3").unwrap() as u32 + 6;
    host.edit_file(&path, &[text_edit((start, start + 3), "0.4")]);
    let snap = host.snapshot();
    let _ = snap.diagnostics(file).unwrap();
    let _ = snap.code_lenses(file).unwrap();
    let log = host.take_query_log();
    let count = |query: &str| log.iter().filter(|l| l.starts_with(query)).count();
    assert_eq!(count("lower_item("), 1, "{log:#?}");
    assert_eq!(count("item_layout("), 1, "{log:#?}");
    // A comment typed inside `main` lowers nothing again.
    let start = ITEMS.find("  both;").unwrap() as u32;
    host.edit_file(&path, &[text_edit((start, start), "  // later\n")]);
    let _ = host.snapshot().diagnostics(file).unwrap();
    let log = host.take_query_log();
    assert_eq!(
        log.iter().filter(|l| l.starts_with("lower_item(")).count(),
        0,
        "{log:#?}"
    );
}
