//! The inertia matrix by the composite rigid body algorithm (Featherstone ch. 6), in frame 0.

use super::small::{with_len, Len};
use nalgebra::{Matrix3, Vector3};

use super::chain::{composite_inertia, joint_transforms, joint_trig_len};
use super::small::{cross, dot, mat_vec};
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

    /// Adds a body of mass m at c with tensor `ic` about its centre (parallel axis theorem):
    /// I += ic + m (|c|^2 1 - c c^T).
    #[inline(always)]
    pub(crate) fn add(&mut self, m: f64, c: Vector3<f64>, ic: &Matrix3<f64>) {
        self.mass += m;
        self.moment += m * c;
        let cc = dot(&c, &c);
        for col in 0..3 {
            for row in 0..3 {
                let outer = c[row] * c[col];
                let shifted = if row == col { cc - outer } else { -outer };
                self.inertia[(row, col)] += ic[(row, col)] + m * shifted;
            }
        }
    }

    /// Momentum (angular about the origin, linear) of the composite moving with the spatial
    /// velocity (omega, v_o), v_o the velocity of the body point at the origin.
    #[inline(always)]
    fn momentum(&self, omega: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let linear = self.mass * v + cross(omega, &self.moment);
        let angular = mat_vec(&self.inertia, omega) + cross(&self.moment, v);
        (angular, linear)
    }
}

/// Spatial motion axis of joint j (0-based) in frame 0 at the origin: (z, o x z) for a revolute
/// joint through o, (0, z) for a prismatic one.
#[inline(always)]
pub(crate) fn motion_axis(
    kind: JointKind,
    ws: &Workspace,
    j: usize,
) -> (Vector3<f64>, Vector3<f64>) {
    let z = ws.rot[j].column(2).into_owned();
    match kind {
        JointKind::Revolute => (z, cross(&ws.pos[j], &z)),
        JointKind::Prismatic => (Vector3::zeros(), z),
    }
}

/// D(q) by the composite rigid body algorithm: D_ij = S_i^T I^c_j S_j for i <= j, where I^c_j is
/// the spatial inertia of links j..n and S the joint motion axes, all in frame 0.
///
/// Needs [`crate::algorithm::forward_kinematics`]. Lands in `ws.d`.
pub fn crba(robot: &Robot, ws: &mut Workspace) {
    with_len!(robot.dof(), len => crba_len(len, robot, ws))
}

#[inline(always)]
fn crba_len<L: Len>(len: L, robot: &Robot, ws: &mut Workspace) {
    let n = len.get();
    let links = &robot.links()[..n];
    for (j, link) in links.iter().enumerate() {
        let (w, v) = motion_axis(link.joint, ws, j);
        ws.axis_w[j] = w;
        ws.axis_v[j] = v;
    }
    let axis_w = &ws.axis_w[..n];
    let axis_v = &ws.axis_v[..n];
    let com = &ws.com[..n];
    let inertia_world = &ws.inertia_world[..n];
    let d = &mut ws.d.as_mut_slice()[..n * n];
    let mut composite = Composite::EMPTY;
    for j in (0..n).rev() {
        composite.add(links[j].mass, com[j], &inertia_world[j]);
        let (angular, linear) = composite.momentum(&axis_w[j], &axis_v[j]);
        for i in 0..=j {
            let v = dot(&axis_w[i], &angular) + dot(&axis_v[i], &linear);
            // Column-major: (i, j) at i + j n.
            d[i + j * n] = v;
            d[j + i * n] = v;
        }
    }
}

/// D(q) from q alone: the composite rigid body algorithm in joint frames (`chain.rs`), whose
/// kinematics are one sine-cosine pair and one plane-rotation transform per joint, with the
/// links' inertias constant in their joint frames (computed once with the robot). The same D
/// as [`forward_kinematics`](super::forward_kinematics) then [`crba`], up to rounding. Lands in
/// `ws.d` (and leaves the joints' sines and cosines in `ws`, not the frame-0 kinematics).
///
/// # Panics
/// If `q.len()` differs from the robot's number of joints.
pub fn mass_matrix(robot: &Robot, ws: &mut Workspace, q: &[f64]) {
    with_len!(robot.dof(), len => {
        assert_eq!(q.len(), len.get(), "q has {} values for {} joints", q.len(), len.get());
        joint_trig_len(len, robot, q, &mut ws.joint_trig);
        joint_transforms(len, robot, ws);
        composite_inertia(len, robot, ws);
    })
}
