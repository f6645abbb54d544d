//! Client settings: the `mimic` section of `initializationOptions`,
//! `workspace/didChangeConfiguration` and `workspace/configuration`.
//!
//! ```json
//! { "mimic": { "profile": "arkit", "rate": 60, "inlayHints": { "enable": true },
//!              "defines": { "blink": 0.15 } } }
//! ```
//!
//! The section may also come bare (without the `mimic` wrapper). A value of
//! the wrong type is ignored (the default is kept) and reported as a warning.

use serde_json::Value;

/// The server's view of the client settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// Profile name (`arkit`, `mpeg4`, `facs`, `paper`); `None` or `""`: the
    /// project's `mimic.toml` decides.
    pub profile: Option<String>,
    /// Frame rate override.
    pub rate: Option<f64>,
    /// Whether inlay hints are shown.
    pub inlay_hints: bool,
    /// Symbolic constants, like `--define NAME=NUMBER`.
    pub defines: Vec<(String, f64)>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            profile: None,
            rate: None,
            inlay_hints: true,
            defines: Vec::new(),
        }
    }
}

impl Config {
    /// Reads settings; returns them and a warning per ignored value. `None`
    /// if `value` holds no `mimic` section at all (null, or other sections).
    pub fn from_json(value: &Value) -> Option<(Config, Vec<String>)> {
        let section = match value {
            Value::Object(map) if map.contains_key("mimic") => match map.get("mimic") {
                None | Some(Value::Null) => return None,
                Some(section) => section,
            },
            Value::Object(map) if looks_like_section(map) => value,
            _ => return None,
        };
        let Value::Object(map) = section else {
            return Some((
                Config::default(),
                vec!["`mimic` settings: not an object".to_owned()],
            ));
        };
        let mut config = Config::default();
        let mut warnings = Vec::new();
        match map.get("profile") {
            None | Some(Value::Null) => {}
            Some(Value::String(s)) if s.trim().is_empty() => {}
            Some(Value::String(s)) => config.profile = Some(s.trim().to_owned()),
            Some(v) => warnings.push(format!("`mimic.profile`: expected a string, got {v}")),
        }
        match map.get("rate") {
            None | Some(Value::Null) => {}
            Some(v) => match v.as_f64() {
                Some(r) if r.is_finite() && r > 0.0 => config.rate = Some(r),
                _ => warnings.push(format!("`mimic.rate`: expected a positive number, got {v}")),
            },
        }
        match map.get("inlayHints") {
            None | Some(Value::Null) => {}
            Some(Value::Bool(b)) => config.inlay_hints = *b,
            Some(Value::Object(h)) => match h.get("enable") {
                None | Some(Value::Null) => {}
                Some(Value::Bool(b)) => config.inlay_hints = *b,
                Some(v) => {
                    warnings.push(format!(
                        "`mimic.inlayHints.enable`: expected a boolean, got {v}"
                    ));
                }
            },
            Some(v) => warnings.push(format!("`mimic.inlayHints`: expected an object, got {v}")),
        }
        match map.get("defines") {
            None | Some(Value::Null) => {}
            Some(Value::Object(d)) => {
                for (name, v) in d {
                    match v.as_f64() {
                        Some(x) if x.is_finite() => config.defines.push((name.clone(), x)),
                        _ => warnings.push(format!(
                            "`mimic.defines.{name}`: expected a number, got {v}"
                        )),
                    }
                }
            }
            Some(v) => warnings.push(format!("`mimic.defines`: expected an object, got {v}")),
        }
        Some((config, warnings))
    }

    /// The settings as mimic-ide takes them.
    pub fn to_ide(&self) -> mimic_ide::Settings {
        mimic_ide::Settings {
            profile: self.profile.clone(),
            rate: self.rate,
            inlay_hints: self.inlay_hints,
            defines: self.defines.clone(),
        }
    }
}

fn looks_like_section(map: &serde_json::Map<String, Value>) -> bool {
    ["profile", "rate", "inlayHints", "defines"]
        .iter()
        .any(|k| map.contains_key(*k))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn full_section() {
        let v = json!({"mimic": {"profile": "arkit", "rate": 30, "inlayHints": {"enable": false},
                       "defines": {"blink": 0.15}}});
        let (c, w) = Config::from_json(&v).expect("section");
        assert!(w.is_empty());
        assert_eq!(
            c,
            Config {
                profile: Some("arkit".into()),
                rate: Some(30.0),
                inlay_hints: false,
                defines: vec![("blink".into(), 0.15)],
            }
        );
    }

    #[test]
    fn bare_section_and_empty_profile() {
        let (c, w) = Config::from_json(&json!({"profile": "", "rate": 60})).expect("section");
        assert!(w.is_empty());
        assert_eq!(c.profile, None);
        assert_eq!(c.rate, Some(60.0));
        assert!(c.inlay_hints);
    }

    #[test]
    fn wrong_types_are_ignored_with_warnings() {
        let v = json!({"mimic": {"profile": 3, "rate": -1, "inlayHints": {"enable": "yes"},
                       "defines": {"a": "x", "b": 2}}});
        let (c, w) = Config::from_json(&v).expect("section");
        assert_eq!(w.len(), 4);
        assert_eq!(
            c,
            Config {
                defines: vec![("b".into(), 2.0)],
                ..Config::default()
            }
        );
    }

    #[test]
    fn no_section() {
        assert_eq!(Config::from_json(&Value::Null), None);
        assert_eq!(Config::from_json(&json!({"rust-analyzer": {}})), None);
        assert_eq!(Config::from_json(&json!({"mimic": null})), None);
    }
}
