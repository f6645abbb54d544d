//! End-to-end tests of the `mimic` binary. Snapshots (`tests/data/*.stderr`,
//! `*.stdout`) are refreshed with `UPDATE_EXPECT=1 cargo test -p mimic-cli`.

use std::path::PathBuf;

use assert_cmd::Command;

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn mimic() -> Command {
    let mut cmd = Command::cargo_bin("mimic").expect("the mimic binary is built");
    cmd.current_dir(data_dir()).env("NO_COLOR", "1");
    cmd
}

fn stderr_of(output: &std::process::Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("UTF-8 stderr")
}

#[test]
fn check_clean_example_exits_0_silently() {
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let output = mimic()
        .arg("check")
        .arg(examples.join("paper-table2.mimic"))
        .arg(examples.join("paper-figure3.mimic"))
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(0), "{}", stderr_of(&output));
    assert!(output.stderr.is_empty());
    assert!(output.stdout.is_empty());
}

#[test]
fn check_five_errors_exits_1_with_all_five() {
    let output = mimic()
        .args(["check", "five_errors.mimic"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(1));
    let stderr = stderr_of(&output);
    for (code, position) in [
        ("E0015", "five_errors.mimic:2:14"),
        ("E0010", "five_errors.mimic:4:21"),
        ("E0001", "five_errors.mimic:5:21"),
        ("E0017", "five_errors.mimic:6:3"),
        ("E0021", "five_errors.mimic:7:11"),
    ] {
        assert!(
            stderr.contains(&format!("error[{code}]")),
            "{code} missing:\n{stderr}"
        );
        assert!(stderr.contains(position), "{position} missing:\n{stderr}");
    }
    assert_eq!(stderr.matches("error[").count(), 5, "{stderr}");
    expect_test::expect_file![data_dir().join("five_errors.stderr")].assert_eq(&stderr);
}

#[test]
fn check_missing_file_exits_2_naming_it() {
    let output = mimic()
        .args(["check", "does-not-exist.mimic"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = stderr_of(&output);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("`does-not-exist.mimic`"), "{stderr}");
}

#[test]
fn check_non_utf8_file_exits_2_naming_it() {
    let output = mimic()
        .args(["check", "not_utf8.mimic"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    let stderr = stderr_of(&output);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("`not_utf8.mimic`") && stderr.contains("UTF-8"),
        "{stderr}"
    );
}

#[test]
fn check_reports_every_file_and_exits_with_the_worst() {
    let output = mimic()
        .args(["check", "five_errors.mimic", "does-not-exist.mimic"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(stderr_of(&output).matches("error[").count(), 5);
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(mimic().output().expect("runs").status.code(), Some(2));
    assert_eq!(
        mimic().arg("check").output().expect("runs").status.code(),
        Some(2)
    );
    assert_eq!(
        mimic()
            .arg("frobnicate")
            .output()
            .expect("runs")
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn parse_prints_the_tree() {
    let output = mimic()
        .args(["parse", "small.mimic"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(0));
    let stdout = String::from_utf8(output.stdout).expect("UTF-8 stdout");
    expect_test::expect_file![data_dir().join("small.stdout")].assert_eq(&stdout);
}

#[test]
fn parse_with_errors_prints_them_and_exits_1() {
    let output = mimic()
        .args(["parse", "five_errors.mimic"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(1));
    let stdout = String::from_utf8(output.stdout).expect("UTF-8 stdout");
    assert_eq!(stdout.matches("error[").count(), 5);
}

#[test]
fn no_color_is_respected_and_pipes_get_no_colour() {
    let output = mimic()
        .env_remove("NO_COLOR")
        .args(["check", "five_errors.mimic"])
        .output()
        .expect("runs");
    assert!(!output.stderr.contains(&0x1b), "escape codes on a pipe");
}
