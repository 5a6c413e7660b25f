//! The reliability review's defects, one regression test each: every hostile input is refused
//! with one line that names the flag or field (exit 2), or runs bounded; none aborts, hangs,
//! panics or prints `null`.
#![allow(clippy::unwrap_used)]

mod common;

use std::io::Read;
use std::process::{Command, Stdio};

use common::{assert_names, bad, idlab, TempFile};

fn scara_file_with(edit: impl FnOnce(&mut serde_json::Value)) -> TempFile {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/scara-vertical.json"
    ))
    .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    edit(&mut v);
    TempFile::new("robot.json", &v.to_string())
}

#[test]
fn h1_a_thousand_links_are_refused_before_any_work() {
    let file = scara_file_with(|v| {
        let link = v["links"][0].clone();
        v["links"] = serde_json::Value::Array(vec![link; 1000]);
    });
    let q = vec!["0.1"; 1000].join(",");
    let line = bad(&["dynamics", "--robot", file.path(), "--q", &q, "--qd", &q]);
    assert_names(&line, &["1000 links", "at most 32"]);
}

#[test]
fn h2_tiny_steps_and_periods_are_refused_by_name() {
    for (args, names) in [
        (
            vec![
                "--dt",
                "1e-9",
                "--control-period",
                "1e-9",
                "--duration",
                "600",
            ],
            vec!["--dt", "dt_s"],
        ),
        (
            vec!["--dt", "1e-300", "--duration", "1"],
            vec!["--dt", "dt_s"],
        ),
        (
            vec![
                "--dt",
                "1e-5",
                "--control-period",
                "1e-5",
                "--duration",
                "600",
            ],
            vec!["duration_s", "physics steps"],
        ),
    ] {
        let mut all = vec!["simulate"];
        all.extend(args.iter().copied());
        let line = bad(&all);
        assert_names(&line, &names);
    }
    let file = TempFile::new(
        "scenario.json",
        r#"{"dt_s":1e-9,"control_period_s":1e-9,"duration_s":600}"#,
    );
    assert_names(&bad(&["simulate", "--scenario", file.path()]), &["dt_s"]);
}

#[test]
fn m1_a_closed_stdout_ends_quietly() {
    for args in [
        vec!["simulate", "--print-scenario"],
        vec!["compare", "--robot", "scara-vertical", "--duration", "0.2"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_idlab"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes away before anything is read.
        drop(child.stdout.take());
        let mut stderr = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut stderr)
            .unwrap();
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(0), "{args:?}: {status:?} {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn m2_absurd_gains_and_periods_are_refused_not_zeroed() {
    let line = bad(&["simulate", "--wn", "1e200,1e200,1e200", "--duration", "1"]);
    assert_names(&line, &["--wn", "controller.wn"]);
    let line = bad(&["simulate", "--trajectory", "circle:0.6,0.2,0.1,1e-300"]);
    assert_names(&line, &["reference.circle.period_s"]);
    let file = TempFile::new(
        "scenario.json",
        r#"{"controller":{"wn":[1e200,1e200,1e200]}}"#,
    );
    assert_names(
        &bad(&["simulate", "--scenario", file.path()]),
        &["controller.wn"],
    );
}

#[test]
fn m2_dynamics_never_prints_null() {
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-vertical",
        "--q",
        "0,0,0",
        "--qd",
        "0,0,0",
        "--qdd",
        "1e308,1e308,1e308",
    ]);
    assert_names(&line, &["tau", "overflow"]);
    for (field, value) in [("gear_ratio", 1e200), ("mass", 1e308)] {
        let file = scara_file_with(|v| {
            if field == "mass" {
                v["links"][0]["mass"] = value.into();
            } else {
                v["links"][0]["motor"][field] = value.into();
            }
        });
        let out = idlab(&[
            "dynamics",
            "--robot",
            file.path(),
            "--q",
            "0,0,0",
            "--qd",
            "0,0,0",
        ]);
        assert_eq!(out.status.code(), Some(2), "{field}: {out:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(field), "{field}: {stderr}");
        assert!(!String::from_utf8_lossy(&out.stdout).contains("null"));
    }
}

#[test]
fn m3_m4_absurd_plants_targets_and_starts_name_their_flag() {
    for (args, names) in [
        (
            vec!["--payload", "1e308"],
            vec!["--payload", "plant.payload_kg"],
        ),
        (vec!["--g", "1e308"], vec!["--g", "plant.g"]),
        (
            vec!["--joint-target", "1e300,0,0"],
            vec!["--joint-target", "reference.joint"],
        ),
        (
            vec!["--joint-target", "0,0,5"],
            vec!["--joint-target", "limits"],
        ),
        (vec!["--q0", "0,0,5"], vec!["--q0", "q0"]),
        (vec!["--q0", "1e7,0,0"], vec!["--q0", "q0"]),
    ] {
        let mut all = vec!["simulate"];
        all.extend(args.iter().copied());
        assert_names(&bad(&all), &names);
    }
}

#[test]
fn l3_echoed_control_characters_stay_out_of_the_terminal() {
    let file = scara_file_with(|v| {
        v["links"][0]["k\n\u{1b}[2J"] = 1.into();
    });
    let line = bad(&[
        "dynamics",
        "--robot",
        file.path(),
        "--q",
        "0,0,0",
        "--qd",
        "0,0,0",
    ]);
    assert!(!line.contains('\u{1b}'), "{line:?}");
}

#[test]
fn l5_endless_files_are_refused_before_reading() {
    for flag in ["--scenario", "--path"] {
        let line = bad(&["simulate", flag, "/dev/zero"]);
        assert_names(&line, &[flag, "character device"]);
    }
    let line = bad(&[
        "dynamics",
        "--robot",
        "/dev/zero",
        "--q",
        "0,0,0",
        "--qd",
        "0,0,0",
    ]);
    assert_names(&line, &["--robot", "character device"]);
}

/// L4: a JSON array where a file has an object is refused with its path (serde's derived
/// structs would take it by position), and a byte-order mark in front of a file is dropped.
#[test]
fn l4_positional_arrays_are_refused_and_a_byte_order_mark_is_not_an_error() {
    let scara = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/scara-vertical.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&scara).unwrap();
    // The whole robot as an array of its fields, in their order.
    let positional = serde_json::json!([v["name"], v["gravity"], v["links"]]);
    let file = TempFile::new("positional.json", &positional.to_string());
    let dynamics =
        |path: &str| bad(&["dynamics", "--robot", path, "--q", "0,0,0", "--qd", "0,0,0"]);
    assert_names(&dynamics(file.path()), &["--robot", "JSON array", "object"]);
    let file = scara_file_with(|v| {
        let motor = v["links"][1]["motor"].as_object().unwrap().clone();
        v["links"][1]["motor"] = motor.values().cloned().collect();
    });
    assert_names(&dynamics(file.path()), &["links[1].motor", "object"]);
    let file = TempFile::new("scenario.json", r#"[null, "scara-horizontal"]"#);
    assert_names(
        &bad(&["simulate", "--scenario", file.path()]),
        &["--scenario", "JSON array"],
    );
    let file = TempFile::new(
        "scenario.json",
        r#"{"reference": {"circle": [[0.6, 0.0], 0.0, 0.1, 4.0]}}"#,
    );
    let line = bad(&["simulate", "--scenario", file.path()]);
    assert_names(&line, &["reference.circle", "object"]);
    // A byte-order mark (as some editors save UTF-8) is not part of the JSON.
    let file = TempFile::new("bom.json", &format!("\u{feff}{scara}"));
    let out = idlab(&[
        "dynamics",
        "--robot",
        file.path(),
        "--q",
        "0,0,0",
        "--qd",
        "0,0,0",
    ]);
    assert!(out.status.success(), "{out:?}");
    let file = TempFile::new("bom-scenario.json", "\u{feff}{\"duration_s\": 0.05}");
    let out = idlab(&["simulate", "--scenario", file.path()]);
    assert!(out.status.success(), "{out:?}");
}
