//! The script language: Vector and Matrix, the guide's names, the model functions, the state
//! `s`, memory, commands.
#![allow(clippy::unwrap_used)]

use idlab_core::lab::scenario::{RobotPreset, Scenario};
use idlab_core::scara_ik::Elbow;
use idlab_core::{all_terms, forward_kinematics, presets, Orientation, Workspace};
use idlab_script::{Matrix, Script, ScriptRunner, Vector, STATE_FIELDS};
use rhai::{Dynamic, Map};

/// Round-off allowed between the script's linear algebra and the core's.
const ROUND_OFF: f64 = 1e-12;

/// Runs one call of `control` whose body is `body` (which stores into s.memory) on the
/// vertical SCARA at the default scenario's start; the memory afterwards.
fn memory_after(body: &str) -> Map {
    let source = format!("fn control(s) {{\n{body}\ns.phi\n}}\n");
    let script = Script::compile("t.rhai", &source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0, 6.0, 7.0]);
    runner.step(&mut session).unwrap();
    runner.memory()
}

fn value(body: &str) -> Dynamic {
    memory_after(&format!("s.memory.x = {body};"))
        .remove("x")
        .unwrap()
}

fn vector(body: &str) -> Vec<f64> {
    value(body).cast::<Vector>().0
}

fn number(body: &str) -> f64 {
    value(body).cast::<f64>()
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= ROUND_OFF)
}

#[test]
fn vectors_and_matrices_have_the_guides_operators() {
    assert_eq!(
        vector("vector(1, 2.5, 3) + vector(1.0, 1.0, 1.0)"),
        [2.0, 3.5, 4.0]
    );
    assert_eq!(
        vector("vector(1, 2, 3) - vector([1, 1, 1])"),
        [0.0, 1.0, 2.0]
    );
    assert_eq!(vector("-vector(1, -2)"), [-1.0, 2.0]);
    assert_eq!(vector("2 * vector(1, 2) * 0.5"), [1.0, 2.0]);
    assert_eq!(vector("vector(2, 4) / 2"), [1.0, 2.0]);
    let m = "matrix([[1, 2], [3, 4]])";
    assert_eq!(vector(&format!("{m} * vector(1, 1)")), [3.0, 7.0]);
    assert_eq!(vector(&format!("({m} * {m})[1]")), [15.0, 22.0]);
    assert_eq!(number(&format!("transpose({m})[0][1]")), 3.0);
    assert_eq!(number(&format!("(inverse({m}) * {m})[1][1]")), 1.0);
    assert_eq!(vector(&format!("diag({m})")), [1.0, 4.0]);
    assert_eq!(vector("diag(vector(1, 2)) * vector(3, 4)"), [3.0, 8.0]);
    assert_eq!(vector("(identity(2) * 3.0)[0]"), [3.0, 0.0]);
    assert_eq!(vector("zeros(3)"), [0.0; 3]);
    let lengths = value("len(zeros(2, 4)) + zeros(2, 4).cols() + len(vector(1, 2, 3))");
    assert_eq!(lengths.as_int().unwrap(), 9);
    assert_eq!(number("dot(vector(1, 2), vector(3, 4))"), 11.0);
    assert_eq!(number("norm(vector(3, 4))"), 5.0);
    assert_eq!(
        vector("cross(vector(1, 0, 0), vector(0, 1, 0))"),
        [0.0, 0.0, 1.0]
    );
    // The guide's names, for both types.
    assert_eq!(vector("MAdd(vector(1, 2), vector(3, 4))"), [4.0, 6.0]);
    assert_eq!(vector("MSub(vector(1, 2), vector(3, 4))"), [-2.0, -2.0]);
    assert_eq!(vector(&format!("MMult({m}, vector(1, 0))")), [1.0, 3.0]);
    assert_eq!(vector(&format!("MAdd({m}, {m})[0]")), [2.0, 4.0]);
    assert_eq!(vector(&format!("MSub({m}, {m})[1]")), [0.0, 0.0]);
    assert_eq!(vector(&format!("MMult({m}, identity(2))[1]")), [3.0, 4.0]);
    assert_eq!(vector("MMult(2, vector(1, 2))"), [2.0, 4.0]);
}

#[test]
fn elements_are_read_and_written_by_index() {
    let m = memory_after(
        "let v = zeros(3); v[1] = 2.5; v[2] = 4;\n\
         let m = identity(3); m[0][2] = 7.0; m[1] = vector(1, 2, 3);\n\
         s.memory.v = v; s.memory.m = m; s.memory.e = m[0][2] + v[1];",
    );
    assert_eq!(m["v"].clone().cast::<Vector>().0, [0.0, 2.5, 4.0]);
    let mat = m["m"].clone().cast::<Matrix>();
    assert_eq!(
        (mat.at(0, 2), mat.at(1, 0), mat.at(1, 2), mat.at(2, 2)),
        (7.0, 1.0, 3.0, 1.0)
    );
    assert_eq!(m["e"].clone().cast::<f64>(), 9.5);
}

#[test]
fn math_functions_take_floats_and_integers() {
    assert!((number("atan2(1.0, 1.0)") - std::f64::consts::FRAC_PI_4).abs() < ROUND_OFF);
    assert_eq!(number("sqrt(16)"), 4.0);
    assert_eq!(number("sin(0) + cos(0.0) + abs(-2.0) + max(1.0, 3.0)"), 6.0);
    assert!((number("PI()") - std::f64::consts::PI).abs() < ROUND_OFF);
}

#[test]
fn the_state_holds_every_documented_field_at_the_measured_state() {
    let fields: Vec<String> = STATE_FIELDS
        .iter()
        .map(|f| format!("\"{f}\" in s"))
        .collect();
    let m = memory_after(&format!(
        "s.memory.all = [{}];\ns.memory.s = s.q + s.qd;\ns.memory.t = s.t + s.dt;\n\
         s.memory.vertical = s.vertical; s.memory.wn = s.wn; s.memory.target = s.target;\n\
         s.memory.M = s.M; s.memory.phi = s.phi; s.memory.q_d = s.q_d; s.memory.pen = s.pen;",
        fields.join(", ")
    ));
    let all = m["all"].clone().cast::<rhai::Array>();
    assert!(all.iter().all(|b| b.as_bool().unwrap()), "{all:?}");
    assert_eq!(m["t"].clone().cast::<f64>(), 0.04);
    assert!(m["vertical"].as_bool().unwrap());
    assert_eq!(m["wn"].clone().cast::<Vector>().0, [5.0, 6.0, 7.0]);
    assert_eq!(m["target"].clone().cast::<Vector>().0, [0.6, 0.4, 0.0]);
    // M and phi are the controller model's at q0 = 0.
    let model = presets::scara_model(Orientation::Vertical);
    let mut ws = Workspace::new(&model);
    all_terms(&model, &mut ws, &[0.0; 3], &[0.0; 3]);
    let big_m = m["M"].clone().cast::<Matrix>();
    for i in 0..3 {
        for j in 0..3 {
            assert!((big_m.at(i, j) - ws.m[(i, j)]).abs() <= ROUND_OFF);
        }
    }
    assert!(close(
        &m["phi"].clone().cast::<Vector>().0,
        ws.phi.as_slice()
    ));
    assert!(close(
        &m["pen"].clone().cast::<Vector>().0,
        &[1.0, 0.0, 0.0]
    ));
    // q_d is the set point's IK.
    let scara = idlab_core::scara_ik::Scara::from_robot(&model).unwrap();
    let q_d = scara.inverse(0.6, 0.4, 0.0, Elbow::Negative).unwrap();
    assert!(close(&m["q_d"].clone().cast::<Vector>().0, &q_d));
}

#[test]
fn the_model_functions_agree_with_the_core() {
    let model = presets::scara_model(Orientation::Vertical);
    let mut ws = Workspace::new(&model);
    let (q, qd) = ([0.3, -0.7, 0.05], [1.0, -2.0, 0.3]);
    all_terms(&model, &mut ws, &q, &qd);
    let m = memory_after(
        "let d = dynamics([0.3, -0.7, 0.05], vector(1.0, -2.0, 0.3));\n\
         s.memory.C = d.C; s.memory.phi = d.phi; s.memory.B = d.B;\n\
         let k = DK(vector(0.3, -0.7, 0.05)); s.memory.pen = k.pen; s.memory.R = k.R03;\n\
         s.memory.ik = IK(k.pen[0], k.pen[1], k.pen[2]);\n\
         s.memory.ik_up = IK(k.pen[0], k.pen[1], k.pen[2], 1);\n\
         s.memory.J = jacobian([0.3, -0.7, 0.05]);",
    );
    let c = m["C"].clone().cast::<Matrix>();
    assert!((0..3).all(|i| (0..3).all(|j| (c.at(i, j) - ws.c[(i, j)]).abs() <= ROUND_OFF)));
    assert!(close(
        &m["phi"].clone().cast::<Vector>().0,
        ws.phi.as_slice()
    ));
    forward_kinematics(&model, &mut ws, &q);
    assert!(close(
        &m["pen"].clone().cast::<Vector>().0,
        ws.tool_position().as_slice()
    ));
    let r = m["R"].clone().cast::<Matrix>();
    assert!((r.at(2, 2) - ws.rot[3][(2, 2)]).abs() <= ROUND_OFF);
    // IK undoes DK (the lab's elbow is negative, as q2 = -0.7 here).
    assert!(close(&m["ik"].clone().cast::<Vector>().0, &q));
    let up = m["ik_up"].clone().cast::<Vector>().0;
    assert!(up[1] > 0.0, "{up:?}");
    assert_eq!(m["J"].clone().cast::<Matrix>().rows(), 3);
}

#[test]
fn ik_of_a_point_out_of_reach_says_why() {
    let source = "fn control(s) {\n    let q = IK(2.0, 0.0, 0.0);\n    s.phi\n}\n";
    let script = Script::compile("reach.rhai", source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    let e = runner.step(&mut session).unwrap_err().to_string();
    assert!(e.starts_with("reach.rhai:2:13: "), "{e}");
    assert!(e.contains("out of reach"), "{e}");
    // A script can catch it and decide.
    let m = memory_after(
        "s.memory.x = \"reached\";\ntry { IK(2.0, 0.0, 0.0); } catch (e) { s.memory.x = e; }",
    );
    assert!(m["x"].to_string().contains("out of reach"), "{m:?}");
}

#[test]
fn memory_keeps_what_the_script_stores_from_one_call_to_the_next() {
    let source = "fn control(s) {\n\
        if !(\"first_t\" in s.memory) { s.memory.first_t = s.t; }\n\
        s.memory.calls = (s.memory.calls ?? 0) + 1;\n\
        s.memory.list = s.memory.list ?? [];\n\
        s.memory.list.push(s.t);\n\
        s.memory.last = s.q;\n\
        s.phi\n}\n";
    let script = Script::compile("memory.rhai", source).unwrap();
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    runner.run_for(&mut session, 0.2).unwrap();
    let m = runner.memory();
    assert_eq!(m["calls"].as_int().unwrap(), 5);
    assert_eq!(runner.calls(), 5);
    assert_eq!(m["first_t"].clone().cast::<f64>(), 0.0);
    let list = m["list"].clone().cast::<rhai::Array>();
    assert_eq!(list.len(), 5, "{list:?}");
    // The last call saw q at t = 0.16 s.
    let last = m["last"].clone().cast::<Vector>().0;
    let logged = session.log().row(4);
    assert_eq!((logged[0], &logged[1..4]), (0.16, &last[..]));
    // reset() forgets it.
    runner.reset(&session);
    assert!(runner.memory().is_empty());
}

#[test]
fn a_voltage_command_goes_through_the_motor_model() {
    let source = "fn control(s) { #{ voltage: [100, 0, 0] } }";
    let script = Script::compile("v.rhai", source).unwrap();
    let s = Scenario {
        robot: RobotPreset::ScaraHorizontal,
        ..Scenario::default()
    };
    let mut session = s.build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    runner.run_for(&mut session, 0.1).unwrap();
    let v_max = session.plant().links()[0].motor.v_max;
    assert_eq!(session.motors()[0].voltage, v_max, "clamped to Vmax");
    assert!(session.saturated_s()[0] > 0.0);
    assert!(session.qd()[0] > 0.0);
}

#[test]
fn print_goes_to_the_sink_the_caller_gives() {
    let lines = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    let sink = lines.clone();
    let mut script = Script::compile(
        "p.rhai",
        "fn control(s) { print(`t = ${s.t}`); debug(s.q); s.phi }",
    )
    .unwrap();
    script.on_print(move |text| sink.borrow_mut().push(text.to_string()));
    let mut session = Scenario::default().build().unwrap();
    let mut runner = ScriptRunner::new(script, &session, &[5.0; 3]);
    runner.run_for(&mut session, 0.05).unwrap();
    assert_eq!(
        *lines.borrow(),
        [
            "t = 0.0",
            "vector([0, 0, 0])",
            "t = 0.04",
            "vector([0, 0, 0])"
        ]
        .map(String::from)
    );
}
