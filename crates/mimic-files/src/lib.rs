//! File access for the MIMIC tools (spec §4, "What may be read", revision 4).
//!
//! Every file the tools read because of a program — the program itself in
//! the CLI, expression files, `mimic.toml`, profiles given by path — and
//! every file they write goes through this crate, so that the CLI, the
//! language server and the formatter follow one set of rules:
//!
//! - [`read_text`] reads a file only when its canonical path lies inside the
//!   project root or a folder the person granted ([`ReadPolicy`]); it opens
//!   without blocking, checks on the opened handle that it is a regular
//!   file, and bounds the size before and during the read. A FIFO, a device
//!   or `/dev/zero` is an error, never a hang or a runaway.
//! - [`project_root`] and [`find_project_file`] are the project-root rule
//!   and the bounded walk up for `mimic.toml`.
//! - [`write_atomically`] replaces a file through a temporary file in the
//!   target's folder, keeping the old file's permission bits and any
//!   symbolic link on the way, and names the user's path when it fails.
//!
//! The crate knows nothing about MIMIC itself; the layers above turn a
//! [`ReadError`] into a diagnostic with a stable code.

mod policy;
mod read;
mod root;
mod write;

pub use policy::{PolicyError, ReadPolicy};
pub use read::{
    FileKind, ReadError, read_regular_bytes, read_regular_text, read_text, read_text_with_timeout,
    run_with_timeout,
};
pub use root::{find_project_file, project_root};
pub use write::{WriteError, write_atomically};

/// The default largest file the tools read: 16 MiB.
pub const DEFAULT_MAX_FILE_BYTES: u64 = 16 << 20;
