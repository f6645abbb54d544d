//! Hover fixtures.

use expect_test::{Expect, expect};

use crate::fixture::Fixture;

fn check(spec: &str, expected: Expect) {
    let f = Fixture::new(spec);
    let hover = f.snap().hover(f.file, f.offset()).unwrap();
    let actual = match hover {
        Some(h) => {
            let text: String = f.text[h.range.0 as usize..h.range.1 as usize]
                .chars()
                .take(30)
                .collect();
            format!("{:?} {text:?}\n{}", h.range, h.markdown)
        }
        None => "no hover".to_string(),
    };
    expected.assert_eq(&actual);
}

#[test]
fn parallel_group() {
    check(
        "main {\n  $0[\n    brow <min=0.3, max=0.4, period=5>;\n    jaw <in=2, hold=3, value=0.5>;\n  ]\n}",
        expect![[r#"
            (9, 88) "[\n    brow <min=0.3, max=0.4, "
            **parallel** · 0 s → 5 s (5 s)"#]],
    );
}

#[test]
fn connecting_fade() {
    check(
        "main {\n  $0jaw <in=5,hold=15,exp,out=10,value=0.1,connect>;\n  jaw <in=5,value=0.2>;\n}",
        expect![[r#"
            (9, 57) "jaw <in=5,hold=15,exp,out=10,v"
            **fade** `jaw` · 0 s → 30 s (30 s)

            shape `exp` · blend `add` · `jaw`: no range, rest 0

            fade in 5 s · hold 15 s · fade out 10 s · level 0 → 0.1 → 0.2

            connect → line 3, fades out to 0.2"#]],
    );
}

#[test]
fn connect_target() {
    check(
        "main {\n  jaw <in=1,value=0.1,connect>;\n  j$0aw <in=10,hold=10,exp,out=5,value=0.1,connect>;\n  jaw <in=1,value=0.05>;\n}",
        expect![[r#"
            (41, 89) "jaw <in=10,hold=10,exp,out=5,v"
            **fade** `jaw` · 1 s → 26 s (25 s)

            shape `exp` · blend `add` · `jaw`: no range, rest 0

            fade in 10 s · hold 10 s · fade out 5 s · level 0.1 → 0.1 → 0.05

            connect target (flat fade-in)

            connect → line 4, fades out to 0.05"#]],
    );
}

#[test]
fn elastic_oscillation() {
    check(
        "main [\n  ey$0elid_right <min=0.325,max=0.375,period=5>;\n  jaw <in=132, value=1>;\n]",
        expect![[r#"
            (9, 53) "eyelid_right <min=0.325,max=0."
            **oscillation** `eyelid_right` · 0 s → 132 s (132 s)

            shape `sin` · blend `add` · `eyelid_right`: no range, rest 0

            between 0.325 and 0.375 · 0.2 Hz (period 5 s) · elastic: spans to the end of its parallel"#]],
    );
}

#[test]
fn keyframes() {
    check(
        "main {\n  jaw <in=35, value=0.5>;\n  eyelid_right ( 0 $0  37;\n    0.5 0.3; )\n}",
        expect![[r#"
            (35, 72) "eyelid_right ( 0   37;\n    0.5"
            **keyframes** `eyelid_right` · 35 s → 72 s (37 s)

            shape `linear` · blend `add` · `eyelid_right`: no range, rest 0

            2 keyframes · active 35 s → 72 s"#]],
    );
}

#[test]
fn parameter_name() {
    check(
        "main { jaw <in=1, ho$0ld=2, value=0.5>; }",
        expect![[r#"
        (18, 22) "hold"
        **hold** (parameter)

        Hold duration: the time `value` is kept after the fade-in.

        `hold=d` with d ≥ 0 seconds (default 0).

        Allowed on fades and expression uses."#]],
    );
}

#[test]
fn constant() {
    check(
        "//- /mimic.toml\n[constants]\nblink = 0.15\n//- /main.mimic\nmain { jaw <in=1, value=bl$0ink>; }",
        expect![[r#"
            (24, 29) "blink"
            **constant** `blink` = 0.15

            from the project file or the `defines` setting"#]],
    );
}

#[test]
fn macro_use_and_expansions() {
    check(
        "def blink { eyelid <in=0.1, out=0.1, value=1>; }\nmain { bl$0ink; jaw <in=1, value=1>; blink; }",
        expect![[r#"
            (56, 61) "blink"
            **macro** `blink` · 0 s → 0.2 s (0.2 s)

            ```mimic
            def blink { eyelid <in=0.1, out=0.1, value=1>; }
            ```"#]],
    );
}

#[test]
fn action_inside_macro_lists_expansions() {
    check(
        "def blink { eye$0lid <in=0.1, out=0.1, value=1>; }\nmain { blink; jaw <in=1, value=1>; blink; }",
        expect![[r#"
            (12, 46) "eyelid <in=0.1, out=0.1, value"
            **fade** `eyelid` · 0 s → 0.2 s (0.2 s)

            shape `linear` · blend `add` · `eyelid`: no range, rest 0

            fade in 0.1 s · hold 0 s · fade out 0.1 s · level 0 → 1 → 0

            expanded 2 times:
            - 0 s → 0.2 s (0.2 s)
            - 1.2 s → 1.4 s (0.2 s)"#]],
    );
}

#[test]
fn macro_definition() {
    check(
        "def bl$0ink { eyelid <in=0.1, out=0.1, value=1>; }\nmain { blink; jaw <in=1, value=1>; blink; }",
        expect![[r#"
            (4, 9) "blink"
            **macro** `blink` · 0.2 s · used 2 times

            expanded 2 times:
            - 0 s → 0.2 s (0.2 s)
            - 1.2 s → 1.4 s (0.2 s)"#]],
    );
}

#[test]
fn expression_use_and_file() {
    let spec = "//- /smile.xpr\nmouth 0.8\ncheek 0.4\n//- /main.mimic\ndefxpr smile \"smi$0le.xpr\"\nmain { smile <in=1, hold=2, out=1, value=0.5>; }";
    check(
        spec,
        expect![[r#"
        (13, 24) "\"smile.xpr\""
        `/mimic-fixture/smile.xpr`

        | parameter | level |
        | --- | --- |
        | `mouth` | 0.8 |
        | `cheek` | 0.4 |"#]],
    );
    check(
        &spec
            .replace("smi$0le.xpr", "smile.xpr")
            .replace("{ smile", "{ sm$0ile"),
        expect![[r#"
        (32, 37) "smile"
        **expression** `smile` · 0 s → 4 s (4 s)

        | parameter | level |
        | --- | --- |
        | `mouth` | 0.4 |
        | `cheek` | 0.2 |

        ```mimic
        defxpr smile "smile.xpr"
        ```"#]],
    );
}

#[test]
fn main_keyword() {
    check(
        "m$0ain {\n  jaw <in=1, value=0.5>;\n  [ jaw <in=2, value=0.2>; brow <min=0, max=1, period=2>; ]\n}",
        expect![[r#"
            (0, 4) "main"
            **main** · T = 3 s

            sequence · 0 s → 3 s (3 s)

            3 atomic actions on 2 parameters"#]],
    );
}

#[test]
fn indentation_in_sequence_has_no_hover() {
    check(
        "main {\n  jaw <in=1, value=1>;\n $0 jaw <in=2, value=1>;\n}",
        expect![[r#"no hover"#]],
    );
}

#[test]
fn comment_in_group_has_no_hover() {
    check(
        "main [\n  jaw <in=1, value=1>;\n  // a no$0te\n  /* and */ jaw <in=2, value=1>;\n]",
        expect![[r#"no hover"#]],
    );
    check(
        "main [\n  jaw <in=1, value=1>;\n  // a note\n  /* an$0d */ jaw <in=2, value=1>;\n]",
        expect![[r#"no hover"#]],
    );
}

#[test]
fn numbers_as_written_or_rounded() {
    check(
        "main [ $0brow <min=0.325, max=0.375, period=3>; jaw <in=3, value=1>; ]",
        expect![[r#"
            (7, 45) "brow <min=0.325, max=0.375, pe"
            **oscillation** `brow` · 0 s → 3 s (3 s)

            shape `sin` · blend `add` · `brow`: no range, rest 0

            between 0.325 and 0.375 · 0.333 Hz (period 3 s) · elastic: spans to the end of its parallel"#]],
    );
    assert_eq!(super::num(0.1 + 0.2), "0.3");
    assert_eq!(super::num(1.0 / 7.0), "0.143");
    assert_eq!(super::num(100.0 / 3.0), "33.3");
    assert_eq!(super::num(1e5 / 3.0), "33333");
    assert_eq!(super::num(0.0125), "0.0125");
    assert_eq!(super::num(-2.5), "-2.5");
}

#[test]
fn one_parameter() {
    check(
        "ma$0in { jaw <in=1, value=1>; }",
        expect![[r#"
            (0, 4) "main"
            **main** · T = 1 s

            sequence · 0 s → 1 s (1 s)

            1 atomic action on 1 parameter"#]],
    );
}

#[test]
fn an_unused_definition_is_named() {
    check(
        "def never { $0jaw <in=1, value=1>; }\nmain { jaw <in=1, value=1>; }",
        expect![[r#"
            (12, 32) "jaw <in=1, value=1>;"
            not in the timeline: it is in `never`, which is never used"#]],
    );
}

#[test]
fn broken_program_does_not_panic() {
    check(
        "main { jaw <in=1, value=$0",
        expect![[r#"
            (7, 24) "jaw <in=1, value="
            not in the timeline: E0021 `=` without a value: expected a number or a name after it"#]],
    );
}

#[test]
fn profile_range_and_rest() {
    check(
        "//- /mimic.toml\nprofile = \"arkit\"\n[parameters.jawOpen]\nrest = 0.1\n//- /main.mimic\nmain { jaw$0Open <in=1, value=0.5, sin, overwrite>; }",
        expect![[r#"
            (7, 49) "jawOpen <in=1, value=0.5, sin,"
            **fade** `jawOpen` · 0 s → 1 s (1 s)

            shape `sin` · blend `overwrite` · `jawOpen`: range 0 … 1, rest 0.1

            fade in 1 s · hold 0 s · fade out 0 s · level 0.1 → 0.5 → 0.1"#]],
    );
}
