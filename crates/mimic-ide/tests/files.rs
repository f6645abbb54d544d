//! What the editor's database may read (spec §4 "What may be read"): only
//! regular files inside the project root or a granted folder, never a
//! blocking open, at most the size limit; the walk up for `mimic.toml`
//! stops at the workspace folder; reads can be left to the caller
//! (deferred), who may time them out.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::Duration;

use mimic_ide::{AnalysisHost, Code, Overrides, ReadError, Settings};

/// A fresh canonical folder under the target directory.
fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("files-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::canonicalize(&dir).unwrap()
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(status.success(), "mkfifo {}", path.display());
}

/// Runs `f` on another thread; fails if it takes more than 10 s (a hang).
fn within_10s<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = send.send(f());
    });
    receive
        .recv_timeout(Duration::from_secs(10))
        .expect("hung for 10 s")
}

/// `code first-line-of-message` of each diagnostic of `path`.
fn diagnostics(host: &AnalysisHost, path: &Path) -> Vec<String> {
    let file = host.file_id(path).unwrap();
    host.snapshot()
        .diagnostics(file)
        .unwrap()
        .into_iter()
        .map(|d| format!("{} {}", d.code, d.message.lines().next().unwrap_or("")))
        .collect()
}

fn with_overrides(overrides: Overrides) -> Settings {
    Settings {
        overrides,
        ..Settings::default()
    }
}

#[test]
fn a_named_pipe_is_an_error_at_once() {
    let dir = temp_dir("fifo");
    mkfifo(&dir.join("fifo.xpr"));
    mkfifo(&dir.join("mimic.toml"));
    let program = dir.join("p.mimic");
    let found = within_10s(move || {
        let mut host = AnalysisHost::new();
        let text = "defxpr smile \"fifo.xpr\";\nmain { smile <in=1,value=1>; }\n";
        host.set_file_text(&program, Arc::from(text));
        let file = host.file_id(&program).unwrap();
        let all = host.snapshot().diagnostics(file).unwrap();
        let at = (all.iter())
            .find(|d| d.code == Code::NotRegularFile && d.range != (0, 0))
            .map(|d| &text[d.range.0 as usize..d.range.1 as usize]);
        (diagnostics(&host, &program), at.map(str::to_owned))
    });
    let (codes, at) = found;
    assert!(
        codes.contains(
            &"E0406 cannot read `fifo.xpr`: not a regular file (a named pipe (FIFO))".to_owned()
        ),
        "{codes:?}"
    );
    assert!(
        codes.iter().any(|c| c.starts_with("E0406 ")
            && c.ends_with(
                "mimic.toml: cannot read the project file: not a regular file (a named pipe (FIFO))"
            )),
        "{codes:?}"
    );
    assert_eq!(at.as_deref(), Some("\"fifo.xpr\""));
}

#[test]
fn files_outside_the_project_get_no_input_and_the_same_words() {
    let dir = temp_dir("outside");
    let program = dir.join("p.mimic");
    let text = "defxpr a \"/dev/zero\";\ndefxpr b \"/etc/passwd\";\ndefxpr c \"/etc/nope-404\";\n\
                defxpr d \"../outside.xpr\";\nmain { a; b; c; d; }\n";
    std::fs::write(dir.parent().unwrap().join("outside.xpr"), "jaw 1\n").unwrap();
    let mut host = AnalysisHost::new();
    host.set_file_text(&program, Arc::from(text));
    let codes = diagnostics(&host, &program);
    let outside: Vec<&String> = codes.iter().filter(|c| c.starts_with("E0405")).collect();
    assert_eq!(
        outside,
        [
            "E0405 cannot read `/dev/zero`: outside the project root",
            "E0405 cannot read `/etc/passwd`: outside the project root",
            "E0405 cannot read `/etc/nope-404`: outside the project root",
            "E0405 cannot read `../outside.xpr`: outside the project root",
        ]
    );
    // Never opened: the host has no input for any of them.
    for path in ["/dev/zero", "/etc/passwd", "/etc/nope-404"] {
        assert_eq!(host.file_id(Path::new(path)), None, "{path}");
    }
    assert_eq!(
        host.file_id(&dir.parent().unwrap().join("outside.xpr")),
        None
    );
}

#[test]
fn a_grant_opens_a_folder_and_the_size_limit_applies() {
    let base = temp_dir("grant");
    let (project, shared) = (base.join("project"), base.join("shared"));
    std::fs::create_dir_all(&project).unwrap();
    std::fs::create_dir_all(&shared).unwrap();
    std::fs::write(shared.join("smile.xpr"), "jaw 0.5\n").unwrap();
    std::fs::write(project.join("big.xpr"), "jaw 0.5 # 21 bytes..\n").unwrap();
    let program = project.join("p.mimic");
    let text = "defxpr smile \"../shared/smile.xpr\";\ndefxpr big \"big.xpr\";\n\
                main { smile <in=1,value=1>; big <in=1,value=1>; }\n";
    let mut host = AnalysisHost::new();
    host.set_workspace_folders(std::slice::from_ref(&project));
    host.set_file_text(&program, Arc::from(text));
    assert_eq!(
        diagnostics(&host, &program),
        ["E0405 cannot read `../shared/smile.xpr`: outside the project root"]
    );
    // Relative to the workspace folder.
    host.set_settings(with_overrides(Overrides {
        allow_read: vec![PathBuf::from("../shared")],
        max_file_bytes: Some(20),
        ..Overrides::default()
    }));
    assert_eq!(
        diagnostics(&host, &program),
        ["E0407 cannot read `big.xpr`: the file has 21 bytes, more than the limit of 20 bytes"]
    );
    host.set_settings(with_overrides(Overrides {
        allow_read: vec![PathBuf::from("../nope")],
        ..Overrides::default()
    }));
    let codes = diagnostics(&host, &program);
    assert!(
        codes
            .iter()
            .any(|c| c.starts_with("E0701 the `allowRead` setting: ")
                && c.contains("no such folder")),
        "{codes:?}"
    );
}

#[test]
fn the_walk_up_for_the_project_file_stops_at_the_workspace_folder() {
    let outer = temp_dir("ceiling");
    let inner = outer.join("inner");
    std::fs::create_dir_all(&inner).unwrap();
    std::fs::write(outer.join("mimic.toml"), "profile = \"nope\"\n").unwrap();
    let program = inner.join("p.mimic");
    let text = "main { jaw <in=1,value=1>; }\n";
    let mut host = AnalysisHost::new();
    host.set_file_text(&program, Arc::from(text));
    let codes = diagnostics(&host, &program);
    assert!(codes.iter().any(|c| c.starts_with("E0701")), "{codes:?}");
    host.set_workspace_folders(std::slice::from_ref(&inner));
    assert_eq!(diagnostics(&host, &program), Vec::<String>::new());
    // The `root` setting bounds it too, and becomes the project root.
    host.set_workspace_folders(&[]);
    host.set_settings(with_overrides(Overrides {
        root: Some(inner.clone()),
        ..Overrides::default()
    }));
    assert_eq!(diagnostics(&host, &program), Vec::<String>::new());
}

#[test]
fn the_project_file_that_applies_sets_the_root() {
    let base = temp_dir("root");
    let sub = base.join("sub");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(base.join("smile.xpr"), "jaw 0.5\n").unwrap();
    let program = sub.join("p.mimic");
    let text = "defxpr smile \"../smile.xpr\";\nmain { smile <in=1,value=1>; }\n";
    let mut host = AnalysisHost::new();
    host.set_workspace_folders(std::slice::from_ref(&base));
    host.set_file_text(&program, Arc::from(text));
    assert_eq!(
        diagnostics(&host, &program),
        ["E0405 cannot read `../smile.xpr`: outside the project root"]
    );
    // A project file above the program makes its folder the root.
    std::fs::write(base.join("mimic.toml"), "").unwrap();
    host.file_changed_on_disk(&base.join("mimic.toml"));
    assert_eq!(diagnostics(&host, &program), Vec::<String>::new());
    std::fs::remove_file(base.join("mimic.toml")).unwrap();
    host.file_changed_on_disk(&base.join("mimic.toml"));
    assert_eq!(
        diagnostics(&host, &program),
        ["E0405 cannot read `../smile.xpr`: outside the project root"]
    );
}

#[test]
fn deferred_reads_wait_for_their_results_and_a_timeout_is_an_error() {
    let dir = temp_dir("deferred");
    std::fs::write(dir.join("smile.xpr"), "jaw 0.5\n").unwrap();
    let program = dir.join("p.mimic");
    let text = "defxpr smile \"smile.xpr\";\nmain { smile <in=1,value=1>; }\n";
    let mut host = AnalysisHost::new();
    host.set_deferred_reads(true);
    host.set_workspace_folders(std::slice::from_ref(&dir));
    let file = host.set_file_text(&program, Arc::from(text));
    assert!(host.snapshot().is_waiting(file).unwrap());
    let reads = host.take_disk_reads();
    let names: Vec<String> = (reads.iter())
        .map(|r| r.path().file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["mimic.toml", "smile.xpr"]);
    // An edit that keeps the `defxpr` paths reads nothing again.
    host.set_file_text(&program, Arc::from(format!("{text}// more\n")));
    assert!(host.take_disk_reads().is_empty());
    for read in &reads {
        let result = if read.path().ends_with("smile.xpr") {
            Err(ReadError::TimedOut {
                after: Duration::from_secs(2),
            })
        } else {
            read.read()
        };
        host.finish_disk_read(read, result);
    }
    assert!(!host.snapshot().is_waiting(file).unwrap());
    assert_eq!(
        diagnostics(&host, &program),
        ["E0408 cannot read `smile.xpr`: reading timed out after 2 s"]
    );
    // The file watcher asks again; a stale result is dropped.
    host.file_changed_on_disk(&dir.join("smile.xpr"));
    let again = host.take_disk_reads();
    assert_eq!(again.len(), 1);
    let stale = &reads[1];
    host.finish_disk_read(stale, Err(ReadError::Missing));
    assert!(host.snapshot().is_waiting(file).unwrap());
    host.finish_disk_read(&again[0], again[0].read());
    assert!(!host.snapshot().is_waiting(file).unwrap());
    assert_eq!(diagnostics(&host, &program), Vec::<String>::new());
}

const STUDIO: &str = "[parameters.smile]\nmin = 0\nmax = 1\n";

#[test]
fn a_profile_given_by_path_is_read_under_the_rules() {
    let dir = temp_dir("profile");
    std::fs::create_dir_all(dir.join("faces")).unwrap();
    std::fs::write(dir.join("faces/studio.toml"), STUDIO).unwrap();
    let program = dir.join("p.mimic");
    let text = "main { smile <in=1,value=0.5>; frown <in=1,value=1>; }\n";
    let unknown_frown = |codes: &[String]| {
        codes.len() == 1 && codes[0].starts_with("E0101 ") && codes[0].contains("frown")
    };
    // Named by the project file, relative to its folder.
    std::fs::write(dir.join("mimic.toml"), "profile = \"faces/studio.toml\"\n").unwrap();
    let mut host = AnalysisHost::new();
    host.set_workspace_folders(std::slice::from_ref(&dir));
    host.set_file_text(&program, Arc::from(text));
    let codes = diagnostics(&host, &program);
    assert!(unknown_frown(&codes), "{codes:?}");
    // Named by the setting, relative to the workspace folder.
    std::fs::remove_file(dir.join("mimic.toml")).unwrap();
    host.file_changed_on_disk(&dir.join("mimic.toml"));
    assert_eq!(diagnostics(&host, &program), Vec::<String>::new());
    host.set_settings(with_overrides(Overrides {
        profile: Some("faces/studio.toml".into()),
        ..Overrides::default()
    }));
    let codes = diagnostics(&host, &program);
    assert!(unknown_frown(&codes), "{codes:?}");
    // A profile file outside the project is never read.
    host.set_settings(with_overrides(Overrides {
        profile: Some("/etc/passwd.toml".into()),
        ..Overrides::default()
    }));
    let codes = diagnostics(&host, &program);
    assert!(
        codes
            .iter()
            .any(|c| c.starts_with("E0701 the `profile` setting: ")
                && c.contains("outside the project root")),
        "{codes:?}"
    );
    assert_eq!(host.file_id(Path::new("/etc/passwd.toml")), None);
    // A project file naming one outside: its read error's code.
    host.set_settings(Settings::default());
    std::fs::write(dir.join("mimic.toml"), "profile = \"../studio.toml\"\n").unwrap();
    host.file_changed_on_disk(&dir.join("mimic.toml"));
    let toml = host.file_id(&dir.join("mimic.toml")).unwrap();
    let codes: Vec<String> = (host.snapshot().diagnostics(toml).unwrap().iter())
        .map(|d| format!("{} {}", d.code, d.message))
        .collect();
    assert!(
        codes.len() == 1
            && codes[0].starts_with("E0405 ")
            && codes[0].contains("outside the project root"),
        "{codes:?}"
    );
}

#[test]
fn a_grant_reaches_the_profile_file_a_project_file_names() {
    let base = temp_dir("profile-grant");
    let (project, shared) = (base.join("project"), base.join("shared"));
    std::fs::create_dir_all(&project).unwrap();
    std::fs::create_dir_all(&shared).unwrap();
    std::fs::write(shared.join("studio.toml"), STUDIO).unwrap();
    std::fs::write(
        project.join("mimic.toml"),
        "profile = \"../shared/studio.toml\"\n",
    )
    .unwrap();
    let program = project.join("p.mimic");
    let mut host = AnalysisHost::new();
    host.set_workspace_folders(std::slice::from_ref(&project));
    host.set_file_text(&program, Arc::from("main { frown <in=1,value=1>; }\n"));
    let toml = project.join("mimic.toml");
    let codes = diagnostics(&host, &toml);
    assert!(
        codes.len() == 1 && codes[0].starts_with("E0405 "),
        "{codes:?}"
    );
    host.set_settings(with_overrides(Overrides {
        allow_read: vec![PathBuf::from("../shared")],
        ..Overrides::default()
    }));
    assert_eq!(diagnostics(&host, &toml), Vec::<String>::new());
    let codes = diagnostics(&host, &program);
    assert!(
        codes.len() == 1 && codes[0].starts_with("E0101 ") && codes[0].contains("frown"),
        "{codes:?}"
    );
}
