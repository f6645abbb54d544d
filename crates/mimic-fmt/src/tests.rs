//! Layout tests that fixtures cannot hold: syntax errors, CRLF, the
//! paper's example (the layout fixtures are in `test_data/`).

use expect_test::expect;

use super::format_text;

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
              jaw ( 0   1    2   3    4    5;
                    0.2 0.25 0.2 0.27 0.19 0.22; )
              [
                eyelid_right ( 0   37;
                               0.1 0.2; )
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
            jaw ( 0   5    20;
                  0.1 0.15 0.05; )
          ]
          [
            eyelid_right <min=0.315, max=0.385, period=3, sin>;
            {
              jaw <in=5, hold=15, sin, out=10, value=0.1>;
              jaw ( 0   1    2   3    4    5;
                    0.2 0.25 0.2 0.27 0.19 0.22; )
              jaw <left=10, in=5, hold=5, linear, out=5, value=0.2>;
              jaw <in=5, hold=10, exp, out=10, value=0.1, connect>;
              jaw <in=10, hold=10, sin, out=5, value=0.3>;
            }
            eyelid_right <left=10> ( 0 20  40   70   90;
                                     0 0.1 0.05 0.15 0.0; )
          ]
        }

        // The program of the paper's Table 2, reconstructed from the garbled listing in
        // the extracted paper text. Lines 1-45 carry the paper's own line numbers.
    "#]]
    .assert_eq(&format_text(text).unwrap());
}
