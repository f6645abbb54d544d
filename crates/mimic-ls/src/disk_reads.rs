//! Reading files from disk for the analysis, off the server's locks.
//!
//! The host never reads under the analysis lock: it queues a
//! [`DiskRead`] for every expression file and project file it needs
//! ([`mimic_ide::AnalysisHost::set_deferred_reads`]), and [`Shared::sync`]
//! hands them to this task. Each read runs on a blocking thread, is
//! abandoned after [`READ_TIMEOUT`] (spec §4: `reading timed out`, E0408),
//! and its result goes back to the host with the next changes. Meanwhile
//! only the documents that name the file wait: the diagnostics task does
//! not publish a document while a file it reads is being read
//! ([`mimic_ide::Snapshot::is_waiting`]); every other document is analysed
//! and answered as usual. An abandoned read stays on its own thread until
//! the file system answers; its result is dropped.

use std::sync::Arc;
use std::time::Duration;

use mimic_ide::{DiskRead, ReadError};

use crate::world::Shared;

/// How long a read may take before it is abandoned (spec §4).
pub const READ_TIMEOUT: Duration = Duration::from_secs(2);

/// Runs forever: starts the reads the host asks for.
pub async fn run(shared: Arc<Shared>) {
    loop {
        shared.reads_ready.notified().await;
        for read in shared.take_reads() {
            let shared = shared.clone();
            tokio::spawn(async move {
                let result = read_in_time(&shared, read.clone()).await;
                shared.read_done(read, result);
            });
        }
    }
}

/// Reads on a blocking thread, at most [`READ_TIMEOUT`].
async fn read_in_time(shared: &Shared, read: DiskRead) -> Result<String, ReadError> {
    let stall = test_stall(shared, &read);
    let joined = tokio::task::spawn_blocking(move || {
        mimic_files::run_with_timeout(
            move || {
                stall();
                read.read()
            },
            READ_TIMEOUT,
        )
    })
    .await;
    joined.unwrap_or_else(|e| {
        Err(ReadError::Io {
            kind: std::io::ErrorKind::Other,
            message: format!("the read stopped: {e}"),
        })
    })
}

/// In test builds: a read of the file named by `MIMIC_LS_TEST_STUCK_READ`
/// hangs as on a stuck network share (for the timeout's tests).
#[cfg(feature = "test-hooks")]
fn test_stall(shared: &Shared, read: &DiskRead) -> impl FnOnce() + Send + 'static {
    let stuck = shared.stuck_read.as_deref().is_some_and(|name| {
        read.path()
            .file_name()
            .is_some_and(|n| n.to_string_lossy() == name)
    });
    move || {
        if stuck {
            std::thread::sleep(Duration::from_secs(60));
        }
    }
}

/// Nothing outside test builds.
#[cfg(not(feature = "test-hooks"))]
fn test_stall(_: &Shared, _: &DiskRead) -> impl FnOnce() + Send + 'static {
    || {}
}
