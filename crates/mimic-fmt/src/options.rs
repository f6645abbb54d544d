//! How the layout is spelled: the indentation and the width of a line.
//!
//! Options come from up to three places, per option: the `[format]` table
//! of `mimic.toml`, then the editor's options (LSP `tabSize` and
//! `insertSpaces`), then the defaults. [`FormatSettings`] is what one place
//! says (each option optional); [`FormatSettings::or`] layers them and
//! [`FormatSettings::resolve`] fills the rest with the defaults.

use std::ops::RangeInclusive;

/// The options of one formatting, every one decided.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct FormatOptions {
    /// Columns per indentation level; with tabs, the width a tab counts
    /// for when a line is measured against `max_width`.
    pub indent_width: u8,
    /// Indent with one tab per level instead of spaces. Alignment (the
    /// continuation of a parameter list after its `<`, the values under the
    /// times) is spaces after the tabs, so it survives any tab width.
    pub use_tabs: bool,
    /// The column that parameter lists wrap before; keyframes go on two
    /// rows past column 80, or past this one when it is smaller.
    pub max_width: u16,
}

impl FormatOptions {
    /// The defaults: two spaces, 100 columns.
    pub const DEFAULT: FormatOptions = FormatOptions {
        indent_width: 2,
        use_tabs: false,
        max_width: 100,
    };
    /// The valid values of `indent_width`.
    pub const INDENT_WIDTHS: RangeInclusive<u8> = 1..=16;
    /// The valid values of `max_width`.
    pub const MAX_WIDTHS: RangeInclusive<u16> = 40..=1000;
}

impl Default for FormatOptions {
    fn default() -> FormatOptions {
        FormatOptions::DEFAULT
    }
}

/// What one source of options says; `None` leaves an option to the next
/// source.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct FormatSettings {
    /// [`FormatOptions::indent_width`].
    pub indent_width: Option<u8>,
    /// [`FormatOptions::use_tabs`].
    pub use_tabs: Option<bool>,
    /// [`FormatOptions::max_width`].
    pub max_width: Option<u16>,
}

impl FormatSettings {
    /// The editor's options: its tab size (ignored outside
    /// [`FormatOptions::INDENT_WIDTHS`]) and whether it inserts spaces.
    pub fn from_editor(tab_size: u32, insert_spaces: bool) -> FormatSettings {
        FormatSettings {
            indent_width: u8::try_from(tab_size)
                .ok()
                .filter(|w| FormatOptions::INDENT_WIDTHS.contains(w)),
            use_tabs: Some(!insert_spaces),
            max_width: None,
        }
    }

    /// These settings, with `lower`'s for the options these leave open.
    pub fn or(self, lower: FormatSettings) -> FormatSettings {
        FormatSettings {
            indent_width: self.indent_width.or(lower.indent_width),
            use_tabs: self.use_tabs.or(lower.use_tabs),
            max_width: self.max_width.or(lower.max_width),
        }
    }

    /// The options, with the defaults for those still open (and for values
    /// out of range, which a caller should have refused).
    pub fn resolve(self) -> FormatOptions {
        let d = FormatOptions::DEFAULT;
        FormatOptions {
            indent_width: self
                .indent_width
                .filter(|w| FormatOptions::INDENT_WIDTHS.contains(w))
                .unwrap_or(d.indent_width),
            use_tabs: self.use_tabs.unwrap_or(d.use_tabs),
            max_width: self
                .max_width
                .filter(|w| FormatOptions::MAX_WIDTHS.contains(w))
                .unwrap_or(d.max_width),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_project_file_wins_over_the_editor_over_the_defaults() {
        let project = FormatSettings {
            indent_width: Some(4),
            ..FormatSettings::default()
        };
        let editor = FormatSettings::from_editor(8, false);
        assert_eq!(
            project.or(editor).resolve(),
            FormatOptions {
                indent_width: 4,
                use_tabs: true,
                max_width: 100
            }
        );
        assert_eq!(
            FormatSettings::default().or(editor).resolve().indent_width,
            8
        );
        assert_eq!(FormatSettings::default().resolve(), FormatOptions::DEFAULT);
    }

    #[test]
    fn an_editor_tab_size_out_of_range_is_ignored() {
        for size in [0, 17, 300, u32::MAX] {
            let editor = FormatSettings::from_editor(size, true);
            assert_eq!(editor.indent_width, None, "{size}");
            assert_eq!(editor.resolve(), FormatOptions::DEFAULT);
        }
        assert_eq!(FormatSettings::from_editor(16, true).indent_width, Some(16));
    }
}
