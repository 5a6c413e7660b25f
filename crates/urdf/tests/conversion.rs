//! URDF to DH: the converted robot's M, C qd and phi against the planar arm's closed forms,
//! against the same terms computed from the URDF alone (no DH), and the UR5's URDF against the
//! shipped UR5 robot file.
#![allow(clippy::unwrap_used)]

mod common;

use common::*;
use idlab_core::{all_terms, json::robot_from_json, JointKind, Robot, Workspace};
use idlab_urdf::{robot_from_urdf, FK_TOLERANCE};
use nalgebra::{Rotation3, Vector3};

/// The issue's bound on the dynamics terms.
const TERMS_TOL: f64 = 1e-9;

fn ur5_urdf() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/ur5.urdf"
    ))
    .unwrap()
}

fn ur5_json() -> Robot {
    robot_from_json(include_str!("../../../assets/robots/ur5.json")).unwrap()
}

/// Joint speeds for configuration `q`.
fn speeds(q: &[f64]) -> Vec<f64> {
    q.iter()
        .enumerate()
        .map(|(k, v)| 0.7 - 0.9 * v + 0.3 * k as f64)
        .collect()
}

#[test]
fn the_planar_arm_gives_its_closed_forms() {
    let c = robot_from_urdf(&planar_urdf()).unwrap();
    assert_eq!(c.joints, ["shoulder", "elbow"]);
    assert_eq!(c.root, "world");
    assert_eq!(c.tool_link, "tool");
    let robot = &c.robot;
    assert_eq!(robot.dof(), 2);
    // The revolute joint keeps its limits, the continuous one has none.
    assert_eq!(robot.links()[0].limits.unwrap().min, -3.0);
    assert!(robot.links()[1].limits.is_none());
    assert!(robot.links().iter().all(|l| l.motor.is_ideal()));
    assert!(c.fk_error_m <= FK_TOLERANCE && c.fk_error_rot <= FK_TOLERANCE);
    let mut ws = Workspace::new(robot);
    let mut worst = 0.0_f64;
    for q in configurations(2) {
        let qd = speeds(&q);
        all_terms(robot, &mut ws, &q, &qd);
        let (m, cqd, phi) = planar_closed_forms([q[0], q[1]], [qd[0], qd[1]]);
        for a in 0..2 {
            for b in 0..2 {
                worst = worst.max((ws.m[(a, b)] - m[a][b]).abs());
            }
            worst = worst.max((ws.cqd[a] - cqd[a]).abs());
            worst = worst.max((ws.phi[a] - phi[a]).abs());
        }
        // The tool point (the fixed tool joint's child) is the last DH frame's origin.
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let in_plane = Vector3::new(L1 * c1 + L2 * c12, 0.0, L1 * s1 + L2 * s12);
        let expected =
            Vector3::new(0.1, 0.2, 0.5) + Rotation3::from_euler_angles(0.0, 0.0, 0.4) * in_plane;
        let tool = c.base * nalgebra::Point3::from(ws.pos[2]);
        assert!(
            (tool.coords - expected).norm() < 1e-12,
            "tool at {q:?}: {tool} vs {expected}"
        );
    }
    assert!(worst <= TERMS_TOL, "closed forms off by {worst:e}");
}

#[test]
fn the_planar_arm_agrees_with_the_urdf_own_terms() {
    let text = planar_urdf();
    let c = robot_from_urdf(&text).unwrap();
    assert_same_as_reference(&text, &c.robot, &c.joints);
}

/// M and phi of the converted robot against [`reference_terms`] at the sample configurations.
fn assert_same_as_reference(text: &str, robot: &Robot, joints: &[String]) {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut ws = Workspace::new(robot);
    for q in configurations(robot.dof()) {
        let (m, phi) = reference_terms(text, joints, &q, g);
        all_terms(robot, &mut ws, &q, &vec![0.0; q.len()]);
        let dm = (&ws.m - &m).amax();
        let dphi = (&ws.phi - &phi).amax();
        assert!(dm <= TERMS_TOL, "M off by {dm:e} at {q:?}\n{}\n{m}", ws.m);
        assert!(dphi <= TERMS_TOL, "phi off by {dphi:e} at {q:?}");
    }
}

#[test]
fn the_ur5_urdf_gives_the_shipped_ur5() {
    let text = ur5_urdf();
    let c = robot_from_urdf(&text).unwrap();
    let urdf = &c.robot;
    let json = ur5_json();
    assert_eq!(urdf.dof(), 6);
    assert_eq!(c.tool_link, "tool0");
    // The root's frame is frame 0 and the tool frame the last DH frame.
    assert!(c.base.translation.vector.norm() < 1e-15 && c.base.rotation.angle() < 1e-15);
    assert!(c.tool.translation.vector.norm() < 1e-12 && c.tool.rotation.angle() < 1e-12);
    let (mut wu, mut wj) = (Workspace::new(urdf), Workspace::new(&json));
    let mut worst = [0.0_f64; 3];
    for q in configurations(6) {
        let qd = speeds(&q);
        all_terms(urdf, &mut wu, &q, &qd);
        all_terms(&json, &mut wj, &q, &qd);
        worst[0] = worst[0].max((&wu.m - &wj.m).amax());
        worst[1] = worst[1].max((&wu.cqd - &wj.cqd).amax());
        worst[2] = worst[2].max((&wu.phi - &wj.phi).amax());
        // Same tool point.
        assert!((wu.pos[6] - wj.pos[6]).norm() < 1e-12, "tool at {q:?}");
    }
    assert!(
        worst.iter().all(|&w| w <= TERMS_TOL),
        "M, C qd, phi off by {worst:?}"
    );
    assert_same_as_reference(&text, urdf, &c.joints);
}

/// A 3-joint arm with skew axes, a prismatic joint, a link split in two by a fixed joint and a
/// fixed side branch that carries mass: every fixed part merged, no axis along a frame's z.
fn skew_arm() -> String {
    r#"<robot name="skew">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a"/>
    <origin xyz="0.05 -0.02 0.3" rpy="0.3 -0.2 0.1"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <link name="a">
    <inertial><origin xyz="0.1 0.02 -0.03" rpy="0.1 0.2 0.3"/><mass value="1.2"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0005" izz="0.025"/></inertial>
  </link>
  <joint name="a_split" type="fixed">
    <parent link="a"/><child link="a_outer"/>
    <origin xyz="0.2 0.05 0" rpy="0 0.4 0"/>
  </joint>
  <link name="a_outer">
    <inertial><origin xyz="0.05 0 0.01"/><mass value="0.7"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="a"/><child link="camera"/>
    <origin xyz="0 0.1 0.05" rpy="1 0 0"/>
  </joint>
  <link name="camera">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="a_outer"/><child link="b"/>
    <origin xyz="0.1 0 0.05" rpy="0 0 0.5"/>
    <axis xyz="0.3 1 0.2"/>
    <limit lower="-0.2" upper="0.4" effort="1" velocity="1"/>
  </joint>
  <link name="b">
    <inertial><origin xyz="0 0.1 0" rpy="0 0 0"/><mass value="0.9"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j3" type="continuous">
    <parent link="b"/><child link="c"/>
    <origin xyz="0.02 0.3 -0.04" rpy="-0.6 0.2 0"/>
    <axis xyz="1 1 0"/>
  </joint>
  <link name="c">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="c"/><child link="tip"/>
    <origin xyz="0.3 0.02 0.01" rpy="0.2 0.3 0.4"/>
  </joint>
  <link name="tip">
    <inertial><mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
</robot>"#
        .to_string()
}

#[test]
fn fixed_joints_and_fixed_branches_are_merged_exactly() {
    let text = skew_arm();
    let c = robot_from_urdf(&text).unwrap();
    assert_eq!(c.joints, ["j1", "j2", "j3"]);
    assert_eq!(c.tool_link, "tip");
    let links = c.robot.links();
    assert_eq!(links[1].joint, JointKind::Prismatic);
    // Link 1 carries a, a_outer and the camera; link 3 carries c and the tip.
    assert!((links[0].mass - 2.2).abs() < 1e-12);
    assert!((links[2].mass - 0.7).abs() < 1e-12);
    assert!(c.fk_error_m <= FK_TOLERANCE);
    assert_same_as_reference(&text, &c.robot, &c.joints);
}

#[test]
fn gravity_is_turned_into_frame_0() {
    // The planar arm's base turned about z leaves gravity along -z; a root whose first axis is
    // x gets gravity in frame 0's axes.
    let c = robot_from_urdf(&skew_arm()).unwrap();
    let g0 = c.robot.gravity();
    let back = c.base.rotation * g0;
    assert!(
        (back - Vector3::new(0.0, 0.0, -9.81)).norm() < 1e-12,
        "{back}"
    );
    assert!(
        (g0 - Vector3::new(0.0, 0.0, -9.81)).norm() > 1.0,
        "frame 0 is turned: {g0}"
    );
}
