//! The locked hinge's short cut against the chain's own solve.

use super::*;
use crate::algorithm::{joint_trig, AnyAxes};
use crate::control::PidGains;
use crate::model::presets::{scara_plant, PlantOptions};
use crate::model::Orientation;
use crate::model::{box_inertia, JointKind, Motor};

/// A hinge like the lab's RotUp (axis horizontal, stops at 0 and 90 deg, the arm's axes
/// perpendicular to it), its table's centre off the axis so that its weight has a moment.
fn rot_up_hinge(g: f64) -> BaseHinge {
    let half_pi = core::f64::consts::FRAC_PI_2;
    BaseHinge {
        link: Link {
            joint: JointKind::Revolute,
            theta: 0.0,
            d: 0.0,
            a: 0.01,
            alpha: -half_pi,
            mass: 2.0,
            com: Vector3::new(0.1, -0.05, -0.03),
            inertia: box_inertia(2.0, [1.2, 1.2, 0.1]),
            motor: Motor {
                resistance: 0.1,
                i_max: 40.0,
                coulomb: 0.0,
                ..Motor::SIMTWO
            },
            limits: Some(Limits {
                min: 0.0,
                max: half_pi,
            }),
        },
        arm_theta: -half_pi,
        arm_d: -0.06,
        gravity: Vector3::new(0.0, -g, 0.0),
        pid: Pid::new(PidGains {
            kp: vec![20.0],
            ki: vec![0.0],
            kd: vec![200.0],
        }),
    }
}

/// The chain's solve at the hinge's stage state and, when the stop holds it, the arm's rows on
/// the locked hinge: (held, the arm's accelerations).
fn by_the_chain(base: &mut TurningBase) -> (bool, [f64; 3]) {
    joint_trig(&base.chain, &base.q, &mut base.ws.joint_trig);
    let (chain, ws, v, tau) = (&base.chain, &mut base.ws, &base.v, &base.tau);
    solve_for_step(Fixed::<4>, chain, ws, v, tau, MassFactor::Ldlt).expect("the chain's solve");
    let mut qdd = [0.0; 3];
    qdd.copy_from_slice(&base.ws.qdd.as_slice()[1..]);
    let (angle, rate) = base.stage;
    let held = base.held_at_stop(angle, rate);
    if held {
        let arm_tau = [base.tau[1], base.tau[2], base.tau[3]];
        base.solve_arm_on_locked_hinge(&arm_tau, &mut qdd);
    }
    (held, qdd)
}

#[test]
fn the_arm_on_a_locked_hinge_moves_as_the_chain_has_it() {
    let (mut holds, mut frees) = (0, 0);
    for (orientation, angle) in [
        (Orientation::Horizontal, 0.0),
        (Orientation::Vertical, core::f64::consts::FRAC_PI_2),
    ] {
        let arm = scara_plant(orientation, PlantOptions::default()).expect("plant");
        let mut arm_ws = Workspace::new(&arm);
        let mut base = TurningBase::new(rot_up_hinge(9.81), &arm, angle).expect("base");
        for s in 0..200 {
            let x = |k: usize| (0.71 * (s * 11 + k) as f64).sin();
            let q = [2.0 * x(0), 2.5 * x(1), 0.06 * x(2).abs()];
            let v = [4.0 * x(3), 6.0 * x(4), 0.2 * x(5)];
            let tau = [3.0 * x(6), 2.0 * x(7), 5.0 * x(8)];
            // The hinge's own torque, both ways round: the stop holds or lets go.
            let hinge_tau = 40.0 * x(9);
            base.stage = (angle, 0.0);
            base.q[0] = angle;
            base.v[0] = 0.0;
            base.tau[0] = hinge_tau;
            base.q[1..].copy_from_slice(&q);
            base.v[1..].copy_from_slice(&v);
            base.tau[1..].copy_from_slice(&tau);
            let (held, want) = by_the_chain(&mut base);
            joint_trig(&arm, &q, &mut arm_ws.joint_trig);
            joint_trig(&base.chain, &base.q, &mut base.ws.joint_trig);
            let locked = base
                .locked_arm(0, &arm, &mut arm_ws, (&v, &tau), hinge_tau)
                .expect("solve");
            let stop = if held { Stop::Holds } else { Stop::LetsGo };
            assert_eq!(
                locked, stop,
                "{orientation:?} at {q:?}, hinge torque {hinge_tau}"
            );
            if held {
                holds += 1;
                let got = &arm_ws.qdd.as_slice()[..3];
                for k in 0..3 {
                    let scale = 1.0 + want[k].abs();
                    assert!(
                        (got[k] - want[k]).abs() <= 1e-9 * scale,
                        "joint {k}: {} vs {} ({orientation:?} at {q:?})",
                        got[k],
                        want[k]
                    );
                }
            } else {
                frees += 1;
            }
        }
    }
    // Both outcomes were seen.
    assert!(holds > 50 && frees > 50, "{holds} held, {frees} let go");
}

#[test]
fn a_turning_base_refuses_an_arm_it_has_no_solve_for() {
    use alloc::string::ToString;
    let three = scara_plant(Orientation::Horizontal, PlantOptions::default()).expect("plant");
    let base = TurningBase::new(rot_up_hinge(9.81), &three, 0.0).expect("the SCARA");
    for arm in [
        crate::model::presets::planar_2r(),
        crate::model::presets::puma560(),
    ] {
        let n = arm.dof();
        let want = ModelError::TurningBaseArm {
            got: n,
            want: TURNING_BASE_ARM_JOINTS,
        };
        let e = TurningBase::new(rot_up_hinge(9.81), &arm, 0.0).expect_err("refused");
        assert_eq!(e, want);
        assert!(e.to_string().contains(&alloc::format!("got {n}")), "{e}");
        assert_eq!(base.with_arm(&arm).expect_err("refused"), want);
    }
}

#[test]
fn the_held_hinge_torque_is_the_chains_newton_euler() {
    let pi = core::f64::consts::PI;
    for (orientation, angle) in [
        (Orientation::Horizontal, 0.0),
        (Orientation::Vertical, pi / 2.0),
        (Orientation::Horizontal, 0.4),
    ] {
        let arm = scara_plant(orientation, PlantOptions::default()).expect("plant");
        let mut arm_ws = Workspace::new(&arm);
        let mut base = TurningBase::new(rot_up_hinge(9.81), &arm, angle).expect("base");
        let g = base.arm_gravity(angle);
        for s in 0..100 {
            let x = |k: usize| (0.53 * (s * 13 + k) as f64).cos();
            let q = [2.0 * x(0), 2.5 * x(1), 0.06 * x(2).abs()];
            let v = [4.0 * x(3), 6.0 * x(4), 0.2 * x(5)];
            let qdd = [30.0 * x(6), 50.0 * x(7), 2.0 * x(8)];
            joint_trig(&arm, &q, &mut arm_ws.joint_trig);
            let len = Fixed::<3>;
            let (n, f) = inverse_dynamics_and_mass(
                len,
                AnyAxes,
                &arm,
                &mut arm_ws,
                &v,
                Some(&qdd),
                &g,
                None,
            );
            let (offset, trig0) = (base.arm_offset, base.hinge_trig);
            let got = held_first_joint_force(&base.chain, &trig0, offset, &n, &f);
            // The chain's own Newton-Euler at (angle, q), speeds (0, v), accelerations (0, qdd).
            let (cq, cv, cqdd) = (
                [angle, q[0], q[1], q[2]],
                [0.0, v[0], v[1], v[2]],
                [0.0, qdd[0], qdd[1], qdd[2]],
            );
            let chain = base.chain.clone();
            joint_trig(&chain, &cq, &mut base.ws.joint_trig);
            let gc = chain.gravity();
            let four = Fixed::<4>;
            inverse_dynamics_and_mass(
                four,
                AnyAxes,
                &chain,
                &mut base.ws,
                &cv,
                Some(&cqdd),
                &gc,
                None,
            );
            let want = base.ws.tau[0];
            assert!(
                (got - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "{got} vs {want} ({orientation:?} at RotUp {angle}, q {q:?})"
            );
        }
    }
}
