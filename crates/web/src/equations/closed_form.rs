//! The SCARA's model terms in closed form, as the seed writes them (eq. 14, 18, 20-24), from
//! the parameters of the lab's robot: the "Equations" panel shows these beside the numbers the
//! core computes with its own algorithms (CRBA, Christoffel symbols from the joint-frame
//! derivatives, the gravity torque), so the two are independent ways to the same M, C, phi, B.
//!
//! The forms hold for the lab's RRP arm: two revolute joints about parallel vertical axes
//! (alpha = 0, pi), a prismatic pen axis, each link's centre of mass on its x axis (link 3's at
//! the pen point) and diagonal inertia tensors. [`ScaraConstants::from_robot`] refuses any
//! other model with the reason, so the panel never shows a formula for the wrong arm.

use core::f64::consts::PI;

use idlab_core::{JointKind, Robot};

/// How far a parameter may be from the shape the closed forms assume (alpha, offsets, products
/// of inertia), in its own unit.
pub const SHAPE_TOL: f64 = 1e-12;

/// The constants in the closed forms, read from a robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScaraConstants {
    /// Link masses m1, m2, m3, kg.
    pub m: [f64; 3],
    /// Link lengths l1, l2, m.
    pub l: [f64; 2],
    /// Distances from joints 1 and 2 to their link's centre of mass, lc1, lc2, m.
    pub lc: [f64; 2],
    /// Each link's moment of inertia about its centre, about z (I_zz of the tensor), kg m^2.
    pub iz: [f64; 3],
    /// Gravity's magnitude, m/s^2.
    pub g: f64,
    /// Reflected rotor inertias r_k^2 J_mk (the diagonal of J, eq. 24), kg m^2 (kg).
    pub jr: [f64; 3],
    /// Viscous coefficients r_k^2 (B_mk + K_bk K_mk / R_k) (the diagonal of B, eq. 23-24).
    pub b: [f64; 3],
}

/// The closed forms' M, C, phi and B at one state (rows).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClosedTerms {
    /// M(q) = D(q) + J.
    pub m: [[f64; 3]; 3],
    /// C(q, qd).
    pub c: [[f64; 3]; 3],
    /// phi(q).
    pub phi: [f64; 3],
    /// B.
    pub b: [[f64; 3]; 3],
}

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() <= SHAPE_TOL
}

impl ScaraConstants {
    /// The constants of `robot`, or why the SCARA's closed forms do not describe it.
    pub fn from_robot(robot: &Robot) -> Result<ScaraConstants, String> {
        let links = robot.links();
        let kinds = [
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Prismatic,
        ];
        if links.len() != 3 || links.iter().zip(kinds).any(|(l, k)| l.joint != k) {
            return Err(format!(
                "the closed forms are the lab SCARA's (revolute, revolute, prismatic); \
                 this model ({}) has another chain",
                robot.name()
            ));
        }
        let alpha_ok = near(links[0].alpha, 0.0)
            && (near(links[1].alpha, PI) || near(links[1].alpha, -PI))
            && near(links[2].alpha, 0.0);
        let offsets_ok =
            links.iter().all(|l| near(l.d, 0.0) && near(l.theta, 0.0)) && near(links[2].a, 0.0);
        let com_ok = links
            .iter()
            .all(|l| near(l.com.y, 0.0) && near(l.com.z, 0.0))
            && near(links[2].com.x, 0.0);
        let inertia_ok = links.iter().all(|l| {
            let i = &l.inertia;
            [(0, 1), (0, 2), (1, 2)]
                .iter()
                .all(|&(r, c)| near(i[(r, c)], 0.0) && near(i[(c, r)], 0.0))
        });
        if !(alpha_ok && offsets_ok && com_ok && inertia_ok) {
            return Err(format!(
                "the closed forms assume the lab SCARA's frames, centres of mass and \
                 diagonal inertias; this model ({}) differs",
                robot.name()
            ));
        }
        let motor = |k: usize| &links[k].motor;
        Ok(ScaraConstants {
            m: [links[0].mass, links[1].mass, links[2].mass],
            l: [links[0].a, links[1].a],
            // Frame i sits at the link's far end: the centre is a_i + com_x from joint i.
            lc: [links[0].a + links[0].com.x, links[1].a + links[1].com.x],
            iz: [
                links[0].inertia[(2, 2)],
                links[1].inertia[(2, 2)],
                links[2].inertia[(2, 2)],
            ],
            g: robot.gravity().norm(),
            jr: [0, 1, 2].map(|k| {
                let m = motor(k);
                m.gear_ratio * m.gear_ratio * m.jm
            }),
            b: [0, 1, 2].map(|k| {
                let m = motor(k);
                m.gear_ratio * m.gear_ratio * (m.bm + m.kb * m.km / m.resistance)
            }),
        })
    }

    /// The inertia matrix D(q) (eq. 14-15 worked out for the SCARA).
    pub fn d(&self, q: &[f64; 3]) -> [[f64; 3]; 3] {
        let [m1, m2, m3] = self.m;
        let [l1, l2] = self.l;
        let [lc1, lc2] = self.lc;
        let [iz1, iz2, iz3] = self.iz;
        let c2 = q[1].cos();
        let d11 = m1 * lc1 * lc1
            + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2)
            + m3 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2)
            + iz1
            + iz2
            + iz3;
        let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + m3 * (l2 * l2 + l1 * l2 * c2) + iz2 + iz3;
        let d22 = m2 * lc2 * lc2 + m3 * l2 * l2 + iz2 + iz3;
        [[d11, d12, 0.0], [d12, d22, 0.0], [0.0, 0.0, m3]]
    }

    /// h = c121 = c211 = c221 = -c112, the only nonzero Christoffel symbols (eq. 20).
    pub fn h(&self, q: &[f64; 3]) -> f64 {
        let [_, m2, m3] = self.m;
        let [l1, l2] = self.l;
        -(m2 * l1 * self.lc[1] + m3 * l1 * l2) * q[1].sin()
    }

    /// phi(q) = dP/dq (eq. 18): the horizontal arm's, or the vertical one's.
    pub fn phi(&self, vertical: bool, q: &[f64; 3]) -> [f64; 3] {
        let [m1, m2, m3] = self.m;
        let [l1, l2] = self.l;
        let [lc1, lc2] = self.lc;
        let g = self.g;
        if vertical {
            let (c1, c12) = (q[0].cos(), (q[0] + q[1]).cos());
            [
                g * (m1 * lc1 * c1 + m2 * (l1 * c1 + lc2 * c12) + m3 * (l1 * c1 + l2 * c12)),
                g * c12 * (m2 * lc2 + m3 * l2),
                0.0,
            ]
        } else {
            [0.0, 0.0, -m3 * g]
        }
    }

    /// M, C, phi and B at (q, qd), with phi the vertical arm's if `vertical`.
    pub fn terms(&self, vertical: bool, q: &[f64; 3], qd: &[f64; 3]) -> ClosedTerms {
        let mut m = self.d(q);
        for (k, row) in m.iter_mut().enumerate() {
            row[k] += self.jr[k];
        }
        // c_kj = sum_i c_ijk qd_i (eq. 22).
        let h = self.h(q);
        let c = [
            [h * qd[1], h * (qd[0] + qd[1]), 0.0],
            [-h * qd[0], 0.0, 0.0],
            [0.0; 3],
        ];
        let mut b = [[0.0; 3]; 3];
        for (k, row) in b.iter_mut().enumerate() {
            row[k] = self.b[k];
        }
        ClosedTerms {
            m,
            c,
            phi: self.phi(vertical, q),
            b,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
#[path = "closed_form_tests.rs"]
mod tests;
