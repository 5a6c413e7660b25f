//! `idlab compare --script A --script B` (and `--controller NAME`) end to end: each column's
//! numbers are `idlab simulate`'s for the same settings (exactly in `--json`, to the digits shown
//! in the table), a script and the built-in controller it mirrors agree, and a bad script is
//! named FILE:LINE:COL with exit status 2 before anything runs.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use serde_json::Value;

fn shipped(name: &str) -> String {
    format!("{}/../../assets/scripts/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A scenario file from `simulate --print-scenario` with these flags.
fn scenario_file(flags: &[&str]) -> TempFile {
    let mut args = vec!["simulate", "--print-scenario"];
    args.extend(flags);
    let out = idlab(&args);
    assert!(out.status.success(), "{out:?}");
    TempFile::new("scenario.json", &String::from_utf8(out.stdout).unwrap())
}

/// `simulate --scenario FILE` with the script (or the controller) of one column.
fn simulate(scenario: &str, column: &(&str, String)) -> Value {
    let (flag, value) = column;
    ok_json(&["simulate", "--scenario", scenario, flag, value])
}

fn columns() -> Vec<(&'static str, String)> {
    vec![
        ("--script", shipped("computed_torque.rhai")),
        ("--script", shipped("pd_gravity.rhai")),
        ("--controller", String::from("pid")),
    ]
}

fn compare_args<'a>(scenario: &'a str, cols: &'a [(&'static str, String)]) -> Vec<&'a str> {
    let mut args = vec!["compare", "--scenario", scenario];
    for (flag, value) in cols {
        args.push(flag);
        args.push(value);
    }
    args
}

#[test]
fn the_json_runs_are_simulates_runs() {
    let file = scenario_file(&["--trajectory", "circle:0.6,0.2,0.15,4", "--duration", "2"]);
    let cols = columns();
    let mut args = compare_args(file.path(), &cols);
    args.push("--json");
    let v = ok_json(&args);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3, "{v}");
    for (run, col) in runs.iter().zip(&cols) {
        let sim = simulate(file.path(), col);
        for key in PER_JOINT {
            assert_eq!(run[key], sim[key], "{col:?} {key}");
        }
        assert_eq!(run["steps"], sim["steps"], "{col:?}");
        assert_eq!(run["path_rms_error_m"], sim["path_rms_error_m"], "{col:?}");
        assert_eq!(run["control_period_s"], sim["control_period_s"], "{col:?}");
        assert_eq!(run["controller"], sim["controller"], "{col:?}");
    }
    // The columns differ: the PID is not computed torque.
    assert_ne!(runs[0]["rms_error"], runs[2]["rms_error"]);
}

/// The numbers of one table cell ("1.23, -0.500, 4.0e-5"), each with half its last digit.
fn cell_numbers(cell: &str) -> Vec<Option<(f64, f64)>> {
    cell.split(", ")
        .map(|s| {
            let s = s.trim();
            if s == "-" {
                return None;
            }
            let x: f64 = s
                .parse()
                .unwrap_or_else(|_| panic!("{s:?} is not a number"));
            let half = match s.split_once('e') {
                Some((m, e)) => {
                    let decimals = m.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
                    0.5 * 10f64.powi(e.parse::<i32>().unwrap() - decimals)
                }
                None if s == "0" => 1e-9,
                None => {
                    let decimals = s.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
                    0.5 * 10f64.powi(-decimals)
                }
            };
            Some((x, half * 1.000001))
        })
        .collect()
}

#[test]
fn the_tables_numbers_are_simulates_to_the_digits_shown() {
    let file = scenario_file(&["--robot", "scara-horizontal", "--duration", "1.5"]);
    let cols = columns();
    let out = idlab(&compare_args(file.path(), &cols));
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    let sims: Vec<Value> = cols.iter().map(|c| simulate(file.path(), c)).collect();
    // Revolute, revolute, prismatic: deg, deg, mm for the errors.
    let units = [
        180.0 / std::f64::consts::PI,
        180.0 / std::f64::consts::PI,
        1e3,
    ];
    let rows = [
        ("final error", "final_error", true),
        ("RMS error", "rms_error", true),
        ("max error", "max_abs_error", true),
        ("settling (s)", "settling_time_s", false),
        ("max \\|u\\|", "max_abs_u", false),
        ("saturated (s)", "saturated_s", false),
    ];
    for (name, key, angles) in rows {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no row {name:?} in\n{text}"));
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").skip(1).collect();
        assert_eq!(cells.len(), cols.len(), "{line}");
        for (cell, sim) in cells.iter().zip(&sims) {
            let got = cell_numbers(cell);
            let want = sim[key].as_array().unwrap();
            assert_eq!(got.len(), want.len(), "{line}");
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                match (g, w.as_f64()) {
                    (None, None) => {}
                    (Some((x, half)), Some(w)) => {
                        let w = if angles { w * units[k] } else { w };
                        assert!(
                            (x - w).abs() <= *half,
                            "{name}[{k}]: table {x}, simulate {w}"
                        );
                    }
                    _ => panic!("{name}[{k}]: table {cell:?}, simulate {w}"),
                }
            }
        }
    }
}

#[test]
fn a_script_against_its_built_in_controller_is_the_same_run() {
    let file = scenario_file(&["--duration", "2"]);
    let cols = vec![
        ("--script", shipped("computed_torque.rhai")),
        ("--controller", String::from("computed-torque")),
    ];
    let mut args = compare_args(file.path(), &cols);
    args.push("--json");
    let v = ok_json(&args);
    let runs = v["runs"].as_array().unwrap();
    for key in ["final_error", "rms_error", "max_abs_error", "max_abs_u"] {
        let (a, b) = (vector(&runs[0], key), vector(&runs[1], key));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-9, "{key}: script {x}, built-in {y}");
        }
    }
}

#[test]
fn a_bad_script_names_file_line_col_and_exits_2_before_any_run() {
    let script = TempFile::new("broken.rhai", "fn control(s) {\n    s.phi +\n}\n");
    let good = shipped("computed_torque.rhai");
    let line = bad(&["compare", "--script", &good, "--script", script.path()]);
    assert!(
        line.starts_with(&format!("idlab: {}:3:1: ", script.path())),
        "{line}"
    );
    let line = bad(&[
        "compare",
        "--script",
        "/nonexistent/a.rhai",
        "--controller",
        "pid",
    ]);
    assert_names(&line, &["--script /nonexistent/a.rhai", "cannot read"]);
    assert_names(&bad(&["compare", "--json"]), &["--script", "--controller"]);
    assert_names(
        &bad(&["compare", "--controller", "pid", "--duration", "0"]),
        &["--duration 0", "duration_s"],
    );
}
