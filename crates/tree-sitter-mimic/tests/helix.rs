//! editors/helix/languages.toml parses and has what Helix needs for MIMIC.

mod common;

use toml::Value;

fn languages() -> toml::Table {
    let path = common::repo_root().join("editors/helix/languages.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    text.parse::<toml::Table>()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn str_array(v: &Value) -> Vec<&str> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_str().expect("a string"))
        .collect()
}

#[test]
fn language_entry() {
    let t = languages();
    let langs = t["language"].as_array().expect("[[language]]");
    let mimic = langs
        .iter()
        .find(|l| l.get("name").and_then(Value::as_str) == Some("mimic"))
        .expect("a [[language]] named mimic");
    assert_eq!(mimic["scope"].as_str(), Some("source.mimic"));
    assert_eq!(str_array(&mimic["file-types"]), ["mimic"]);
    // `comment-tokens` (a list) is the current key; `comment-token` is the old one.
    assert_eq!(str_array(&mimic["comment-tokens"]), ["//"]);
    assert!(mimic.get("comment-token").is_none());
    let block = mimic["block-comment-tokens"]
        .as_table()
        .expect("block-comment-tokens");
    assert_eq!(block["start"].as_str(), Some("/*"));
    assert_eq!(block["end"].as_str(), Some("*/"));
    let indent = mimic["indent"].as_table().expect("indent");
    assert!(indent["tab-width"].as_integer().is_some());
    assert!(indent["unit"].as_str().is_some());
    assert_eq!(str_array(&mimic["language-servers"]), ["mimic-ls"]);
    assert_eq!(str_array(&mimic["roots"]), ["mimic.toml"]);
}

#[test]
fn expression_file_language_entry() {
    let t = languages();
    let langs = t["language"].as_array().expect("[[language]]");
    let xpr = langs
        .iter()
        .find(|l| l.get("name").and_then(Value::as_str) == Some("mimic_xpr"))
        .expect("a [[language]] named mimic_xpr");
    assert_eq!(xpr["scope"].as_str(), Some("source.mimic-xpr"));
    assert_eq!(str_array(&xpr["file-types"]), ["xpr"]);
    assert_eq!(str_array(&xpr["comment-tokens"]), ["#", "//"]);
    assert_eq!(str_array(&xpr["language-servers"]), ["mimic-ls"]);
    assert_eq!(str_array(&xpr["roots"]), ["mimic.toml"]);
}

#[test]
fn language_server_entry() {
    let t = languages();
    let ls = &t["language-server"]["mimic-ls"];
    assert_eq!(ls["command"].as_str(), Some("mimic-ls"));
    assert_eq!(str_array(&ls["args"]), ["--stdio"]);
    // Only what the user sets is sent: a sent rate or profile would
    // override the project's mimic.toml.
    let mimic = ls["config"]["mimic"].as_table().expect("config.mimic");
    let keys: Vec<&str> = mimic.keys().map(String::as_str).collect();
    assert_eq!(keys, ["inlayHints"]);
    assert_eq!(mimic["inlayHints"]["enable"].as_bool(), Some(true));
}

#[test]
fn the_commented_server_settings_are_valid_once_uncommented() {
    let path = common::repo_root().join("editors/helix/languages.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let uncommented: Vec<&str> = text
        .lines()
        .skip_while(|l| *l != "[language-server.mimic-ls.config.mimic]")
        .take_while(|l| !l.is_empty())
        .map(|l| {
            l.strip_prefix("# ")
                .filter(|l| l.contains(" = "))
                .unwrap_or(l)
        })
        .collect();
    let table = uncommented
        .join("\n")
        .parse::<toml::Table>()
        .unwrap_or_else(|e| panic!("{e}"));
    let mimic = table["language-server"]["mimic-ls"]["config"]["mimic"]
        .as_table()
        .expect("config.mimic");
    let mut keys: Vec<&str> = mimic.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "allowRead",
            "defines",
            "docsUrl",
            "inlayHints",
            "maxFileBytes",
            "maxSamples",
            "profile",
            "rate",
            "root",
            "tolerance"
        ]
    );
    assert_eq!(str_array(&mimic["allowRead"]), ["/srv/faces"]);
    assert!(mimic["maxFileBytes"].as_integer().is_some());
    assert!(
        mimic["docsUrl"]
            .as_str()
            .is_some_and(|u| u.contains("{code}"))
    );
}

#[test]
fn grammar_entry_points_at_the_tree_sitter_grammar() {
    let t = languages();
    let grammars = t["grammar"].as_array().expect("[[grammar]]");
    let g = grammars
        .iter()
        .find(|g| g.get("name").and_then(Value::as_str) == Some("mimic"))
        .expect("a [[grammar]] named mimic");
    let path = g["source"]["path"].as_str().expect("source.path");
    assert!(path.ends_with("/syntax/tree-sitter-mimic"), "{path}");
    // What the path names must be a buildable grammar: Helix compiles src/parser.c.
    let grammar = common::repo_root().join("syntax/tree-sitter-mimic");
    for f in ["grammar.js", "src/parser.c", "src/tree_sitter/parser.h"] {
        assert!(
            grammar.join(f).exists(),
            "{f} missing in {}",
            grammar.display()
        );
    }
    // install.sh replaces the placeholder with the checkout's path.
    let install =
        std::fs::read_to_string(common::repo_root().join("editors/helix/install.sh")).unwrap();
    assert!(
        install.contains(path),
        "install.sh does not substitute {path}"
    );
}
