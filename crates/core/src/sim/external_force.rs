//! External forces on the plant: a constant push or the page's mouse-drag spring.

use nalgebra::Vector3;

use crate::model::{JointKind, Robot, Workspace};

/// A force on a point of a plant link (never in the controller's model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointForce {
    /// Link, 0-based.
    pub link: usize,
    /// The point in the link's frame, m.
    pub point: Vector3<f64>,
    /// How the force is made.
    pub kind: ForceKind,
}

/// A constant force or a spring-damper pulling the point to a target (the page's mouse drag).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForceKind {
    /// A fixed force in frame 0, N.
    Constant(Vector3<f64>),
    /// F = k (target - p) - c v_p in frame 0.
    Spring {
        /// Where the point is pulled, frame 0, m.
        target: Vector3<f64>,
        /// k, N/m.
        stiffness: f64,
        /// c, N s/m.
        damping: f64,
    },
}

/// tau += Jp^T F for a force F at a body point p of link `f.link`.
pub(super) fn add_point_force(
    robot: &Robot,
    ws: &Workspace,
    f: &PointForce,
    qd: &[f64],
    tau: &mut [f64],
) {
    let i = f.link;
    let p = ws.pos[i + 1] + ws.rot[i + 1] * f.point;
    let column = |j: usize| -> Vector3<f64> {
        let z = ws.rot[j].column(2).into_owned();
        match robot.links()[j].joint {
            JointKind::Revolute => z.cross(&(p - ws.pos[j])),
            JointKind::Prismatic => z,
        }
    };
    let force = match f.kind {
        ForceKind::Constant(force) => force,
        ForceKind::Spring {
            target,
            stiffness,
            damping,
        } => {
            let mut v = Vector3::zeros();
            for j in 0..=i {
                v += column(j) * qd[j];
            }
            stiffness * (target - p) - damping * v
        }
    };
    for j in 0..=i {
        tau[j] += column(j).dot(&force);
    }
}
