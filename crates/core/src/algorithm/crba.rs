//! The inertia matrix by the composite rigid body algorithm (Featherstone ch. 6), in frame 0.

use nalgebra::{Matrix3, Vector3};

use crate::model::Workspace;
use crate::model::{JointKind, Robot};

/// Composite rigid body of links j..n, about the origin of frame 0.
#[derive(Clone, Copy)]
pub(crate) struct Composite {
    pub mass: f64,
    /// First moment sum m_i c_i.
    pub moment: Vector3<f64>,
    /// Rotational inertia about the frame-0 origin.
    pub inertia: Matrix3<f64>,
}

impl Composite {
    pub(crate) const EMPTY: Composite = Composite {
        mass: 0.0,
        moment: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Adds a body of mass m at c with tensor `ic` about its centre (parallel axis theorem).
    pub(crate) fn add(&mut self, m: f64, c: Vector3<f64>, ic: &Matrix3<f64>) {
        self.mass += m;
        self.moment += m * c;
        let cc = c.dot(&c);
        self.inertia += ic + m * (Matrix3::from_diagonal_element(cc) - c * c.transpose());
    }

    /// Momentum (angular about the origin, linear) of the composite moving with the spatial
    /// velocity (omega, v_o), v_o the velocity of the body point at the origin.
    fn momentum(&self, omega: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let linear = self.mass * v + omega.cross(&self.moment);
        let angular = self.inertia * omega + self.moment.cross(v);
        (angular, linear)
    }
}

/// Spatial motion axis of joint j (0-based) in frame 0 at the origin: (z, o x z) for a revolute
/// joint through o, (0, z) for a prismatic one.
#[inline]
pub(crate) fn motion_axis(
    kind: JointKind,
    ws: &Workspace,
    j: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let z = ws.rot[j].column(2).into_owned();
    match kind {
        JointKind::Revolute => (z, ws.pos[j].cross(&z)),
        JointKind::Prismatic => (Vector3::zeros(), z),
    }
}

/// D(q) by the composite rigid body algorithm: D_ij = S_i^T I^c_j S_j for i <= j, where I^c_j is
/// the spatial inertia of links j..n and S the joint motion axes, all in frame 0.
///
/// Needs [`crate::algorithm::forward_kinematics`]. Lands in `ws.d`.
pub fn crba(robot: &Robot, ws: &mut Workspace) {
    let links = robot.links();
    for (j, link) in links.iter().enumerate() {
        let (w, v) = motion_axis(link.joint, ws, j);
        ws.axis_w[j] = w;
        ws.axis_v[j] = v;
    }
    let mut composite = Composite::EMPTY;
    for j in (0..links.len()).rev() {
        composite.add(links[j].mass, ws.com[j], &ws.inertia_world[j]);
        let (angular, linear) = composite.momentum(&ws.axis_w[j], &ws.axis_v[j]);
        for i in 0..=j {
            let v = ws.axis_w[i].dot(&angular) + ws.axis_v[i].dot(&linear);
            ws.d[(i, j)] = v;
            ws.d[(j, i)] = v;
        }
    }
}
