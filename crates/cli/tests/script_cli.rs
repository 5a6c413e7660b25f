//! `idlab simulate --script` and `idlab check --script` end to end: a script gives the built-in
//! controller's JSON and CSV to 1e-9; its errors exit 2 (before the run) or 1 (during it);
//! the guide's checks pass the shipped solution and fail the starting point.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use serde_json::Value;

/// How close a script's run must be to the built-in's.
const SAME_RUN: f64 = 1e-9;

/// The issue's example, as written.
const EXAMPLE: &str = r#"
fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
"#;

fn shipped(name: &str) -> String {
    format!("{}/../../assets/scripts/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn assert_same_metrics(built_in: &Value, script: &Value) {
    assert_eq!(built_in["steps"], script["steps"]);
    assert_eq!(built_in["log_rows"], script["log_rows"]);
    assert_eq!(built_in["control_period_s"], script["control_period_s"]);
    for key in ["final_error", "rms_error", "max_abs_error", "max_abs_u"] {
        let (a, b) = (vector(built_in, key), vector(script, key));
        for k in 0..3 {
            assert!(
                (a[k] - b[k]).abs() <= SAME_RUN,
                "{key}[{k}]: built-in {} script {}",
                a[k],
                b[k]
            );
        }
    }
    if let Some(p) = built_in["path_rms_error_m"].as_f64() {
        assert!((p - path_rms(script)).abs() <= SAME_RUN);
    }
}

#[test]
fn the_shipped_solution_gives_the_built_in_runs_json() {
    let file = shipped("computed_torque.rhai");
    for flags in [
        vec![],
        vec![
            "--robot",
            "scara-horizontal",
            "--trajectory",
            "circle:0.6,0.2,0.15,4",
        ],
        vec![
            "--control-period",
            "0.01",
            "--wn",
            "8,3,5",
            "--duration",
            "2",
        ],
    ] {
        let mut built_in = vec!["simulate", "--controller", "computed-torque"];
        built_in.extend(&flags);
        let mut scripted = vec!["simulate", "--script", &file];
        scripted.extend(&flags);
        let (a, b) = (ok_json(&built_in), ok_json(&scripted));
        assert_same_metrics(&a, &b);
        assert_eq!(b["controller"], "script");
        assert_eq!(b["script"], file.as_str());
    }
}

#[test]
fn the_issues_example_gives_the_built_in_run_and_the_same_csv() {
    let script = TempFile::new("example.rhai", EXAMPLE);
    let (csv_a, csv_b) = (TempFile::empty("a.csv"), TempFile::empty("b.csv"));
    let a = ok_json(&["simulate", "--csv", csv_a.path()]);
    let b = ok_json(&["simulate", "--script", script.path(), "--csv", csv_b.path()]);
    assert_same_metrics(&a, &b);
    let (ta, tb) = (
        std::fs::read_to_string(&csv_a.0).unwrap(),
        std::fs::read_to_string(&csv_b.0).unwrap(),
    );
    let (la, lb): (Vec<&str>, Vec<&str>) = (ta.lines().collect(), tb.lines().collect());
    assert_eq!(la.len(), lb.len());
    assert_eq!(la[0], lb[0], "the same header");
    for (ra, rb) in la.iter().zip(&lb).skip(1) {
        let parse = |r: &str| -> Vec<f64> { r.split(',').map(|x| x.parse().unwrap()).collect() };
        for (x, y) in parse(ra).iter().zip(parse(rb)) {
            assert!((x - y).abs() <= SAME_RUN, "{ra}\n{rb}");
        }
    }
}

#[test]
fn a_script_that_does_not_compile_exits_2_with_file_line_col() {
    let script = TempFile::new("syntax.rhai", "fn control(s) {\n    s.phi +\n}\n");
    let line = bad(&["simulate", "--script", script.path()]);
    assert!(
        line.starts_with(&format!("idlab: {}:3:1: ", script.path())),
        "{line}"
    );
    let script = TempFile::new("unknown.rhai", "fn control(s) {\n    gravity(s.q)\n}\n");
    let line = bad(&["simulate", "--script", script.path()]);
    assert_names(&line, &[":2:5: ", "unknown function gravity"]);
    let script = TempFile::new("nocontrol.rhai", "fn ctrl(s) { s.phi }");
    assert_names(
        &bad(&["simulate", "--script", script.path()]),
        &["fn control(s)"],
    );
    assert_names(
        &bad(&["simulate", "--script", "/nonexistent/x.rhai"]),
        &["--script /nonexistent/x.rhai", "cannot read"],
    );
}

#[test]
fn a_script_that_fails_during_the_run_prints_its_json_with_the_error_and_exits_1() {
    let script = TempFile::new(
        "late.rhai",
        "fn control(s) {\n    if s.t > 1.0 {\n        loop {}\n    }\n    s.phi\n}\n",
    );
    let out = idlab(&["simulate", "--script", script.path()]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let error = v["error"].as_str().unwrap();
    assert!(
        error.starts_with(&format!("{}:3:9: at t = 1.040 s", script.path())),
        "{error}"
    );
    assert!(error.contains("endless loop"), "{error}");
    assert_eq!(v["log_rows"], 26, "the samples before the failed call");
    let line = one_line(&[], &out.stderr);
    assert_eq!(line, format!("idlab: {error}"));
}

fn check(args: &[&str]) -> (Option<i32>, String, String) {
    let mut all = vec!["check"];
    all.extend(args);
    let out = idlab(&all);
    (
        out.status.code(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// The table's rows as (step, result) pairs.
fn results(table: &str) -> Vec<(String, String)> {
    table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| step"))
        .map(|l| {
            let cells: Vec<&str> = l.split(" | ").collect();
            (
                cells[0].trim_start_matches("| ").to_string(),
                cells[cells.len() - 2].to_string(),
            )
        })
        .collect()
}

#[test]
fn check_passes_the_shipped_solution() {
    let (code, stdout, stderr) = check(&[
        "--script",
        &shipped("computed_torque.rhai"),
        "--gravity-script",
        &shipped("gravity.rhai"),
    ]);
    assert_eq!(code, Some(0), "{stdout}{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    let rows = results(&stdout);
    assert_eq!(rows.len(), 13, "{stdout}");
    assert!(rows.iter().all(|(_, r)| r == "pass"), "{stdout}");
    assert!(stdout.contains("13 of 13 checks passed."), "{stdout}");
}

#[test]
fn check_fails_the_starting_point_and_names_the_failed_checks() {
    let (code, stdout, stderr) = check(&["--script", &shipped("starting_point.rhai")]);
    assert_eq!(code, Some(1), "{stdout}{stderr}");
    let failed: Vec<String> = results(&stdout)
        .into_iter()
        .filter(|(_, r)| r == "FAIL")
        .map(|(step, _)| step)
        .collect();
    for step in ["2c", "2d", "3c", "3d", "3e"] {
        assert!(
            failed.contains(&step.to_string()),
            "{step} did not fail:\n{stdout}"
        );
    }
    assert!(stdout.contains("failed: 2c-set-point"), "{stdout}");
    assert!(
        stdout.contains("Step 4 (gravity only) not graded"),
        "{stdout}"
    );
    let line = one_line(&[], stderr.as_bytes());
    assert_names(&line, &["checks failed", "2c-set-point", "3e-beats-pid"]);
}

#[test]
fn check_json_gives_graders_every_number() {
    let (code, stdout, _) = check(&[
        "--script",
        &shipped("computed_torque.rhai"),
        "--gravity-script",
        &shipped("computed_torque.rhai"),
        "--json",
    ]);
    assert_eq!(code, Some(1));
    let v: Value = serde_json::from_str(stdout.trim()).unwrap();
    assert_eq!(v["passed"], false);
    let checks = v["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 13);
    let failed: Vec<&str> = checks
        .iter()
        .filter(|c| c["passed"] == false)
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(failed, ["4-horizontal-stays", "4-vertical-stays"]);
    for c in checks {
        assert!(c["measured"].is_f64() && c["threshold"].is_f64(), "{c}");
        for key in ["step", "name", "comparison", "unit", "note"] {
            assert!(c[key].is_string(), "{key}: {c}");
        }
    }
}

#[test]
fn check_of_a_script_that_does_not_compile_exits_2() {
    let script = TempFile::new("bad.rhai", "fn control(s) { s.phi + }");
    let line = bad(&["check", "--script", script.path()]);
    assert!(
        line.starts_with(&format!("idlab: {}:1:", script.path())),
        "{line}"
    );
    assert_names(&bad(&["check"]), &["--script"]);
}
