//! Fuzzes every editor feature of `mimic_ide::AnalysisHost` at every offset
//! of a generated near-valid program (hover, completion, definition,
//! references, highlights, rename, selection; and once per file lenses,
//! inlays, tokens, symbols, folding, formatting, quick fixes, compile,
//! timeline): never a panic, every range inside its file. The formatter is
//! idempotent, and formatting keeps the diagnostic codes and the tracks.

#![no_main]

use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock};

use libfuzzer_sys::fuzz_target;
use mimic_fuzz::{Project, Rendered, analyse, check_range, on_worker_stack};
use mimic_ide::{AnalysisHost, FileId, Snapshot};
use mimic_tracks::output::Format;

/// Programs longer than this are skipped: every offset is probed.
const MAX_LEN: usize = 1500;

fn every_feature(snapshot: &Snapshot, file: FileId, text: &str) {
    let len = text.len() as u32;
    let ok = |what: &str| format!("{what} was cancelled without a change");
    for d in snapshot.diagnostics(file).expect(&ok("diagnostics")) {
        check_range(text, d.range, d.code.as_str());
    }
    for lens in snapshot.code_lenses(file).expect(&ok("lenses")) {
        check_range(text, lens.range, "lens");
    }
    for hint in snapshot.inlay_hints(file, (0, len)).expect(&ok("inlays")) {
        check_range(text, (hint.offset, hint.offset), "inlay");
    }
    for token in snapshot.semantic_tokens(file).expect(&ok("tokens")) {
        check_range(text, token.range, "token");
        let piece = &text[token.range.0 as usize..token.range.1 as usize];
        assert!(!piece.contains('\n'), "a token spans lines: {piece:?}");
    }
    let _ = snapshot.document_symbols(file).expect(&ok("symbols"));
    for fold in snapshot.folding_ranges(file).expect(&ok("folding")) {
        check_range(text, fold.range, "fold");
    }
    let edits = |edits: Option<Vec<mimic_ide::TextEdit>>| {
        for edit in edits.into_iter().flatten() {
            check_range(text, edit.range, "format edit");
        }
    };
    edits(snapshot.format(file, &Default::default()).expect(&ok("format")));
    edits(snapshot.format_range(file, (len / 3, len / 2), &Default::default()).expect(&ok("format range")));
    let _ = snapshot.code_actions(file, (0, len)).expect(&ok("code actions"));
    let _ = snapshot.compile(file, Format::Json).expect(&ok("compile"));
    let _ = snapshot.timeline(file, false).expect(&ok("timeline"));

    let mut offsets: Vec<u32> = text.char_indices().map(|(i, _)| i as u32).collect();
    offsets.push(len);
    for &offset in &offsets {
        if let Some(hover) = snapshot.hover(file, offset).expect(&ok("hover")) {
            check_range(text, hover.range, "hover");
        }
        let _ = snapshot.completions(file, offset).expect(&ok("completion"));
        for target in snapshot.goto_definition(file, offset).expect(&ok("definition")) {
            if target.file == file {
                check_range(text, target.full_range, "definition");
                check_range(text, target.focus_range, "definition focus");
            }
        }
        for r in snapshot.references(file, offset, true).expect(&ok("references")) {
            if r.file == file {
                check_range(text, r.range, "reference");
            }
        }
        for h in snapshot.document_highlights(file, offset).expect(&ok("highlights")) {
            check_range(text, h.range, "highlight");
        }
        if let Ok(range) = snapshot.prepare_rename(file, offset).expect(&ok("prepare rename")) {
            check_range(text, range, "rename range");
            if let Ok(change) = snapshot.rename(file, offset, "renamed").expect(&ok("rename")) {
                for (target, edits) in &change.edits {
                    if *target == file {
                        for edit in edits {
                            check_range(text, edit.range, "rename edit");
                        }
                    }
                }
            }
        }
    }
    let selections = snapshot.selection_ranges(file, &offsets).expect(&ok("selection"));
    for ranges in selections {
        for range in ranges {
            check_range(text, range, "selection");
        }
    }
}

/// The sorted diagnostic codes of a text and its tracks as JSON (or the
/// codes of the compile's refusal).
fn meaning(rendered: &Rendered, text: &str) -> (Vec<&'static str>, Option<String>) {
    let analysis = analyse(rendered, text);
    let mut codes: Vec<&'static str> = analysis.diagnostics.iter().map(|d| d.code.as_str()).collect();
    codes.sort_unstable();
    let tracks = match (&analysis.program, analysis.has_errors()) {
        (Some(program), false) => {
            let (tracks, _) = mimic_tracks::report::compile_with_diagnostics(program, &rendered.options);
            tracks.map(|tracks| {
                let mut out = Vec::new();
                mimic_tracks::output::write_tracks(&tracks, Format::Json, &mut out).expect("JSON");
                String::from_utf8(out).expect("UTF-8")
            })
        }
        _ => None,
    };
    (codes, tracks)
}

fuzz_target!(|project: Project| {
    let rendered = project.render();
    if rendered.program.len() > MAX_LEN {
        return;
    }
    on_worker_stack(|| {
        // One host for the whole run, as in an editor: every input sets all
        // the files it may read (a missing expression file is closed, so it
        // is read from disk, where it does not exist), so the answers depend
        // on this input only.
        static HOST: OnceLock<Mutex<AnalysisHost>> = OnceLock::new();
        let mut host = HOST
            .get_or_init(|| Mutex::new(AnalysisHost::new()))
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let dir = Path::new("/mimic-fuzz/project");
        host.set_file_text(&dir.join("mimic.toml"), Arc::from(rendered.project_toml.as_str()));
        for i in 0..3 {
            let name = format!("x{i}.xpr");
            match rendered.expressions.get(&name) {
                Some(text) => {
                    host.set_file_text(&dir.join(&name), text.clone());
                }
                None => host.close_file(&dir.join(&name)),
            }
        }
        let text = rendered.program.as_str();
        let file = host.set_file_text(&dir.join("face.mimic"), Arc::from(text));
        every_feature(&host.snapshot(), file, text);
        for (name, xpr) in &rendered.expressions {
            if let Some(id) = host.file_id(&dir.join(name)) {
                let snapshot = host.snapshot();
                for d in snapshot.diagnostics(id).expect("xpr diagnostics") {
                    check_range(xpr, d.range, d.code.as_str());
                }
            }
        }

        if let Some(formatted) = mimic_fmt::format_text(text) {
            assert_eq!(
                mimic_fmt::format_text(&formatted).as_deref(),
                Some(formatted.as_str()),
                "formatting is not idempotent"
            );
            assert!(
                mimic_syntax::parse(&formatted).errors().is_empty(),
                "formatting made a syntax error:\n{formatted}"
            );
            assert_eq!(
                meaning(&rendered, text),
                meaning(&rendered, &formatted),
                "formatting changed the meaning:\n{text}\n---\n{formatted}"
            );
        }
    });
});
