//! What the URDF tests share: the planar two-link arm written as URDF with its closed forms,
//! and a mass matrix and gravity torque computed from the URDF directly (its own forward
//! kinematics and Jacobians, no DH), to hold the conversion against.
#![allow(dead_code, clippy::unwrap_used)]

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

pub mod planar;
pub use planar::*;

/// A URDF `<origin>` as a transform (fixed-axis roll, pitch, yaw).
fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(p.xyz.0)),
        UnitQuaternion::from_euler_angles(p.rpy.0[0], p.rpy.0[1], p.rpy.0[2]),
    )
}

/// M(q) and phi(q) of a serial URDF computed from the URDF itself: each link's pose by
/// composing its joints' origins and motions, then M = sum m Jv^T Jv + Jw^T I Jw and
/// phi = -sum m Jv^T g over every link with mass, the Jacobian columns from the moving joints'
/// axes (u x (c - p) and u for a revolute joint, u and 0 for a prismatic one). `q` is in the
/// order of `joints` (the moving joints' names).
pub fn reference_terms(
    text: &str,
    joints: &[String],
    q: &[f64],
    gravity: Vector3<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let urdf = urdf_rs::read_from_string(text).unwrap();
    let n = joints.len();
    let child_of: std::collections::HashSet<&str> =
        urdf.joints.iter().map(|j| j.child.link.as_str()).collect();
    let root = urdf
        .links
        .iter()
        .find(|l| !child_of.contains(l.name.as_str()))
        .unwrap()
        .name
        .clone();
    // (link, pose, the moving joints above it as (index, world axis, world point, prismatic))
    type Above = Vec<(usize, Vector3<f64>, Vector3<f64>, bool)>;
    let mut frontier: Vec<(String, Isometry3<f64>, Above)> =
        vec![(root, Isometry3::identity(), Vec::new())];
    let mut m = DMatrix::zeros(n, n);
    let mut phi = DVector::zeros(n);
    while let Some((name, at, above)) = frontier.pop() {
        let link = urdf.links.iter().find(|l| l.name == name).unwrap();
        let mass = link.inertial.mass.value;
        if mass > 0.0 {
            let frame = at * pose(&link.inertial.origin);
            let c = frame.translation.vector;
            let r = frame.rotation.to_rotation_matrix().into_inner();
            let t = &link.inertial.inertia;
            let local = Matrix3::new(
                t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
            );
            let inertia = r * local * r.transpose();
            let mut jv = vec![Vector3::zeros(); n];
            let mut jw = vec![Vector3::zeros(); n];
            for &(k, u, p, prismatic) in &above {
                if prismatic {
                    jv[k] = u;
                } else {
                    jv[k] = u.cross(&(c - p));
                    jw[k] = u;
                }
            }
            for a in 0..n {
                phi[a] -= mass * jv[a].dot(&gravity);
                for b in 0..n {
                    m[(a, b)] += mass * jv[a].dot(&jv[b]) + jw[a].dot(&(inertia * jw[b]));
                }
            }
        }
        for j in urdf.joints.iter().filter(|j| j.parent.link == name) {
            let origin = at * pose(&j.origin);
            let axis = Vector3::from(j.axis.xyz.0).normalize();
            let mut above = above.clone();
            let motion = match joints.iter().position(|x| *x == j.name) {
                Some(k) => {
                    let u = origin.rotation * axis;
                    let prismatic = j.joint_type == urdf_rs::JointType::Prismatic;
                    above.push((k, u, origin.translation.vector, prismatic));
                    if prismatic {
                        Isometry3::from_parts(
                            Translation3::from(axis * q[k]),
                            UnitQuaternion::identity(),
                        )
                    } else {
                        Isometry3::from_parts(
                            Translation3::identity(),
                            UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), q[k]),
                        )
                    }
                }
                None => Isometry3::identity(),
            };
            frontier.push((j.child.link.clone(), origin * motion, above));
        }
    }
    (m, phi)
}

/// Sample configurations for an n-joint arm, within +-2 rad.
pub fn configurations(n: usize) -> Vec<Vec<f64>> {
    vec![
        vec![0.0; n],
        (0..n).map(|k| 0.3 - 0.17 * k as f64).collect(),
        (0..n).map(|k| -1.1 + 0.41 * k as f64).collect(),
        (0..n)
            .map(|k| if k % 2 == 0 { 2.0 } else { -0.6 })
            .collect(),
        (0..n).map(|k| 1.3 * (k as f64 + 0.5).sin()).collect(),
    ]
}
