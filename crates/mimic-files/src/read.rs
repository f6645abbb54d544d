//! Bounded, non-blocking reads of text files.

use std::io::{self, Read};
use std::path::Path;
use std::time::Duration;

use crate::policy::ReadPolicy;

/// What a path that is not a regular file is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum FileKind {
    /// A directory.
    Folder,
    /// A named pipe.
    Fifo,
    /// A Unix socket.
    Socket,
    /// A character device (`/dev/zero`, a terminal).
    CharDevice,
    /// A block device (a disk).
    BlockDevice,
    /// Anything else the system reports.
    Other,
}

impl FileKind {
    /// The kind of a file that is not regular, from its metadata.
    fn of(file_type: std::fs::FileType) -> FileKind {
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            if file_type.is_fifo() {
                return FileKind::Fifo;
            }
            if file_type.is_socket() {
                return FileKind::Socket;
            }
            if file_type.is_char_device() {
                return FileKind::CharDevice;
            }
            if file_type.is_block_device() {
                return FileKind::BlockDevice;
            }
        }
        if file_type.is_dir() {
            FileKind::Folder
        } else {
            FileKind::Other
        }
    }

    /// The kind with an article, as in "is a named pipe".
    pub fn described(self) -> &'static str {
        match self {
            FileKind::Folder => "a folder",
            FileKind::Fifo => "a named pipe (FIFO)",
            FileKind::Socket => "a socket",
            FileKind::CharDevice => "a character device",
            FileKind::BlockDevice => "a block device",
            FileKind::Other => "not a regular file",
        }
    }
}

/// Why a file was not read. The variants carry no path: [`ReadError::describe`]
/// names the path as the user wrote it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ReadError {
    /// The canonical path lies outside the project root and every granted
    /// folder; the file was not looked at, whether it exists or not.
    OutsideRoot,
    /// The path is a folder, a FIFO, a socket or a device.
    NotRegular(FileKind),
    /// The file has more than `max` bytes (`size` when known before the
    /// read; `None` when it grew while being read).
    TooLarge {
        /// Its size when the read began, if that was already too large.
        size: Option<u64>,
        /// The limit.
        max: u64,
    },
    /// No such file.
    Missing,
    /// The file is not UTF-8; `offset` is the first invalid byte.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// Reading took longer than `after` and was abandoned.
    TimedOut {
        /// The time allowed.
        after: Duration,
    },
    /// The system refused (permission, I/O error, ...).
    Io {
        /// The kind of the system's error.
        kind: io::ErrorKind,
        /// The system's message.
        message: String,
    },
}

impl ReadError {
    /// A one-line message naming `path` (as the user wrote it).
    pub fn describe(&self, path: &Path) -> String {
        format!("cannot read `{}`: {self}", path.display())
    }

    fn from_io(error: &io::Error) -> ReadError {
        match error.kind() {
            io::ErrorKind::NotFound => ReadError::Missing,
            kind => ReadError::Io {
                kind,
                message: io_reason(error),
            },
        }
    }
}

/// The system's message without the "(os error N)" suffix.
pub(crate) fn io_reason(error: &io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(at) => text[..at].to_string(),
        None => text,
    }
}

/// Sizes in the unit a person reads (bytes, KiB, MiB).
fn human(bytes: u64) -> String {
    if bytes >= 1 << 20 && bytes.is_multiple_of(1 << 20) {
        format!("{} MiB", bytes >> 20)
    } else if bytes >= 1 << 10 && bytes.is_multiple_of(1 << 10) {
        format!("{} KiB", bytes >> 10)
    } else {
        format!("{bytes} bytes")
    }
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::OutsideRoot => f.write_str("outside the project root"),
            ReadError::NotRegular(kind) => {
                write!(f, "not a regular file ({})", kind.described())
            }
            ReadError::TooLarge {
                size: Some(size),
                max,
            } => write!(
                f,
                "the file has {size} bytes, more than the limit of {}",
                human(*max)
            ),
            ReadError::TooLarge { size: None, max } => write!(
                f,
                "the file grew past the limit of {} while it was read",
                human(*max)
            ),
            ReadError::Missing => f.write_str("no such file"),
            ReadError::NotUtf8 { offset } => {
                write!(f, "not UTF-8 text (invalid byte at offset {offset})")
            }
            ReadError::TimedOut { after } => write!(
                f,
                "reading timed out after {} s",
                after.as_secs_f64().max(0.001)
            ),
            ReadError::Io { message, .. } => f.write_str(message),
        }
    }
}

impl std::error::Error for ReadError {}

/// Reads `path` as UTF-8 text if its canonical path lies inside `policy`
/// (spec §4): outside, nothing is opened and the answer is
/// [`ReadError::OutsideRoot`] whether the file exists or not. Inside, the
/// file is read as [`read_regular_text`] does, with the policy's limit.
pub fn read_text(path: &Path, policy: &ReadPolicy) -> Result<String, ReadError> {
    if policy.resolve(path).is_none() {
        return Err(ReadError::OutsideRoot);
    }
    // The lenient resolution above also answers for missing files; the file
    // itself is opened by its full canonical path, so that what is read is
    // what was checked (and a path through a missing folder stays missing).
    let canonical = std::fs::canonicalize(path).map_err(|e| ReadError::from_io(&e))?;
    if !policy.contains(&canonical) {
        return Err(ReadError::OutsideRoot);
    }
    read_no_follow(&canonical, policy.max_bytes())
}

/// Reads `path` as UTF-8 text if it is a regular file of at most `max_bytes`
/// bytes, wherever it is: for the file a person names on the command line.
///
/// The path is checked first (a FIFO, socket or device is refused before it
/// is opened, since opening some devices has effects), then opened with
/// `O_NONBLOCK` — so even a FIFO swapped in meanwhile cannot block the open —
/// and checked again on the opened handle (`fstat`). The size is checked
/// before the read and enforced during it: a file that grows past the limit
/// while it is read is refused after `max_bytes + 1` bytes.
pub fn read_regular_text(path: &Path, max_bytes: u64) -> Result<String, ReadError> {
    read_with(path, max_bytes, false)
}

/// The bytes of `path` if it is a regular file of at most `max_bytes`
/// bytes, wherever it is, checked and opened as [`read_regular_text`] does:
/// for data files a person names on the command line (a take, a model).
pub fn read_regular_bytes(path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadError> {
    read_bytes_with(path, max_bytes, false)
}

/// [`read_regular_text`] of a canonical path, refusing a symbolic link that
/// appeared since it was resolved.
fn read_no_follow(canonical: &Path, max_bytes: u64) -> Result<String, ReadError> {
    read_with(canonical, max_bytes, true)
}

fn read_with(path: &Path, max_bytes: u64, no_follow: bool) -> Result<String, ReadError> {
    let bytes = read_bytes_with(path, max_bytes, no_follow)?;
    String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8 {
        offset: e.utf8_error().valid_up_to(),
    })
}

fn read_bytes_with(path: &Path, max_bytes: u64, no_follow: bool) -> Result<Vec<u8>, ReadError> {
    let before = std::fs::metadata(path).map_err(|e| ReadError::from_io(&e))?;
    if !before.is_file() {
        return Err(ReadError::NotRegular(FileKind::of(before.file_type())));
    }
    let mut file = open_non_blocking(path, no_follow)?;
    let metadata = file.metadata().map_err(|e| ReadError::from_io(&e))?;
    if !metadata.is_file() {
        return Err(ReadError::NotRegular(FileKind::of(metadata.file_type())));
    }
    if metadata.len() > max_bytes {
        return Err(ReadError::TooLarge {
            size: Some(metadata.len()),
            max: max_bytes,
        });
    }
    let capacity = usize::try_from(metadata.len()).unwrap_or(0);
    let mut bytes = Vec::with_capacity(capacity);
    (&mut file)
        .take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| ReadError::from_io(&e))?;
    if bytes.len() as u64 > max_bytes {
        return Err(ReadError::TooLarge {
            size: None,
            max: max_bytes,
        });
    }
    Ok(bytes)
}

#[cfg(unix)]
fn open_non_blocking(path: &Path, no_follow: bool) -> Result<std::fs::File, ReadError> {
    use std::os::unix::fs::OpenOptionsExt;
    let mut flags = libc::O_NONBLOCK | libc::O_NOCTTY;
    if no_follow {
        flags |= libc::O_NOFOLLOW;
    }
    match std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(flags)
        .open(path)
    {
        Ok(file) => Ok(file),
        // A socket cannot be opened (ENXIO); a link that replaced the
        // checked file is not followed (ELOOP).
        Err(e) if e.raw_os_error() == Some(libc::ENXIO) => {
            Err(ReadError::NotRegular(FileKind::Socket))
        }
        Err(e) if no_follow && e.raw_os_error() == Some(libc::ELOOP) => Err(ReadError::Io {
            kind: io::ErrorKind::Other,
            message: "the file was replaced by a symbolic link while it was read".into(),
        }),
        Err(e) => Err(ReadError::from_io(&e)),
    }
}

#[cfg(not(unix))]
fn open_non_blocking(path: &Path, _no_follow: bool) -> Result<std::fs::File, ReadError> {
    std::fs::File::open(path).map_err(|e| ReadError::from_io(&e))
}

/// [`read_text`] on another thread, abandoned after `timeout` with
/// [`ReadError::TimedOut`], for callers that must never wait on a stuck file
/// system (the language server). An abandoned read finishes or stays stuck
/// on its own thread; its result is dropped.
pub fn read_text_with_timeout(
    path: &Path,
    policy: &ReadPolicy,
    timeout: Duration,
) -> Result<String, ReadError> {
    let path = path.to_path_buf();
    let policy = policy.clone();
    run_with_timeout(move || read_text(&path, &policy), timeout)
}

/// Runs `read` on a new thread and waits at most `timeout` for it: after
/// that, [`ReadError::TimedOut`], and the thread is left to finish (or stay
/// stuck) on its own.
pub fn run_with_timeout(
    read: impl FnOnce() -> Result<String, ReadError> + Send + 'static,
    timeout: Duration,
) -> Result<String, ReadError> {
    let (sender, receiver) = std::sync::mpsc::sync_channel(1);
    let spawned = std::thread::Builder::new()
        .name("mimic-read".into())
        .spawn(move || {
            let _ = sender.send(read());
        });
    if let Err(e) = spawned {
        return Err(ReadError::from_io(&e));
    }
    receiver
        .recv_timeout(timeout)
        .unwrap_or(Err(ReadError::TimedOut { after: timeout }))
}

#[cfg(test)]
#[path = "read_tests.rs"]
mod tests;
