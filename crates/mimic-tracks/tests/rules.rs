//! One test per rule of spec sections 5–8, each a tiny program with the
//! exact expected numbers.

mod common;

use common::*;
use mimic_analysis::Time;
use mimic_tracks::{Options, TracksError, compile};

fn entry(kind: &str, start: f64, end: f64) -> (String, f64, f64) {
    (kind.to_string(), start, end)
}

// ---- Section 5: timing -------------------------------------------------

#[test]
fn sequence_children_follow_the_cursor_with_negative_left() {
    assert_eq!(
        times("main { a <in=1,value=1>; b <left=-0.5,in=1,value=1>; c <left=1,hold=1,value=1>; }"),
        vec![
            entry("sequence", 0.0, 3.5),
            entry("fade a", 0.0, 1.0),
            entry("fade b", 0.5, 1.5),
            entry("fade c", 2.5, 3.5),
        ]
    );
}

#[test]
fn sequence_ends_at_its_latest_child_not_its_cursor() {
    assert_eq!(
        times("main { a <hold=4,value=1>; b <left=-3,hold=1,value=1>; }"),
        vec![
            entry("sequence", 0.0, 4.0),
            entry("fade a", 0.0, 4.0),
            entry("fade b", 1.0, 2.0)
        ]
    );
}

#[test]
fn group_ends_at_its_own_start_when_children_end_earlier() {
    assert_eq!(
        times("main [ <left=2> { a <left=-3,hold=1,value=1>; } b <hold=3,value=1>; ]"),
        vec![
            entry("parallel", 0.0, 3.0),
            entry("sequence", 2.0, 2.0),
            entry("fade a", -1.0, 0.0),
            entry("fade b", 0.0, 3.0),
        ]
    );
}

#[test]
fn parallel_right_alignment_uses_the_reference_end() {
    assert_eq!(
        times(
            "main [ a <hold=4,value=1>; b <right,hold=1,value=1>; c <right=-1,hold=1,value=1>; d <right=2,hold=1,value=1>; ]"
        ),
        vec![
            entry("parallel", 0.0, 6.0),
            entry("fade a", 0.0, 4.0),
            entry("fade b", 3.0, 4.0),
            entry("fade c", 2.0, 3.0),
            entry("fade d", 5.0, 6.0),
        ]
    );
}

#[test]
fn parallel_of_right_aligned_children_uses_the_longest() {
    assert_eq!(
        times("main [ a <right,hold=2,value=1>; b <right=1,hold=1,value=1>; ]"),
        vec![
            entry("parallel", 0.0, 3.0),
            entry("fade a", 0.0, 2.0),
            entry("fade b", 2.0, 3.0)
        ]
    );
}

#[test]
fn elastic_oscillation_spans_to_the_parallels_end() {
    assert_eq!(
        times("main [ a <hold=5,value=1>; o <left=1,min=0,max=1,period=2>; ]"),
        vec![
            entry("parallel", 0.0, 5.0),
            entry("fade a", 0.0, 5.0),
            entry("oscillation o", 1.0, 5.0)
        ]
    );
}

#[test]
fn main_left_shifts_the_program() {
    let text = "main <left=-1> { a <in=2,value=1>; }";
    assert_eq!(
        times(text),
        vec![entry("sequence", -1.0, 1.0), entry("fade a", -1.0, 1.0)]
    );
    // Only the output before 0 is dropped: the fade is half-way at 0.
    assert_pairs(&track(text), &[(0.0, 0.5), (1.0, 1.0)]);
    assert!(diagnostics(text).iter().any(|d| d.code.as_str() == "W0506"));
}

#[test]
fn macro_use_applies_its_parameters_to_the_group() {
    assert_eq!(
        times("def m { a <in=1,value=1>; } main { b <hold=1,value=1>; m <left=2>; }"),
        vec![
            entry("sequence", 0.0, 4.0),
            entry("fade b", 0.0, 1.0),
            entry("macro", 3.0, 4.0),
            entry("sequence", 3.0, 4.0),
            entry("fade a", 3.0, 4.0),
        ]
    );
}

#[test]
fn times_round_to_the_nearest_nanosecond_half_away() {
    let program = resolve_with(
        "main { a <hold=0.0000000015,value=1>; b <hold=0.00000000049,value=1>; }",
        &Default::default(),
    );
    assert_eq!(program.timeline[1].end, Time::from_nanos(2));
    assert_eq!(program.timeline[2].end, Time::from_nanos(2));
    assert_eq!(program.duration, Time::from_nanos(2));
}

// ---- Section 6: values of one action -----------------------------------

#[test]
fn linear_fade_with_hold_is_four_pairs() {
    assert_pairs(
        &track("main { a <in=1,hold=1,out=1,value=1>; }"),
        &[(0.0, 0.0), (1.0, 1.0), (2.0, 1.0), (3.0, 0.0)],
    );
}

#[test]
fn keyframes_are_two_pairs() {
    assert_pairs(&track("main { a (0 2; 0 1;) }"), &[(0.0, 0.0), (2.0, 1.0)]);
}

#[test]
fn keyframes_rest_before_their_first_time() {
    assert_pairs(
        &track("main { a (1 2; 0.5 1;) }"),
        &[(0.0, 0.0), (1.0, 0.0), (1.0, 0.5), (2.0, 1.0)],
    );
}

#[test]
fn equal_keyframe_times_jump() {
    assert_pairs(
        &track("main { a (0 0 1; 0 1 0;) }"),
        &[(0.0, 1.0), (1.0, 0.0)],
    );
    assert_pairs(
        &track("main { a (0 1 1 2; 0 1 0.5 0.5;) }"),
        &[(0.0, 0.0), (1.0, 1.0), (1.0, 0.5), (2.0, 0.5)],
    );
}

#[test]
fn shapes_follow_section_6_1() {
    for (shape, expected) in [
        ("linear", 0.25),
        ("sin", (1.0 - (std::f64::consts::PI * 0.25).cos()) / 2.0),
        ("log", (1.0f64 + 9.0 * 0.25).log10()),
        ("exp", (10f64.powf(0.25) - 1.0) / 9.0),
    ] {
        let tracks = tracks_with(
            &format!("main {{ a <in=4,value=1,{shape}>; }}"),
            &Default::default(),
            &Options::default(),
        );
        let pairs = &tracks.tracks["a"];
        let at_one = pairs.iter().find(|(t, _)| *t == Time::from_secs(1));
        let value = at_one.map(|p| p.1).unwrap_or_else(|| {
            let i = pairs.partition_point(|p| p.0 < Time::from_secs(1));
            let ((t0, v0), (t1, v1)) = (pairs[i - 1], pairs[i]);
            v0 + (v1 - v0) * (1e9 - t0.nanos() as f64) / (t1.nanos() - t0.nanos()) as f64
        });
        assert!(
            (value - expected).abs() < 1e-6,
            "{shape}: {value} vs {expected}"
        );
    }
}

#[test]
fn zero_fade_in_and_out_are_jumps() {
    assert_pairs(
        &pairs("main { x <hold=1,value=0.3>; y <hold=1,value=1>; x <hold=1,value=0.3>; }")["x"],
        &[
            (0.0, 0.3),
            (1.0, 0.3),
            (1.0, 0.0),
            (2.0, 0.0),
            (2.0, 0.3),
            (3.0, 0.3),
        ],
    );
}

#[test]
fn connect_fades_out_to_the_next_level_and_holds_across_a_gap() {
    assert_pairs(
        &track("main { a <in=1,out=1,value=1,connect>; a <left=2,in=1,value=0.5>; }"),
        &[(0.0, 0.0), (1.0, 1.0), (2.0, 0.5), (5.0, 0.5)],
    );
}

#[test]
fn connect_to_keyframes_and_oscillations_uses_their_start_level() {
    assert_pairs(
        &track("main { a <in=1,out=1,value=1,connect>; a (0 1; 0.2 0.4;) }"),
        &[(0.0, 0.0), (1.0, 1.0), (2.0, 0.2), (3.0, 0.4)],
    );
    assert_pairs(
        &track("main { a <out=1,value=1,connect>; a <min=0.25,max=0.25,period=1,duration=1>; }"),
        &[(0.0, 1.0), (1.0, 0.25), (2.0, 0.25)],
    );
}

#[test]
fn connect_picks_the_earliest_activation_after_the_hold() {
    // The keyframes activate at 1.5 (offset), before the fade at 2.
    assert_pairs(
        &track(
            "main [ a <in=1,out=1,value=1,connect>; a <left=2,hold=1,value=0.3>; a <left=1> (0.5 1; 0.6 0.6;) ]",
        ),
        &[
            (0.0, 0.0),
            (1.0, 1.0),
            (1.5, 0.8),
            (1.5, 1.4),
            (2.0, 1.2),
            (2.0, 0.3),
            (3.0, 0.3),
        ],
    );
}

#[test]
fn connect_without_next_returns_to_rest_with_a_warning() {
    let text = "main { a <in=1,out=1,value=1,connect>; }";
    assert_pairs(&track(text), &[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
    assert!(diagnostics(text).iter().any(|d| d.code.as_str() == "W0508"));
}

#[test]
fn zero_length_connect_still_makes_a_connect_target() {
    assert_pairs(
        &track("main { a <value=1,connect>; a <in=1,value=0.5>; }"),
        &[(0.0, 0.5), (1.0, 0.5)],
    );
}

#[test]
fn oscillation_triangle_and_cosine() {
    assert_pairs(
        &track("main { a <min=0,max=1,period=2,duration=2,linear>; }"),
        &[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)],
    );
    let cosine = track("main { a <min=0,max=1,freq=0.5,duration=2>; }");
    let mid = cosine
        .iter()
        .find(|(t, _)| (*t - 0.5).abs() < 1e-9)
        .map(|p| p.1);
    assert!(mid.is_none_or(|v| (v - 0.5).abs() < 1e-6));
    assert!(cosine.iter().any(|(t, v)| *t == 1.0 && *v == 1.0));
}

#[test]
fn group_shape_overrides_the_oscillation_default() {
    assert_pairs(
        &track("main <linear> [ a <min=0,max=1,period=2,duration=2>; ]"),
        &[(0.0, 0.0), (1.0, 1.0), (2.0, 0.0)],
    );
}

#[test]
fn zero_duration_actions_are_never_active() {
    assert_pairs(
        &track("main { a <value=1>; a (1 1; 5 5;) a <hold=1,value=0.5>; }"),
        &[(0.0, 0.0), (1.0, 0.0), (1.0, 0.5), (2.0, 0.5)],
    );
}

// ---- Section 7: blending -------------------------------------------------

#[test]
fn add_layers_offsets_from_rest() {
    let cfg = config("[parameters.a]\nrest = 0.5\n");
    let tracks = tracks_with(
        "main [ a <hold=2,value=0.7>; a <hold=1,value=0.6>; ]",
        &cfg,
        &Options::default(),
    );
    assert_pairs(
        &pairs_of(&tracks)["a"],
        &[(0.0, 0.8), (1.0, 0.8), (1.0, 0.7), (2.0, 0.7)],
    );
}

#[test]
fn average_is_the_mean_of_all_active() {
    assert_pairs(
        &track("main [ a <hold=2,value=1>; a <hold=1,value=0.5,average>; ]"),
        &[(0.0, 0.75), (1.0, 0.75), (1.0, 1.0), (2.0, 1.0)],
    );
}

#[test]
fn overwrite_latest_activation_wins_ties_to_later_text() {
    assert_pairs(
        &track(
            "main [ a <hold=3,value=1,overwrite>; a <left=1,hold=1,value=0.2>; a <left=2,hold=1,value=0.4,overwrite>; ]",
        ),
        &[(0.0, 1.0), (2.0, 1.0), (2.0, 0.4), (3.0, 0.4)],
    );
    assert_pairs(
        &track("main [ a <hold=1,value=1,overwrite>; a <hold=1,value=0.3,overwrite>; ]"),
        &[(0.0, 0.3), (1.0, 0.3)],
    );
}

#[test]
fn blended_values_are_clamped_to_the_profile_range_with_one_warning_per_run() {
    let cfg = config("[parameters.a]\nmin = 0\nmax = 1\n");
    let program = resolve_with(
        "main { [ a <hold=1,value=0.8>; a <hold=1,value=0.8>; ] a <hold=1,value=0.5>; [ a <hold=1,value=0.9>; a <hold=1,value=0.9>; ] }",
        &cfg,
    );
    let tracks = compile(&program, &Options::default()).unwrap();
    assert_pairs(
        &pairs_of(&tracks)["a"],
        &[
            (0.0, 1.0),
            (1.0, 1.0),
            (1.0, 0.5),
            (2.0, 0.5),
            (2.0, 1.0),
            (3.0, 1.0),
        ],
    );
    assert_eq!(tracks.clamped.len(), 2);
    assert_eq!(tracks.clamped[0].extreme, 1.6);
    assert_eq!(
        (tracks.clamped[1].from, tracks.clamped[1].to),
        (Time::from_secs(2), Time::from_secs(3))
    );
}

#[test]
fn a_clamped_run_spans_where_the_curve_crosses_the_bound_not_the_frames() {
    let cfg = config("[parameters.a]\nmin = 0\nmax = 1\n");
    // 1.4 t reaches 1 at 1/1.4 s (between the frames at 0.7 and 0.7167 s)
    // and 1.4 (3 - t) leaves it at 3 - 1/1.4 s.
    let program = resolve_with(
        "main [ a <in=1,hold=1,out=1,value=0.8>; a <in=1,hold=1,out=1,value=0.6>; ]",
        &cfg,
    );
    let tracks = compile(&program, &Options::default()).unwrap();
    assert_eq!(tracks.clamped.len(), 1);
    let run = &tracks.clamped[0];
    let near = |t: Time, nanos: f64| (t.nanos() as f64 - nanos).abs() <= 2.0;
    assert!(near(run.from, 1e9 / 1.4), "{:?}", run.from);
    assert!(near(run.to, 3e9 - 1e9 / 1.4), "{:?}", run.to);
    // The samples are clamped as before: every frame at or above the bound.
    let a = &pairs_of(&tracks)["a"];
    assert!(a.iter().all(|&(_, v)| v <= 1.0));
}

#[test]
fn a_clamped_run_that_jumps_keeps_the_instant_of_the_jump() {
    let cfg = config("[parameters.a]\nmin = 0\nmax = 1\n");
    let program = resolve_with(
        "main { a <hold=1,value=0.5>; [ a <hold=0.5,value=0.8>; a <hold=0.5,value=0.8>; ] a <hold=1,value=0.5>; }",
        &cfg,
    );
    let tracks = compile(&program, &Options::default()).unwrap();
    assert_eq!(
        tracks
            .clamped
            .iter()
            .map(|r| (r.from, r.to))
            .collect::<Vec<_>>(),
        [(Time::from_secs(1), Time::from_nanos(1_500_000_000))]
    );
}

// ---- Section 8: output ---------------------------------------------------

#[test]
fn constant_track_is_two_pairs_and_tracks_cover_zero_to_t() {
    let all = pairs("main [ a <hold=10,value=0.5>; b <left=-2,hold=3,value=1>; ]");
    assert_pairs(&all["a"], &[(0.0, 0.5), (10.0, 0.5)]);
    assert_pairs(
        &all["b"],
        &[(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (10.0, 0.0)],
    );
}

#[test]
fn last_pair_is_the_left_limit_at_t() {
    assert_pairs(
        &track("main { a <hold=2,value=1>; }"),
        &[(0.0, 1.0), (2.0, 1.0)],
    );
}

#[test]
fn frames_are_rounded_to_the_nanosecond() {
    let opts = Options {
        rate: mimic_analysis::Ratio::new(3, 1).unwrap(),
        rate_text: "3".into(),
        tolerance: -1.0,
        ..Options::default()
    };
    let tracks = tracks_with("main { a <in=1,value=1,sin>; }", &Default::default(), &opts);
    let stamps: Vec<i64> = tracks.tracks["a"].iter().map(|p| p.0.nanos()).collect();
    assert_eq!(stamps, vec![0, 333_333_333, 666_666_667, 1_000_000_000]);
}

#[test]
fn sample_limit_refuses_with_the_count() {
    let program = resolve_with(
        "main { a <hold=10,value=1>; b <min=0,max=1,freq=100,duration=10>; }",
        &Default::default(),
    );
    let opts = Options {
        max_samples: 1000,
        ..Options::default()
    };
    match compile(&program, &opts) {
        // 1201 frames on each track; b adds 2001 half periods, 201 of which
        // fall on frames (every 50 ms).
        Err(TracksError::TooManySamples {
            count,
            exact: true,
            limit: 1000,
        }) => assert_eq!(count, 1201.0 + 3001.0),
        other => panic!("{other:?}"),
    }
    let huge = resolve_with(
        "main { a <min=0,max=1,freq=1e15,duration=10>; }",
        &Default::default(),
    );
    assert!(matches!(
        compile(&huge, &Options::default()),
        Err(TracksError::TooManySamples { exact: false, .. })
    ));
}

// ---- Limits ----------------------------------------------------------------

/// Analyses and compiles `text` on a thread with a 16 MiB stack, half of
/// what the language server's workers have; the number of tracks.
fn tracks_on_small_stack(text: String) -> Option<usize> {
    let handle = std::thread::Builder::new()
        .stack_size(16 << 20)
        .spawn(move || {
            let analysis = analyze_with(&text, &Default::default());
            let program = analysis.program?;
            Some(compile(&program, &Options::default()).ok()?.tracks.len())
        })
        .unwrap();
    handle.join().expect("no stack overflow")
}

#[test]
fn the_deepest_nesting_fits_in_a_small_stack() {
    let depth = mimic_syntax::MAX_NESTING as usize - 1;
    let text = format!(
        "main {}x <hold=1,value=1>; {}",
        "{ ".repeat(depth),
        "} ".repeat(depth)
    );
    assert_eq!(tracks_on_small_stack(text), Some(1));
}

#[test]
fn the_deepest_expansion_fits_in_a_small_stack() {
    // A chain of macros, each a group around the next: just inside the
    // expansion depth limit.
    let chain = mimic_analysis::layout::MAX_DEPTH as usize / 2 - 2;
    let mut text = String::from("def m0 { x <hold=1,value=1>; }\n");
    for i in 1..chain {
        text += &format!("def m{i} {{ m{}; }}\n", i - 1);
    }
    text += &format!("main {{ m{}; }}\n", chain - 1);
    assert_eq!(tracks_on_small_stack(text), Some(1));
}
