//! `idlab dynamics` end to end: the built binary, its JSON on stdout, and its one-line errors
//! with exit status 2.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;

use serde_json::Value;

/// A matrix as an array of `n` rows of `n` numbers.
fn matrix(v: &Value, key: &str, n: usize) -> Vec<Vec<f64>> {
    let rows = v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array: {v}"));
    assert_eq!(rows.len(), n, "{key}: {n} rows");
    rows.iter()
        .map(|r| {
            let r = r
                .as_array()
                .unwrap_or_else(|| panic!("{key}: a row is not an array"));
            assert_eq!(r.len(), n, "{key}: {n} columns");
            r.iter().map(|x| x.as_f64().unwrap()).collect()
        })
        .collect()
}

fn mat_vec(m: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

fn assert_close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = a.iter().chain(b).fold(1.0_f64, |s, x| s.max(x.abs()));
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * scale,
            "{what}[{k}]: {x} vs {y} ({a:?} vs {b:?})"
        );
    }
}

fn csv(x: &[f64]) -> String {
    x.iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

const PRESETS: [(&str, usize); 4] = [
    ("scara-horizontal", 3),
    ("scara-vertical", 3),
    ("planar-2r", 2),
    ("puma560", 6),
];

#[test]
fn output_has_every_matrix_with_the_right_sizes() {
    for (name, n) in PRESETS {
        let q = csv(&(0..n).map(|k| 0.2 + 0.1 * k as f64).collect::<Vec<_>>());
        let qd = csv(&(0..n).map(|k| 0.5 - 0.3 * k as f64).collect::<Vec<_>>());
        let v = ok_json(&["dynamics", "--robot", name, "--q", &q, "--qd", &qd]);
        for key in ["M", "D", "C", "B"] {
            matrix(&v, key, n);
        }
        for key in ["phi", "Cqd"] {
            assert_eq!(vector(&v, key).len(), n, "{name}: {key}");
        }
        assert!(v.get("tau").is_none(), "{name}: tau only with --qdd: {v}");
        // M and B are symmetric; B is diagonal.
        let m = matrix(&v, "M", n);
        let b = matrix(&v, "B", n);
        for i in 0..n {
            for j in 0..n {
                assert!((m[i][j] - m[j][i]).abs() <= 1e-12, "{name}: M symmetric");
                if i != j {
                    assert_eq!(b[i][j], 0.0, "{name}: B diagonal");
                }
            }
        }
        // Cqd is C qd.
        let qd: Vec<f64> = qd.split(',').map(|s| s.parse().unwrap()).collect();
        assert_close(&vector(&v, "Cqd"), &mat_vec(&matrix(&v, "C", n), &qd), name);
    }
}

#[test]
fn tau_is_m_qdd_plus_c_qd_plus_b_qd_plus_phi() {
    for (name, n) in PRESETS {
        let q: Vec<f64> = (0..n).map(|k| -0.4 + 0.37 * k as f64).collect();
        let qd: Vec<f64> = (0..n).map(|k| 1.1 - 0.6 * k as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|k| -2.0 + 1.3 * k as f64).collect();
        let v = ok_json(&[
            "dynamics",
            "--robot",
            name,
            "--q",
            &csv(&q),
            "--qd",
            &csv(&qd),
            "--qdd",
            &csv(&qdd),
        ]);
        let m = matrix(&v, "M", n);
        let c = matrix(&v, "C", n);
        let b = matrix(&v, "B", n);
        let phi = vector(&v, "phi");
        let expected: Vec<f64> = (0..n)
            .map(|k| mat_vec(&m, &qdd)[k] + mat_vec(&c, &qd)[k] + mat_vec(&b, &qd)[k] + phi[k])
            .collect();
        let tau = vector(&v, "tau");
        assert_eq!(tau.len(), n, "{name}: tau length");
        assert_close(&tau, &expected, &format!("{name} tau"));
    }
}

#[test]
fn negative_values_with_a_space_or_an_equals_sign() {
    let spaced = idlab(&[
        "dynamics",
        "--robot",
        "scara-vertical",
        "--q",
        "-0.3,0.7,0",
        "--qd",
        "-1,0.5,-0.2",
        "--qdd",
        "-2,-1,0",
    ]);
    let equals = idlab(&[
        "dynamics",
        "--robot=scara-vertical",
        "--q=-0.3,0.7,0",
        "--qd=-1,0.5,-0.2",
        "--qdd=-2,-1,0",
    ]);
    assert!(spaced.status.success(), "{spaced:?}");
    assert!(equals.status.success(), "{equals:?}");
    assert!(!spaced.stdout.is_empty());
    assert_eq!(spaced.stdout, equals.stdout);
    let v: Value = serde_json::from_slice(&spaced.stdout).unwrap();
    assert_eq!(vector(&v, "q"), vec![-0.3, 0.7, 0.0]);
}

#[test]
fn horizontal_scara_gravity_loads_only_the_pen() {
    let v = ok_json(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        "0.4,-1.2,0.05",
        "--qd",
        "0,0,0",
    ]);
    assert_close(&vector(&v, "phi"), &[0.0, 0.0, -0.1 * 9.8], "phi");
}

#[test]
fn vertical_scara_gravity_does_not_load_the_pen() {
    let v = ok_json(&[
        "dynamics",
        "--robot",
        "scara-vertical",
        "--q",
        "0.4,-1.2,0.05",
        "--qd",
        "0,0,0",
    ]);
    let phi = vector(&v, "phi");
    // Zero up to rounding: the pen axis is horizontal (cos/sin of alpha = pi leave ~1e-16).
    assert!(phi[2].abs() <= 1e-12, "{phi:?}");
    assert!(phi[0].abs() > 0.1, "the arm itself is loaded: {phi:?}");
}

#[test]
fn a_robot_file_works_like_its_preset() {
    let robot = idlab_core::presets::by_name("scara-vertical").unwrap();
    let mut file: Value = serde_json::from_str(&idlab_core::json::robot_to_json(&robot)).unwrap();
    file["name"] = Value::from("my-scara");
    let tmp = TempFile::new("robot", &file.to_string());
    let args = |robot: &str| -> Vec<String> {
        [
            "dynamics",
            "--robot",
            robot,
            "--q",
            "0.1,0.2,0.03",
            "--qd",
            "1,-1,0.5",
            "--qdd",
            "0,1,2",
        ]
        .map(String::from)
        .to_vec()
    };
    let from_file = ok_json(
        &args(tmp.path())
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    let from_preset = ok_json(
        &args("scara-vertical")
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert_eq!(from_file["robot"], "my-scara");
    for key in ["M", "D", "C", "phi", "B", "Cqd", "tau"] {
        assert_eq!(from_file[key], from_preset[key], "{key}");
    }
    // The shipped asset file works too.
    let asset = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/puma560.json"
    );
    let v = ok_json(&[
        "dynamics",
        "--robot",
        asset,
        "--q",
        "0,0,0,0,0,0",
        "--qd",
        "0,0,0,0,0,0",
    ]);
    matrix(&v, "M", 6);
}

// ---- Bad input: status 2, one line on stderr ---------------------------------------------

const GOOD_Q: &str = "0.1,0.2,0.03";

#[test]
fn unknown_preset() {
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-diagonal",
        "--q",
        GOOD_Q,
        "--qd",
        GOOD_Q,
    ]);
    assert_names(
        &line,
        &["--robot", "scara-diagonal", "preset", "scara-horizontal"],
    );
}

#[test]
fn missing_file() {
    let path = std::env::temp_dir().join(format!(
        "idlab-cli-test-{}-does-not-exist.json",
        std::process::id()
    ));
    let path = path.to_str().unwrap();
    let line = bad(&["dynamics", "--robot", path, "--q", GOOD_Q, "--qd", GOOD_Q]);
    assert_names(&line, &["--robot", path, "file"]);
}

#[test]
fn invalid_json_file() {
    let tmp = TempFile::new(
        "invalid",
        "{ \"name\": \"x\",\n  \"gravity\": [0, 0, -9.8],\n  oops }\n",
    );
    let line = bad(&[
        "dynamics",
        "--robot",
        tmp.path(),
        "--q",
        GOOD_Q,
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &["--robot", tmp.path(), "robot file", "line 3"]);
}

#[test]
fn robot_file_with_an_unknown_key() {
    let robot = idlab_core::presets::by_name("scara-horizontal").unwrap();
    let mut file: Value = serde_json::from_str(&idlab_core::json::robot_to_json(&robot)).unwrap();
    file["links"][1]["wingspan"] = Value::from(2.0);
    let tmp = TempFile::new("unknown-key", &serde_json::to_string_pretty(&file).unwrap());
    let line = bad(&[
        "dynamics",
        "--robot",
        tmp.path(),
        "--q",
        GOOD_Q,
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &[tmp.path(), "link 2", "wingspan", "unknown field"]);
}

#[test]
fn robot_file_with_a_bad_value() {
    let robot = idlab_core::presets::by_name("scara-horizontal").unwrap();
    let mut file: Value = serde_json::from_str(&idlab_core::json::robot_to_json(&robot)).unwrap();
    file["links"][2]["motor"]["resistance"] = Value::from(0.0);
    let tmp = TempFile::new("bad-value", &file.to_string());
    let line = bad(&[
        "dynamics",
        "--robot",
        tmp.path(),
        "--q",
        GOOD_Q,
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &[tmp.path(), "link 3", "resistance"]);
}

#[test]
fn wrong_vector_length() {
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        "0.1,0.2",
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &["--q", "0.1,0.2", "3", "got 2"]);
    let line = bad(&[
        "dynamics",
        "--robot",
        "puma560",
        "--q",
        "0,0,0,0,0,0",
        "--qd",
        "0,0,0,0,0,0",
        "--qdd",
        "1,2,3,4,5,6,7",
    ]);
    assert_names(&line, &["--qdd", "6", "got 7"]);
}

#[test]
fn a_value_that_is_not_a_number() {
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        GOOD_Q,
        "--qd",
        "0,abc,0",
    ]);
    assert_names(&line, &["--qd", "abc", "value 2", "not a number"]);
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        "0,,0",
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &["--q", "value 2", "not a number"]);
}

#[test]
fn nan_and_infinite_values() {
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        GOOD_Q,
        "--qd",
        GOOD_Q,
        "--qdd",
        "0,nan,0",
    ]);
    assert_names(&line, &["--qdd", "nan", "value 2", "not finite"]);
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        "inf,0,0",
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &["--q", "inf", "value 1", "not finite"]);
    let line = bad(&[
        "dynamics",
        "--robot",
        "scara-horizontal",
        "--q",
        "1e999,0,0",
        "--qd",
        GOOD_Q,
    ]);
    assert_names(&line, &["--q", "1e999", "not finite"]);
}

#[test]
fn missing_required_flag() {
    let line = bad(&["dynamics", "--robot", "scara-horizontal", "--q", GOOD_Q]);
    assert_names(&line, &["required", "--qd"]);
    let line = bad(&["dynamics", "--q", GOOD_Q, "--qd", GOOD_Q]);
    assert_names(&line, &["required", "--robot"]);
}

#[test]
fn other_argument_errors_are_one_line_too() {
    let line = bad(&[
        "dynamics", "--robot", "puma560", "--q", GOOD_Q, "--qd", GOOD_Q, "--qqd", "1",
    ]);
    assert_names(&line, &["--qqd"]);
    let line = bad(&["dynamics", "--robot", "puma560", "--q", GOOD_Q, "--qd"]);
    assert_names(&line, &["--qd", "value"]);
    let line = bad(&["dynamcs"]);
    assert_names(&line, &["dynamcs"]);
    let line = bad(&[]);
    assert_names(&line, &["dynamics"]);
}
