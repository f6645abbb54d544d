//! `mimic fmt` on expression files (`.xpr`): their own layout, written
//! atomically as programs are (the mode kept), `--check`, and files with
//! lines that are not `NAME NUMBER` reported and left alone.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

use assert_cmd::Command;

/// A folder with one file, to run `mimic` in.
struct Folder {
    dir: tempfile::TempDir,
}

impl Folder {
    fn with(name: &str, text: &str) -> (Folder, PathBuf) {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join(name);
        std::fs::write(&path, text).expect("write");
        (Folder { dir }, path)
    }

    /// `mimic ARGS` in the folder: exit code and standard error.
    fn mimic(&self, args: &[&str]) -> (Option<i32>, String) {
        let output = Command::cargo_bin("mimic")
            .expect("the mimic binary is built")
            .current_dir(self.dir.path())
            .env("NO_COLOR", "1")
            .args(args)
            .timeout(Duration::from_secs(20))
            .output()
            .expect("runs");
        (
            output.status.code(),
            String::from_utf8_lossy(&output.stderr).into_owned(),
        )
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).expect("read")
}

const SMILE: &str = "# smile\n  zyg_l 0.8\nzygomatic_r\t0.80 // right\n\n\n";

#[test]
fn fmt_lays_out_an_expression_file_and_keeps_its_mode() {
    let (folder, path) = Folder::with("smile.xpr", SMILE);
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).expect("chmod");
    let (code, stderr) = folder.mimic(&["fmt", "--check", "smile.xpr"]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("smile.xpr is not formatted"), "{stderr}");
    assert_eq!(read(&path), SMILE);
    let (code, stderr) = folder.mimic(&["fmt", "smile.xpr"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(
        read(&path),
        "# smile\nzyg_l       0.8\nzygomatic_r 0.80 // right\n"
    );
    let mode = std::fs::metadata(&path).expect("stat").permissions().mode();
    assert_eq!(mode & 0o777, 0o640);
    assert_eq!(folder.mimic(&["fmt", "--check", "smile.xpr"]).0, Some(0));
}

#[test]
fn fmt_reports_bad_lines_of_an_expression_file_and_formats_nothing() {
    let (folder, path) = Folder::with("bad.xpr", "jaw   0.5\nsmile\n");
    let (code, stderr) = folder.mimic(&["fmt", "bad.xpr"]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("error[E0401]"), "{stderr}");
    assert!(stderr.contains("bad.xpr:2:1"), "{stderr}");
    assert!(
        stderr.contains("`bad.xpr` has lines that are not `NAME NUMBER`; it was not formatted"),
        "{stderr}"
    );
    assert_eq!(read(&path), "jaw   0.5\nsmile\n");
}

#[test]
fn an_expression_file_is_formatted_whatever_the_project_file_says() {
    // Its layout has no options: the project file is not read for it.
    let (folder, path) = Folder::with("smile.xpr", "a  1\n");
    std::fs::write(
        folder.dir.path().join("mimic.toml"),
        "[format]\nindent_width = 0\n",
    )
    .expect("write");
    let (code, stderr) = folder.mimic(&["fmt", "smile.xpr"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(read(&path), "a 1\n");
}
