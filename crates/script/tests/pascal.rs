//! The lab's SimTwo names (in the letter cases its code writes them) and shapes: vectors as
//! n x 1 matrices, mixed with Vectors and returned as the command.
#![allow(clippy::unwrap_used)]

use idlab_core::lab::scenario::Scenario;
use idlab_script::{Matrix, Script, ScriptRunner, Vector};
use rhai::Dynamic;

/// What one call stores in `s.memory.x`, `body` running before it.
fn value(body: &str) -> Dynamic {
    let source = format!("fn control(s) {{\n{body}\ns.phi\n}}\n");
    let script = Script::compile("lab.rhai", &source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0, 6.0, 7.0]);
    runner.step(&mut session).unwrap();
    runner.memory().remove("x").unwrap()
}

fn matrix(body: &str) -> Matrix {
    value(body).cast::<Matrix>()
}

fn rows(rows: &[&[f64]]) -> Matrix {
    Matrix::from_rows(&rows.iter().map(|r| r.to_vec()).collect::<Vec<_>>()).unwrap()
}

#[test]
fn the_labs_matrix_functions_in_its_letter_cases() {
    for zeros in ["Mzeros", "MZeros", "mzeros", "MZEROS"] {
        assert_eq!(
            matrix(&format!("s.memory.x = {zeros}(2, 3);")),
            Matrix::zeros(2, 3).unwrap()
        );
    }
    for eye in ["Meye", "MEye", "meye"] {
        assert_eq!(
            matrix(&format!("s.memory.x = {eye}(3);")),
            Matrix::identity(3).unwrap()
        );
    }
    assert_eq!(
        matrix("s.memory.x = MTran(matrix([[1, 2, 3], [4, 5, 6]]));"),
        rows(&[&[1.0, 4.0], &[2.0, 5.0], &[3.0, 6.0]])
    );
    assert_eq!(
        matrix("s.memory.x = MMultReal(Meye(2), 2.5);"),
        rows(&[&[2.5, 0.0], &[0.0, 2.5]])
    );
    assert_eq!(
        value("s.memory.x = MGetV(matrix([[1, 2], [3, 4]]), 1, 0);").cast::<f64>(),
        3.0
    );
    assert_eq!(value("s.memory.x = Mgetv(s.wn, 2, 0);").cast::<f64>(), 7.0);
}

#[test]
fn msetv_changes_the_callers_matrix_0_based() {
    // The seed's gains, as Appendix D writes them.
    let k0 = matrix(
        "let W_mat = s.wn;\n\
         let K0_mat = Mzeros(3,3);\n\
         MSetV(K0_mat,0,0,MGetV(W_mat,0,0)*MGetV(W_mat,0,0));\n\
         MSetV(K0_mat,1,1,MGetV(W_mat,1,0)*MGetV(W_mat,1,0));\n\
         Msetv(K0_mat,2,2,MGetV(W_mat,2,0)*MGetV(W_mat,2,0));\n\
         s.memory.x = K0_mat;",
    );
    assert_eq!(k0, Matrix::diag(&Vector(vec![25.0, 36.0, 49.0])).unwrap());
    // An integer value, and a Vector's element (column 0).
    let v = value("let v = zeros(3); MSetV(v, 1, 0, 2); s.memory.x = v;").cast::<Vector>();
    assert_eq!(v, Vector(vec![0.0, 2.0, 0.0]));
}

#[test]
fn an_index_outside_names_the_shape() {
    let script = Script::compile(
        "lab.rhai",
        "fn control(s) {\n    let m = Mzeros(3, 1);\n    MSetV(m, 3, 0, 1.0);\n    s.phi\n}\n",
    )
    .unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let e = runner.step(&mut session).unwrap_err().to_string();
    assert_eq!(
        e,
        "lab.rhai:3:5: at t = 0.000 s, control(s): element (3, 0) is outside the 3x1 matrix \
         (rows 0..2, columns 0..0)"
    );
}

#[test]
fn an_n_by_1_matrix_is_a_vector() {
    // MAdd, MSub, MMult and + - of a 3x1 matrix and a Vector give a Vector.
    let v = value("let r = Mzeros(3, 1); MSetV(r, 0, 0, 1.0); s.memory.x = MAdd(r, s.wn);")
        .cast::<Vector>();
    assert_eq!(v, Vector(vec![6.0, 6.0, 7.0]));
    let v = value("s.memory.x = MSub(s.wn, MMultReal(MTran(MTran(s.wn)), 2));").cast::<Vector>();
    assert_eq!(v, Vector(vec![-5.0, -6.0, -7.0]));
    let v = value("s.memory.x = Mzeros(3, 1) + s.wn - Mzeros(3, 1);").cast::<Vector>();
    assert_eq!(v, Vector(vec![5.0, 6.0, 7.0]));
    let m = matrix("s.memory.x = MMult(Meye(3), MTran(MTran(s.wn)));");
    assert_eq!(m, Vector(vec![5.0, 6.0, 7.0]).to_column());
    // A model function takes one too.
    let pen = value("s.memory.x = DK(Mzeros(3, 1)).pen;").cast::<Vector>();
    assert_eq!(pen.len(), 3);
    // Shapes that disagree say so.
    let script = Script::compile(
        "lab.rhai",
        "fn control(s) {\n    MAdd(Mzeros(2, 1), s.wn)\n}\n",
    )
    .unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    assert_eq!(
        runner.step(&mut session).unwrap_err().to_string(),
        "lab.rhai:2:5: at t = 0.000 s, control(s): MAdd(a, b): a 2x1 matrix and a vector of 3 \
         elements (a Vector is an n x 1 column)"
    );
}

#[test]
fn the_labs_control_in_its_shapes_runs_as_computed_torque() {
    // The seed's Control procedure's outer and inner loops with the lab's 3x1 matrices, its
    // names and its letter cases; the command is a 3x1 matrix.
    let lab = "fn control(s) {\n\
        let W_mat = s.wn;\n\
        let K0_mat = Mzeros(3,3);\n\
        let K1_mat = MZeros(3,3);\n\
        for i in 0..3 {\n\
            MSetV(K0_mat,i,i,MGetV(W_mat,i,0)*MGetV(W_mat,i,0));\n\
            Msetv(K1_mat,i,i,2*MGetV(W_mat,i,0));\n\
        }\n\
        let Q = Mzeros(3,1); let Qd = Mzeros(3,1); let Qr = Mzeros(3,1);\n\
        for i in 0..3 {\n\
            MSetV(Q,i,0,s.q[i]); MSetV(Qd,i,0,s.qd[i]); MSetV(Qr,i,0,s.q_d[i]);\n\
        }\n\
        let r = MAdd(MMult(K0_mat, Qr), MAdd(MMult(K1_mat, s.qd_d), s.qdd_d));\n\
        let aq = MSub(MSub(r, MMult(K0_mat, Q)), MMult(K1_mat, Qd));\n\
        let Torque = MAdd(MAdd(MMult(s.M, aq), MMult(MAdd(s.C, s.B), Qd)), s.phi);\n\
        MMultReal(MTran(MTran(Torque)), 1)\n\
        }\n";
    let solution = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/scripts/computed_torque.rhai"
    ))
    .unwrap();
    let run = |text: &str| {
        let script = Script::compile("lab.rhai", text).unwrap();
        let mut session = Scenario::default().build().unwrap();
        let mut runner = ScriptRunner::new(script, &session, &[5.0, 6.0, 7.0]);
        runner.run_for(&mut session, 1.0).unwrap();
        session.q().to_vec()
    };
    let (a, b) = (run(lab), run(&solution));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-9, "{a:?} against {b:?}");
    }
}
