//! The dynamics algorithms checked against each other, against the seed's closed forms for the
//! SCARA and against finite differences of the energies.
#![allow(clippy::unwrap_used)]

mod common;

use common::{max_diff, robots, Rng};
use idlab_core::{
    all_terms, christoffel, coriolis_matrix, crba, forward_dynamics, forward_kinematics,
    gravity_torque, inertia_sum, jacobians, kinetic_energy, motor_terms, potential_energy, presets,
    rnea, Orientation, Robot, Workspace,
};
use nalgebra::{DMatrix, DVector};

/// Agreement with a closed form evaluated in f64.
const CLOSED_FORM_TOL: f64 = 1e-12;
/// Agreement of two exact algorithms, relative to the size of the values.
const ALGORITHM_RTOL: f64 = 1e-9;
/// Agreement with a central finite difference (step FD_STEP), relative.
const FD_RTOL: f64 = 2e-5;
const FD_STEP: f64 = 1e-5;
/// Random states per robot.
const STATES: usize = 20;
/// Random arms besides the presets.
const RANDOM_ARMS: usize = 40;

fn scale(v: &[f64]) -> f64 {
    1.0 + v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

fn assert_close(what: &str, got: &[f64], want: &[f64], rtol: f64) {
    let tol = rtol * scale(want);
    let diff = max_diff(got, want);
    assert!(
        diff <= tol,
        "{what}: differs by {diff:e} (tolerance {tol:e})\n got  {got:?}\n want {want:?}"
    );
}

fn random_state(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        rng.vec(n, -3.0, 3.0),
        rng.vec(n, -2.0, 2.0),
        rng.vec(n, -5.0, 5.0),
    )
}

/// rnea at (q, qd, qdd) into a fresh vector.
fn tau(robot: &Robot, ws: &mut Workspace, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    forward_kinematics(robot, ws, q);
    rnea(robot, ws, qd, qdd);
    ws.tau.as_slice().to_vec()
}

fn mass_matrix(robot: &Robot, ws: &mut Workspace, q: &[f64]) -> DMatrix<f64> {
    forward_kinematics(robot, ws, q);
    crba(robot, ws);
    ws.d.clone()
}

#[test]
fn scara_matches_seed_closed_forms() {
    let mut rng = Rng::new(1);
    for orientation in [Orientation::Horizontal, Orientation::Vertical] {
        let robot = presets::scara(orientation);
        let mut ws = Workspace::new(&robot);
        let (m1, m2, m3) = (0.2, 0.2, 0.1);
        let (l1, l2, lc1, lc2) = (0.6, 0.4, 0.3, 0.2);
        let g = 9.8;
        // Izz of each box about its centre: m (lx^2 + ly^2) / 12.
        let iz1 = m1 * (0.6 * 0.6 + 0.04 * 0.04) / 12.0;
        let iz2 = m2 * (0.4 * 0.4 + 0.04 * 0.04) / 12.0;
        let iz3 = m3 * (0.02 * 0.02 + 0.02 * 0.02) / 12.0;
        for _ in 0..200 {
            let q = rng.vec(3, -3.2, 3.2);
            let qd = rng.vec(3, -3.0, 3.0);
            all_terms(&robot, &mut ws, &q, &qd);
            let (c1, s2, c2) = (q[0].cos(), q[1].sin(), q[1].cos());
            let c12 = (q[0] + q[1]).cos();
            let d11 = m1 * lc1 * lc1
                + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2)
                + m3 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2)
                + iz1
                + iz2
                + iz3;
            let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + m3 * (l2 * l2 + l1 * l2 * c2) + iz2 + iz3;
            let d22 = m2 * lc2 * lc2 + m3 * l2 * l2 + iz2 + iz3;
            let d = [d11, d12, 0.0, d12, d22, 0.0, 0.0, 0.0, m3];
            let got_d: Vec<f64> = ws.d.transpose().as_slice().to_vec(); // row-major
            assert_close("D(q)", &got_d, &d, CLOSED_FORM_TOL);
            // c121 = c211 = c221 = -c112 = h; every other symbol is zero.
            let h = -(m2 * l1 * lc2 + m3 * l1 * l2) * s2;
            for i in 0..3 {
                for j in 0..3 {
                    for k in 0..3 {
                        let want = match (i, j, k) {
                            (0, 1, 0) | (1, 0, 0) | (1, 1, 0) => h,
                            (0, 0, 1) => -h,
                            _ => 0.0,
                        };
                        let got = ws.christoffel_symbol(i, j, k);
                        assert!(
                            (got - want).abs() <= CLOSED_FORM_TOL,
                            "c{}{}{} = {got}, want {want}",
                            i + 1,
                            j + 1,
                            k + 1
                        );
                    }
                }
            }
            let c = [
                h * qd[1],
                h * (qd[0] + qd[1]),
                0.0,
                -h * qd[0],
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ];
            assert_close("C(q, qd)", ws.c.transpose().as_slice(), &c, CLOSED_FORM_TOL);
            let phi = match orientation {
                Orientation::Horizontal => [0.0, 0.0, -m3 * g],
                // The corrected vertical phi: l1 (not lc1) in the m2 and m3 terms.
                Orientation::Vertical => [
                    g * (m1 * lc1 * c1 + m2 * (l1 * c1 + lc2 * c12) + m3 * (l1 * c1 + l2 * c12)),
                    g * c12 * (m2 * lc2 + m3 * l2),
                    0.0,
                ],
            };
            assert_close("phi(q)", ws.phi.as_slice(), &phi, CLOSED_FORM_TOL);
            // B = diag(Bm + Kb Km / R) = 0.1 + 0.56^2 / 0.12.
            let b = 0.1 + 0.56 * 0.56 / 0.12;
            for k in 0..3 {
                assert!((ws.b[(k, k)] - b).abs() < CLOSED_FORM_TOL);
                assert_eq!(ws.m[(k, k)], ws.d[(k, k)], "Jm = 0, so M = D");
            }
        }
    }
}

#[test]
fn mass_matrix_columns_are_rnea_differences() {
    let mut rng = Rng::new(2);
    for robot in robots(20, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, _, _) = random_state(&mut rng, n);
            let zero = vec![0.0; n];
            let d = mass_matrix(&robot, &mut ws, &q);
            let bias = tau(&robot, &mut ws, &q, &zero, &zero);
            for i in 0..n {
                let mut e = zero.clone();
                e[i] = 1.0;
                let t = tau(&robot, &mut ws, &q, &zero, &e);
                let col: Vec<f64> = t.iter().zip(&bias).map(|(a, b)| a - b).collect();
                assert_close(
                    &format!("{}: D column {i}", robot.name()),
                    d.column(i).as_slice(),
                    &col,
                    ALGORITHM_RTOL,
                );
            }
        }
    }
}

/// The joint-frame CRBA from q alone against the frame-0 CRBA after the kinematics and against
/// the textbook sum over the Jacobians: three ways to D, on the presets and random arms of 1 to
/// 7 joints (7 takes the run-time-length path).
#[test]
fn joint_frame_mass_matrix_equals_frame_zero_crba_and_textbook_sum() {
    let mut rng = Rng::new(31);
    for robot in robots(32, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let mut fresh = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, _, _) = random_state(&mut rng, n);
            let d_frame0 = mass_matrix(&robot, &mut ws, &q);
            jacobians(&robot, &mut ws);
            inertia_sum(&robot, &mut ws);
            let d_sum = ws.d.clone();
            idlab_core::mass_matrix(&robot, &mut fresh, &q);
            let name = robot.name();
            assert_close(
                &format!("{name}: joint-frame D vs frame-0 CRBA D"),
                fresh.d.as_slice(),
                d_frame0.as_slice(),
                ALGORITHM_RTOL,
            );
            assert_close(
                &format!("{name}: joint-frame D vs textbook sum D"),
                fresh.d.as_slice(),
                d_sum.as_slice(),
                ALGORITHM_RTOL,
            );
        }
    }
}

#[test]
fn textbook_sum_equals_crba_and_is_positive_definite() {
    let mut rng = Rng::new(3);
    for robot in robots(30, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, _, _) = random_state(&mut rng, n);
            let d_crba = mass_matrix(&robot, &mut ws, &q);
            jacobians(&robot, &mut ws);
            inertia_sum(&robot, &mut ws);
            assert_close(
                &format!("{}: sum D vs CRBA D", robot.name()),
                ws.d.as_slice(),
                d_crba.as_slice(),
                ALGORITHM_RTOL,
            );
            assert_close(
                "D symmetric",
                d_crba.as_slice(),
                d_crba.transpose().as_slice(),
                1e-14,
            );
            motor_terms(&robot, &mut ws);
            let eig = ws.m.clone().symmetric_eigen().eigenvalues;
            assert!(
                eig.min() > 0.0,
                "{}: M not positive definite: {eig}",
                robot.name()
            );
        }
    }
}

#[test]
fn rnea_equals_m_qdd_plus_c_qd_plus_phi() {
    let mut rng = Rng::new(4);
    for robot in robots(40, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, n);
            all_terms(&robot, &mut ws, &q, &qd);
            let want = &ws.d * DVector::from_column_slice(&qdd) + &ws.cqd + &ws.phi;
            let got = tau(&robot, &mut ws, &q, &qd, &qdd);
            assert_close(
                &format!("{}: rnea vs D qdd + C qd + phi", robot.name()),
                &got,
                want.as_slice(),
                ALGORITHM_RTOL,
            );
        }
    }
}

#[test]
fn gravity_is_rnea_at_rest_and_coriolis_vanishes_at_rest() {
    let mut rng = Rng::new(5);
    for robot in robots(50, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let zero = vec![0.0; n];
        for _ in 0..STATES {
            let (q, qd, _) = random_state(&mut rng, n);
            let at_rest = tau(&robot, &mut ws, &q, &zero, &zero);
            gravity_torque(&robot, &mut ws);
            assert_close(
                "phi vs rnea(q, 0, 0)",
                ws.phi.as_slice(),
                &at_rest,
                ALGORITHM_RTOL,
            );
            jacobians(&robot, &mut ws);
            christoffel(&robot, &mut ws);
            coriolis_matrix(&mut ws, &zero);
            assert!(ws.c.iter().all(|&c| c == 0.0), "C(q, 0) must be 0");
            // C qd = rnea(q, qd, 0) - rnea(q, 0, 0).
            coriolis_matrix(&mut ws, &qd);
            let cqd = &ws.c * DVector::from_column_slice(&qd);
            let moving = tau(&robot, &mut ws, &q, &qd, &zero);
            let want: Vec<f64> = moving.iter().zip(&at_rest).map(|(a, b)| a - b).collect();
            assert_close(
                "C qd vs rnea difference",
                cqd.as_slice(),
                &want,
                ALGORITHM_RTOL,
            );
        }
    }
}

#[test]
fn forward_dynamics_inverts_rnea() {
    let mut rng = Rng::new(6);
    for robot in robots(60, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, n);
            let t = tau(&robot, &mut ws, &q, &qd, &qdd);
            // u = D qdd + C qd + phi + J qdd + B qd.
            let u: Vec<f64> = (0..n)
                .map(|k| {
                    let m = &robot.links()[k].motor;
                    t[k] + m.reflected_inertia() * qdd[k] + m.damping() * qd[k]
                })
                .collect();
            forward_dynamics(&robot, &mut ws, &q, &qd, &u).unwrap();
            assert_close(
                &format!("{}: forward(rnea(qdd)) vs qdd", robot.name()),
                ws.qdd.as_slice(),
                &qdd,
                1e-7,
            );
        }
    }
}

/// dD/dt along qd by central differences.
fn mdot(robot: &Robot, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let step = |s: f64| -> Vec<f64> { q.iter().zip(qd).map(|(a, b)| a + s * b).collect() };
    let plus = mass_matrix(robot, ws, &step(FD_STEP));
    let minus = mass_matrix(robot, ws, &step(-FD_STEP));
    (plus - minus) / (2.0 * FD_STEP)
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric() {
    let mut rng = Rng::new(7);
    for robot in robots(70, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, qd, _) = random_state(&mut rng, n);
            let md = mdot(&robot, &mut ws, &q, &qd);
            all_terms(&robot, &mut ws, &q, &qd);
            let c = ws.c.clone();
            let c_ct = &c + c.transpose();
            assert_close(
                &format!("{}: Mdot vs C + C^T", robot.name()),
                md.as_slice(),
                c_ct.as_slice(),
                FD_RTOL,
            );
            let nmat = &md - 2.0 * &c;
            let sym = &nmat + nmat.transpose();
            assert!(
                sym.amax() <= FD_RTOL * (1.0 + md.amax()),
                "Mdot - 2C not skew: {sym}"
            );
        }
    }
}

#[test]
fn euler_lagrange_residual_of_the_energies_matches_rnea() {
    // tau_k = d/dt(dK/dqd_k) - dK/dq_k + dP/dq_k, with dK/dqd = D qd (K is quadratic in qd)
    // and the q-derivatives of K and P by central differences of the energy functions.
    let mut rng = Rng::new(8);
    for robot in robots(80, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, n);
            let d = mass_matrix(&robot, &mut ws, &q);
            let md = mdot(&robot, &mut ws, &q, &qd);
            let qd_v = DVector::from_column_slice(&qd);
            let mut lhs = &d * DVector::from_column_slice(&qdd) + &md * &qd_v;
            for k in 0..n {
                let energies = |ws: &mut Workspace, s: f64| {
                    let mut qs = q.clone();
                    qs[k] += s;
                    forward_kinematics(&robot, ws, &qs);
                    // Rigid-body kinetic energy only: drop the rotor term to compare with rnea.
                    let rotor: f64 = robot
                        .links()
                        .iter()
                        .zip(&qd)
                        .map(|(l, v)| 0.5 * l.motor.reflected_inertia() * v * v)
                        .sum();
                    (
                        kinetic_energy(&robot, ws, &qd) - rotor,
                        potential_energy(&robot, ws),
                    )
                };
                let (kp, pp) = energies(&mut ws, FD_STEP);
                let (km, pm) = energies(&mut ws, -FD_STEP);
                lhs[k] += -(kp - km) / (2.0 * FD_STEP) + (pp - pm) / (2.0 * FD_STEP);
            }
            let want = tau(&robot, &mut ws, &q, &qd, &qdd);
            assert_close(
                &format!("{}: Euler-Lagrange residual vs rnea", robot.name()),
                lhs.as_slice(),
                &want,
                FD_RTOL,
            );
        }
    }
}

#[test]
fn kinetic_energy_is_half_qd_m_qd() {
    let mut rng = Rng::new(9);
    for robot in robots(90, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, qd, _) = random_state(&mut rng, n);
            all_terms(&robot, &mut ws, &q, &qd);
            let v = DVector::from_column_slice(&qd);
            let want = 0.5 * v.dot(&(&ws.m * &v));
            let got = kinetic_energy(&robot, &ws, &qd);
            assert!(
                (got - want).abs() <= ALGORITHM_RTOL * (1.0 + want.abs()),
                "{got} vs {want}"
            );
        }
    }
}

#[test]
fn jacobians_match_finite_differences_of_kinematics() {
    let mut rng = Rng::new(10);
    for robot in robots(100, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        for _ in 0..5 {
            let (q, _, _) = random_state(&mut rng, n);
            forward_kinematics(&robot, &mut ws, &q);
            jacobians(&robot, &mut ws);
            let (jv, jac) = (ws.jv.clone(), ws.jacobian.clone());
            for j in 0..n {
                let mut qp = q.clone();
                qp[j] += FD_STEP;
                forward_kinematics(&robot, &mut ws, &qp);
                let (com_p, tool_p) = (ws.com.clone(), ws.tool_position());
                let mut qm = q.clone();
                qm[j] -= FD_STEP;
                forward_kinematics(&robot, &mut ws, &qm);
                for i in 0..n {
                    let fd = (com_p[i] - ws.com[i]) / (2.0 * FD_STEP);
                    assert_close(
                        "Jv_ci column",
                        jv[i * n + j].as_slice(),
                        fd.as_slice(),
                        FD_RTOL,
                    );
                }
                let fd = (tool_p - ws.tool_position()) / (2.0 * FD_STEP);
                assert_close(
                    "tool Jacobian column",
                    jac.fixed_view::<3, 1>(0, j).clone_owned().as_slice(),
                    fd.as_slice(),
                    FD_RTOL,
                );
            }
        }
    }
}

/// Joint-frame Newton-Euler from (q, qd, qdd) alone against the frame-0 one after the
/// kinematics, and against D qdd + (C qd + phi) from the frame-0 CRBA and the forward dynamics'
/// bias: on the presets and random arms of 1 to 7 joints.
#[test]
fn joint_frame_inverse_dynamics_equals_frame_zero_rnea() {
    let mut rng = Rng::new(41);
    for robot in robots(42, RANDOM_ARMS) {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let mut fresh = Workspace::new(&robot);
        for _ in 0..STATES {
            let (q, qd, qdd) = random_state(&mut rng, n);
            let want = tau(&robot, &mut ws, &q, &qd, &qdd);
            idlab_core::inverse_dynamics(&robot, &mut fresh, &q, &qd, &qdd);
            assert_close(
                &format!("{}: joint-frame tau vs frame-0 RNEA", robot.name()),
                fresh.tau.as_slice(),
                &want,
                ALGORITHM_RTOL,
            );
            let d = mass_matrix(&robot, &mut ws, &q);
            let bias = tau(&robot, &mut ws, &q, &qd, &vec![0.0; n]);
            let d_qdd = &d * DVector::from_column_slice(&qdd);
            let sum: Vec<f64> = (0..n).map(|k| d_qdd[k] + bias[k]).collect();
            assert_close(
                "joint-frame tau vs D qdd + bias",
                fresh.tau.as_slice(),
                &sum,
                ALGORITHM_RTOL,
            );
        }
    }
}
