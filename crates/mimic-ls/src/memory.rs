//! The process's heap. glibc's malloc gives threads that allocate at the
//! same time arenas of their own (up to eight per core) and keeps what is
//! freed in each for later: the analyses that run on the blocking threads
//! leave their freed trees, bodies and programs spread over many arenas,
//! so the server's memory grew to several times what the live data needs
//! (540 MB after 2,000 edits of a 100,000-line program, against about
//! 150 MB live). One arena keeps the freed memory in one place, where
//! the next analysis reuses it (540 → 289 MB in that run, two arenas
//! 347 MB); each thread's small cache (tcache) still serves most
//! allocations without the arena's lock, and the latencies did not change.
//!
//! Each edit of a long program also makes a new resolved program (at
//! 100,000 lines, a timeline and atomic actions of about 6 MB each) and
//! frees the previous one. glibc served such blocks with `mmap` and gave
//! them back on `free`, or trimmed the heap's top as soon as 128 KB were
//! free there, so every edit faulted its 15 MB in again, page by page:
//! about 3,000 page faults per edit (620,000 in 200 edits in process,
//! `lsp_edit_cost`, against 35,000 with the thresholds below, and the
//! same peak memory, 134 against 141 MB). Blocks up to [`MMAP_THRESHOLD`]
//! now come from the heap, and its top is given back only past
//! [`TRIM_THRESHOLD`].

/// The size from which a block is mapped on its own: glibc's largest.
pub const MMAP_THRESHOLD: i32 = 32 << 20;

/// How much free memory the heap's top keeps before it is given back.
pub const TRIM_THRESHOLD: i32 = 64 << 20;

/// Limits the heap to one arena and keeps the memory of large blocks for
/// the next edit; called once, before any thread starts.
pub fn configure_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `mallopt` only sets tuning parameters of glibc's malloc; it
    // is called before the runtime starts any thread.
    unsafe {
        libc::mallopt(libc::M_ARENA_MAX, 1);
        libc::mallopt(libc::M_MMAP_THRESHOLD, MMAP_THRESHOLD);
        libc::mallopt(libc::M_TRIM_THRESHOLD, TRIM_THRESHOLD);
    }
}
