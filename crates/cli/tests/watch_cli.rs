//! `idlab simulate --script F --csv`: the values the script watches follow the log's columns,
//! each row's from the call at that row's time; and the lab's Control procedure in Rhai
//! (assets/scripts/simtwo_control.rhai) gives the built-in computed torque's run to 1e-9.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;

/// How close a script's run must be to the built-in's.
const SAME_RUN: f64 = 1e-9;
/// How close a watched value must be to the same value computed from the log's columns.
const SAME_VALUE: f64 = 1e-12;

fn shipped(name: &str) -> String {
    format!("{}/../../assets/scripts/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The CSV's header and rows (an empty cell is None).
fn read_csv(path: &str) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(String::from)
        .collect::<Vec<_>>();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|c| (!c.is_empty()).then(|| c.parse::<f64>().unwrap()))
                .collect::<Vec<_>>()
        })
        .collect::<Vec<_>>();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "every row has the header's width");
    }
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

#[test]
fn the_csv_carries_the_watched_values_after_the_logs_columns() {
    let script = TempFile::new(
        "watch.rhai",
        "fn control(s) {\n\
         let K0 = diag(s.wn) * diag(s.wn);\n\
         let K1 = 2.0 * diag(s.wn);\n\
         let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);\n\
         watch(\"aq\", aq);\n\
         if s.t >= 1.0 { watch(\"late\", s.t); }\n\
         watch(\"K1\", K1);\n\
         s.M * aq + s.C * s.qd + s.B * s.qd + s.phi\n\
         }\n",
    );
    let plain = TempFile::empty("plain.csv");
    let watched = TempFile::empty("watched.csv");
    ok_json(&[
        "simulate",
        "--csv",
        plain.path(),
        "--duration",
        "2",
        "--wn",
        "4,6,8",
    ]);
    let out = ok_json(&[
        "simulate",
        "--script",
        script.path(),
        "--csv",
        watched.path(),
        "--duration",
        "2",
        "--wn",
        "4,6,8",
    ]);
    let (base, _) = read_csv(plain.path());
    let (header, rows) = read_csv(watched.path());
    assert_eq!(rows.len() as u64, out["log_rows"].as_u64().unwrap());
    // The log's own columns first, unchanged; then the watched ones in their first watch's
    // order, a Matrix row by row.
    assert_eq!(header[..base.len()], base[..]);
    assert_eq!(
        header[base.len()..],
        [
            "aq[0]", "aq[1]", "aq[2]", "K1[0][0]", "K1[0][1]", "K1[0][2]", "K1[1][0]", "K1[1][1]",
            "K1[1][2]", "K1[2][0]", "K1[2][1]", "K1[2][2]", "late"
        ]
    );
    let wn = [4.0, 6.0, 8.0];
    for row in &rows {
        let t = row[0].unwrap();
        for k in 0..3 {
            let q = row[col(&header, &format!("q{}", k + 1))].unwrap();
            let q_d = row[col(&header, &format!("q_d{}", k + 1))].unwrap();
            let qd = row[col(&header, &format!("qd{}", k + 1))].unwrap();
            // A set point: qd_d = qdd_d = 0.
            let aq = wn[k] * wn[k] * (q_d - q) - 2.0 * wn[k] * qd;
            let got = row[col(&header, &format!("aq[{k}]"))].unwrap();
            assert!(
                (got - aq).abs() <= SAME_VALUE * aq.abs().max(1.0),
                "t = {t}: aq[{k}] {got} against {aq}"
            );
            assert_eq!(
                row[col(&header, &format!("K1[{k}][{k}]"))],
                Some(2.0 * wn[k])
            );
        }
        // Watched from t = 1 s on only: empty before.
        let late = row[col(&header, "late")];
        if t < 1.0 - 1e-9 {
            assert_eq!(late, None, "t = {t}");
        } else {
            assert_eq!(late, Some(t));
        }
    }
}

#[test]
fn a_script_that_watches_nothing_writes_the_logs_columns_only() {
    let plain = TempFile::empty("builtin.csv");
    let scripted = TempFile::empty("scripted.csv");
    ok_json(&["simulate", "--csv", plain.path(), "--duration", "1"]);
    ok_json(&[
        "simulate",
        "--script",
        &shipped("computed_torque.rhai"),
        "--csv",
        scripted.path(),
        "--duration",
        "1",
    ]);
    let (a, _) = read_csv(plain.path());
    let (b, _) = read_csv(scripted.path());
    assert_eq!(a, b);
}

#[test]
fn the_labs_control_procedure_gives_the_built_in_computed_torques_run() {
    let file = shipped("simtwo_control.rhai");
    for flags in [
        vec![],
        vec!["--robot", "scara-horizontal"],
        vec!["--exact-model"],
        vec!["--target", "0.5,-0.3,0.02", "--wn", "4,6,8"],
        vec![
            "--robot",
            "scara-horizontal",
            "--q0",
            "0.3,-0.5,0.01",
            "--wn",
            "7,3,5",
        ],
    ] {
        let mut built = vec!["simulate", "--controller", "computed-torque"];
        built.extend(&flags);
        let csv = TempFile::empty("simtwo.csv");
        let mut scripted = vec!["simulate", "--script", &file, "--csv", csv.path()];
        scripted.extend(&flags);
        let a = ok_json(&built);
        let b = ok_json(&scripted);
        assert_eq!(a["steps"], b["steps"], "{flags:?}");
        assert_eq!(a["log_rows"], b["log_rows"], "{flags:?}");
        for key in ["final_error", "rms_error", "max_abs_error", "max_abs_u"] {
            let (x, y) = (vector(&a, key), vector(&b, key));
            for k in 0..3 {
                assert!(
                    (x[k] - y[k]).abs() <= SAME_RUN,
                    "{flags:?}: {key}[{k}]: built-in {} script {}",
                    x[k],
                    y[k]
                );
            }
        }
        // Its MatrixToRangeF(16, 8 and 9, ...): r = K0 q_d and aq = r - K0 q - K1 qd for a
        // set point, from the log's own columns.
        let wn = flags
            .iter()
            .position(|f| *f == "--wn")
            .map_or(vec![5.0; 3], |i| {
                flags[i + 1]
                    .split(',')
                    .map(|x| x.parse().unwrap())
                    .collect()
            });
        let (header, rows) = read_csv(csv.path());
        for row in &rows {
            let at = |name: &str| row[col(&header, name)].unwrap();
            for k in 0..3 {
                let (q, q_d, qd) = (
                    at(&format!("q{}", k + 1)),
                    at(&format!("q_d{}", k + 1)),
                    at(&format!("qd{}", k + 1)),
                );
                let r = wn[k] * wn[k] * q_d;
                let aq = r - wn[k] * wn[k] * q - 2.0 * wn[k] * qd;
                for (name, want) in [("r", r), ("aq", aq)] {
                    let got = at(&format!("{name}[{k}]"));
                    assert!(
                        (got - want).abs() <= SAME_VALUE * want.abs().max(1.0),
                        "{flags:?}: {name}[{k}] at t = {}: {got} against {want}",
                        at("t")
                    );
                }
            }
        }
    }
}
