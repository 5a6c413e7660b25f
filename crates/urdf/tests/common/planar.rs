//! The planar two-link arm written as URDF and its closed forms (shared with the command
//! line's tests, which include this file).
#![allow(dead_code)]

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Link lengths, centre-of-mass distances, masses of the planar arm.
pub const L1: f64 = 0.8;
pub const L2: f64 = 0.6;
pub const LC1: f64 = 0.35;
pub const LC2: f64 = 0.25;
pub const M1: f64 = 2.5;
pub const M2: f64 = 1.5;
pub const G: f64 = 9.81;

/// Inertial rpy of the two links: tensors that are not diagonal in the link frames.
const RPY1: [f64; 3] = [0.2, 0.5, -0.3];
const RPY2: [f64; 3] = [-0.4, 0.1, 0.7];
/// Principal moments of the two links.
const P1: [f64; 3] = [0.01, 0.06, 0.055];
const P2: [f64; 3] = [0.004, 0.03, 0.028];

/// A planar two-link arm in the vertical x-z plane of its root, as URDF: a world link, a base
/// fixed to it (offset and turned about z, so frame 0 is not the root's), both joints about
/// -y (up is positive), the links along x, a fixed tool joint at the tip with a tool link, and
/// a massless sensor on a fixed side branch of link 1. Link 2's centre of mass is off the
/// plane (along the axis), which changes nothing in a planar arm.
pub fn planar_urdf() -> String {
    let [r1, p1, y1] = RPY1;
    let [r2, p2, y2] = RPY2;
    format!(
        r#"<?xml version="1.0"?>
<robot name="planar-2r-urdf">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.1 0.2 0.5" rpy="0 0 0.4"/>
  </joint>
  <link name="base">
    <inertial><mass value="3"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="{LC1} 0 0" rpy="{r1} {p1} {y1}"/>
      <mass value="{M1}"/>
      <inertia ixx="{a}" ixy="0" ixz="0" iyy="{b}" iyz="0" izz="{c}"/>
    </inertial>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="link1"/>
    <child link="sensor"/>
    <origin xyz="0.2 0 0.05"/>
  </joint>
  <link name="sensor"/>
  <joint name="elbow" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="{L1} 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="{LC2} 0.03 0" rpy="{r2} {p2} {y2}"/>
      <mass value="{M2}"/>
      <inertia ixx="{d}" ixy="0" ixz="0" iyy="{e}" iyz="0" izz="{f}"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="{L2} 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
"#,
        a = P1[0],
        b = P1[1],
        c = P1[2],
        d = P2[0],
        e = P2[1],
        f = P2[2],
    )
}

/// The moment of inertia about the joint axis (-y of the link frame) through the centre of
/// mass of a tensor with principal moments `p` in a frame turned by `rpy`: u^T R P R^T u.
fn moment_about_axis(p: [f64; 3], rpy: [f64; 3]) -> f64 {
    let r = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2])
        .to_rotation_matrix()
        .into_inner();
    let i = r * Matrix3::from_diagonal(&Vector3::from(p)) * r.transpose();
    let u = Vector3::new(0.0, -1.0, 0.0);
    (u.transpose() * i * u)[(0, 0)]
}

/// The planar arm's closed forms (Spong, Hutchinson and Vidyasagar, section 7.3.2): M(q),
/// C(q, qd) qd and phi(q), gravity G down, angles from the horizontal upwards.
pub fn planar_closed_forms(q: [f64; 2], qd: [f64; 2]) -> ([[f64; 2]; 2], [f64; 2], [f64; 2]) {
    let i1 = moment_about_axis(P1, RPY1);
    let i2 = moment_about_axis(P2, RPY2);
    let (c1, c2, c12) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos());
    let s2 = q[1].sin();
    let d11 = M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * c2) + i1 + i2;
    let d12 = M2 * (LC2 * LC2 + L1 * LC2 * c2) + i2;
    let d22 = M2 * LC2 * LC2 + i2;
    let h = -M2 * L1 * LC2 * s2;
    let cqd = [
        h * qd[1] * qd[1] + 2.0 * h * qd[0] * qd[1],
        -h * qd[0] * qd[0],
    ];
    let phi = [
        (M1 * LC1 + M2 * L1) * G * c1 + M2 * LC2 * G * c12,
        M2 * LC2 * G * c12,
    ];
    ([[d11, d12], [d12, d22]], cqd, phi)
}
