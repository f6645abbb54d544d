//! Layout tests: small programs and their canonical layout, CRLF.

use expect_test::{Expect, expect};

use super::format_text;

fn check(input: &str, expected: Expect) {
    let formatted = format_text(input).expect("no syntax errors");
    expected.assert_eq(&formatted);
    assert_eq!(
        format_text(&formatted).as_deref(),
        Some(formatted.as_str()),
        "idempotent"
    );
}

#[test]
fn canonical_layout() {
    check(
        "defxpr smile   \"smile.xpr\";\n\n\n\ndef blink{eyelid<in=0.1,out=0.1 ,value=1>;}\nmain<left=1,sin>{jaw<in=1,hold=2,value=0.5>;[brow<min=0,max=1,period=2>;\n\n\n   <left=2>{jaw(0 1;0 1;)}]}",
        expect![[r#"
            defxpr smile "smile.xpr";

            def blink {
              eyelid <in=0.1, out=0.1, value=1>;
            }
            main <left=1, sin> {
              jaw <in=1, hold=2, value=0.5>;
              [
                brow <min=0, max=1, period=2>;

                <left=2> {
                  jaw ( 0 1; 0 1; )
                }
              ]
            }
        "#]],
    );
}

#[test]
fn comments_stay_in_place() {
    check(
        "// header\n\n/* block */ main { // after brace\n  jaw <in=1, // inside params\n value=1>; // trailing\n\n  // own line\n  jaw /* inline */ <in=1, value=1>;\n  // before closer\n}\n// end",
        expect![[r#"
            // header

            /* block */
            main { // after brace
              jaw <in=1, // inside params
                   value=1>; // trailing

              // own line
              jaw /* inline */ <in=1, value=1>;
              // before closer
            }
            // end
        "#]],
    );
}

#[test]
fn long_keyframes_are_aligned() {
    check(
        "main { jaw ( 0 1 2 3 4 5 6 7 8 9 10 11 12; 0.2 0.25 0.2 0.27 0.19 0.22 0.1 0.1 0.1 0.1 0.1 0.1 0.1; ) }",
        expect![[r#"
            main {
              jaw ( 0   1    2   3    4    5    6   7   8   9   10  11  12;
                    0.2 0.25 0.2 0.27 0.19 0.22 0.1 0.1 0.1 0.1 0.1 0.1 0.1; )
            }
        "#]],
    );
}

#[test]
fn long_parameter_lists_wrap() {
    check(
        "main { [ [ [ eyelid_right <left=15, min=0.100000001, max=0.200000002, period=5.0000001, duration=10.0000001, linear, overwrite>; ] ] ] }",
        expect![[r#"
            main {
              [
                [
                  [
                    eyelid_right <left=15, min=0.100000001, max=0.200000002, period=5.0000001,
                                  duration=10.0000001, linear, overwrite>;
                  ]
                ]
              ]
            }
        "#]],
    );
}

#[test]
fn syntax_errors_are_not_formatted() {
    assert_eq!(format_text("main { jaw <in=1, value=1> }"), None);
    assert_eq!(format_text(""), None);
}

#[test]
fn crlf_input_keeps_crlf() {
    let input = "main {\r\n  jaw <in=1,value=1>; // c\r\n\r\n\r\n  jaw <in=2, value=1>;\r\n}\r\n";
    let out = format_text(input).unwrap();
    assert_eq!(
        out,
        "main {\r\n  jaw <in=1, value=1>; // c\r\n\r\n  jaw <in=2, value=1>;\r\n}\r\n"
    );
    assert_eq!(
        out.replace("\r\n", "\n"),
        format_text(&input.replace("\r\n", "\n")).unwrap()
    );
}

#[test]
fn table2_layout() {
    let text = include_str!("../../../examples/paper-table2.mimic");
    expect![[r#"
        main {
          [
            eyelid_right <min=0.325, max=0.375, period=5, sin>;
            {
              jaw <in=5, hold=15, exp, out=10, value=0.1, connect>;
              jaw ( 0 1 2 3 4 5; 0.2 0.25 0.2 0.27 0.19 0.22; )
              [
                eyelid_right ( 0 37; 0.1 0.2; )
                jaw <left=15, min=0.1, max=0.2, period=5, duration=10, linear>;
                jaw <left=10, in=5, hold=10, sin, out=5, value=0.2>;
              ]
              jaw <in=5, hold=10, exp, out=10, value=0.07, connect>;
              [
                jaw <in=10, hold=10, exp, out=5, value=0.1, connect>;
                <left=10> {
                  jaw <min=0.1, max=0.15, period=3, duration=10, linear>;
                  jaw <left=5, min=0.05, max=0.1, freq=0.4, duration=10, sin>;
                }
              ]
            }
          ]
          [
            eyelid_right <min=0.345, max=0.365, freq=0.4, sin>;
            jaw ( 0 5 20; 0.1 0.15 0.05; )
          ]
          [
            eyelid_right <min=0.315, max=0.385, period=3, sin>;
            {
              jaw <in=5, hold=15, sin, out=10, value=0.1>;
              jaw ( 0 1 2 3 4 5; 0.2 0.25 0.2 0.27 0.19 0.22; )
              jaw <left=10, in=5, hold=5, linear, out=5, value=0.2>;
              jaw <in=5, hold=10, exp, out=10, value=0.1, connect>;
              jaw <in=10, hold=10, sin, out=5, value=0.3>;
            }
            eyelid_right <left=10> ( 0 20 40 70 90; 0 0.1 0.05 0.15 0.0; )
          ]
        }

        // The program of the paper's Table 2, reconstructed from the garbled listing in
        // the extracted paper text. Lines 1-45 carry the paper's own line numbers.
    "#]]
    .assert_eq(&format_text(text).unwrap());
}
