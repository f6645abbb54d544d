//! Client settings: the `mimic` section of `initializationOptions`,
//! `workspace/didChangeConfiguration` and `workspace/configuration`.
//!
//! ```json
//! { "mimic": { "profile": "arkit", "rate": 60, "tolerance": 1e-6, "maxSamples": 10000000,
//!              "defines": { "blink": 0.15 }, "inlayHints": { "enable": true },
//!              "docsUrl": "https://example.org/mimic/diagnostics#{code}",
//!              "root": "faces", "allowRead": ["../shared"], "maxFileBytes": 16777216 } }
//! ```
//!
//! The section is deserialised straight into [`mimic_ide::Settings`]: its
//! overrides are the CLI's (`mimic_analysis::Overrides`, same keys in camel
//! case). The section may also come bare (without the `mimic` wrapper).
//! A value of the wrong type is ignored (its default is kept) and reported
//! as a warning; unknown keys are ignored.

use mimic_ide::{Overrides, Settings};
use serde::Deserialize;
use serde_json::{Map, Value};

/// `inlayHints`: a boolean or `{ "enable": boolean }`.
#[derive(Deserialize)]
#[serde(untagged)]
enum InlayHints {
    Enabled(bool),
    Table {
        #[serde(default)]
        enable: Option<bool>,
    },
}

/// The section as the client writes it.
#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase", default)]
struct Section {
    #[serde(flatten)]
    overrides: Overrides,
    inlay_hints: Option<InlayHints>,
    docs_url: Option<String>,
}

impl Section {
    fn into_settings(self) -> Settings {
        let inlay_hints = match self.inlay_hints {
            Some(InlayHints::Enabled(enabled)) => enabled,
            Some(InlayHints::Table {
                enable: Some(enabled),
            }) => enabled,
            _ => true,
        };
        Settings {
            overrides: self.overrides,
            inlay_hints,
            docs_url: self.docs_url.filter(|u| !u.trim().is_empty()),
        }
    }
}

/// The keys the section may have.
const KEYS: [&str; 10] = [
    "profile",
    "rate",
    "tolerance",
    "maxSamples",
    "defines",
    "inlayHints",
    "docsUrl",
    "root",
    "allowRead",
    "maxFileBytes",
];

/// Reads settings; returns them and a warning per ignored value. `None`
/// if `value` holds no `mimic` section at all (null, or other sections).
pub fn settings_from_json(value: &Value) -> Option<(Settings, Vec<String>)> {
    let section = match value {
        Value::Object(map) if map.contains_key("mimic") => match map.get("mimic") {
            None | Some(Value::Null) => return None,
            Some(section) => section,
        },
        Value::Object(map) if KEYS.iter().any(|k| map.contains_key(*k)) => value,
        _ => return None,
    };
    let Value::Object(map) = section else {
        return Some((
            Settings::default(),
            vec!["`mimic` settings: not an object".to_owned()],
        ));
    };
    if let Ok(section) = Section::deserialize(section) {
        return Some((section.into_settings(), Vec::new()));
    }
    // Keep every key that is right on its own; report the others.
    let mut kept = Map::new();
    let mut warnings = Vec::new();
    for (key, v) in map {
        let alone = Value::Object(Map::from_iter([(key.clone(), v.clone())]));
        match Section::deserialize(&alone) {
            Ok(_) => {
                kept.insert(key.clone(), v.clone());
            }
            Err(e) => warnings.push(format!("`mimic.{key}`: {e}; got {v}")),
        }
    }
    let section = Section::deserialize(&Value::Object(kept)).unwrap_or_default();
    Some((section.into_settings(), warnings))
}

#[cfg(test)]
mod tests {
    use super::*;
    use mimic_ide::Decimal;
    use mimic_ide::Overrides;
    use serde_json::json;

    fn decimal(text: &str) -> Decimal {
        Decimal::parse(text).expect("a number")
    }

    #[test]
    fn full_section() {
        let v = json!({"mimic": {"profile": "arkit", "rate": 29.97, "tolerance": 0.001,
                       "maxSamples": 500, "inlayHints": {"enable": false},
                       "defines": {"blink": 0.15, "n": 2},
                       "docsUrl": "https://example.org/codes/"}});
        let (c, w) = settings_from_json(&v).expect("section");
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(
            c,
            Settings {
                overrides: Overrides {
                    profile: Some("arkit".into()),
                    rate: Some(decimal("29.97")),
                    tolerance: Some(0.001),
                    max_samples: Some(500),
                    defines: [
                        ("blink".into(), decimal("0.15")),
                        ("n".into(), decimal("2"))
                    ]
                    .into(),
                    ..Overrides::default()
                },
                inlay_hints: false,
                docs_url: Some("https://example.org/codes/".into()),
            }
        );
    }

    #[test]
    fn bare_section_and_empty_profile() {
        let (c, w) = settings_from_json(&json!({"profile": "", "rate": "60", "inlayHints": false}))
            .expect("section");
        assert!(w.is_empty());
        assert_eq!(c.overrides.profile, None);
        assert_eq!(c.overrides.rate, Some(decimal("60")));
        assert!(!c.inlay_hints);
    }

    #[test]
    fn wrong_types_are_ignored_with_warnings() {
        let v = json!({"mimic": {"profile": 3, "rate": [1], "inlayHints": {"enable": "yes"},
                       "defines": {"a": "x"}, "maxSamples": -1, "tolerance": 0.5}});
        let (c, w) = settings_from_json(&v).expect("section");
        assert_eq!(w.len(), 5, "{w:?}");
        assert_eq!(
            c,
            Settings {
                overrides: Overrides {
                    tolerance: Some(0.5),
                    ..Overrides::default()
                },
                ..Settings::default()
            }
        );
    }

    #[test]
    fn the_read_settings() {
        let v = json!({"root": "faces", "allowRead": ["../shared", "/opt/faces"],
                       "maxFileBytes": 1024});
        let (c, w) = settings_from_json(&v).expect("a bare section");
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(c.overrides.root, Some("faces".into()));
        assert_eq!(
            c.overrides.allow_read,
            [std::path::PathBuf::from("../shared"), "/opt/faces".into()]
        );
        assert_eq!(c.overrides.max_file_bytes, Some(1024));
        let (c, w) = settings_from_json(&json!({"mimic": {"maxFileBytes": -1, "allowRead": "x"}}))
            .expect("section");
        assert_eq!(w.len(), 2, "{w:?}");
        assert_eq!(c.overrides, Overrides::default());
    }

    #[test]
    fn no_section() {
        assert_eq!(settings_from_json(&Value::Null), None);
        assert_eq!(settings_from_json(&json!({"rust-analyzer": {}})), None);
        assert_eq!(settings_from_json(&json!({"mimic": null})), None);
    }
}
