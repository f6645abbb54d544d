//! Completion fixtures.

use expect_test::{Expect, expect};

use crate::fixture::Fixture;

fn check(spec: &str, expected: Expect) {
    let f = Fixture::new(spec);
    let items = f.snap().completions(f.file, f.offset()).unwrap();
    let out: String = items
        .iter()
        .map(|i| {
            let mut line = format!("{:?} {}", i.kind, i.label);
            if i.insert_text != i.label {
                line.push_str(&format!(" → {:?}", i.insert_text));
            }
            if let Some(d) = &i.detail {
                line.push_str(&format!(" ({d})"));
            }
            line.push('\n');
            line
        })
        .collect();
    expected.assert_eq(&out);
}

#[test]
fn empty_params_of_unknown_kind() {
    check(
        "main { jaw <$0>; }",
        expect![[r#"
        Snippet fade → "in=${1:1},hold=${2:1},out=${3:1},value=${4:0.5}" (in, hold, out, value)
        Snippet oscillation → "min=${1},max=${2},period=${3}" (min, max, period)
        ParameterName left (start shift in seconds (optional))
        ParameterName in → "in=" (fade-in, seconds)
        ParameterName hold → "hold=" (hold, seconds)
        ParameterName out → "out=" (fade-out, seconds)
        ParameterName value → "value=" (level (scale of an expression))
        ParameterName connect (fade out to the next action's level)
        ParameterName duration → "duration=" (length of an oscillation, seconds)
        ParameterName freq → "freq=" (frequency, Hz)
        ParameterName period → "period=" (period, seconds)
        ParameterName min → "min=" (lowest level)
        ParameterName max → "max=" (highest level)
        ParameterName linear (shape: straight)
        ParameterName sin (shape: eased in and out)
        ParameterName log (shape: fast, then slow)
        ParameterName exp (shape: slow, then fast)
        ParameterName add (blend: add offsets from rest)
        ParameterName average (blend: mean of the active levels)
        ParameterName overwrite (blend: replace the others)
    "#]],
    );
}

#[test]
fn fade_params_without_present_ones() {
    check(
        "main { jaw <in=1, $0, sin>; }",
        expect![[r#"
        ParameterName left (start shift in seconds (optional))
        ParameterName hold → "hold=" (hold, seconds)
        ParameterName out → "out=" (fade-out, seconds)
        ParameterName value → "value=" (level (scale of an expression))
        ParameterName connect (fade out to the next action's level)
        ParameterName add (blend: add offsets from rest)
        ParameterName average (blend: mean of the active levels)
        ParameterName overwrite (blend: replace the others)
    "#]],
    );
}

#[test]
fn oscillation_params_typing_a_name() {
    check(
        "main [ jaw <min=0, max=1, fr$0>; ]",
        expect![[r#"
        ParameterName left (start shift in seconds (optional))
        ParameterName right (end shift from the parallel's end (optional))
        ParameterName duration → "duration=" (length of an oscillation, seconds)
        ParameterName freq → "freq=" (frequency, Hz)
        ParameterName period → "period=" (period, seconds)
        ParameterName linear (shape: straight)
        ParameterName sin (shape: eased in and out)
        ParameterName log (shape: fast, then slow)
        ParameterName exp (shape: slow, then fast)
        ParameterName add (blend: add offsets from rest)
        ParameterName average (blend: mean of the active levels)
        ParameterName overwrite (blend: replace the others)
    "#]],
    );
}

#[test]
fn group_in_sequence_has_no_right() {
    check(
        "main { <$0> [ jaw <in=1, value=1>; ] }",
        expect![[r#"
        ParameterName left (start shift in seconds (optional))
        ParameterName linear (shape: straight)
        ParameterName sin (shape: eased in and out)
        ParameterName log (shape: fast, then slow)
        ParameterName exp (shape: slow, then fast)
        ParameterName add (blend: add offsets from rest)
        ParameterName average (blend: mean of the active levels)
        ParameterName overwrite (blend: replace the others)
    "#]],
    );
}

#[test]
fn main_and_macro_use() {
    check(
        "main <$0> { jaw <in=1, value=1>; }",
        expect![[r#"
        ParameterName left (start shift in seconds (optional))
        ParameterName linear (shape: straight)
        ParameterName sin (shape: eased in and out)
        ParameterName log (shape: fast, then slow)
        ParameterName exp (shape: slow, then fast)
        ParameterName add (blend: add offsets from rest)
        ParameterName average (blend: mean of the active levels)
        ParameterName overwrite (blend: replace the others)
    "#]],
    );
    check(
        "def m { jaw <in=1, value=1>; }\nmain [ m <$0>; ]",
        expect![[r#"
        ParameterName left (start shift in seconds (optional))
        ParameterName right (end shift from the parallel's end (optional))
        ParameterName linear (shape: straight)
        ParameterName sin (shape: eased in and out)
        ParameterName log (shape: fast, then slow)
        ParameterName exp (shape: slow, then fast)
        ParameterName add (blend: add offsets from rest)
        ParameterName average (blend: mean of the active levels)
        ParameterName overwrite (blend: replace the others)
    "#]],
    );
}

#[test]
fn constants_after_eq() {
    check(
        "//- /mimic.toml\n[constants]\nblink = 0.15\nwide = 2\n//- /main.mimic\nmain { jaw <in=1, value=$0>; }",
        expect![[r#"
            Constant blink (= 0.15)
            Constant wide (= 2)
        "#]],
    );
    check(
        "//- /mimic.toml\n[constants]\nblink = 0.15\n//- /main.mimic\nmain { jaw <in=1, sin, value=1, connect$0>; }",
        expect![[r#"
            ParameterName left (start shift in seconds (optional))
            ParameterName hold → "hold=" (hold, seconds)
            ParameterName out → "out=" (fade-out, seconds)
            ParameterName connect (fade out to the next action's level)
            ParameterName add (blend: add offsets from rest)
            ParameterName average (blend: mean of the active levels)
            ParameterName overwrite (blend: replace the others)
        "#]],
    );
}

#[test]
fn action_names_with_profile() {
    check(
        "//- /mimic.toml\nprofile = \"paper\"\n//- /main.mimic\ndefxpr smile \"smile.xpr\"\ndef blink { eyelid_left <in=1, value=1>; }\nmain {\n  blink;\n  $0\n}",
        expect![[r#"
            Expression smile (expression · smile.xpr)
            Macro blink (macro · 1 s)
            AnimationParameter eyelid_left (no range · rest 0)
            AnimationParameter eyelid_right (no range · rest 0)
            AnimationParameter head_rot_x (no range · rest 0)
            AnimationParameter head_rot_y (no range · rest 0)
            AnimationParameter jaw (no range · rest 0)
            AnimationParameter lookat_x (no range · rest 0)
        "#]],
    );
}

#[test]
fn action_names_without_profile() {
    check(
        "main {\n  jaw <in=1, value=1>;\n  brow ( 0 1; 0 1; )\n  j$0\n}",
        expect![[r#"
        AnimationParameter jaw (used in this program)
        AnimationParameter brow (used in this program)
    "#]],
    );
}

#[test]
fn keywords_at_top_level_only() {
    check(
        "$0",
        expect![[r#"
        Keyword def (def NAME { ... }: a macro)
        Keyword defxpr (defxpr NAME "file.xpr": an expression)
        Keyword main (main { ... }: the program)
    "#]],
    );
    check(
        "def m { jaw <in=1, value=1>; }\n$0\nmain { m; }",
        expect![[r#"
        Keyword def (def NAME { ... }: a macro)
        Keyword defxpr (defxpr NAME "file.xpr": an expression)
    "#]],
    );
    check(
        "main { jaw <in=1, value=1>; }\n// comment $0",
        expect![[""]],
    );
    check("main { jaw ( 0 1$0; 0 1; ) }", expect![[""]]);
}

#[test]
fn expression_file_parameters() {
    check(
        "//- /mimic.toml\nprofile = \"paper\"\n//- /smile.xpr\njaw 0.5\nhe$0",
        expect![[r#"
        AnimationParameter eyelid_left (no range · rest 0)
        AnimationParameter eyelid_right (no range · rest 0)
        AnimationParameter head_rot_x (no range · rest 0)
        AnimationParameter head_rot_y (no range · rest 0)
        AnimationParameter jaw (no range · rest 0)
        AnimationParameter lookat_x (no range · rest 0)
    "#]],
    );
}

/// Inside `def b`, neither `b` nor `a` (which uses `b`) is offered: both
/// would be a recursion (E0104); `c` is.
#[test]
fn no_recursive_macro() {
    check(
        "def a { b; }\ndef b { jaw <in=1, value=1>; $0 }\ndef c { jaw <in=1, value=1>; }\nmain { a; c; }",
        expect![[r#"
            Macro c (macro · 1 s)
            AnimationParameter jaw (used in this program)
        "#]],
    );
}

/// Every item replaces the whole word under the cursor and is documented.
#[test]
fn replaces_the_word_and_has_documentation() {
    let f = Fixture::new("def blink { jaw <in=1, value=1>; }\nmain { bl$0ink_old; }");
    let items = f.snap().completions(f.file, f.offset()).unwrap();
    let start = f.text.find("blink_old").unwrap() as u32;
    assert!(!items.is_empty());
    for item in &items {
        assert_eq!(item.replace, (start, start + 9), "{item:?}");
        assert!(item.documentation.is_some(), "{item:?}");
    }
    let blink = items.iter().find(|i| i.label == "blink").unwrap();
    expect![[r#"
        ```mimic
        def blink { jaw <in=1, value=1>; }
        ```"#]]
    .assert_eq(blink.documentation.as_deref().unwrap_or_default());
    let f = Fixture::new("main { jaw <in=1, val$0>; }");
    let items = f.snap().completions(f.file, f.offset()).unwrap();
    let value = items.iter().find(|i| i.label == "value").unwrap();
    let start = f.text.find("val>").unwrap() as u32;
    assert_eq!(value.replace, (start, start + 3));
    let f = Fixture::new("main { jaw <$0>; }");
    let items = f.snap().completions(f.file, f.offset()).unwrap();
    assert!(items.iter().all(|i| i.replace == (f.offset(), f.offset())));
    assert!(items.iter().all(|i| i.documentation.is_some()));
}
