use std::path::{Path, PathBuf};
use std::time::Duration;

use super::*;

/// A project folder with a root policy over it.
struct Project {
    dir: tempfile::TempDir,
    root: PathBuf,
}

impl Project {
    fn new() -> Project {
        let dir = tempfile::tempdir().expect("tempdir");
        let root = dir.path().join("project");
        std::fs::create_dir(&root).expect("mkdir");
        Project { dir, root }
    }

    fn policy(&self) -> ReadPolicy {
        ReadPolicy::new(&self.root).expect("root")
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.root.join(name);
        std::fs::write(&path, text).expect("write");
        path
    }

    /// A folder beside the project, outside it.
    fn outside(&self) -> PathBuf {
        let path = self.dir.path().join("elsewhere");
        std::fs::create_dir_all(&path).expect("mkdir");
        path
    }
}

/// Runs `f` on a thread and fails the test if it takes more than 10 s (so
/// that a blocking read fails instead of hanging the test run).
fn within_10s<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = send.send(f());
    });
    receive
        .recv_timeout(Duration::from_secs(10))
        .expect("the read blocked")
}

fn mkfifo(path: &Path) {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(path.as_os_str().as_bytes()).expect("no NUL");
    // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
    let status = unsafe { libc::mkfifo(c.as_ptr(), 0o644) };
    assert_eq!(status, 0, "mkfifo {}", path.display());
}

#[test]
fn a_regular_file_inside_is_read() {
    let project = Project::new();
    let path = project.write("smile.xpr", "jaw 1\n");
    assert_eq!(read_text(&path, &project.policy()), Ok("jaw 1\n".into()));
    let relative_dots = project.root.join("sub/../smile.xpr");
    std::fs::create_dir(project.root.join("sub")).expect("mkdir");
    assert_eq!(
        read_text(&relative_dots, &project.policy()),
        Ok("jaw 1\n".into())
    );
}

#[test]
fn a_fifo_is_refused_without_blocking() {
    let project = Project::new();
    let fifo = project.root.join("fifo.xpr");
    mkfifo(&fifo);
    let policy = project.policy();
    let (path, p) = (fifo.clone(), policy.clone());
    assert_eq!(
        within_10s(move || read_text(&path, &p)),
        Err(ReadError::NotRegular(FileKind::Fifo))
    );
    // Also when reached through a symbolic link inside the project.
    std::os::unix::fs::symlink(&fifo, project.root.join("link.xpr")).expect("symlink");
    let link = project.root.join("link.xpr");
    assert_eq!(
        within_10s(move || read_text(&link, &policy)),
        Err(ReadError::NotRegular(FileKind::Fifo))
    );
    let path = fifo.clone();
    assert_eq!(
        within_10s(move || read_regular_text(&path, 1 << 20)),
        Err(ReadError::NotRegular(FileKind::Fifo))
    );
    let path = fifo.clone();
    assert_eq!(
        within_10s(move || read_regular_bytes(&path, 1 << 20)),
        Err(ReadError::NotRegular(FileKind::Fifo))
    );
}

#[test]
fn bytes_are_read_as_they_are_within_the_limit() {
    let project = Project::new();
    let path = project.root.join("take.bin");
    std::fs::write(&path, b"\xff\x00abc").expect("write");
    assert_eq!(read_regular_bytes(&path, 5), Ok(b"\xff\x00abc".to_vec()));
    assert_eq!(
        read_regular_bytes(&path, 4),
        Err(ReadError::TooLarge {
            size: Some(5),
            max: 4
        })
    );
    assert_eq!(
        read_regular_text(&path, 5),
        Err(ReadError::NotUtf8 { offset: 0 })
    );
    assert_eq!(
        read_regular_bytes(&project.root.join("nope"), 5),
        Err(ReadError::Missing)
    );
}

#[test]
fn the_opened_handle_is_checked_too() {
    // The check before opening can be raced; the open itself must not
    // block on a FIFO, and `fstat` on the handle must refuse it.
    let project = Project::new();
    let fifo = project.root.join("fifo.xpr");
    mkfifo(&fifo);
    let file = within_10s(move || open_non_blocking(&fifo, true)).expect("opens at once");
    assert_eq!(
        FileKind::of(file.metadata().expect("fstat").file_type()),
        FileKind::Fifo
    );
}

#[test]
fn devices_are_refused_without_reading() {
    let project = Project::new();
    let mut policy = project.policy();
    policy.grant(Path::new("/dev")).expect("grant /dev");
    for device in ["/dev/zero", "/dev/null", "/dev/urandom"] {
        let p = policy.clone();
        assert_eq!(
            within_10s(move || read_text(Path::new(device), &p)),
            Err(ReadError::NotRegular(FileKind::CharDevice)),
            "{device}"
        );
        assert_eq!(
            within_10s(move || read_regular_text(Path::new(device), 1 << 20)),
            Err(ReadError::NotRegular(FileKind::CharDevice)),
            "{device}"
        );
    }
    // Without the grant, /dev/zero is simply outside.
    assert_eq!(
        read_text(Path::new("/dev/zero"), &project.policy()),
        Err(ReadError::OutsideRoot)
    );
}

#[test]
fn folders_and_sockets_are_not_regular_files() {
    let project = Project::new();
    let policy = project.policy();
    std::fs::create_dir(project.root.join("folder.xpr")).expect("mkdir");
    assert_eq!(
        read_text(&project.root.join("folder.xpr"), &policy),
        Err(ReadError::NotRegular(FileKind::Folder))
    );
    assert_eq!(
        read_text(&project.root, &policy),
        Err(ReadError::NotRegular(FileKind::Folder))
    );
    let socket = project.root.join("socket.xpr");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).expect("bind");
    assert_eq!(
        read_text(&socket, &policy),
        Err(ReadError::NotRegular(FileKind::Socket))
    );
}

#[test]
fn outside_is_refused_the_same_whether_the_file_exists_or_not() {
    let project = Project::new();
    let policy = project.policy();
    let outside = project.outside();
    std::fs::write(outside.join("secret.xpr"), "jaw 1\n").expect("write");
    let existing = read_text(&outside.join("secret.xpr"), &policy);
    let missing = read_text(&outside.join("no-such.xpr"), &policy);
    let through_missing_folder = read_text(&outside.join("nope/x.xpr"), &policy);
    assert_eq!(existing, Err(ReadError::OutsideRoot));
    assert_eq!(missing, existing);
    assert_eq!(through_missing_folder, existing);
    for path in [
        "/etc/shadow",
        "/etc/passwd",
        "/root/.ssh/id_rsa",
        "/no/such/file",
    ] {
        let error = read_text(Path::new(path), &policy).expect_err(path);
        assert_eq!(error, ReadError::OutsideRoot, "{path}");
        assert_eq!(
            error.describe(Path::new(path)),
            format!("cannot read `{path}`: outside the project root")
        );
    }
}

#[test]
fn dot_dot_is_resolved_before_the_check() {
    let project = Project::new();
    let policy = project.policy();
    std::fs::write(project.outside().join("x.xpr"), "jaw 1\n").expect("write");
    std::fs::create_dir(project.root.join("sub")).expect("mkdir");
    for path in [
        "../elsewhere/x.xpr",
        "sub/../../elsewhere/x.xpr",
        "sub/../..",
    ] {
        assert_eq!(
            read_text(&project.root.join(path), &policy),
            Err(ReadError::OutsideRoot),
            "{path}"
        );
    }
}

#[test]
fn symbolic_links_count_by_their_target() {
    let project = Project::new();
    let policy = project.policy();
    let outside = project.outside();
    std::fs::write(outside.join("secret.xpr"), "jaw 1\n").expect("write");
    let inside = project.write("inside.xpr", "eye 1\n");
    // In the project, pointing out of it: refused.
    let out_link = project.root.join("out.xpr");
    std::os::unix::fs::symlink(outside.join("secret.xpr"), &out_link).expect("symlink");
    assert_eq!(read_text(&out_link, &policy), Err(ReadError::OutsideRoot));
    // A dangling link out of the project: refused the same way.
    let dangling = project.root.join("dangling.xpr");
    std::os::unix::fs::symlink(outside.join("gone.xpr"), &dangling).expect("symlink");
    assert_eq!(read_text(&dangling, &policy), Err(ReadError::OutsideRoot));
    // A folder link out of the project.
    std::os::unix::fs::symlink(&outside, project.root.join("dir")).expect("symlink");
    assert_eq!(
        read_text(&project.root.join("dir/secret.xpr"), &policy),
        Err(ReadError::OutsideRoot)
    );
    // Outside, pointing into the project: read.
    let in_link = outside.join("in.xpr");
    std::os::unix::fs::symlink(&inside, &in_link).expect("symlink");
    assert_eq!(read_text(&in_link, &policy), Ok("eye 1\n".into()));
    // In the project, pointing into it: read.
    let local = project.root.join("local.xpr");
    std::os::unix::fs::symlink("inside.xpr", &local).expect("symlink");
    assert_eq!(read_text(&local, &policy), Ok("eye 1\n".into()));
}

#[test]
fn granted_folders_may_be_read() {
    let project = Project::new();
    let outside = project.outside();
    std::fs::write(outside.join("shared.xpr"), "jaw 1\n").expect("write");
    let mut policy = project.policy();
    assert_eq!(
        read_text(&outside.join("shared.xpr"), &policy),
        Err(ReadError::OutsideRoot)
    );
    policy.grant(&outside).expect("grant");
    assert_eq!(
        read_text(&outside.join("shared.xpr"), &policy),
        Ok("jaw 1\n".into())
    );
}

#[test]
fn the_size_is_checked_before_the_read() {
    let project = Project::new();
    let path = project.write("big.xpr", "0123456789A");
    let policy = project.policy().with_max_bytes(10);
    assert_eq!(
        read_text(&path, &policy),
        Err(ReadError::TooLarge {
            size: Some(11),
            max: 10
        })
    );
    let exact = project.write("exact.xpr", "0123456789");
    assert_eq!(read_text(&exact, &policy), Ok("0123456789".into()));
    let default = project.policy();
    assert_eq!(default.max_bytes(), 16 << 20);
    let big = project.root.join("huge.xpr");
    let file = std::fs::File::create(&big).expect("create");
    file.set_len((16 << 20) + 1).expect("sparse file");
    assert_eq!(
        read_text(&big, &default),
        Err(ReadError::TooLarge {
            size: Some((16 << 20) + 1),
            max: 16 << 20
        })
    );
}

#[test]
fn the_size_is_enforced_during_the_read() {
    // Files under /proc are regular files of size 0 whose contents are made
    // as they are read: the check before the read passes, the bound during
    // the read must stop it.
    let maps = Path::new("/proc/self/maps");
    let size = std::fs::metadata(maps).expect("stat").len();
    assert_eq!(size, 0, "/proc/self/maps reports its size as 0");
    assert_eq!(
        read_regular_text(maps, 16),
        Err(ReadError::TooLarge {
            size: None,
            max: 16
        })
    );
    let message = ReadError::TooLarge {
        size: None,
        max: 16,
    }
    .describe(maps);
    assert_eq!(
        message,
        "cannot read `/proc/self/maps`: the file grew past the limit of 16 bytes while it was read"
    );
}

#[test]
fn missing_and_non_utf8_files() {
    let project = Project::new();
    let policy = project.policy();
    assert_eq!(
        read_text(&project.root.join("nope.xpr"), &policy),
        Err(ReadError::Missing)
    );
    assert_eq!(
        read_text(&project.root.join("nope/x.xpr"), &policy),
        Err(ReadError::Missing)
    );
    let path = project.root.join("latin1.xpr");
    std::fs::write(&path, b"jaw 1\nbl\xe9 2\n").expect("write");
    let error = read_text(&path, &policy).expect_err("not UTF-8");
    assert_eq!(error, ReadError::NotUtf8 { offset: 8 });
    assert_eq!(
        error.describe(Path::new("latin1.xpr")),
        "cannot read `latin1.xpr`: not UTF-8 text (invalid byte at offset 8)"
    );
    project.write("file", "x");
    assert!(matches!(
        read_text(&project.root.join("file/x.xpr"), &policy),
        Err(ReadError::Io { .. })
    ));
}

#[test]
fn messages_name_the_path_as_given() {
    let kinds = [
        (
            ReadError::NotRegular(FileKind::Fifo),
            "not a regular file (a named pipe (FIFO))",
        ),
        (
            ReadError::TooLarge {
                size: Some(20_000_000),
                max: 16 << 20,
            },
            "the file has 20000000 bytes, more than the limit of 16 MiB",
        ),
        (ReadError::Missing, "no such file"),
        (
            ReadError::TimedOut {
                after: Duration::from_secs(2),
            },
            "reading timed out after 2 s",
        ),
    ];
    for (error, reason) in kinds {
        assert_eq!(
            error.describe(Path::new("faces/smile.xpr")),
            format!("cannot read `faces/smile.xpr`: {reason}")
        );
    }
}

#[test]
fn a_slow_read_is_abandoned() {
    let started = std::time::Instant::now();
    let result = run_with_timeout(
        || {
            std::thread::sleep(Duration::from_secs(5));
            Ok(String::new())
        },
        Duration::from_millis(100),
    );
    assert_eq!(
        result,
        Err(ReadError::TimedOut {
            after: Duration::from_millis(100)
        })
    );
    assert!(started.elapsed() < Duration::from_secs(4));
    let project = Project::new();
    let path = project.write("smile.xpr", "jaw 1\n");
    assert_eq!(
        read_text_with_timeout(&path, &project.policy(), Duration::from_secs(10)),
        Ok("jaw 1\n".into())
    );
}
