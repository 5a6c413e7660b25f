//! Hostile URDFs: nothing panics or overflows, every one is refused (or read) with a message.
#![allow(clippy::unwrap_used)]

use idlab_urdf::robot_from_urdf;

/// A chain of `n` revolute joints about alternating axes.
fn chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for k in 1..=n {
        s.push_str(&format!(
            r#"<link name="l{k}"><inertial><mass value="1"/>
               <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
               <joint name="j{k}" type="continuous"><parent link="l{p}"/><child link="l{k}"/>
               <origin xyz="0 0 0.1"/><axis xyz="{ax}"/></joint>"#,
            p = k - 1,
            ax = if k % 2 == 0 { "1 0 0" } else { "0 1 0" },
        ));
    }
    s.push_str("</robot>");
    s
}

#[test]
fn hostile_urdfs_are_refused_with_a_message() {
    // Deep nesting of unknown elements.
    let deep = format!(
        "<robot name=\"x\">{}{}</robot>",
        "<a>".repeat(100_000),
        "</a>".repeat(100_000)
    );
    let e = robot_from_urdf(&deep).unwrap_err().to_string();
    assert!(e.contains("nest deeper than 64 levels at line 1"), "{e}");
    // Nesting within the bound reaches the parser (a <robot> of unknown elements, no links).
    let within = format!(
        "<robot name=\"x\"><!-- <<<< --><a b=\"/>\">{}{}</a></robot>",
        "<a>".repeat(62),
        "</a>".repeat(62)
    );
    let e = robot_from_urdf(&within).unwrap_err().to_string();
    assert!(!e.contains("nest deeper"), "{e}");
    // Not-a-number and infinite values.
    for bad in ["NaN", "inf", "1e999"] {
        let text = chain(2).replace(
            "<origin xyz=\"0 0 0.1\"/>",
            &format!("<origin xyz=\"0 {bad} 0.1\"/>"),
        );
        let e = robot_from_urdf(&text).unwrap_err().to_string();
        assert!(!e.contains('\n'), "{e}");
    }
    // More joints than the model takes, and a long chain of links read quickly.
    let e = robot_from_urdf(&chain(33)).unwrap_err().to_string();
    assert!(e.contains("33"), "{e}");
    assert_eq!(robot_from_urdf(&chain(32)).unwrap().robot.dof(), 32);
}
