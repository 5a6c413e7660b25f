//! The `puma560` preset against Robotics Toolbox's published values at its nominal pose.
//!
//! The reference numbers are the ones Robotics Toolbox for Python checks its own `Puma560`
//! model against (petercorke/robotics-toolbox-python, `tests/test_DHRobot.py`: `test_inertia`,
//! `test_coriolis`, `test_gravload`), quoted to four decimals; the toolbox compares with numpy's
//! `assert_array_almost_equal(..., decimal=4)`, that is |difference| < 1.5e-4, and so do we. Its
//! `inertia` includes the rotors' reflected inertia (G^2 Jm), as our M = D + J does; its
//! `coriolis` is the Christoffel C(q, qd), as ours is. The toolbox puts frame 0 0.672 m higher
//! (d1), which moves nothing in M, C or the gravity torque.
#![allow(clippy::unwrap_used)]

use idlab_core::{all_terms, presets, Robot, Workspace};
use std::f64::consts::PI;

/// numpy's `decimal=4`.
const DECIMAL_4: f64 = 1.5e-4;

/// The toolbox's `qn`, "a nominal non-singular configuration".
const QN: [f64; 6] = [0.0, PI / 4.0, PI, 0.0, PI / 4.0, 0.0];

/// `test_inertia`: M(qn).
const INERTIA: [[f64; 6]; 6] = [
    [3.6594, -0.4044, 0.1006, -0.0025, 0.0000, -0.0000],
    [-0.4044, 4.4137, 0.3509, 0.0000, 0.0024, 0.0000],
    [0.1006, 0.3509, 0.9378, 0.0000, 0.0015, 0.0000],
    [-0.0025, 0.0000, 0.0000, 0.1925, 0.0000, 0.0000],
    [0.0000, 0.0024, 0.0015, 0.0000, 0.1713, 0.0000],
    [-0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1941],
];

/// `test_coriolis`: C(qn, qd) at qd = (1, 2, 3, 1, 2, 3).
const CORIOLIS_QD: [f64; 6] = [1.0, 2.0, 3.0, 1.0, 2.0, 3.0];
const CORIOLIS: [[f64; 6]; 6] = [
    [-0.1735, -2.0494, -0.1178, -0.0002, -0.0045, 0.0001],
    [0.6274, 1.1572, 1.9287, -0.0015, -0.0003, -0.0000],
    [-0.3608, -0.7734, -0.0018, -0.0009, -0.0064, -0.0000],
    [0.0011, 0.0005, -0.0001, 0.0002, 0.0002, -0.0001],
    [-0.0002, 0.0028, 0.0046, -0.0002, -0.0000, -0.0000],
    [0.0001, 0.0000, 0.0000, 0.0000, 0.0000, 0.0],
];

/// `test_gravload`: the torque that holds the arm at qn against 9.81 m/s^2.
const GRAVLOAD: [f64; 6] = [-0.0000, 31.6399, 6.0351, 0.0000, 0.0283, 0.0];

fn terms(robot: &Robot, qd: &[f64]) -> Workspace {
    let mut ws = Workspace::new(robot);
    all_terms(robot, &mut ws, &QN, qd);
    ws
}

fn assert_matrix(what: &str, got: &nalgebra::DMatrix<f64>, want: &[[f64; 6]; 6]) {
    for (i, row) in want.iter().enumerate() {
        for (j, &w) in row.iter().enumerate() {
            let g = got[(i, j)];
            assert!(
                (g - w).abs() < DECIMAL_4,
                "{what}[{}][{}] = {g:.6}, Robotics Toolbox has {w:.4}",
                i + 1,
                j + 1
            );
        }
    }
}

#[test]
fn inertia_matches_robotics_toolbox() {
    let ws = terms(&presets::puma560(), &[0.0; 6]);
    assert_matrix("M", &ws.m, &INERTIA);
}

#[test]
fn coriolis_matches_robotics_toolbox() {
    let ws = terms(&presets::puma560(), &CORIOLIS_QD);
    assert_matrix("C", &ws.c, &CORIOLIS);
}

#[test]
fn gravity_torque_matches_robotics_toolbox() {
    let ws = terms(&presets::puma560(), &[0.0; 6]);
    for (k, &want) in GRAVLOAD.iter().enumerate() {
        let got = ws.phi[k];
        assert!(
            (got - want).abs() < DECIMAL_4,
            "phi[{}] = {got:.6}, Robotics Toolbox has {want:.4}",
            k + 1
        );
    }
}

/// The shipped robot file is the preset, number for number.
#[test]
fn asset_file_is_the_preset() {
    let text = include_str!("../../../assets/robots/puma560.json");
    let file = idlab_core::json::robot_from_json(text).unwrap();
    let preset = presets::puma560();
    assert_eq!(file.dof(), preset.dof());
    for (k, (a, b)) in file.links().iter().zip(preset.links()).enumerate() {
        assert_eq!(a, b, "link {}", k + 1);
    }
}
