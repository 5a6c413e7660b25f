//! # idlab-urdf
//!
//! URDF robot files for idlab: the serial chain a URDF describes, converted to the core's
//! standard-DH [`Robot`] and checked.
//!
//! - **The chain.** One root; revolute, continuous (a revolute joint without limits) and
//!   prismatic joints are the DH joints, base first; fixed joints are merged, so a link and
//!   everything fixed to it (a flange, a tool, a sensor on a side branch) are one DH link, their
//!   masses, centres of mass and inertias combined. A loop, a branch with moving joints on two
//!   sides, a floating, planar or spherical joint, a mimic joint, and a moving link without mass
//!   are refused with the joint or link named ([`UrdfError`]).
//! - **Base and tool.** idlab's robot has no base or tool transform. Frame 0 is put on the first
//!   joint's axis, as close to the URDF root's frame as DH allows ([`Conversion::base`]); the
//!   dynamics see the base only through gravity, so the gravity given in the root's frame is
//!   turned into frame 0. The last DH frame's origin is the tool point: the origin of the link
//!   farthest out through fixed joints (a fixed tool joint's child), so DK reports where the tool
//!   is; what DH cannot give of the tool frame's orientation is left in [`Conversion::tool`].
//! - **Inertias** are moved into the DH frames: each URDF link's inertial (mass, centre of mass,
//!   tensor about it in the inertial frame) is turned into the root frame at the home
//!   configuration, combined by the parallel-axis theorem, and expressed in its DH frame's axes
//!   about the combined centre of mass.
//! - **Joint variables** are the URDF's: q = 0 is the URDF's home and the positive sense its
//!   axis's, so a joint's DH `theta` (or `d`) is the home offset.
//! - **Motors.** A URDF has no motor data: every joint gets [`Motor::IDEAL`] (torque =
//!   command) with the joint's `<dynamics damping friction>` as its viscous and Coulomb friction.
//! - **The check.** On every load the DH model's forward kinematics (the core's own) is compared
//!   with the URDF's, for every link frame and the tool, at the home configuration and at
//!   sample configurations within the limits: [`FK_TOLERANCE`] m in position and in the rotation
//!   matrices' entries, or the file is refused.

mod chain;
mod error;
mod frames;

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use idlab_core::{forward_kinematics, JointKind, Limits, Link, Motor, Robot, Workspace};

pub use error::UrdfError;

/// The largest difference, m (and in rotation-matrix entries), between the URDF's forward
/// kinematics and the DH model's that a conversion accepts.
pub const FK_TOLERANCE: f64 = 1e-9;

/// Gravity in the URDF root's frame unless the caller says otherwise: 9.81 m/s^2 along -z,
/// ROS's convention (REP 103: z up).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A URDF converted: the DH robot and what the conversion placed.
#[derive(Debug, Clone)]
pub struct Conversion {
    /// The robot, in standard DH form.
    pub robot: Robot,
    /// DH frame 0 in the URDF root link's frame.
    pub base: Isometry3<f64>,
    /// The tool link's frame in the last DH frame (a pure rotation: its origin is the tool
    /// point; the identity when DH could align the frames).
    pub tool: Isometry3<f64>,
    /// The URDF's root link.
    pub root: String,
    /// The URDF link whose origin is the tool point.
    pub tool_link: String,
    /// The URDF names of the DH joints, base first.
    pub joints: Vec<String>,
    /// The largest position difference the kinematics check found, m.
    pub fk_error_m: f64,
    /// The largest rotation-matrix entry difference it found.
    pub fk_error_rot: f64,
}

/// Reads a URDF and converts its chain, gravity [`DEFAULT_GRAVITY`] in the root's frame.
pub fn robot_from_urdf(text: &str) -> Result<Conversion, UrdfError> {
    robot_from_urdf_with_gravity(text, Vector3::from(DEFAULT_GRAVITY))
}

/// Reads a URDF and converts its chain; `gravity` is in the URDF root link's frame, m/s^2.
pub fn robot_from_urdf_with_gravity(
    text: &str,
    gravity: Vector3<f64>,
) -> Result<Conversion, UrdfError> {
    let max = idlab_core::bounds::MAX_INPUT_BYTES;
    if text.len() as u64 > max {
        return Err(UrdfError::TooLarge {
            bytes: text.len(),
            max,
        });
    }
    if let Some(line) = too_deep(text) {
        return Err(UrdfError::TooDeep {
            line,
            max: MAX_NESTING,
        });
    }
    let urdf = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Parse {
        message: one_line(&e.to_string()),
    })?;
    convert(&urdf, gravity)
}

/// The deepest nesting of XML elements a URDF may have (a URDF needs 4: robot, link,
/// inertial, origin). The parser recurses per level, so a file of nested elements could
/// otherwise overflow the stack.
pub const MAX_NESTING: usize = 64;

/// The line where the elements of `text` nest deeper than [`MAX_NESTING`], if they do: a scan
/// of tags that skips comments, processing instructions, declarations and quoted attribute
/// values.
fn too_deep(text: &str) -> Option<usize> {
    let b = text.as_bytes();
    let (mut depth, mut line, mut i) = (0usize, 1usize, 0usize);
    let skip_to = |from: usize, end: &[u8]| -> usize {
        b[from..]
            .windows(end.len())
            .position(|w| w == end)
            .map_or(b.len(), |p| from + p + end.len())
    };
    while i < b.len() {
        match b[i] {
            b'\n' => {
                line += 1;
                i += 1;
            }
            b'<' if b[i..].starts_with(b"<!--") => i = skip_to(i, b"-->"),
            b'<' if b[i..].starts_with(b"<![CDATA[") => i = skip_to(i, b"]]>"),
            b'<' if b.get(i + 1).is_some_and(|c| matches!(c, b'?' | b'!')) => i = skip_to(i, b">"),
            b'<' if b.get(i + 1) == Some(&b'/') => {
                depth = depth.saturating_sub(1);
                i = skip_to(i, b">");
            }
            b'<' => {
                // An opening tag: to its '>' outside quotes; "/>" closes it at once.
                let mut j = i + 1;
                let mut quote = None;
                while j < b.len() {
                    match (quote, b[j]) {
                        (None, b'"' | b'\'') => quote = Some(b[j]),
                        (Some(q), c) if c == q => quote = None,
                        (None, b'>') => break,
                        (_, b'\n') => line += 1,
                        _ => {}
                    }
                    j += 1;
                }
                if b.get(j.wrapping_sub(1)) != Some(&b'/') {
                    depth += 1;
                    if depth > MAX_NESTING {
                        return Some(line);
                    }
                }
                i = j + 1;
            }
            _ => i += 1,
        }
    }
    None
}

/// A message on one line (the parser's may span several).
fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A URDF `<origin>` as a transform (rpy: roll about x, then pitch about y, then yaw about z,
/// all about the fixed axes).
fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [roll, pitch, yaw] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// The motion of joint `j` at value `q` (in the joint's frame).
fn motion(j: &urdf_rs::Joint, q: f64) -> Isometry3<f64> {
    let axis = Vector3::from(j.axis.xyz.0);
    match j.joint_type {
        urdf_rs::JointType::Prismatic => Isometry3::from_parts(
            Translation3::from(axis.normalize() * q),
            UnitQuaternion::identity(),
        ),
        _ if chain::moves(&j.joint_type) => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Unit::new_normalize(axis), q),
        ),
        _ => Isometry3::identity(),
    }
}

/// Every link's frame in the root frame at joint values `q` (one per moving joint, in chain
/// order; other joints at 0).
fn link_poses(
    urdf: &urdf_rs::Robot,
    chain: &chain::Chain,
    q_of_joint: &[Option<f64>],
) -> Vec<Isometry3<f64>> {
    let mut poses = vec![Isometry3::identity(); urdf.links.len()];
    let index: std::collections::HashMap<&str, usize> = urdf
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    for &(link, joint) in &chain.order {
        if let Some(j) = joint {
            let jt = &urdf.joints[j];
            let parent = poses[index[jt.parent.link.as_str()]];
            let q = q_of_joint[j].unwrap_or(0.0);
            poses[link] = parent * pose(&jt.origin) * motion(jt, q);
        }
    }
    poses
}

/// Mass, centre of mass (root frame) and tensor about it (root axes) of `links` at `poses`.
fn combined_inertia(
    urdf: &urdf_rs::Robot,
    links: &[usize],
    poses: &[Isometry3<f64>],
) -> Result<(f64, Vector3<f64>, Matrix3<f64>), UrdfError> {
    let mut parts = Vec::with_capacity(links.len());
    for &l in links {
        let inertial = &urdf.links[l].inertial;
        let m = inertial.mass.value;
        if !(m.is_finite() && m >= 0.0) {
            return Err(UrdfError::BadMass {
                link: urdf.links[l].name.clone(),
                mass: m,
            });
        }
        if m == 0.0 {
            continue;
        }
        let frame = poses[l] * pose(&inertial.origin);
        let i = &inertial.inertia;
        let local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, //
            i.ixy, i.iyy, i.iyz, //
            i.ixz, i.iyz, i.izz,
        );
        let r = frame.rotation.to_rotation_matrix().into_inner();
        parts.push((m, frame.translation.vector, r * local * r.transpose()));
    }
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass == 0.0 {
        return Ok((0.0, Vector3::zeros(), Matrix3::zeros()));
    }
    let com = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, i) in parts {
        // Parallel axes: I + m (|r|^2 E - r r^T), r from the combined centre of mass.
        let r = c - com;
        inertia += i + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m;
    }
    Ok((mass, com, inertia))
}

fn convert(urdf: &urdf_rs::Robot, gravity: Vector3<f64>) -> Result<Conversion, UrdfError> {
    let chain = chain::serial_chain(urdf)?;
    let n_joints = urdf.joints.len();
    let home = link_poses(urdf, &chain, &vec![None; n_joints]);
    let link_index: std::collections::HashMap<&str, usize> = urdf
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    // Joint axes at home, root frame.
    let mut axes = Vec::with_capacity(chain.moving.len());
    for &j in &chain.moving {
        let jt = &urdf.joints[j];
        let axis = Vector3::from(jt.axis.xyz.0);
        if !(axis.iter().all(|v| v.is_finite()) && axis.norm() > 1e-12) {
            return Err(UrdfError::BadAxis {
                joint: jt.name.clone(),
                axis: jt.axis.xyz.0,
            });
        }
        let at = home[link_index[jt.parent.link.as_str()]] * pose(&jt.origin);
        axes.push(frames::Axis {
            point: at.translation.vector,
            dir: at.rotation * axis.normalize(),
        });
    }
    let tool_pose = home[chain.tool];
    let base = frames::base_frame(&axes[0]);
    let rows = frames::dh_rows(&base, &axes, &tool_pose);
    let legend = chain
        .moving
        .iter()
        .enumerate()
        .map(|(k, &j)| format!("{} '{}'", k + 1, urdf.joints[j].name))
        .collect::<Vec<_>>()
        .join(", ");
    let mut links = Vec::with_capacity(rows.len());
    for (k, (row, &j)) in rows.iter().zip(&chain.moving).enumerate() {
        let jt = &urdf.joints[j];
        let body = &chain.bodies[k + 1];
        let (mass, com, inertia) = combined_inertia(urdf, body, &home)?;
        if mass <= 0.0 {
            return Err(UrdfError::Massless {
                link: jt.child.link.clone(),
                joint: jt.name.clone(),
            });
        }
        let r = row.frame.rotation.to_rotation_matrix().into_inner();
        let inertia = r.transpose() * inertia * r;
        let inertia = (inertia + inertia.transpose()) * 0.5;
        let prismatic = jt.joint_type == urdf_rs::JointType::Prismatic;
        let limits = match jt.joint_type {
            urdf_rs::JointType::Continuous => None,
            _ if jt.limit.lower == jt.limit.upper => None,
            _ => Some(Limits {
                min: jt.limit.lower,
                max: jt.limit.upper,
            }),
        };
        let (damping, friction) = jt
            .dynamics
            .as_ref()
            .map_or((0.0, 0.0), |d| (d.damping, d.friction));
        links.push(Link {
            joint: if prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            theta: row.theta,
            d: row.d,
            a: row.a,
            alpha: row.alpha,
            mass,
            com: frames::in_frame(&row.frame, &com),
            inertia,
            motor: Motor {
                bm: damping,
                coulomb: friction,
                ..Motor::IDEAL
            },
            limits,
        });
    }
    let g0 = base.rotation.inverse() * gravity;
    let name = if urdf.name.trim().is_empty() {
        "urdf".to_string()
    } else {
        urdf.name.clone()
    };
    let robot = Robot::new(name, g0, links).map_err(|source| UrdfError::Model {
        source,
        legend: legend.clone(),
    })?;
    let last = rows.last().map_or(base, |r| r.frame);
    let mut conversion = Conversion {
        robot,
        base,
        tool: last.inverse() * tool_pose,
        root: urdf.links[chain.root].name.clone(),
        tool_link: urdf.links[chain.tool].name.clone(),
        joints: chain
            .moving
            .iter()
            .map(|&j| urdf.joints[j].name.clone())
            .collect(),
        fk_error_m: 0.0,
        fk_error_rot: 0.0,
    };
    check_kinematics(urdf, &chain, &rows, &home, &mut conversion)?;
    Ok(conversion)
}

/// Sample configurations: home, then values spread over each joint's travel (its limits, or
/// +-2 rad, +-0.3 m without).
fn samples(robot: &Robot) -> Vec<Vec<f64>> {
    let n = robot.dof();
    let mut out = vec![vec![0.0; n]];
    for s in 0..6 {
        out.push(
            robot
                .links()
                .iter()
                .enumerate()
                .map(|(k, l)| {
                    let wave = (1.7 * s as f64 + 2.3 * k as f64 + 0.4).sin();
                    match (l.limits, l.joint) {
                        (Some(lim), _) => {
                            0.5 * (lim.min + lim.max) + 0.45 * (lim.max - lim.min) * wave
                        }
                        (None, JointKind::Revolute) => 2.0 * wave,
                        (None, JointKind::Prismatic) => 0.3 * wave,
                    }
                })
                .collect(),
        );
    }
    out
}

/// Compares every moving link's frame and the tool's, URDF against DH, at [`samples`].
fn check_kinematics(
    urdf: &urdf_rs::Robot,
    chain: &chain::Chain,
    rows: &[frames::Row],
    home: &[Isometry3<f64>],
    conversion: &mut Conversion,
) -> Result<(), UrdfError> {
    let robot = &conversion.robot;
    let mut ws = Workspace::new(robot);
    // Each link's frame in its DH frame, fixed.
    let mut fixed: Vec<(usize, usize, Isometry3<f64>)> = Vec::new();
    for (k, body) in chain.bodies.iter().enumerate().skip(1) {
        for &l in body {
            fixed.push((k, l, rows[k - 1].frame.inverse() * home[l]));
        }
    }
    for q in samples(robot) {
        let mut q_of_joint = vec![None; urdf.joints.len()];
        for (&j, &v) in chain.moving.iter().zip(&q) {
            q_of_joint[j] = Some(v);
        }
        let poses = link_poses(urdf, chain, &q_of_joint);
        forward_kinematics(robot, &mut ws, &q);
        for &(k, l, offset) in &fixed {
            let dh = Isometry3::from_parts(
                Translation3::from(ws.pos[k]),
                UnitQuaternion::from_matrix(&ws.rot[k]),
            );
            let predicted = conversion.base * dh * offset;
            let error_m = (predicted.translation.vector - poses[l].translation.vector).norm();
            let rot = |p: &Isometry3<f64>| p.rotation.to_rotation_matrix().into_inner();
            let error_rad = (rot(&predicted) - rot(&poses[l])).amax();
            // Also the raw DH rotation, so that the quaternion round trip hides nothing.
            let error_rad = error_rad.max(
                (conversion.base.rotation.to_rotation_matrix().into_inner()
                    * ws.rot[k]
                    * rot(&offset)
                    - rot(&poses[l]))
                .amax(),
            );
            if !(error_m <= FK_TOLERANCE && error_rad <= FK_TOLERANCE) {
                return Err(UrdfError::KinematicsMismatch {
                    joint: urdf.joints[chain.moving[k - 1]].name.clone(),
                    link: urdf.links[l].name.clone(),
                    error_m,
                    error_rad,
                    q,
                    tol: FK_TOLERANCE,
                });
            }
            conversion.fk_error_m = conversion.fk_error_m.max(error_m);
            conversion.fk_error_rot = conversion.fk_error_rot.max(error_rad);
        }
    }
    Ok(())
}
