//! `watch(name, value)`, the SimTwo sheet's cells (`RangeToMatrix`, `GetRCValue`,
//! `MatrixToRangeF`) and the line of a division that makes a NaN: values against the state
//! they come from, messages with their exact text and position.
#![allow(clippy::unwrap_used)]

use idlab_core::lab::scenario::Scenario;
use idlab_core::{all_terms, Workspace};
use idlab_script::{watch_columns, Script, ScriptRunner, Watch, WatchValue};

const WN: [f64; 3] = [5.0, 6.0, 7.0];

/// A runner of `source` on the default scenario (the vertical SCARA), with `WN` as s.wn.
fn runner(source: &str) -> (ScriptRunner, idlab_core::Session) {
    let script = Script::compile("w.rhai", source).unwrap();
    let session = Scenario::default().build().unwrap();
    let runner = ScriptRunner::new(script, &session, &WN);
    (runner, session)
}

fn watched<'a>(w: &'a [Watch], name: &str) -> &'a WatchValue {
    &w.iter().find(|w| w.name == name).unwrap().value
}

/// The error of the first call.
fn first_error(source: &str) -> String {
    let (mut r, mut session) = runner(source);
    r.step(&mut session).unwrap_err().to_string()
}

#[test]
fn watch_keeps_each_calls_numbers_vectors_and_matrices() {
    let (mut r, mut session) = runner(
        "fn control(s) {\n\
         let K0 = diag(s.wn) * diag(s.wn);\n\
         let aq = K0 * (s.q_d - s.q) - 2.0 * diag(s.wn) * s.qd;\n\
         watch(\"aq\", aq);\n\
         watch(\"t\", s.t);\n\
         watch(\"K0\", K0);\n\
         watch(\"n\", s.n);\n\
         s.M * aq + s.C * s.qd + s.B * s.qd + s.phi\n\
         }\n",
    );
    r.record_watches(true);
    let mut calls = 0;
    for _ in 0..200 {
        let t = session.t_s();
        let sample = r.calls();
        // The state the call sees, computed here from the session.
        let (q, qd) = (session.q().to_vec(), session.qd().to_vec());
        r.step(&mut session).unwrap();
        if r.calls() == sample {
            continue;
        }
        calls += 1;
        let w = r.watched();
        assert_eq!(
            w.iter().map(|w| w.name.as_str()).collect::<Vec<_>>(),
            ["aq", "t", "K0", "n"]
        );
        assert_eq!(watched(w, "t"), &WatchValue::Number(t));
        assert_eq!(watched(w, "n"), &WatchValue::Number(3.0));
        let q_d = session.log().rows().last().unwrap()[4..7].to_vec();
        let aq: Vec<f64> = (0..3)
            .map(|k| WN[k] * WN[k] * (q_d[k] - q[k]) - 2.0 * WN[k] * qd[k])
            .collect();
        let WatchValue::Vector(got) = watched(w, "aq") else {
            panic!("aq is not a Vector")
        };
        for k in 0..3 {
            assert!(
                (got[k] - aq[k]).abs() <= 1e-12,
                "aq[{k}]: {} {}",
                got[k],
                aq[k]
            );
        }
        assert_eq!(
            watched(w, "K0"),
            &WatchValue::Matrix {
                rows: 3,
                cols: 3,
                values: vec![25.0, 0.0, 0.0, 0.0, 36.0, 0.0, 0.0, 0.0, 49.0]
            }
        );
    }
    assert_eq!(calls, 5, "t = 0, 0.04, ..., 0.16 in 200 steps of 1 ms");
    assert_eq!(r.watch_log().len(), calls);
    let (header, cells) = watch_columns(r.watch_log());
    assert_eq!(
        header,
        [
            "aq[0]", "aq[1]", "aq[2]", "t", "K0[0][0]", "K0[0][1]", "K0[0][2]", "K0[1][0]",
            "K0[1][1]", "K0[1][2]", "K0[2][0]", "K0[2][1]", "K0[2][2]", "n"
        ]
    );
    assert_eq!(cells.len(), calls);
    assert_eq!(cells[1][3], Some(0.04));
}

#[test]
fn a_name_keeps_its_shape_and_is_a_variables_name() {
    assert_eq!(
        first_error(
            "fn control(s) {\n\
             watch(\"x\", s.q);\n\
             watch(\"x\", 1.0);\n\
             s.phi\n\
             }\n"
        ),
        "w.rhai:3:1: at t = 0.000 s, control(s): watch(\"x\", ...): a number, but it was a \
         Vector of 3 at its first watch (a watched name keeps its shape; watch this one under \
         another name)"
    );
    assert_eq!(
        first_error("fn control(s) {\n    watch(\"a b\", 1.0);\n    s.phi\n}\n"),
        "w.rhai:2:5: at t = 0.000 s, control(s): watch(\"a b\", ...): a name is 1 to 32 \
         letters, digits or _, starting with a letter or _ (as a variable's name)"
    );
    assert_eq!(
        first_error("fn control(s) {\n    watch(\"m\", s.memory);\n    s.phi\n}\n"),
        "w.rhai:2:5: at t = 0.000 s, control(s): watch(\"m\", value): the value must be a \
         number, a Vector or a Matrix, not Memory"
    );
    // Watched again in the same call: the last value.
    let (mut r, mut session) =
        runner("fn control(s) { watch(\"x\", 1.0); watch(\"x\", 2.0); s.phi }");
    r.step(&mut session).unwrap();
    assert_eq!(r.watched().len(), 1);
    assert_eq!(watched(r.watched(), "x"), &WatchValue::Number(2.0));
}

#[test]
fn the_sheets_cells_are_the_calls_state_by_simtwos_coordinates() {
    let (mut r, mut session) = runner(
        "fn control(s) {\n\
         watch(\"W_mat\", RangeToMatrix(12, 10, 3, 1));\n\
         watch(\"M_mat\", rangetomatrix(24, 7, 3, 3));\n\
         watch(\"B_mat\", RANGETOMATRIX(32, 7, 3, 3));\n\
         watch(\"phi\", RangeToMatrix(24, 10, 3, 1));\n\
         watch(\"xyz\", RangeToMatrix(12, 9, 3, 1));\n\
         watch(\"vertical\", GetRCValue(10, 2));\n\
         watch(\"q2_deg\", GetRCValue(3, 8));\n\
         s.phi\n\
         }\n",
    );
    // Away from q = 0, so that the cells differ from one another.
    r.run_for(&mut session, 0.5).unwrap();
    let before_call = (session.q().to_vec(), session.qd().to_vec());
    r.sample_now(&session);
    r.step(&mut session).unwrap();
    let (q, qd) = before_call;
    let model = session.model().clone();
    let mut ws = Workspace::new(&model);
    all_terms(&model, &mut ws, &q, &qd);
    let w = r.watched();
    assert_eq!(watched(w, "W_mat"), &WatchValue::Vector(WN.to_vec()));
    let m: Vec<f64> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| ws.m[(i, j)])
        .collect();
    assert_eq!(
        watched(w, "M_mat"),
        &WatchValue::Matrix {
            rows: 3,
            cols: 3,
            values: m
        }
    );
    let b: Vec<f64> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| ws.b[(i, j)])
        .collect();
    assert_eq!(
        watched(w, "B_mat"),
        &WatchValue::Matrix {
            rows: 3,
            cols: 3,
            values: b
        }
    );
    assert_eq!(
        watched(w, "phi"),
        &WatchValue::Vector(ws.phi.as_slice().to_vec())
    );
    assert_eq!(watched(w, "xyz"), &WatchValue::Vector(vec![0.6, 0.4, 0.0]));
    assert_eq!(watched(w, "vertical"), &WatchValue::Number(1.0));
    assert_eq!(watched(w, "q2_deg"), &WatchValue::Number(q[1].to_degrees()));
}

#[test]
fn a_cell_the_sheet_does_not_mirror_says_which_it_does() {
    assert_eq!(
        first_error("fn control(s) {\n    let x = RangeToMatrix(1, 1, 1, 1);\n    s.phi\n}\n"),
        "w.rhai:2:13: at t = 0.000 s, control(s): RangeToMatrix(1, 1, 1, 1): cell (1, 1) is \
         not one that idlab's sheet mirrors; the cells read are (10, 2) Vertical (1 for the \
         vertical SCARA, else 0), (2..4, 8) measured q (deg, deg, m), (12..14, 8) measured pen \
         x, y, z (m), (12..14, 9) set point X, Y, Z (m), (12..14, 10) wn (rad/s), (20..22, 8) \
         error q - q_d (deg, deg, m), (24..26, 7..9) M, (24..26, 10) phi, (28..30, 7..9) C, \
         (32..34, 7..9) B"
    );
    assert_eq!(
        first_error("fn control(s) {\n    let x = GetRCValue(17, 9);\n    s.phi\n}\n"),
        "w.rhai:2:13: at t = 0.000 s, control(s): GetRCValue(17, 9): cell (17, 9) is aq, \
         which the script writes (MatrixToRangeF or watch); idlab does not read it back: keep \
         the value in a variable"
    );
    // A range running off its block.
    assert!(
        first_error("fn control(s) { let x = RangeToMatrix(12, 10, 4, 1); s.phi }")
            .contains("cell (15, 10) is not one that idlab's sheet mirrors")
    );
}

#[test]
fn matrix_to_range_f_writes_r_aq_u_as_watch_does() {
    let body = "let K0 = diag(s.wn) * diag(s.wn);\n\
                let K1 = 2.0 * diag(s.wn);\n\
                let R_mat = MAdd(s.qdd_d, MAdd(MMult(K1, s.qd_d), MMult(K0, s.q_d)));\n\
                let Aq_mat = MSub(MSub(R_mat, MMult(K0, s.q)), MMult(K1, s.qd));\n\
                let U_mat = s.M * Aq_mat + s.C * s.qd + s.B * s.qd + s.phi;\n";
    let sheet = format!(
        "fn control(s) {{\n{body}\
         MatrixToRangeF(16, 8, R_mat, \"%.3f\");\n\
         matrixtorangef(16, 9, MTran(MTran(Aq_mat)), \"%.3f\");\n\
         MATRIXTORANGEF(16, 10, U_mat, \"%.3f\");\n\
         U_mat\n}}\n"
    );
    let watching = format!(
        "fn control(s) {{\n{body}\
         watch(\"r\", R_mat);\n\
         watch(\"aq\", Aq_mat);\n\
         watch(\"u\", U_mat);\n\
         U_mat\n}}\n"
    );
    let (mut a, mut sa) = runner(&sheet);
    let (mut b, mut sb) = runner(&watching);
    for _ in 0..100 {
        a.step(&mut sa).unwrap();
        b.step(&mut sb).unwrap();
        assert_eq!(a.watched(), b.watched());
    }
    assert_eq!(
        a.watched()
            .iter()
            .map(|w| w.name.as_str())
            .collect::<Vec<_>>(),
        ["r", "aq", "u"]
    );
    assert_eq!(
        first_error("fn control(s) {\n    MatrixToRangeF(16, 11, s.q, \"%.3f\");\n    s.phi\n}\n"),
        "w.rhai:2:5: at t = 0.000 s, control(s): MatrixToRangeF(16, 11, ...): idlab's sheet \
         takes the script's r, aq, u (and M, phi, C, B) at their first cell: (16, 8) r, (16, 9) \
         aq, (16, 10) u, (24, 7) M, (24, 10) phi, (28, 7) C, (32, 7) B"
    );
    assert_eq!(
        first_error("fn control(s) {\n    MatrixToRangeF(16, 9, s.M, \"%.3f\");\n    s.phi\n}\n"),
        "w.rhai:2:5: at t = 0.000 s, control(s): MatrixToRangeF(16, 9, ...): the cells of aq \
         hold a column (a Vector or an n x 1 Matrix), not a 3x3 Matrix"
    );
}

#[test]
fn a_nan_from_a_division_is_reported_at_the_division() {
    // The review's case: 1/2 is the integer 0, and phi / 0 holds NaN and infinities.
    assert_eq!(
        first_error(
            "fn control(s) {\n\
             \x20   let k = 1/2;\n\
             \x20   let u = s.phi / k;\n\
             \x20   let v = u * 1.0;\n\
             \x20   v\n\
             }\n"
        ),
        "w.rhai:3:19: at t = 0.000 s, control(s): the command of joint 1 is inf; this division \
         made the first non-finite number: Vector / 0 holds inf"
    );
    // A number divided by a number, inside a function of the script's.
    assert_eq!(
        first_error(
            "fn ratio(a, b) {\n\
             \x20   a / b\n\
             }\n\
             fn control(s) {\n\
             \x20   let g = ratio(s.q[0], s.q[1]);\n\
             \x20   s.phi + vector(g, 0.0, 0.0)\n\
             }\n"
        ),
        "w.rhai:2:7: at t = 0.000 s, control(s): the command of joint 1 is NaN; this division \
         made the first non-finite number: 0 / 0 = NaN"
    );
    // A NaN from elsewhere keeps the result's line.
    assert_eq!(
        first_error("fn control(s) {\n    let x = sqrt(-1.0);\n    s.phi + vector(x, 0, 0)\n}\n"),
        "w.rhai:3:11: at t = 0.000 s, control(s): the command of joint 1 is NaN"
    );
}
