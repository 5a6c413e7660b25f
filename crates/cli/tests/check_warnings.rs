//! `idlab check` lists the script's warnings (what compiles but is most likely a mistake, as
//! `7/10`, which is 0 in integer arithmetic) with file, line and column, in its markdown, JSON
//! and Gradescope outputs; a script without any lists none.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use serde_json::Value;

/// The solution with an integer division on line 2 (column 16) and `^` on line 3 (column 20);
/// neither changes what it commands.
const WARNED: &str = "fn control(s) {
    let zeta = 7/10;
    let unused = 6 ^ 3;
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
";

const DIVISION: &str = "7/10 is 0 in integer arithmetic; write 7.0/10.0";
const XOR: &str = "`^` is XOR in Rhai (integers only), not a power: use `**` for powers, as in \
                   x ** 2";

fn check(args: &[&str]) -> String {
    let out = idlab(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {out:?}");
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn check_lists_the_warnings_in_every_format() {
    let script = TempFile::new("warned.rhai", WARNED);
    let file = script.path();
    let markdown = check(&["check", "--script", file]);
    let listed = format!(
        "Warnings (the script runs, but these are most likely mistakes):\n\n\
         - {file}:2:16: warning: {DIVISION}\n\
         - {file}:3:20: warning: {XOR}\n"
    );
    assert!(markdown.contains(&listed), "{markdown}");

    let json: Value = serde_json::from_str(&check(&["check", "--script", file, "--json"])).unwrap();
    assert_eq!(
        json["warnings"],
        serde_json::json!([
            { "file": file, "line": 2, "col": 16, "message": DIVISION },
            { "file": file, "line": 3, "col": 20, "message": XOR },
        ])
    );
    assert_eq!(json["passed"], true, "a warning fails no check");

    let results: Value = serde_json::from_str(&check(&[
        "check",
        "--script",
        file,
        "--format",
        "gradescope",
    ]))
    .unwrap();
    let output = results["output"].as_str().unwrap();
    assert!(
        output.ends_with(&format!(
            "\nWarnings (the script runs, but these are most likely mistakes):\n\
             {file}:2:16: warning: {DIVISION}\n\
             {file}:3:20: warning: {XOR}"
        )),
        "{output}"
    );
}

#[test]
fn a_script_without_warnings_lists_none() {
    let file = format!(
        "{}/../../assets/scripts/computed_torque.rhai",
        env!("CARGO_MANIFEST_DIR")
    );
    let markdown = check(&["check", "--script", &file]);
    assert!(!markdown.contains("Warnings"), "{markdown}");
    let json: Value =
        serde_json::from_str(&check(&["check", "--script", &file, "--json"])).unwrap();
    assert_eq!(json["warnings"], serde_json::json!([]));
}
