//! Golden runs through the command line: `idlab simulate --csv` of the lab's set point and
//! circle must write the very bytes whose hashes `crates/core/tests/golden_runs.txt` keeps (the
//! core's test hashes the same runs built as scenarios, and the RotUp run, which has no flag).
#![allow(clippy::unwrap_used)]

mod common;

use common::{ok_json, TempFile};

const GOLDEN: &str = include_str!("../../core/tests/golden_runs.txt");

/// FNV-1a, 64 bits (as the core's golden test).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn golden(name: &str) -> u64 {
    let line = GOLDEN
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name))
        .unwrap_or_else(|| panic!("golden_runs.txt has no line for {name}"));
    u64::from_str_radix(line.split_whitespace().nth(1).unwrap(), 16).unwrap()
}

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
