//! `mimic compile` without `-o` on a terminal (a pseudo-terminal made by
//! util-linux `script`): long tracks are not printed, a note says how long
//! they are and how to write them; short tracks print as usual; a pipe
//! always gets the tracks.

use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn mimic() -> PathBuf {
    assert_cmd::cargo::cargo_bin("mimic")
}

/// Runs `mimic ARGS` with its standard output and error on a fresh
/// pseudo-terminal; what the terminal showed, and the exit status.
fn on_terminal(args: &str) -> (String, i32) {
    let command = format!("{} {args}", mimic().display());
    let output = Command::new("script")
        .args(["--quiet", "--return", "--command", &command, "/dev/null"])
        .current_dir(repo())
        .env("NO_COLOR", "1")
        .output()
        .expect("util-linux `script` runs (package bsdutils)");
    let shown = String::from_utf8(output.stdout)
        .expect("UTF-8")
        .replace("\r\n", "\n");
    (shown, output.status.code().unwrap_or(-1))
}

#[test]
fn long_tracks_on_a_terminal_are_replaced_by_a_note() {
    let (shown, status) = on_terminal("compile examples/paper-table2.mimic");
    assert_eq!(status, 0, "{shown}");
    expect_test::expect![[r#"
        note: the tracks are 624 KB of JSON (623657 bytes), more than a terminal shows; nothing was printed
          = help: write them to a file: mimic compile examples/paper-table2.mimic -o paper-table2.json
          = help: or page through them: mimic compile examples/paper-table2.mimic | less
    "#]]
    .assert_eq(&shown.replace(&mimic().display().to_string(), "mimic"));
}

#[test]
fn the_note_covers_every_format() {
    let (shown, status) = on_terminal("compile examples/paper-table2.mimic --format livelink");
    assert_eq!(status, 0, "{shown}");
    // After the export's warnings about unmapped parameters.
    assert!(shown.contains("\nnote: the tracks are "), "{shown}");
    assert!(shown.contains("of Live Link Face CSV"), "{shown}");
    assert!(
        shown.contains("--format livelink -o paper-table2.csv"),
        "{shown}"
    );
    assert!(!shown.contains("Timecode"), "the take was printed: {shown}");
}

#[test]
fn short_tracks_on_a_terminal_print_as_usual() {
    let (shown, status) =
        on_terminal("compile examples/paper-table2.mimic --format text --rate 0.01");
    assert_eq!(status, 0, "{shown}");
    assert!(!shown.contains("note:"), "{shown}");
    let piped = Command::new(mimic())
        .args([
            "compile",
            "examples/paper-table2.mimic",
            "--format",
            "text",
            "--rate",
            "0.01",
        ])
        .current_dir(repo())
        .output()
        .expect("runs");
    assert_eq!(shown, String::from_utf8(piped.stdout).expect("UTF-8"));
}

#[test]
fn a_pipe_gets_long_tracks_and_no_note() {
    let piped = Command::new(mimic())
        .args(["compile", "examples/paper-table2.mimic"])
        .current_dir(repo())
        .output()
        .expect("runs");
    assert_eq!(piped.status.code(), Some(0));
    assert!(
        piped.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
    assert_eq!(piped.stdout.len(), 623_657);
    assert!(piped.stdout.starts_with(br#"{"duration": 262.0"#));
}

#[test]
fn an_output_file_on_a_terminal_is_written_as_usual() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("tracks.json");
    let (shown, status) = on_terminal(&format!(
        "compile examples/paper-table2.mimic -o {}",
        out.display()
    ));
    assert_eq!(status, 0, "{shown}");
    assert_eq!(shown, "");
    assert_eq!(std::fs::metadata(&out).expect("written").len(), 623_657);
}
