//! The `[format]` table of `mimic.toml`: the formatter's options for the
//! project, shared by `mimic fmt` and the editor (where they win over the
//! editor's own options; see `docs/formatting.md`).

use std::ops::{Range, RangeInclusive};

use mimic_fmt::{FormatOptions, FormatSettings};
use serde::Deserialize;
use toml::Spanned;

/// `[format]` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct FormatTable {
    indent_width: Option<Spanned<i64>>,
    use_tabs: Option<bool>,
    max_width: Option<Spanned<i64>>,
}

/// A whole number of `range` for the key `key`, or the message and the
/// value's range in the file.
fn whole<T: TryFrom<i64> + PartialOrd + std::fmt::Display>(
    key: &str,
    value: &Spanned<i64>,
    range: &RangeInclusive<T>,
) -> Result<T, (String, Range<usize>)> {
    let n = *value.get_ref();
    T::try_from(n)
        .ok()
        .filter(|v| range.contains(v))
        .ok_or_else(|| {
            (
                format!(
                    "[format] `{key}` must be a whole number from {} to {}, not {n}",
                    range.start(),
                    range.end()
                ),
                value.span(),
            )
        })
}

impl FormatTable {
    /// The settings, or what is wrong with a value and where.
    pub(crate) fn settings(&self) -> Result<FormatSettings, (String, Range<usize>)> {
        Ok(FormatSettings {
            indent_width: self
                .indent_width
                .as_ref()
                .map(|v| whole("indent_width", v, &FormatOptions::INDENT_WIDTHS))
                .transpose()?,
            use_tabs: self.use_tabs,
            max_width: self
                .max_width
                .as_ref()
                .map(|v| whole("max_width", v, &FormatOptions::MAX_WIDTHS))
                .transpose()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::config::Config;

    #[test]
    fn the_format_table_is_read() {
        let config = Config::from_project_toml(
            "rate = 30\n[format]\nindent_width = 4\nuse_tabs = true\nmax_width = 80\n",
            None,
        )
        .unwrap();
        assert_eq!(config.format.indent_width, Some(4));
        assert_eq!(config.format.use_tabs, Some(true));
        assert_eq!(config.format.max_width, Some(80));
        let partial = Config::from_project_toml("[format]\nuse_tabs = false\n", None).unwrap();
        assert_eq!(partial.format.indent_width, None);
        assert_eq!(partial.format.use_tabs, Some(false));
        assert_eq!(
            Config::from_project_toml("", None).unwrap().format,
            Default::default()
        );
    }

    #[test]
    fn bad_format_values_are_errors_at_the_value() {
        let cases = [
            ("[format]\nindent_width = 0\n", "0", "from 1 to 16, not 0"),
            (
                "[format]\nindent_width = 17\n",
                "17",
                "from 1 to 16, not 17",
            ),
            (
                "[format]\nmax_width = 10\n",
                "10",
                "from 40 to 1000, not 10",
            ),
            ("[format]\nmax_width = -3\n", "-3", "not -3"),
            ("[format]\nindent_width = \"4\"\n", "\"4\"", "invalid type"),
            ("[format]\nuse_tabs = 1\n", "1", "invalid type"),
            (
                "[format]\ntab_size = 4\n",
                "tab_size",
                "unknown field `tab_size`",
            ),
        ];
        for (text, at, message) in cases {
            let err = Config::from_project_toml(text, None).unwrap_err();
            assert!(err.message.contains(message), "{text}: {}", err.message);
            let (a, b) = err.range.expect("a range");
            assert_eq!(&text[a..b], at, "{text}: {}", err.message);
        }
    }
}
