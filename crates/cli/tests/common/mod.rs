//! Helpers shared by the command-line tests: run the built binary, read its one JSON object
//! or its one stderr line, and make temporary files.
#![allow(dead_code, clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;

/// The per-joint metrics `idlab simulate` prints, each an array of one value per joint.
pub const PER_JOINT: [&str; 6] = [
    "final_error",
    "rms_error",
    "max_abs_error",
    "settling_time_s",
    "max_abs_u",
    "saturated_s",
];

pub fn idlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_idlab"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs a command that must succeed and returns its one JSON object.
pub fn ok_json(args: &[&str]) -> Value {
    let out = idlab(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?} failed: {stderr}");
    assert!(stderr.is_empty(), "{args:?} wrote to stderr: {stderr}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        stdout.trim_end().lines().count(),
        1,
        "one JSON object on one line: {stdout}"
    );
    let v: Value = serde_json::from_str(&stdout).unwrap();
    assert!(v.is_object(), "{v}");
    v
}

/// Runs a command that must fail with status 2 and returns its single stderr line.
pub fn bad(args: &[&str]) -> String {
    let out = idlab(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    assert!(
        out.stdout.is_empty(),
        "{args:?}: nothing on stdout: {out:?}"
    );
    one_line(args, &out.stderr)
}

pub fn one_line(args: &[&str], stderr: &[u8]) -> String {
    let stderr = String::from_utf8(stderr.to_vec()).unwrap();
    assert!(stderr.ends_with('\n'), "{stderr:?}");
    let body = stderr.strip_suffix('\n').unwrap();
    assert!(
        !body.contains('\n'),
        "{args:?}: exactly one line on stderr, got {stderr:?}"
    );
    assert!(!body.trim().is_empty(), "{args:?}: empty stderr line");
    body.to_string()
}

pub fn assert_names(line: &str, words: &[&str]) {
    for w in words {
        assert!(line.contains(w), "{line:?} does not name {w:?}");
    }
}

pub fn vector(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

pub fn path_rms(v: &Value) -> f64 {
    v["path_rms_error_m"]
        .as_f64()
        .unwrap_or_else(|| panic!("no path_rms_error_m: {v}"))
}

/// A file in the temp directory with a name no other test (or run) uses; removed on drop.
pub struct TempFile(pub PathBuf);

impl TempFile {
    pub fn new(tag: &str, contents: &str) -> TempFile {
        let f = TempFile::empty(tag);
        std::fs::write(&f.0, contents).unwrap();
        f
    }
    /// A fresh name; the file does not exist yet.
    pub fn empty(tag: &str) -> TempFile {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .subsec_nanos();
        TempFile(std::env::temp_dir().join(format!(
            "idlab-cli-test-{}-{n}-{nanos}-{tag}",
            std::process::id()
        )))
    }
    pub fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}
