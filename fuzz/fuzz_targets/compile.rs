//! Fuzzes the analysis and the tracks on near-valid programs made by an
//! `arbitrary`-driven generator (profiles, macros, expression files,
//! keyframes, extreme numbers, small edits that break the text), with the
//! sample limit on: never a panic, every diagnostic inside the text, and
//! every compiled track sorted in time, finite, and covering `[0, T]`.

#![no_main]

use libfuzzer_sys::fuzz_target;
use mimic_fuzz::{Project, analyse, check_range, on_worker_stack};
use mimic_tracks::report::compile_with_diagnostics;

fuzz_target!(|project: Project| {
    let rendered = project.render();
    on_worker_stack(|| {
        let text = &rendered.program;
        let analysis = analyse(&rendered, text);
        for d in &analysis.diagnostics {
            check_range(text, d.range, d.code.as_str());
        }
        for (name, file) in &analysis.expression_files {
            let xpr = &rendered.expressions[name];
            for d in &file.diagnostics {
                check_range(xpr, d.range, d.code.as_str());
            }
        }
        let Some(program) = analysis.program.as_ref().filter(|_| !analysis.has_errors()) else {
            return;
        };
        let (tracks, found) = compile_with_diagnostics(program, &rendered.options);
        let diagnostics: Vec<_> = found
            .iter()
            .map(|d| analysis.source_map.place_at(d))
            .collect();
        for d in &diagnostics {
            check_range(text, d.range, d.code.as_str());
        }
        let Some(tracks) = tracks else {
            assert!(
                diagnostics.iter().any(|d| d.is_error()),
                "no tracks and no error"
            );
            return;
        };
        for (name, track) in &tracks.tracks {
            let (Some(first), Some(last)) = (track.first(), track.last()) else {
                panic!("track {name} is empty");
            };
            assert_eq!(first.0.nanos(), 0, "track {name} does not start at 0");
            assert_eq!(last.0, tracks.duration, "track {name} does not end at T");
            for pair in track.windows(2) {
                assert!(pair[0].0 <= pair[1].0, "track {name} goes back in time");
            }
            for (t, v) in track {
                assert!(v.is_finite(), "track {name} has {v} at {t}");
            }
        }
        let mut json = Vec::new();
        mimic_tracks::output::write_tracks(&tracks, mimic_tracks::output::Format::Json, &mut json)
            .expect("JSON output");
    });
});
