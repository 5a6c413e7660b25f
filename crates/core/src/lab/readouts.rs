//! What the sheet shows, refreshed every control period: the state and the pen always; inverse
//! dynamics' r, aq, u, the error q - Q_desir and the controller model's M, C, B and phi only
//! while ID is on, as the seed's Control procedure writes them (`if InvDynON then ...
//! MatrixToRangeF`): while ID is off they keep what ID wrote last (zeros before the first ID).

use core::f64::consts::PI;

use super::Lab;
use crate::algorithm::all_terms;
use crate::control::{outer_loop, Controller};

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
    /// q - Q_desir: deg, deg, m (written while ID is on).
    pub error: [f64; 3],
    /// r = qdd_d + K0 q_d + K1 qd_d of inverse dynamics (written while ID is on).
    pub r: [f64; 3],
    /// aq of inverse dynamics (written while ID is on).
    pub aq: [f64; 3],
    /// u of inverse dynamics (written while ID is on).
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
    /// True while the joint PIDs drive the motors.
    pub pids_on: bool,
    /// True when the robot stands one way (RotUp) and the controller's phi is the other's
    /// (the Vertical cell): allowed, and worth a warning.
    pub phi_mismatch: bool,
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

/// The cells ID writes: r, aq, u, the error (deg, deg, m) and M, C, B, phi.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct IdCells {
    r: [f64; 3],
    aq: [f64; 3],
    u: [f64; 3],
    error: [f64; 3],
    m: [[f64; 3]; 3],
    c: [[f64; 3]; 3],
    b: [[f64; 3]; 3],
    phi: [f64; 3],
}

impl Lab {
    /// What ID writes at the current state: the controller's r, aq, u of its last sample,
    /// the model's terms at the measured state and the error q - Q_desir.
    fn id_cells_now(&mut self) -> IdCells {
        let session = &self.session;
        let (q, qd) = (session.q(), session.qd());
        all_terms(session.model(), &mut self.sheet_ws, q, qd);
        let ws = &self.sheet_ws;
        let phi = [ws.phi[0], ws.phi[1], ws.phi[2]];
        let (r, aq, u) = match session.controller() {
            Controller::ComputedTorque(ct) => (to3(&ct.r), to3(&ct.aq), to3(&ct.u)),
            _ => {
                // Gravity only: u = phi, the outer loop as the script still computes it.
                let (mut r, mut aq) = ([0.0; 3], [0.0; 3]);
                outer_loop(
                    &self.active_wn,
                    [&self.q_desired, &[0.0; 3], &[0.0; 3]],
                    q,
                    qd,
                    &mut r,
                    &mut aq,
                );
                (r, aq, phi)
            }
        };
        let d = &self.q_desired;
        IdCells {
            r,
            aq,
            u,
            error: [deg(q[0] - d[0]), deg(q[1] - d[1]), q[2] - d[2]],
            m: rows(&ws.m),
            c: rows(&ws.c),
            b: rows(&ws.b),
            phi,
        }
    }

    /// Keeps what ID wrote last (called as ID goes off).
    pub(super) fn keep_id_cells(&mut self) {
        if self.id_on {
            self.written = Some(self.id_cells_now());
        }
    }

    /// The live values of the sheet at the current state (no allocation).
    pub fn readouts(&mut self) -> Readouts {
        let id = if self.id_on {
            let now = self.id_cells_now();
            self.written = Some(now);
            now
        } else {
            self.written.unwrap_or_default()
        };
        let session = &mut self.session;
        let pen = session.pen_position();
        let (q, motors) = (session.q(), session.motors());
        Readouts {
            t_s: session.t_s(),
            q: [deg(q[0]), deg(q[1]), q[2]],
            pen: [pen.x, pen.y, pen.z],
            error: id.error,
            r: id.r,
            aq: id.aq,
            u: id.u,
            m: id.m,
            c: id.c,
            b: id.b,
            phi: id.phi,
            voltage: [motors[0].voltage, motors[1].voltage, motors[2].voltage],
            current: [motors[0].current, motors[1].current, motors[2].current],
            id_on: self.id_on,
            pids_on: self.pids_on(),
            phi_mismatch: self.phi_mismatch(),
            pen_touching: self.session.pen_touching(),
        }
    }

    /// True when the robot's orientation (RotUp) and the controller's phi (the Vertical cell)
    /// disagree.
    pub fn phi_mismatch(&self) -> bool {
        self.plant_orientation() != self.orientation()
    }
}

pub(super) fn to3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}
