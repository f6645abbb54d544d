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

/// Limits the heap to one arena; called once, before any thread starts.
pub fn limit_arenas() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `mallopt` only sets a tuning parameter of glibc's malloc; it
    // is called before the runtime starts any thread.
    unsafe {
        libc::mallopt(libc::M_ARENA_MAX, 1);
    }
}
