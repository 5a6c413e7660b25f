//! `idlab simulate` and `idlab compare` end to end: the built binary, its JSON (or markdown) on
//! stdout, its CSV log, its scenario files, its one-line errors with exit status 2, and the
//! lab's headline result (computed torque tracks a circle far better than the PID).
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use serde_json::Value;

const CIRCLE: &str = "circle:0.6,0.2,0.15,4";

#[test]
fn output_has_every_metric_per_joint() {
    let v = ok_json(&[
        "simulate",
        "--robot",
        "scara-vertical",
        "--controller",
        "computed-torque",
        "--wn",
        "5,5,5",
        "--target",
        "0.6,0.4,0",
        "--duration",
        "2",
    ]);
    for key in PER_JOINT {
        let a = v[key].as_array().unwrap_or_else(|| panic!("{key}: {v}"));
        assert_eq!(a.len(), 3, "{key}: one value per joint");
        for x in a {
            assert!(
                x.is_f64() || (key == "settling_time_s" && x.is_null()),
                "{key}: {x}"
            );
        }
    }
    assert_eq!(v["steps"], 2000);
    assert_eq!(v["controller"], "computed-torque");
    assert_eq!(v["robot"], "scara-vertical");
    assert_eq!(v["duration_s"], 2.0);
    assert!(v.get("error").is_none(), "{v}");
    assert!(
        v.get("path_rms_error_m").is_none(),
        "a set point has no path error: {v}"
    );
    // The arm moved towards the target: the final error is below the largest.
    let (fin, max) = (vector(&v, "final_error"), vector(&v, "max_abs_error"));
    assert!(fin[0].abs() < 0.1 * max[0], "{v}");

    for controller in [
        "pid",
        "computed-torque",
        "gravity",
        "pd-gravity",
        "task-space",
    ] {
        let v = ok_json(&[
            "simulate",
            "--controller",
            controller,
            "--trajectory",
            CIRCLE,
            "--duration",
            "1",
        ]);
        assert_eq!(v["controller"], controller);
        assert!(path_rms(&v) > 0.0, "{v}");
        for key in PER_JOINT {
            assert_eq!(v[key].as_array().unwrap().len(), 3, "{controller} {key}");
        }
    }
}

#[test]
fn csv_has_the_header_and_one_row_per_control_sample() {
    for (controller, period, rows) in [
        ("computed-torque", "0.04", 25),
        ("computed-torque", "0.01", 100),
        // The PID runs every 10 ms whatever the control period.
        ("pid", "0.04", 100),
    ] {
        let csv = TempFile::empty("run.csv");
        let v = ok_json(&[
            "simulate",
            "--controller",
            controller,
            "--control-period",
            period,
            "--duration",
            "1",
            "--csv",
            csv.path(),
        ]);
        let text = std::fs::read_to_string(csv.path()).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "t,q1,q2,q3,q_d1,q_d2,q_d3,qd1,qd2,qd3,u1,u2,u3,V1,V2,V3,I1,I2,I3,pen_x,pen_y,pen_z"
        );
        let body: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        // duration / period samples (t = 0 up to the last before the end), give or take one.
        assert!(
            (rows..=rows + 1).contains(&body.len()),
            "{controller} at {period}: {} rows, expected about {rows}",
            body.len()
        );
        assert_eq!(v["log_rows"], body.len());
        let dt = 1.0 / rows as f64;
        for (i, row) in body.iter().enumerate() {
            assert_eq!(row.len(), 22);
            assert!(
                (row[0] - i as f64 * dt).abs() < 1e-9,
                "row {i}: t = {}",
                row[0]
            );
        }
        // The last row's error is the JSON's final error.
        let last = body.last().unwrap();
        let fin = vector(&v, "final_error");
        for k in 0..3 {
            assert!((last[1 + k] - last[4 + k] - fin[k]).abs() < 1e-12);
        }
    }
}

#[test]
fn vectors_may_start_with_a_minus_sign() {
    let common = ["simulate", "--duration", "0.5", "--control-period", "0.01"];
    let spaced = idlab(
        &[
            &common[..],
            &[
                "--target",
                "-0.3,0.5,0",
                "--q0",
                "-0.1,0.2,0",
                "--wn",
                "5,5,5",
            ],
        ]
        .concat(),
    );
    let equals = idlab(
        &[
            &common[..],
            &["--target=-0.3,0.5,0", "--q0=-0.1,0.2,0", "--wn=5,5,5"],
        ]
        .concat(),
    );
    assert!(spaced.status.success(), "{spaced:?}");
    assert!(equals.status.success(), "{equals:?}");
    assert!(!spaced.stdout.is_empty());
    assert_eq!(spaced.stdout, equals.stdout);
    // And a circle whose centre has a negative x. It starts far from q = 0: at wn 5 the swing
    // passes 4.29 rad/s, past which the lab's motor (current clamped to 20 A) cannot brake what
    // computed torque feeds forward, and the run runs away; wn 2 swings slower.
    let v = ok_json(&[
        "simulate",
        "--trajectory=circle:-0.5,0.3,0.1,4",
        "--duration",
        "0.5",
        "--wn=2,2,2",
    ]);
    assert!(path_rms(&v).is_finite());
    let v = ok_json(&[
        "simulate",
        "--trajectory",
        "circle:-0.5,0.3,0.1,4",
        "--duration",
        "0.5",
        "--wn",
        "2,2,2",
    ]);
    assert!(path_rms(&v).is_finite());
}

#[test]
fn a_scenario_file_works_like_the_same_flags() {
    let flags = [
        "--robot",
        "scara-horizontal",
        "--controller",
        "pd-gravity",
        "--wn",
        "4,6,8",
        "--trajectory",
        "circle:0.6,0.2,0.15,4",
        "--control-period",
        "0.01",
        "--duration",
        "1.5",
        "--payload",
        "0.05",
        "--elbow",
        "positive",
        "--q0",
        "0.2,0.3,0",
    ];
    let scenario = TempFile::new(
        "lab.json",
        r#"{
            "description": "PD + gravity on the horizontal arm",
            "robot": "scara-horizontal",
            "plant": { "payload_kg": 0.05 },
            "controller": { "kind": "pd-gravity", "wn": [4, 6, 8] },
            "reference": { "circle": { "center": [0.6, 0.2], "radius": 0.15, "period_s": 4 } },
            "elbow": "positive",
            "control_period_s": 0.01,
            "duration_s": 1.5,
            "q0": [0.2, 0.3, 0]
        }"#,
    );
    let from_flags = idlab(&[&["simulate"][..], &flags[..]].concat());
    let from_file = idlab(&["simulate", "--scenario", scenario.path()]);
    assert!(from_flags.status.success(), "{from_flags:?}");
    assert!(from_file.status.success(), "{from_file:?}");
    assert_eq!(
        String::from_utf8(from_flags.stdout.clone()).unwrap(),
        String::from_utf8(from_file.stdout).unwrap()
    );

    // --print-scenario writes the file the flags make; running it gives the same result.
    let printed = idlab(&[&["simulate"][..], &flags[..], &["--print-scenario"][..]].concat());
    assert!(printed.status.success(), "{printed:?}");
    let again = TempFile::new("printed.json", &String::from_utf8(printed.stdout).unwrap());
    let from_printed = idlab(&["simulate", "--scenario", again.path()]);
    assert_eq!(from_flags.stdout, from_printed.stdout);

    // Flags given with the file override its values.
    let v = ok_json(&[
        "simulate",
        "--scenario",
        scenario.path(),
        "--duration",
        "0.5",
        "--controller",
        "computed-torque",
    ]);
    assert_eq!(v["steps"], 500);
    assert_eq!(v["controller"], "computed-torque");
    assert_eq!(v["robot"], "scara-horizontal");
    assert!(path_rms(&v).is_finite(), "the file's circle is kept: {v}");
    let v = ok_json(&[
        "simulate",
        "--scenario",
        scenario.path(),
        "--target",
        "0.6,0.4,0",
    ]);
    assert!(
        v.get("path_rms_error_m").is_none(),
        "the reference is replaced: {v}"
    );
}

#[test]
fn a_path_file_is_followed() {
    let path = TempFile::new(
        "path.csv",
        "x,y,z\n# a square\n0.5,0.3,0\n0.7,0.3,0\n\n0.7,0.5,0\n0.5,0.5,0\n0.5,0.3,0\n",
    );
    let v = ok_json(&[
        "simulate",
        "--path",
        path.path(),
        "--speed",
        "0.2",
        "--duration",
        "5",
        "--control-period",
        "0.01",
        "--exact-model",
    ]);
    assert_eq!(v["reference"], "path");
    assert!(path_rms(&v) < 0.02, "{v}");
    // Without a header too.
    let no_header = TempFile::new("path2.csv", "0.5,0.3,0\n0.7,0.3,0\n");
    let v = ok_json(&["simulate", "--path", no_header.path(), "--duration", "1"]);
    assert!(path_rms(&v).is_finite());
}

#[test]
fn computed_torque_tracks_the_circle_ten_times_better_than_pid() {
    let run = |controller: &str, plant: &[&str]| {
        let v = ok_json(
            &[
                &[
                    "simulate",
                    "--robot",
                    "scara-vertical",
                    "--controller",
                    controller,
                    "--wn",
                    "5,5,5",
                    "--trajectory",
                    CIRCLE,
                    "--control-period",
                    "0.01",
                    "--duration",
                    "8",
                ][..],
                plant,
            ]
            .concat(),
        );
        path_rms(&v)
    };
    // The plant is the controller's model (the issue's claim): ten times less path error.
    let (pid, ct) = (
        run("pid", &["--exact-model"]),
        run("computed-torque", &["--exact-model"]),
    );
    assert!(ct * 10.0 <= pid, "computed torque {ct} m, PID {pid} m");
    // A 0.02 kg payload (20% of the pen's mass) the model does not know: the advantage shrinks.
    let loaded = ["--g", "9.8", "--no-friction", "--payload", "0.02"];
    let (pid_l, ct_l) = (run("pid", &loaded), run("computed-torque", &loaded));
    assert!(
        pid_l / ct_l < 0.5 * pid / ct,
        "{pid_l} / {ct_l} against {pid} / {ct}"
    );
    // On SimTwo's plant (g = 9.81, friction) computed torque still wins, by less: friction
    // sets a dead band the model does not know.
    let (pid_s, ct_s) = (run("pid", &[]), run("computed-torque", &[]));
    assert!(ct_s * 3.0 <= pid_s, "{ct_s} against {pid_s}");
    assert!(ct_s > ct, "friction costs computed torque accuracy");
}

#[test]
fn a_diverging_run_prints_its_json_and_exits_1() {
    // wn = 90 rad/s sampled every 40 ms (wn T = 3.6) is far past the discrete stability limit,
    // though within the accepted wn (bounds::WN_MAX).
    let args = ["simulate", "--wn", "90,90,90", "--duration", "2"];
    let out = idlab(&args);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let line = one_line(&args, &out.stderr);
    assert_names(&line, &["diverged", "joint"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_names(v["error"].as_str().unwrap(), &["diverged"]);
    assert!(v["steps"].as_u64().unwrap() < 2000, "{v}");
}

#[test]
fn pid_options_are_accepted() {
    // The scene's Kd read per second (the physics-step form is 100 times the lab's) chatters
    // between the voltage limits; the lab's own per-sample PID (the default) does not saturate
    // after its first kick.
    let v = ok_json(&[
        "simulate",
        "--controller",
        "pid",
        "--gains",
        "simtwo",
        "--derivative",
        "physics-step",
        "--duration",
        "1",
    ]);
    assert!(vector(&v, "saturated_s")[0] > 0.5, "{v}");
    let v = ok_json(&[
        "simulate",
        "--controller",
        "pid",
        "--derivative",
        "per-sample",
        "--duration",
        "1",
    ]);
    assert!(vector(&v, "saturated_s")[0] < 0.5, "{v}");
    let v = ok_json(&[
        "simulate",
        "--controller",
        "pid",
        "--gains",
        "critically-damped",
        "--derivative",
        "textbook",
        "--duration",
        "1",
    ]);
    assert_eq!(vector(&v, "saturated_s").len(), 3);
    let v = ok_json(&[
        "simulate",
        "--controller",
        "pid",
        "--kp",
        "6,8,10",
        "--ki",
        "0.5,0.5,0",
        "--no-friction",
        "--duration",
        "1",
    ]);
    assert_eq!(vector(&v, "saturated_s").len(), 3);
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let sim = |extra: &[&str]| bad(&[&["simulate"][..], extra].concat());
    assert_names(
        &sim(&["--controller", "lqr"]),
        &["--controller", "lqr", "computed-torque"],
    );
    assert_names(&sim(&["--robot", "puma560"]), &["--robot", "puma560"]);
    assert_names(&sim(&["--wn", "5,5"]), &["--wn", "2 values", "expected 3"]);
    assert_names(&sim(&["--wn", "5,-1,5"]), &["--wn", "> 0"]);
    assert_names(&sim(&["--wn", "5,x,5"]), &["--wn", "\"x\"", "not a number"]);
    assert_names(&sim(&["--target", "0.6,0.4"]), &["--target", "expected 3"]);
    assert_names(&sim(&["--duration", "abc"]), &["--duration", "abc"]);
    assert_names(&sim(&["--duration", "nan"]), &["--duration", "NaN"]);
    assert_names(&sim(&["--duration", "-1"]), &["--duration", "-1"]);
    assert_names(&sim(&["--duration=-1"]), &["--duration", "-1"]);
    assert_names(
        &sim(&["--control-period", "0"]),
        &["--control-period", "got 0"],
    );
    assert_names(&sim(&["--dt", "0.1"]), &["--dt", "0.1"]);
    assert_names(&sim(&["--q0", "1,2"]), &["--q0", "expected 3"]);
    assert_names(&sim(&["--payload", "-0.1"]), &["--payload", "-0.1"]);
    assert_names(
        &sim(&["--exact-model", "--payload", "0.1"]),
        &["--payload", "exact_model"],
    );
    // Unreachable references, named before the run.
    let line = sim(&["--target", "1.2,0,0"]);
    assert_names(&line, &["--target", "(1.2, 0, 0)", "unreachable"]);
    let line = sim(&["--target=-0.05,0.1,0"]);
    assert_names(&line, &["(-0.05, 0.1, 0)", "unreachable"]);
    let line = sim(&["--trajectory", "circle:0.6,0.2,0.5,4"]);
    assert_names(&line, &["--trajectory", "circle point", "unreachable"]);
    assert_names(
        &sim(&["--trajectory", "circle:0.6,0.2,-0.1,4"]),
        &["--trajectory", "radius", "> 0"],
    );
    assert_names(
        &sim(&["--trajectory", "circle:0.6,0.2,0.1,0"]),
        &["--trajectory", "period"],
    );
    assert_names(
        &sim(&["--trajectory", "circle:0.6,0.2"]),
        &["--trajectory", "4 numbers"],
    );
    assert_names(
        &sim(&["--trajectory", "square:1"]),
        &["--trajectory", "circle:"],
    );
    // Two references at once.
    assert_names(
        &sim(&["--target", "0.6,0.4,0", "--trajectory", CIRCLE]),
        &["--target", "--trajectory"],
    );
    assert_names(&sim(&["--speed", "0.2"]), &["--speed", "path"]);
    // Path files.
    let bad_line = TempFile::new("bad.csv", "x,y,z\n0.6,0.4,0\n\n0.7,abc,0\n");
    assert_names(
        &sim(&["--path", bad_line.path()]),
        &[bad_line.path(), "line 4", "\"abc\"", "not a number"],
    );
    let short_line = TempFile::new("short.csv", "0.6,0.4,0\n0.7,0.3\n");
    assert_names(&sim(&["--path", short_line.path()]), &["line 2", "x,y,z"]);
    let far = TempFile::new("far.csv", "0.6,0.4,0\n# far\n1.5,0,0\n");
    assert_names(
        &sim(&["--path", far.path()]),
        &["line 3", "(1.5, 0, 0)", "unreachable"],
    );
    let one = TempFile::new("one.csv", "x,y,z\n0.6,0.4,0\n");
    assert_names(&sim(&["--path", one.path()]), &["at least 2 points"]);
    // A segment through the unreachable core around the base.
    let through = TempFile::new("through.csv", "0.5,0,0\n-0.5,0,0\n");
    assert_names(
        &sim(&["--path", through.path()]),
        &["segment 1", "unreachable"],
    );
    let missing = TempFile::empty("missing.csv");
    assert_names(
        &sim(&["--path", missing.path()]),
        &["--path", missing.path(), "cannot read"],
    );
    assert_names(
        &sim(&["--path", bad_line.path(), "--speed", "0"]),
        &["line 4"],
    );
    let good = TempFile::new("good.csv", "0.6,0.4,0\n0.7,0.3,0\n");
    assert_names(
        &sim(&["--path", good.path(), "--speed", "0"]),
        &["--speed", "> 0"],
    );
    // Scenario files.
    let unknown = TempFile::new(
        "unknown.json",
        r#"{"robot": "scara-vertical", "durationn": 3}"#,
    );
    assert_names(
        &sim(&["--scenario", unknown.path()]),
        &[unknown.path(), "unknown field", "durationn"],
    );
    let nested = TempFile::new(
        "nested.json",
        r#"{"controller": {"kind": "pid", "kp": [1, 2, 3], "gain": 1}}"#,
    );
    assert_names(
        &sim(&["--scenario", nested.path()]),
        &["unknown field", "gain"],
    );
    let bad_value = TempFile::new(
        "radius.json",
        r#"{"reference": {"circle": {"center": [0.6, 0.2], "radius": 0, "period_s": 4}}}"#,
    );
    assert_names(
        &sim(&["--scenario", bad_value.path()]),
        &[bad_value.path(), "reference.circle.radius"],
    );
    let not_json = TempFile::new("not.json", "robot = scara");
    assert_names(
        &sim(&["--scenario", not_json.path()]),
        &[not_json.path(), "line 1"],
    );
    let missing = TempFile::empty("missing.json");
    assert_names(
        &sim(&["--scenario", missing.path()]),
        &["--scenario", "cannot read"],
    );
    // An unwritable CSV fails before the run.
    let dir = TempFile::empty("no-such-dir");
    let csv = format!("{}/run.csv", dir.path());
    assert_names(&sim(&["--csv", &csv]), &["--csv", "cannot create"]);
    assert_names(&sim(&["--bogus"]), &["--bogus"]);
    // compare.
    assert_names(
        &bad(&["compare", "--duration", "0"]),
        &["--duration", "got 0"],
    );
    assert_names(
        &bad(&["compare", "--robot", "puma560"]),
        &["--robot", "puma560"],
    );
}

/// The table rows of a markdown report: the cells of each line after the header and the
/// separator.
fn table(report: &str) -> Vec<Vec<String>> {
    let mut lines = report
        .lines()
        .skip_while(|l| !l.starts_with("| experiment"));
    let header = lines.next().unwrap();
    let columns = header.matches(" | ").count() + 1;
    assert!(lines.next().unwrap().starts_with("|---"));
    lines
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<String> = l
                .trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string())
                .collect();
            assert_eq!(cells.len(), columns, "{l}");
            cells
        })
        .collect()
}

#[test]
fn compare_prints_the_lab_report() {
    let started = std::time::Instant::now();
    let out = idlab(&["compare"]);
    assert!(out.status.success(), "{out:?}");
    assert!(out.stderr.is_empty(), "{out:?}");
    let report = String::from_utf8(out.stdout).unwrap();
    let rows = table(&report);
    let experiments: [(&str, &[&str]); 6] = [
        (
            "set point",
            &[
                "PID",
                "computed torque, wn 5",
                "gravity only",
                "PD + gravity, wn 5",
            ],
        ),
        (
            "circle",
            &[
                "PID",
                "computed torque, wn 5",
                "gravity only",
                "PD + gravity, wn 5",
            ],
        ),
        (
            "circle, exact model",
            &[
                "PID",
                "computed torque, wn 5",
                "gravity only",
                "PD + gravity, wn 5",
            ],
        ),
        (
            "circle, exact model + 0.02 kg payload",
            &["PID", "computed torque, wn 5"],
        ),
        (
            "circle, exact model, control period",
            &[
                "computed torque, wn 5",
                "computed torque, wn 5",
                "computed torque, wn 5",
            ],
        ),
        (
            "circle, exact model, wn",
            &[
                "computed torque, wn 2",
                "computed torque, wn 5",
                "computed torque, wn 10",
            ],
        ),
    ];
    let per_robot: usize = experiments.iter().map(|(_, c)| c.len()).sum();
    assert_eq!(rows.len(), 2 * per_robot, "{report}");
    let path_mm = |robot: &str, experiment: &str, controller: &str, period: &str| -> f64 {
        let row = rows
            .iter()
            .find(|r| r[0] == experiment && r[1] == robot && r[2] == controller && r[3] == period)
            .unwrap_or_else(|| {
                panic!("no row {robot} {experiment} {controller} {period}:\n{report}")
            });
        row[7].parse().unwrap()
    };
    for robot in ["scara-horizontal", "scara-vertical"] {
        for (experiment, controllers) in experiments {
            let mine: Vec<&Vec<String>> = rows
                .iter()
                .filter(|r| r[1] == robot && r[0] == experiment)
                .collect();
            let names: Vec<&str> = mine.iter().map(|r| r[2].as_str()).collect();
            assert_eq!(names, controllers, "{robot} {experiment}");
            for r in mine {
                // PD + gravity feeds the model's B qd forward (2.71 N m s, ten times joint 2's
                // Kd): with the motor's braking current slewed at 0.5 A/ms in torque mode, as
                // SimTwo's motor has it, joint 2's fast start brakes less than that and the
                // set-point run at 10 ms feeds itself. The report says so; every other row is
                // a finished run.
                if r[2].starts_with("PD + gravity") && experiment == "set point" {
                    assert!(
                        r[4].contains("diverged") && r[4].contains("joint 2"),
                        "{r:?}"
                    );
                    continue;
                }
                // Errors in three units, none of them a stopped run.
                assert_eq!(r[4].split(", ").count(), 3, "{r:?}");
                assert!(!r[4].contains("stopped"), "{r:?}");
                if experiment != "set point" {
                    let mm: f64 = r[7].parse().unwrap();
                    assert!(mm.is_finite() && mm > 0.0, "{r:?}");
                }
            }
        }
        // The control period and wn sweeps move computed torque's path error as they should.
        let sweep = "circle, exact model, control period";
        let ct = "computed torque, wn 5";
        let (p1, p10, p40) = (
            path_mm(robot, sweep, ct, "1"),
            path_mm(robot, sweep, ct, "10"),
            path_mm(robot, sweep, ct, "40"),
        );
        assert!(p1 < p10 && p10 < p40, "{robot}: {p1} {p10} {p40}");
        let sweep = "circle, exact model, wn";
        let (w2, w5, w10) = (
            path_mm(robot, sweep, "computed torque, wn 2", "10"),
            path_mm(robot, sweep, "computed torque, wn 5", "10"),
            path_mm(robot, sweep, "computed torque, wn 10", "10"),
        );
        assert!(w2 > w5 && w5 > w10, "{robot}: {w2} {w5} {w10}");
    }
    // The headline, vertical: ten times less path error, and less so with the payload.
    let v = "scara-vertical";
    let pid = path_mm(v, "circle, exact model", "PID", "10");
    let ct = path_mm(v, "circle, exact model", "computed torque, wn 5", "10");
    assert!(ct * 10.0 <= pid, "{ct} {pid}");
    let pid_l = path_mm(v, "circle, exact model + 0.02 kg payload", "PID", "10");
    let ct_l = path_mm(
        v,
        "circle, exact model + 0.02 kg payload",
        "computed torque, wn 5",
        "10",
    );
    assert!(pid_l / ct_l < pid / ct);
    assert_names(
        &report,
        &["## Findings", "scara-vertical, set point: PID stops at"],
    );
    // The findings' readings follow the numbers asserted above: the period sweep rises, the
    // wn sweep falls, so both readings are there.
    assert!(report.contains("the held torque goes stale"), "{report}");
    assert!(report.contains("stiffer gains, less error"), "{report}");
    // And the friction sentence only where the exact model's run shows it.
    for robot in ["scara-horizontal", "scara-vertical"] {
        let plant = path_mm(robot, "circle", "computed torque, wn 5", "10");
        let exact = path_mm(robot, "circle, exact model", "computed torque, wn 5", "10");
        let line = report
            .lines()
            .find(|l| l.starts_with(&format!("- {robot}, circle on SimTwo's plant")))
            .unwrap_or_else(|| panic!("no circle finding for {robot}:\n{report}"));
        assert_eq!(
            line.contains("set most of what is left"),
            plant > 2.0 * exact,
            "{line}"
        );
    }
    assert!(
        started.elapsed().as_secs_f64() < 60.0,
        "compare took {:?}",
        started.elapsed()
    );

    // One robot only, shorter runs.
    let out = idlab(&["compare", "--robot", "scara-vertical", "--duration", "1"]);
    assert!(out.status.success(), "{out:?}");
    let report = String::from_utf8(out.stdout).unwrap();
    let rows = table(&report);
    assert_eq!(rows.len(), per_robot);
    assert!(rows.iter().all(|r| r[1] == "scara-vertical"));
}
