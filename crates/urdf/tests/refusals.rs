//! URDFs that are not a serial chain idlab can model are refused, each with the joint or link
//! named; none panics.
#![allow(clippy::unwrap_used)]

mod common;

use idlab_urdf::{robot_from_urdf, UrdfError};

/// A link with mass.
fn link(name: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><mass value="1"/>
           <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>
           <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
           <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn robot(parts: &[String]) -> String {
    format!("<robot name=\"t\">{}</robot>", parts.concat())
}

/// Refuses `text` and checks the message names every one of `words`.
fn refused(text: &str, words: &[&str]) -> UrdfError {
    let e = robot_from_urdf(text).expect_err("the URDF must be refused");
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg:?}");
    for w in words {
        assert!(msg.contains(w), "{msg:?} does not name {w:?}");
    }
    e
}

#[test]
fn a_two_link_chain_is_accepted() {
    let text = robot(&[
        link("base"),
        link("a"),
        link("b"),
        joint("j1", "revolute", "base", "a"),
        joint("j2", "revolute", "a", "b"),
    ]);
    assert_eq!(robot_from_urdf(&text).unwrap().robot.dof(), 2);
}

#[test]
fn a_loop_is_refused() {
    // b is the child of two joints.
    let text = robot(&[
        link("base"),
        link("a"),
        link("b"),
        joint("j1", "revolute", "base", "a"),
        joint("j2", "revolute", "a", "b"),
        joint("closing", "revolute", "base", "b"),
    ]);
    let e = refused(&text, &["'b'", "'j2'", "'closing'", "loop"]);
    assert!(matches!(e, UrdfError::TwoParents { .. }));
    // A cycle with no root at all.
    let text = robot(&[
        link("a"),
        link("b"),
        joint("ab", "revolute", "a", "b"),
        joint("ba", "revolute", "b", "a"),
    ]);
    refused(&text, &["loop"]);
}

#[test]
fn floating_planar_and_spherical_joints_are_refused() {
    for kind in ["floating", "planar", "spherical"] {
        let text = robot(&[link("base"), link("a"), joint("free", kind, "base", "a")]);
        let e = refused(&text, &["'free'", kind]);
        assert!(matches!(e, UrdfError::UnsupportedJoint { .. }), "{e:?}");
    }
}

#[test]
fn a_moving_link_without_inertia_is_refused() {
    let text = robot(&[
        link("base"),
        link("a"),
        "<link name=\"bare\"/>".to_string(),
        joint("j1", "revolute", "base", "a"),
        joint("j2", "revolute", "a", "bare"),
    ]);
    let e = refused(&text, &["'bare'", "'j2'", "mass", "<inertial>"]);
    assert!(matches!(e, UrdfError::Massless { .. }));
    // A massless link is fine when something with mass is fixed to it.
    let text = robot(&[
        link("base"),
        "<link name=\"bare\"/>".to_string(),
        link("weight"),
        joint("j1", "revolute", "base", "bare"),
        joint("glued", "fixed", "bare", "weight"),
    ]);
    assert!(robot_from_urdf(&text).is_ok());
}

#[test]
fn a_branch_with_two_moving_sides_is_refused() {
    let text = robot(&[
        link("torso"),
        link("left"),
        link("right"),
        joint("left_shoulder", "revolute", "torso", "left"),
        joint("right_shoulder", "revolute", "torso", "right"),
    ]);
    let e = refused(
        &text,
        &["'torso'", "'left_shoulder'", "'right_shoulder'", "serial"],
    );
    assert!(matches!(e, UrdfError::Branch { .. }));
    // Also when one side starts with a fixed joint.
    let text = robot(&[
        link("torso"),
        link("left"),
        link("mount"),
        link("right"),
        joint("left_shoulder", "revolute", "torso", "left"),
        joint("bracket", "fixed", "torso", "mount"),
        joint("right_shoulder", "revolute", "mount", "right"),
    ]);
    refused(&text, &["'left_shoulder'", "'right_shoulder'"]);
}

#[test]
fn other_bad_files_are_refused_with_a_reason() {
    // No moving joint.
    let text = robot(&[link("a"), link("b"), joint("weld", "fixed", "a", "b")]);
    assert!(matches!(
        refused(&text, &["no moving joint"]),
        UrdfError::NoMovingJoint
    ));
    // A joint naming a link that is not there.
    let text = robot(&[link("a"), joint("j", "revolute", "a", "ghost")]);
    refused(&text, &["'j'", "'ghost'"]);
    // Two trees.
    let text = robot(&[
        link("a"),
        link("b"),
        link("c"),
        link("d"),
        joint("j1", "revolute", "a", "b"),
        joint("j2", "revolute", "c", "d"),
    ]);
    refused(&text, &["'a'", "'c'", "two separate"]);
    // A zero axis.
    let text = robot(&[link("a"), link("b"), joint("j", "revolute", "a", "b")])
        .replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>");
    refused(&text, &["'j'", "axis"]);
    // A mimic joint.
    let text = robot(&[
        link("a"),
        link("b"),
        link("c"),
        joint("j1", "revolute", "a", "b"),
        joint("j2", "revolute", "b", "c"),
    ])
    .replace(
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>",
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"j1\"/></joint>",
    );
    refused(&text, &["mimics", "'j1'"]);
    // A negative mass, an unphysical tensor (named through the DH link's joint).
    let text = robot(&[link("a"), link("b"), joint("j", "revolute", "a", "b")]);
    let negative = text.replace(
        "<link name=\"b\"><inertial><mass value=\"1\"/>",
        "<link name=\"b\"><inertial><mass value=\"-1\"/>",
    );
    refused(&negative, &["'b'", "-1"]);
    let bad_tensor = text.replace(
        "<link name=\"b\"><inertial><mass value=\"1\"/>\n           <inertia ixx=\"0.01\"",
        "<link name=\"b\"><inertial><mass value=\"1\"/>\n           <inertia ixx=\"0.05\"",
    );
    assert_ne!(bad_tensor, text);
    refused(&bad_tensor, &["link 1", "1 'j'"]);
    // Not XML, not a URDF, empty.
    for text in ["", "not xml", "<robot name=\"x\"><link></robot>", "<html/>"] {
        robot_from_urdf(text).expect_err(text);
    }
}

#[test]
fn the_planar_arm_with_its_tool_joint_made_floating_is_refused() {
    let text = common::planar_urdf().replace(
        "<joint name=\"tool_joint\" type=\"fixed\">",
        "<joint name=\"tool_joint\" type=\"floating\">",
    );
    refused(&text, &["'tool_joint'", "floating"]);
}
