//! Reading source files, with one-line errors that name the file.

use std::path::Path;

/// Why a source file could not be read.
#[derive(Debug)]
pub enum SourceError {
    /// The file could not be opened or read.
    Io(std::io::Error),
    /// The file is not UTF-8; the offset of the first invalid byte.
    NotUtf8(usize),
    /// The file is larger than the 4 GiB that source positions can address.
    TooLarge(usize),
}

/// Reads `path` as UTF-8 text, or returns a one-line message naming it.
pub fn read_source(path: &Path) -> Result<String, String> {
    read(path).map_err(|error| describe(path, &error))
}

fn read(path: &Path) -> Result<String, SourceError> {
    let bytes = std::fs::read(path).map_err(SourceError::Io)?;
    if u32::try_from(bytes.len()).is_err() {
        return Err(SourceError::TooLarge(bytes.len()));
    }
    String::from_utf8(bytes).map_err(|e| SourceError::NotUtf8(e.utf8_error().valid_up_to()))
}

/// The one-line message for `error` about `path`.
pub fn describe(path: &Path, error: &SourceError) -> String {
    match error {
        SourceError::Io(e) if e.kind() == std::io::ErrorKind::NotFound => {
            format!("cannot read `{}`: no such file", path.display())
        }
        SourceError::Io(e) => format!("cannot read `{}`: {e}", path.display()),
        SourceError::TooLarge(size) => format!(
            "cannot read `{}`: {size} bytes is more than the 4 GiB a MIMIC source may have",
            path.display()
        ),
        SourceError::NotUtf8(offset) => format!(
            "cannot read `{}`: not valid UTF-8 (invalid byte at offset {offset}); MIMIC sources must be UTF-8",
            path.display()
        ),
    }
}
