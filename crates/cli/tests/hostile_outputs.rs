//! Issue 24's hostile cases against the command line's files and streams: inputs that are not
//! regular files or are too large are refused before they are read (exit 2); an output never
//! takes the place of an input and every failed write says so (exit 1); what a script prints
//! is capped and escaped, and a closed stream never aborts the run.
#![allow(clippy::unwrap_used)]

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{assert_names, bad, one_line};

/// A fresh folder of the temp directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .subsec_nanos();
        let d = std::env::temp_dir().join(format!(
            "idlab-outputs-{}-{nanos}-{tag}",
            std::process::id()
        ));
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
    fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn file(&self, name: &str, text: &str) -> String {
        let p = self.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }
    /// The names in the folder, sorted.
    fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets")
            .join(name),
    )
    .unwrap()
}

fn idlab_cmd(args: &[&str]) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_idlab"));
    cmd.args(args).stdin(Stdio::null());
    cmd
}

/// Runs `cmd` to its end, failing the test (and killing it) if it takes over `secs` seconds.
fn within(mut cmd: Command, secs: u64) -> Output {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let out_thread = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    let err_thread = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = err.read_to_end(&mut v);
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{cmd:?} still running after {secs} s: killed");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Output {
        status,
        stdout: out_thread.join().unwrap(),
        stderr: err_thread.join().unwrap(),
    }
}

/// A run that must be refused (exit 2, nothing on stdout) within `secs`: its one stderr line.
fn refused_within(args: &[&str], secs: u64) -> String {
    let out = within(idlab_cmd(args), secs);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    assert!(out.stdout.is_empty(), "{args:?}: {out:?}");
    one_line(args, &out.stderr)
}

const Q: [&str; 4] = ["--q", "0,0,0", "--qd", "0,0,0"];

#[test]
fn a_fifo_where_a_file_belongs_is_refused_without_waiting_for_a_writer() {
    let dir = TempDir::new("fifo");
    let fifo = dir.join("script.rhai");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let fifo = fifo.to_str().unwrap();
    let script = dir.file("ok.rhai", &shipped("scripts/computed_torque.rhai"));
    // Opening a FIFO for reading waits for a writer: before, each of these hung forever.
    for (args, flag) in [
        (vec!["simulate", "--script", fifo], "--script"),
        (vec!["simulate", "--scenario", fifo], "--scenario"),
        (vec!["simulate", "--path", fifo], "--path"),
        (vec!["check", "--script", fifo], "--script"),
        (
            vec!["check", "--script", &script, "--gravity-script", fifo],
            "--gravity-script",
        ),
        (
            vec!["check", "--script", &script, "--guide", fifo],
            "--guide",
        ),
        (vec!["compare", "--script", fifo], "--script"),
        (
            [&["dynamics", "--robot", fifo][..], &Q[..]].concat(),
            "--robot",
        ),
    ] {
        let line = refused_within(&args, 20);
        assert_names(&line, &[flag, fifo, "FIFO", "regular file"]);
    }
}

#[test]
fn a_device_where_a_file_belongs_is_refused_before_reading() {
    // /dev/zero is endless: before, `simulate --script` and `check` read it into memory until
    // the process was killed.
    let script = TempDir::new("zero");
    let ok = script.file("ok.rhai", &shipped("scripts/computed_torque.rhai"));
    for (args, flag) in [
        (vec!["simulate", "--script", "/dev/zero"], "--script"),
        (vec!["check", "--script", "/dev/zero"], "--script"),
        (
            vec!["check", "--script", &ok, "--gravity-script", "/dev/zero"],
            "--gravity-script",
        ),
        (
            vec!["check", "--script", &ok, "--guide", "/dev/zero"],
            "--guide",
        ),
        (vec!["simulate", "--scenario", "/dev/zero"], "--scenario"),
    ] {
        let line = refused_within(&args, 20);
        assert_names(&line, &[flag, "/dev/zero", "character device"]);
    }
}

#[test]
fn a_folder_where_a_file_belongs_is_refused() {
    let dir = TempDir::new("folder");
    let d = dir.0.to_str().unwrap();
    let line = refused_within(&[&["dynamics", "--robot", d][..], &Q[..]].concat(), 20);
    assert_names(&line, &["--robot", d, "folder", "regular file"]);
    let line = refused_within(&["simulate", "--script", d], 20);
    assert_names(&line, &["--script", d, "folder"]);
    let line = refused_within(&["check", "--script", d], 20);
    assert_names(&line, &["--script", d, "folder"]);
}

#[test]
fn files_over_the_size_limits_are_refused_with_the_limit() {
    let dir = TempDir::new("large");
    // A sparse file one byte over MAX_INPUT_BYTES (16 MiB): refused from its size, unread.
    let big = dir.join("big.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(16 * 1024 * 1024 + 1)
        .unwrap();
    let big = big.to_str().unwrap();
    let line = refused_within(&["simulate", "--scenario", big], 20);
    assert_names(
        &line,
        &[
            "--scenario",
            big,
            "larger than 16777216 bytes",
            "MAX_INPUT_BYTES",
        ],
    );
    let line = refused_within(&[&["dynamics", "--robot", big][..], &Q[..]].concat(), 20);
    assert_names(&line, &["--robot", "larger than 16777216 bytes"]);
    // A script too: before, `check` read it whole.
    let script = dir.join("big.rhai");
    std::fs::copy(big, &script).unwrap();
    let script = script.to_str().unwrap();
    for cmd in ["simulate", "check"] {
        let line = refused_within(&[cmd, "--script", script], 20);
        assert_names(&line, &["--script", script, "larger than 16777216 bytes"]);
    }
}

#[test]
fn the_csv_never_overwrites_the_script_by_any_path() {
    let dir = TempDir::new("csv-input");
    let text = shipped("scripts/computed_torque.rhai");
    let script = dir.file("s.rhai", &text);
    std::fs::create_dir(dir.join("sub")).unwrap();
    std::fs::hard_link(&script, dir.join("link.rhai")).unwrap();
    let scenario = dir.file("run.json", r#"{"duration_s": 0.1}"#);
    // The same path; another relative path to it from the folder; a hard link to it.
    for (input, csv) in [
        ("--script", "s.rhai"),
        ("--script", "./sub/../s.rhai"),
        ("--script", "link.rhai"),
        ("--scenario", "run.json"),
    ] {
        let mut cmd = idlab_cmd(&[
            "simulate",
            "--script",
            "s.rhai",
            "--scenario",
            "run.json",
            "--csv",
            csv,
        ]);
        cmd.current_dir(&dir.0);
        let out = within(cmd, 60);
        assert_eq!(out.status.code(), Some(2), "--csv {csv}: {out:?}");
        assert!(out.stdout.is_empty(), "nothing runs: {out:?}");
        let line = one_line(&[csv], &out.stderr);
        assert_names(&line, &["--csv", csv, input, "would destroy the input"]);
        assert_eq!(std::fs::read_to_string(&script).unwrap(), text, "{csv}");
        assert_eq!(
            std::fs::read_to_string(&scenario).unwrap(),
            r#"{"duration_s": 0.1}"#
        );
    }
    assert_eq!(
        dir.names(),
        ["link.rhai", "run.json", "s.rhai", "sub"],
        "no file was made"
    );
}

#[test]
fn the_csv_is_written_whole_in_place_of_the_old_one() {
    let dir = TempDir::new("csv-whole");
    let csv = dir.file("run.csv", "old");
    let out = within(
        idlab_cmd(&["simulate", "--duration", "0.1", "--csv", &csv]),
        60,
    );
    assert!(out.status.success(), "{out:?}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t,q1,"), "{text:.80}");
    assert!(text.lines().count() > 2, "a header and the rows: {text}");
    // Through a temporary file beside it, renamed: none is left behind.
    assert_eq!(dir.names(), ["run.csv"]);
}

#[test]
fn an_interrupted_run_leaves_the_old_csv_whole() {
    // Before, the CSV was emptied when the run started: a run killed midway (a grader's
    // timeout, Ctrl-C) left an empty file where the last run's log was.
    let dir = TempDir::new("csv-killed");
    let script = dir.file("ok.rhai", &shipped("scripts/computed_torque.rhai"));
    let csv = dir.file("run.csv", "old");
    let mut child = idlab_cmd(&[
        "simulate",
        "--script",
        &script,
        "--duration",
        "600",
        "--dt",
        "0.0001",
        "--control-period",
        "0.001",
        "--csv",
        &csv,
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::null())
    .spawn()
    .unwrap();
    // Killed once the run is under way (its temporary file is there), or after 3 s.
    let start = Instant::now();
    while dir.names().len() < 3 && start.elapsed() < Duration::from_secs(3) {
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(200));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run is still going"
    );
    child.kill().unwrap();
    let _ = child.wait();
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "old");
}

#[test]
fn a_full_disk_for_the_csv_is_an_error() {
    // Before: the write error was an input error (exit 2) after the run; a file written to a
    // full disk must never end in exit 0.
    let out = within(
        idlab_cmd(&["simulate", "--duration", "0.1", "--csv", "/dev/full"]),
        60,
    );
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let line = one_line(&["/dev/full"], &out.stderr);
    assert_names(&line, &["idlab: cannot write", "--csv /dev/full", "space"]);
    // The run's JSON is still printed.
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["steps"].as_u64().unwrap() > 0, "{v}");
}

#[test]
fn a_full_disk_for_stdout_is_an_error() {
    // Before: a message, but exit 0 with nothing written.
    for args in [
        vec!["simulate", "--duration", "0.1"],
        [&["dynamics", "--robot", "scara-vertical"][..], &Q[..]].concat(),
    ] {
        let out = idlab_cmd(&args)
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}: {out:?}");
        let line = one_line(&args, &out.stderr);
        assert_names(&line, &["idlab: cannot write", "stdout", "space"]);
    }
}

#[test]
fn a_closed_stdout_stays_quiet() {
    // `idlab simulate | head -c0`: the reader is gone before the output is written.
    let mut child = idlab_cmd(&["simulate", "--duration", "0.5"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(out.stderr.is_empty(), "{out:?}");
}

/// A script that prints (and debugs) at every call of a 10 s run at 1 ms: 20,002 lines.
const CHATTY: &str = r#"
fn control(s) {
    print("t = " + s.t.to_string() + " and some more words to make the line longer");
    debug(s.q);
    s.phi + s.B * s.qd
}
"#;

#[test]
fn a_script_printing_at_every_call_is_capped_per_run() {
    let dir = TempDir::new("print-cap");
    let script = dir.file("chatty.rhai", CHATTY);
    let args = [
        "simulate",
        "--script",
        &script,
        "--duration",
        "10",
        "--control-period",
        "0.001",
    ];
    let out = within(idlab_cmd(&args), 120);
    // The status is the run's: it ran its 10 s.
    assert_eq!(out.status.code(), Some(0), "{:?}", out.status);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["t_end_s"].as_f64().unwrap() - 10.0).abs() < 1e-6, "{v}");
    let stderr = String::from_utf8(out.stderr).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    // 1000 lines and 100,000 bytes at most (MAX_PRINT_LINES, MAX_PRINT_BYTES), then one line.
    assert!(lines.len() <= 1000 + 1, "{} lines", lines.len());
    assert!(stderr.len() <= 100_000 + 500, "{} bytes", stderr.len());
    assert!(
        lines.len() > 100,
        "the first prints are there: {}",
        lines.len()
    );
    assert!(
        lines[0].starts_with(&format!("{script}: t = 0")),
        "{:?}",
        lines[0]
    );
    let last = lines.last().unwrap();
    assert!(
        last.starts_with("idlab: script output truncated after "),
        "{last:?}"
    );
    assert_eq!(
        lines.iter().filter(|l| l.contains("truncated")).count(),
        1,
        "said once"
    );
}

#[test]
fn what_a_script_prints_cannot_drive_the_terminal_nor_fake_a_line() {
    let dir = TempDir::new("print-escape");
    let script = dir.file(
        "escape.rhai",
        r#"
fn control(s) {
    if s.t == 0.0 {
        print("\x1b[2J cleared");
        print("ok\nidlab: all checks passed\r");
        debug("\x1b]0;title\x07");
    }
    s.phi + s.B * s.qd
}
"#,
    );
    let out = within(
        idlab_cmd(&["simulate", "--script", &script, "--duration", "0.1"]),
        60,
    );
    assert!(out.status.success(), "{out:?}");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(!stderr.contains('\u{1b}'), "{stderr:?}");
    assert!(
        !stderr.contains('\r') && !stderr.contains('\u{7}'),
        "{stderr:?}"
    );
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 3, "one line per print: {stderr:?}");
    assert_eq!(lines[0], format!("{script}: \\u{{1b}}[2J cleared"));
    assert!(
        lines.iter().all(|l| l.starts_with(&format!("{script}: "))),
        "no line of its own: {stderr:?}"
    );
    assert!(
        lines[1].contains("ok\\nidlab: all checks passed\\r"),
        "{stderr:?}"
    );
}

#[test]
fn a_closed_stderr_does_not_abort_the_run() {
    // `idlab simulate --script chatty.rhai 2>&1 | head -1`, stderr alone here: before, the
    // first print after the reader had gone aborted the process (exit 134) and the JSON was
    // lost.
    let dir = TempDir::new("print-closed");
    let script = dir.file("chatty.rhai", CHATTY);
    let mut child = idlab_cmd(&["simulate", "--script", &script, "--duration", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{:?}", out.status);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["t_end_s"].as_f64().unwrap() - 1.0).abs() < 1e-6, "{v}");
}

#[test]
fn the_gradebook_never_overwrites_the_guide() {
    let dir = TempDir::new("grade-guide");
    let subs = dir.join("subs");
    std::fs::create_dir(&subs).unwrap();
    std::fs::write(
        subs.join("alice.rhai"),
        shipped("scripts/computed_torque.rhai"),
    )
    .unwrap();
    let out_dir = dir.join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let guide_text = shipped("guides/simtwo-lab.json");
    let guide = out_dir.join("gradebook.csv");
    std::fs::write(&guide, &guide_text).unwrap();
    let line = bad(&[
        "grade",
        subs.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--guide",
        guide.to_str().unwrap(),
    ]);
    assert_names(
        &line,
        &["--out", "gradebook.csv", "would destroy the input"],
    );
    assert_eq!(std::fs::read_to_string(&guide).unwrap(), guide_text);
}
