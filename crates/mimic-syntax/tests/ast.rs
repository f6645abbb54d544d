//! The typed AST over valid and broken programs.

use mimic_syntax::ast::{Action, AstNode, Definition, Group, Item, ParamValue};
use mimic_syntax::{SyntaxKind, parse};

const PROGRAM: &str = r#"defxpr smile "faces/smile \"big\".xpr";
def blink { eyelid <in=0.1, value=1>; }
main <left=2> {
  blink;
  jaw <linear> ( 0 1 2; 0.1 0.2 0.3; )
  <add> [ smile <in=1, value=SMILE>; ]
}
"#;

fn texts(tokens: &[mimic_syntax::SyntaxToken]) -> Vec<String> {
    tokens.iter().map(|t| t.text().to_string()).collect()
}

#[test]
fn items_and_definitions() {
    let file = parse(PROGRAM).tree();
    let kinds: Vec<_> = file
        .items()
        .map(|item| match item {
            Item::MacroDef(_) => "def",
            Item::XprDef(_) => "defxpr",
            Item::Main(_) => "main",
        })
        .collect();
    assert_eq!(kinds, ["defxpr", "def", "main"]);
    let names: Vec<_> = file
        .definitions()
        .map(|d| d.name().map(|t| t.text().to_string()))
        .collect();
    assert_eq!(
        names,
        [Some("smile".to_string()), Some("blink".to_string())]
    );
    let Some(Definition::Xpr(xpr)) = file.definitions().next() else {
        panic!("defxpr first")
    };
    assert_eq!(xpr.path().as_deref(), Some("faces/smile \"big\".xpr"));
    assert_eq!(xpr.file().map(|t| t.kind()), Some(SyntaxKind::STRING));
    assert!(xpr.bare_file_name().is_none());
    let Some(Definition::Macro(def)) = file.definitions().nth(1) else {
        panic!("def second")
    };
    assert!(def.group().is_some_and(|g| g.is_sequence()));
}

#[test]
fn main_and_actions() {
    let main = parse(PROGRAM).tree().main().expect("main");
    assert_eq!(
        main.main_kw().map(|t| t.text().to_string()).as_deref(),
        Some("main")
    );
    let param = main.params().and_then(|p| p.params().next()).expect("left");
    assert_eq!(
        param.name().map(|t| t.text().to_string()).as_deref(),
        Some("left")
    );
    assert!(param.eq_token().is_some());
    assert!(matches!(param.value(), Some(ParamValue::Number(t)) if t.text() == "2"));
    let group = main.group().expect("group");
    let actions: Vec<Action> = group.actions().collect();
    assert_eq!(actions.len(), 3);
    let Action::Named(blink) = &actions[0] else {
        panic!("named")
    };
    assert_eq!(
        blink.name().map(|t| t.text().to_string()).as_deref(),
        Some("blink")
    );
    assert!(blink.params().is_none());
    let Action::Keyframe(jaw) = &actions[1] else {
        panic!("keyframes")
    };
    assert_eq!(
        jaw.name().map(|t| t.text().to_string()).as_deref(),
        Some("jaw")
    );
    let frames = jaw.keyframes().expect("keyframes");
    assert_eq!(texts(&frames.times()), ["0", "1", "2"]);
    assert_eq!(texts(&frames.values()), ["0.1", "0.2", "0.3"]);
    let linear = actions[1]
        .params()
        .and_then(|p| p.params().next())
        .expect("linear");
    assert!(linear.eq_token().is_none() && linear.value().is_none());
    let Action::Group(nested) = &actions[2] else {
        panic!("group")
    };
    assert!(nested.params().is_some());
    let inner = nested.group().expect("inner");
    assert!(matches!(inner, Group::Parallel(_)));
    let smile = inner.actions().next().expect("smile");
    let value = smile
        .params()
        .and_then(|p| p.params().nth(1))
        .and_then(|p| p.value());
    assert!(matches!(value, Some(ParamValue::Name(t)) if t.text() == "SMILE"));
    assert_eq!(Action::cast(smile.syntax().clone()), Some(smile));
}

#[test]
fn broken_programs_still_have_structure() {
    // Missing `main`, bare file name, `=` without a value, missing `;`.
    let parse = parse("defxpr s s.xpr\n{ jaw <in=, value=1>\n  s; }");
    let file = parse.tree();
    let Some(Definition::Xpr(xpr)) = file.definitions().next() else {
        panic!("defxpr")
    };
    assert!(xpr.file().is_none() && xpr.path().is_none());
    assert_eq!(
        xpr.bare_file_name().map(|n| n.to_string()).as_deref(),
        Some("s.xpr")
    );
    let main = file.main().expect("main without keyword");
    assert!(main.main_kw().is_none());
    let actions: Vec<_> = main.group().expect("group").actions().collect();
    assert_eq!(actions.len(), 2);
    let first = actions[0]
        .params()
        .and_then(|p| p.params().next())
        .expect("in");
    assert!(first.eq_token().is_some() && first.value().is_none());
    // `<=1>`: a value but no name.
    let parse = mimic_syntax::parse("main { a <=1>; }");
    let param = parse
        .tree()
        .main()
        .and_then(|m| m.group())
        .and_then(|g| g.actions().next())
        .and_then(|a| a.params())
        .and_then(|p| p.params().next())
        .expect("param");
    assert!(param.name().is_none());
    assert!(matches!(param.value(), Some(ParamValue::Number(_))));
}

#[test]
fn unescape_handles_broken_strings() {
    use mimic_syntax::ast::unescape_string;
    assert_eq!(unescape_string(r#""a\"b""#), "a\"b");
    assert_eq!(unescape_string(r#""a\\""#), "a\\");
    assert_eq!(unescape_string(r#""unterminated"#), "unterminated");
    assert_eq!(unescape_string(r#""ends in \""#), "ends in \"");
    assert_eq!(unescape_string(r#""bad \q""#), "bad \\q");
    assert_eq!(unescape_string("\""), "");
}

#[test]
fn group_tokens() {
    let main = parse("main [ a; ]").tree().main().expect("main");
    let group = main.group().expect("group");
    assert!(!group.is_sequence());
    assert_eq!(group.l_token().map(|t| t.kind()), Some(SyntaxKind::L_BRACK));
    assert_eq!(group.r_token().map(|t| t.kind()), Some(SyntaxKind::R_BRACK));
    let main = parse("main { a;").tree().main().expect("main");
    assert!(main.group().expect("group").r_token().is_none());
}
