//! Golden runs through the command line: `idlab simulate --csv` of the lab's set point and
//! circle must write the very bytes whose hashes `crates/core/tests/golden_runs.txt` keeps (the
//! core's test hashes the same runs built as scenarios, and the RotUp run, which has no flag).
#![allow(clippy::unwrap_used)]

mod common;

use common::{ok_json, TempFile};

#[path = "../../core/tests/golden/hash.rs"]
mod hash;

use hash::{fnv1a, golden};

fn assert_golden_csv(name: &str, flags: &[&str]) {
    let csv = TempFile::empty(name);
    let mut args = vec!["simulate", "--csv", csv.path()];
    args.extend_from_slice(flags);
    let summary = ok_json(&args);
    assert!(summary.get("error").is_none(), "{name}: {summary}");
    let bytes = std::fs::read(&csv.0).unwrap();
    let rows = bytes.iter().filter(|&&b| b == b'\n').count();
    assert!(rows > 100, "{name}: only {rows} lines of log");
    let got = fnv1a(&bytes);
    assert_eq!(
        got,
        golden(name),
        "idlab simulate --csv {flags:?} changed its log ({rows} lines, {} bytes). If that is \
         meant, put `{name} {got:016x}` in crates/core/tests/golden_runs.txt (the core's test \
         must then agree) and say why in the commit",
        bytes.len()
    );
}

#[test]
fn set_point() {
    assert_golden_csv("set-point", &[]);
}

#[test]
fn circle() {
    assert_golden_csv(
        "circle",
        &["--trajectory", "circle:0.6,0.2,0.15,4", "--duration", "8"],
    );
}
