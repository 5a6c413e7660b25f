//! What the sheet shows, refreshed every control period: the state, the errors, inverse
//! dynamics' r, aq and u, and the controller model's M, C, B and phi.

use core::f64::consts::PI;

use super::{Lab, Mode};
use crate::algorithm::all_terms;
use crate::control::{inner_loop_torque, outer_loop, Controller};

/// What the sheet shows, refreshed every control period.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Readouts {
    /// Simulated time, s.
    pub t_s: f64,
    /// Measured q1, q2 (deg) and q3 (m).
    pub q: [f64; 3],
    /// Measured pen point (frame 3's origin, the pen's centre), m.
    pub pen: [f64; 3],
    /// q - q_d: deg, deg, m.
    pub error: [f64; 3],
    /// r = qdd_d + K0 q_d + K1 qd_d of inverse dynamics (towards the set point in force).
    pub r: [f64; 3],
    /// aq of inverse dynamics.
    pub aq: [f64; 3],
    /// u of inverse dynamics (what ID applies, or would apply while it is off).
    pub u: [f64; 3],
    /// M(q), rows.
    pub m: [[f64; 3]; 3],
    /// C(q, qd), rows.
    pub c: [[f64; 3]; 3],
    /// B, rows.
    pub b: [[f64; 3]; 3],
    /// phi(q).
    pub phi: [f64; 3],
    /// Motor voltages, V.
    pub voltage: [f64; 3],
    /// Motor currents, A.
    pub current: [f64; 3],
    /// True while inverse dynamics is on.
    pub id_on: bool,
    /// True while the pen touches the table.
    pub pen_touching: bool,
}

/// DK's answer: the pen's pose for the DK joints.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DkResult {
    /// Pen point (frame 3's origin), m.
    pub pen: [f64; 3],
    /// R03, rows.
    pub r03: [[f64; 3]; 3],
}

fn deg(rad: f64) -> f64 {
    rad * 180.0 / PI
}

fn rows(m: &nalgebra::DMatrix<f64>) -> [[f64; 3]; 3] {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

impl Lab {
    /// The live values of the sheet at the current state (no allocation).
    pub fn readouts(&mut self) -> Readouts {
        let setpoint_joints = self.setpoint_joints();
        let session = &self.session;
        let (q, qd) = (session.q(), session.qd());
        let q_d = &session.reference_sample().q;
        // The plant and the model share their kinematics, so the pen is the model's frame 3.
        all_terms(session.model(), &mut self.sheet_ws, q, qd);
        let ws = &self.sheet_ws;
        let phi = [ws.phi[0], ws.phi[1], ws.phi[2]];
        // Inverse dynamics' r, aq, u towards the set point in force, live or shadowed.
        let (r, aq, u) = match (self.mode, session.controller()) {
            (Mode::InverseDynamics, Controller::ComputedTorque(ct)) => {
                (to3(&ct.r), to3(&ct.aq), to3(&ct.u))
            }
            _ => {
                let (mut r, mut aq, mut u) = ([0.0; 3], [0.0; 3], [0.0; 3]);
                outer_loop(
                    &self.active_wn,
                    [&setpoint_joints, &[0.0; 3], &[0.0; 3]],
                    q,
                    qd,
                    &mut r,
                    &mut aq,
                );
                if self.gravity_only {
                    u = phi;
                } else {
                    inner_loop_torque(ws, qd, &aq, &mut u);
                }
                (r, aq, u)
            }
        };
        let pen = ws.tool_position();
        let motors = session.motors();
        Readouts {
            t_s: session.t_s(),
            q: [deg(q[0]), deg(q[1]), q[2]],
            pen: [pen.x, pen.y, pen.z],
            error: [deg(q[0] - q_d[0]), deg(q[1] - q_d[1]), q[2] - q_d[2]],
            r,
            aq,
            u,
            m: rows(&ws.m),
            c: rows(&ws.c),
            b: rows(&ws.b),
            phi,
            voltage: [motors[0].voltage, motors[1].voltage, motors[2].voltage],
            current: [motors[0].current, motors[1].current, motors[2].current],
            id_on: self.mode == Mode::InverseDynamics,
            pen_touching: session.pen_touching(),
        }
    }
}

pub(super) fn to3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}
