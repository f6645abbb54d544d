//! What `mimic` reads and writes (spec §4 "What may be read", revision 4):
//! hostile paths in programs never hang, exhaust memory or show a file
//! outside the project; writes keep modes and links and name the user's path.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

use assert_cmd::Command;

/// A project folder to run `mimic` in.
struct Project {
    _dir: tempfile::TempDir,
    root: PathBuf,
}

impl Project {
    fn new() -> Project {
        let dir = tempfile::tempdir().expect("tempdir");
        let root = std::fs::canonicalize(dir.path())
            .expect("canonical")
            .join("project");
        std::fs::create_dir(&root).expect("mkdir");
        Project { _dir: dir, root }
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.root.join(name);
        if let Some(folder) = path.parent() {
            std::fs::create_dir_all(folder).expect("mkdir");
        }
        std::fs::write(&path, text).expect("write");
        path
    }

    /// A folder beside the project.
    fn outside(&self) -> PathBuf {
        let path = self.root.parent().expect("parent").join("elsewhere");
        std::fs::create_dir_all(&path).expect("mkdir");
        path
    }

    /// `mimic ARGS` in the project folder, failing after 20 s instead of
    /// hanging.
    fn mimic(&self, args: &[&str]) -> Run {
        let output = Command::cargo_bin("mimic")
            .expect("the mimic binary is built")
            .current_dir(&self.root)
            .env("NO_COLOR", "1")
            .args(args)
            .timeout(Duration::from_secs(20))
            .output()
            .expect("runs");
        Run {
            code: output.status.code(),
            stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
        }
    }
}

/// The outcome of one run.
#[derive(Debug)]
struct Run {
    /// `None` when it was killed (timed out).
    code: Option<i32>,
    stderr: String,
}

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo");
    assert!(status.success(), "mkfifo {}", path.display());
}

fn mode(path: &Path) -> u32 {
    std::fs::metadata(path).expect("stat").permissions().mode() & 0o7777
}

fn set_mode(path: &Path, mode: u32) {
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).expect("chmod");
}

const USES_SMILE: &str = "defxpr smile \"smile.xpr\"\nmain { smile <in=1,value=1>; }\n";

#[test]
fn check_on_a_program_naming_a_fifo_reports_it_at_once() {
    let project = Project::new();
    project.write(
        "face.mimic",
        "defxpr smile \"fifo.xpr\"\nmain { smile <in=1,value=1>; }\n",
    );
    mkfifo(&project.root.join("fifo.xpr"));
    let run = project.mimic(&["check", "face.mimic"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(run.stderr.contains("error[E0406]"), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("cannot read `fifo.xpr`: not a regular file (a named pipe (FIFO))"),
        "{}",
        run.stderr
    );
}

#[test]
fn check_on_a_program_naming_dev_zero_stays_small() {
    let project = Project::new();
    project.write(
        "face.mimic",
        "defxpr smile \"/dev/zero\"\nmain { smile <in=1,value=1>; }\n",
    );
    let run = project.mimic(&["check", "face.mimic"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(run.stderr.contains("error[E0405]"), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("cannot read `/dev/zero`: outside the project root"),
        "{}",
        run.stderr
    );
    // Granted, it is still a device, refused without reading.
    let run = project.mimic(&["check", "face.mimic", "--allow-read", "/dev"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(
        run.stderr
            .contains("cannot read `/dev/zero`: not a regular file (a character device)"),
        "{}",
        run.stderr
    );
}

#[test]
fn check_never_shows_a_file_outside_the_project() {
    let project = Project::new();
    let secret = project.outside().join("shadow");
    std::fs::write(&secret, "root:$6$secret-hash:19000:0:99999:7:::\n").expect("write");
    for (path, name) in [
        (secret.display().to_string(), "existing"),
        ("/etc/shadow".to_string(), "/etc/shadow"),
        ("../elsewhere/shadow".to_string(), "relative"),
        ("../elsewhere/no-such-file".to_string(), "missing"),
    ] {
        project.write(
            "face.mimic",
            &format!("defxpr x \"{path}\"\nmain {{ x <in=1,value=1>; }}\n"),
        );
        let run = project.mimic(&["check", "face.mimic"]);
        assert_eq!(run.code, Some(1), "{name}: {run:?}");
        assert!(
            run.stderr.contains("error[E0405]"),
            "{name}: {}",
            run.stderr
        );
        assert!(
            run.stderr
                .contains(&format!("cannot read `{path}`: outside the project root")),
            "{name}: {}",
            run.stderr
        );
        assert!(
            run.stderr
                .contains("grant its folder with --allow-read / allowRead"),
            "{name}: {}",
            run.stderr
        );
        assert!(
            !run.stderr.contains("secret-hash"),
            "{name}: {}",
            run.stderr
        );
        assert!(!run.stderr.contains("root:"), "{name}: {}", run.stderr);
    }
    // A symbolic link in the project that points out of it is outside too.
    std::os::unix::fs::symlink(&secret, project.root.join("link.xpr")).expect("symlink");
    project.write(
        "face.mimic",
        "defxpr x \"link.xpr\"\nmain { x <in=1,value=1>; }\n",
    );
    let run = project.mimic(&["check", "face.mimic"]);
    assert!(run.stderr.contains("error[E0405]"), "{}", run.stderr);
    assert!(!run.stderr.contains("secret-hash"), "{}", run.stderr);
}

#[test]
fn granted_folders_and_the_root_flag() {
    let project = Project::new();
    let shared = project.outside();
    std::fs::write(shared.join("smile.xpr"), "jaw 1\n").expect("write");
    project.write(
        "face.mimic",
        "defxpr smile \"../elsewhere/smile.xpr\"\nmain { smile <in=1,value=1>; }\n",
    );
    assert_eq!(project.mimic(&["check", "face.mimic"]).code, Some(1));
    let run = project.mimic(&["check", "face.mimic", "--allow-read", "../elsewhere"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    // A root above both folders also lets it be read.
    let run = project.mimic(&["check", "face.mimic", "--root", ".."]);
    assert_eq!(run.code, Some(0), "{run:?}");
    // A grant that is not a folder is a usage error.
    let run = project.mimic(&["check", "face.mimic", "--allow-read", "nope"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(run.stderr, "error: --allow-read: `nope`: no such folder\n");
}

#[test]
fn the_project_file_sets_the_root_and_cannot_widen_it() {
    let project = Project::new();
    project.write("mimic.toml", "rate = 30\n");
    project.write("faces/smile.xpr", "jaw 1\n");
    // A program in a subfolder may read anywhere under mimic.toml's folder.
    project.write(
        "scenes/face.mimic",
        "defxpr smile \"../faces/smile.xpr\"\nmain { smile <in=1,value=1>; }\n",
    );
    let run = project.mimic(&["check", "scenes/face.mimic"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    // Without it, the program's folder is the root.
    std::fs::remove_file(project.root.join("mimic.toml")).expect("rm");
    let run = project.mimic(&["check", "scenes/face.mimic"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(run.stderr.contains("error[E0405]"), "{}", run.stderr);
    // mimic.toml cannot grant anything.
    project.write("mimic.toml", "allow_read = [\"/\"]\n");
    let run = project.mimic(&["check", "scenes/face.mimic"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(
        run.stderr.contains("unknown field `allow_read`"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_fifo_named_mimic_toml_is_an_error_not_a_hang() {
    let project = Project::new();
    project.write("face.mimic", "main { jaw <in=1,value=1>; }\n");
    mkfifo(&project.root.join("mimic.toml"));
    let run = project.mimic(&["check", "face.mimic"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert_eq!(
        run.stderr,
        format!(
            "error[E0406]: {}: cannot read the project file: not a regular file (a named pipe (FIFO))\n",
            project.root.join("mimic.toml").display()
        )
    );
}

#[test]
fn a_program_file_that_is_a_fifo_or_a_device() {
    let project = Project::new();
    mkfifo(&project.root.join("fifo.mimic"));
    let run = project.mimic(&["check", "fifo.mimic"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(
        run.stderr,
        "error: cannot read `fifo.mimic`: not a regular file (a named pipe (FIFO))\n"
    );
    let run = project.mimic(&["check", "/dev/zero"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(
        run.stderr,
        "error: cannot read `/dev/zero`: not a regular file (a character device)\n"
    );
    let run = project.mimic(&["fmt", "fifo.mimic"]);
    assert_eq!(run.code, Some(2), "{run:?}");
}

#[test]
fn the_file_size_limit() {
    let project = Project::new();
    project.write("face.mimic", USES_SMILE);
    // 56 bytes of program, 80 of expression.
    project.write("smile.xpr", &"jaw 1 # the smile\n".repeat(5)[..80]);
    let run = project.mimic(&["check", "face.mimic", "--max-file-bytes", "10"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert!(
        run.stderr.contains("cannot read `face.mimic`: the file has 56 bytes, more than the limit of 10 bytes; raise the limit with --max-file-bytes"),
        "{}",
        run.stderr
    );
    let run = project.mimic(&["check", "face.mimic", "--max-file-bytes", "60"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(run.stderr.contains("error[E0407]"), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("raise the limit with --max-file-bytes / maxFileBytes"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_profile_given_by_path() {
    let project = Project::new();
    project.write(
        "profiles/studio.toml",
        "name = \"studio\"\n[parameters.brow]\nmax = 1.0\n",
    );
    project.write(
        "face.mimic",
        "main { brow <in=1,value=1>; jaw <in=1,value=1>; }\n",
    );
    let run = project.mimic(&["check", "face.mimic", "--profile", "profiles/studio.toml"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(run.stderr.contains("error[E0101]"), "{}", run.stderr);
    assert!(run.stderr.contains("`jaw`"), "{}", run.stderr);
    assert!(
        run.stderr.contains("the profile `studio`"),
        "{}",
        run.stderr
    );
    assert!(!run.stderr.contains("`brow`"), "{}", run.stderr);
    // The same from mimic.toml, relative to its folder.
    project.write("mimic.toml", "profile = \"profiles/studio.toml\"\n");
    let run = project.mimic(&["check", "face.mimic"]);
    assert!(
        run.stderr.contains("the profile `studio`"),
        "{}",
        run.stderr
    );
    // A missing profile file, and one outside the project.
    let run = project.mimic(&["check", "face.mimic", "--profile", "nope.toml"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(
        run.stderr,
        "error: --profile: nope.toml: cannot read the profile: no such file\n"
    );
    let outside = project.outside().join("p.toml");
    std::fs::write(&outside, "[parameters.x]\n").expect("write");
    let run = project.mimic(&[
        "check",
        "face.mimic",
        "--profile",
        &outside.display().to_string(),
    ]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(
        run.stderr,
        format!(
            "error: --profile: {}: cannot read the profile: outside the project root; grant its folder with --allow-read / allowRead\n",
            outside.display()
        )
    );
}

#[test]
fn fmt_keeps_the_mode_of_the_file() {
    let project = Project::new();
    let path = project.write("face.mimic", "main{jaw<in=1,value=1>;}\n");
    set_mode(&path, 0o664);
    let run = project.mimic(&["fmt", "face.mimic"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    assert_eq!(mode(&path), 0o664);
    let formatted = std::fs::read_to_string(&path).expect("read");
    assert_ne!(formatted, "main{jaw<in=1,value=1>;}\n");
    assert_eq!(
        project.mimic(&["fmt", "--check", "face.mimic"]).code,
        Some(0)
    );
}

#[test]
fn fmt_through_a_symbolic_link_formats_the_target_and_keeps_the_link() {
    let project = Project::new();
    let target = project.write("real/face.mimic", "main{jaw<in=1,value=1>;}\n");
    set_mode(&target, 0o640);
    let link = project.root.join("face.mimic");
    std::os::unix::fs::symlink("real/face.mimic", &link).expect("symlink");
    let run = project.mimic(&["fmt", "face.mimic"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    assert!(
        std::fs::symlink_metadata(&link)
            .expect("lstat")
            .file_type()
            .is_symlink()
    );
    assert_ne!(
        std::fs::read_to_string(&target).expect("read"),
        "main{jaw<in=1,value=1>;}\n"
    );
    assert_eq!(mode(&target), 0o640);
}

#[test]
fn compile_and_plot_over_an_existing_file_keep_its_mode() {
    let project = Project::new();
    project.write("face.mimic", "main { jaw <in=1,value=1>; }\n");
    for (command, out) in [("compile", "out.json"), ("plot", "out.svg")] {
        let path = project.write(out, "old");
        set_mode(&path, 0o644);
        let run = project.mimic(&[command, "face.mimic", "-o", out]);
        assert_eq!(run.code, Some(0), "{command}: {run:?}");
        assert_eq!(mode(&path), 0o644, "{command}");
        assert_ne!(std::fs::read_to_string(&path).expect("read"), "old");
    }
    // A new output file gets 0666 less the umask (the test runs with the
    // usual 022 or 002).
    let run = project.mimic(&["compile", "face.mimic", "-o", "new.json"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    let bits = mode(&project.root.join("new.json"));
    assert!(bits == 0o644 || bits == 0o664, "{bits:o}");
}

#[test]
fn compile_through_a_symbolic_link_writes_the_target() {
    let project = Project::new();
    project.write("face.mimic", "main { jaw <in=1,value=1>; }\n");
    let target = project.write("build/tracks.json", "old");
    std::os::unix::fs::symlink("build/tracks.json", project.root.join("out.json"))
        .expect("symlink");
    let run = project.mimic(&["compile", "face.mimic", "-o", "out.json"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    assert!(
        std::fs::symlink_metadata(project.root.join("out.json"))
            .expect("lstat")
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&target)
            .expect("read")
            .starts_with('{')
    );
}

#[test]
fn a_failed_write_names_the_users_path_and_keeps_the_old_file() {
    let project = Project::new();
    project.write("face.mimic", "main { jaw <in=1,value=1>; }\n");
    let run = project.mimic(&["compile", "face.mimic", "-o", "no/such/folder/out.json"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(
        run.stderr,
        "error: cannot write `no/such/folder/out.json`: No such file or directory\n"
    );
    std::fs::create_dir(project.root.join("out")).expect("mkdir");
    let run = project.mimic(&["compile", "face.mimic", "-o", "out"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(run.stderr, "error: cannot write `out`: it is a folder\n");
    assert!(!run.stderr.contains(".tmp"), "{}", run.stderr);
    // A link to a folder that is gone: the message names the link as given.
    std::os::unix::fs::symlink("gone/out.json", project.root.join("dangling.json"))
        .expect("symlink");
    let run = project.mimic(&["compile", "face.mimic", "-o", "dangling.json"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert_eq!(
        run.stderr,
        "error: cannot write `dangling.json`: No such file or directory\n"
    );
    // Nothing was left behind.
    let mut names: Vec<String> = std::fs::read_dir(&project.root)
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["dangling.json", "face.mimic", "out"]);
}

#[test]
fn compile_to_a_fifo_writes_to_it() {
    // `-o /dev/stdout` takes the same path; a FIFO of the test's own keeps
    // the machine's devices out of it.
    let project = Project::new();
    project.write("face.mimic", "main { jaw <in=1,value=1>; }\n");
    let fifo = project.root.join("tracks.fifo");
    mkfifo(&fifo);
    let reader = std::thread::spawn(move || std::fs::read_to_string(fifo).expect("read"));
    let run = project.mimic(&["compile", "face.mimic", "-o", "tracks.fifo"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    assert!(reader.join().expect("reader").starts_with('{'));
    assert!(
        std::fs::symlink_metadata(project.root.join("tracks.fifo"))
            .expect("lstat")
            .file_type()
            .is_fifo()
    );
}

use std::os::unix::fs::FileTypeExt;

#[test]
fn fmt_follows_the_format_table_of_mimic_toml() {
    let project = Project::new();
    project.write("mimic.toml", "[format]\nuse_tabs = true\n");
    let path = project.write("scenes/face.mimic", "main{[jaw<in=1,value=1>;]}\n");
    let run = project.mimic(&["fmt", "scenes/face.mimic"]);
    assert_eq!(run.code, Some(0), "{run:?}");
    assert_eq!(
        std::fs::read_to_string(&path).expect("read"),
        "main {\n\t[\n\t\tjaw <in=1, value=1>;\n\t]\n}\n"
    );
    // Formatted with the table's options, the file passes the check.
    assert_eq!(
        project.mimic(&["fmt", "--check", "scenes/face.mimic"]).code,
        Some(0)
    );
}

#[test]
fn fmt_reports_a_bad_format_table_at_the_value_and_formats_nothing() {
    let project = Project::new();
    project.write("mimic.toml", "[format]\nindent_width = 0\n");
    let path = project.write("face.mimic", "main{jaw<in=1,value=1>;}\n");
    let run = project.mimic(&["fmt", "face.mimic"]);
    assert_eq!(run.code, Some(1), "{run:?}");
    assert!(
        run.stderr
            .contains("[format] `indent_width` must be a whole number from 1 to 16, not 0"),
        "{}",
        run.stderr
    );
    assert!(run.stderr.contains("mimic.toml:2:16"), "{}", run.stderr);
    assert_eq!(
        std::fs::read_to_string(&path).expect("read"),
        "main{jaw<in=1,value=1>;}\n"
    );
}

#[test]
fn import_of_a_take_that_is_a_fifo_or_too_large_fails_at_once() {
    let project = Project::new();
    mkfifo(&project.root.join("take.csv"));
    let run = project.mimic(&["import", "livelink", "take.csv"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert!(
        run.stderr
            .contains("cannot read `take.csv`: not a regular file (a named pipe (FIFO))"),
        "{}",
        run.stderr
    );
    let take =
        "Timecode,BlendShapeCount,HeadYaw\n00:00:00:00.000,61,0.3\n00:00:00:01.000,61,-0.2\n";
    project.write("small.csv", take);
    let run = project.mimic(&["import", "livelink", "small.csv", "--max-file-bytes", "20"]);
    assert_eq!(run.code, Some(2), "{run:?}");
    assert!(
        run.stderr.contains(&format!(
            "cannot read `small.csv`: the file has {} bytes, more than the limit of 20 bytes; \
             raise the limit with --max-file-bytes",
            take.len()
        )),
        "{}",
        run.stderr
    );
    let run = project.mimic(&[
        "import",
        "livelink",
        "small.csv",
        "--rate",
        "60",
        "-o",
        "t.mimic",
    ]);
    assert_eq!(run.code, Some(0), "{run:?}");
}
