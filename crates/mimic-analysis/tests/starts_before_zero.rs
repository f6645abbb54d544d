//! W0506 (an action starts before 0, spec 5) underlines what makes the
//! action start early: its `left` or `right` when that parameter alone does,
//! else the action (or, inside a macro, the use being expanded).

use mimic_analysis::config::Config;
use mimic_analysis::{Code, NoFiles, analyze};

/// The texts that W0506 underlines in `text`, in source order.
fn underlined(text: &str) -> Vec<&str> {
    let parse = mimic_syntax::parse(text);
    let analysis = analyze(text, &parse, &Config::default(), &NoFiles);
    assert!(!analysis.has_errors(), "{:?}", analysis.diagnostics);
    analysis
        .diagnostics
        .iter()
        .filter(|d| d.code == Code::StartsBeforeZero)
        .map(|d| &text[d.range.0 as usize..d.range.1 as usize])
        .collect()
}

#[test]
fn a_negative_left_is_underlined() {
    assert_eq!(
        underlined("main [ x <left=-1,hold=2,value=1>; ]"),
        ["left=-1"]
    );
    assert_eq!(
        underlined("main [ <sin, left = -0.5> { x <hold=2,value=1>; } y <hold=1,value=1>; ]"),
        ["left = -0.5"]
    );
}

#[test]
fn the_left_of_main_is_underlined() {
    assert_eq!(
        underlined("main <left=-1> { a <in=2,value=1>; }"),
        ["left=-1"]
    );
}

#[test]
fn a_negative_right_is_underlined() {
    assert_eq!(
        underlined("main [ a <hold=1,value=1>; b <right=-2,hold=1,value=1>; ]"),
        ["right=-2"]
    );
}

#[test]
fn the_action_is_underlined_when_no_parameter_alone_is_the_cause() {
    // `b` is longer than the reference end it is right-aligned to.
    assert_eq!(
        underlined("main [ a <hold=1,value=1>; b <right,hold=3,value=1>; ]"),
        ["b <right,hold=3,value=1>;"]
    );
    // `b` follows an action that ends before 0.
    assert_eq!(
        underlined(
            "main { a <left=-5,hold=1,value=1>; b <hold=1,value=1>; c <left=4,hold=1,value=1>; }"
        ),
        ["left=-5", "b <hold=1,value=1>;"]
    );
}

#[test]
fn inside_a_macro_the_use_is_underlined() {
    // The use starts at 0.5, the action inside it at -0.5.
    assert_eq!(
        underlined("def m { a <left=-1,hold=2,value=1>; } main { m <left=0.5>; }"),
        ["m <left=0.5>;"]
    );
    // The use itself starts before 0 because of its `left`.
    assert_eq!(
        underlined("def m { a <hold=1,value=1>; } main [ m <left=-1>; b <hold=2,value=1>; ]"),
        ["left=-1"]
    );
}
