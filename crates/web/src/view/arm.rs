//! The arm as bodies: link boxes, joint housings and the pen, and the DH frames, placed by the
//! core's forward kinematics. The main scene ([`crate::view::scene`]) and the ghost's arm
//! ([`crate::view::ghost_arm`]) each hold one. Plain math, tested natively.

use idlab_core::presets::TABLE_TOP_Z_M;
use idlab_core::{forward_kinematics, Robot, Workspace};
use idlab_render::{Axes, Body, Rgba};
use nalgebra::{Matrix3, Matrix4, Vector3};

/// Link boxes (SimTwo's scene): 0.6 x 0.04 x 0.04 m and 0.4 x 0.04 x 0.04 m.
pub const LINK_SECTION_M: f64 = 0.04;
/// The pen as the controller models it, m.
pub const PEN_SIZE_M: [f64; 3] = [0.02, 0.02, 0.05];
/// The pen's default colour, SimTwo's R, G, B = 128, 0, 0.
pub const PEN_COLOR: Rgba = [128.0 / 255.0, 0.0, 0.0, 1.0];
/// Link 1's colour.
pub const LINK1_COLOR: Rgba = [0.95, 0.55, 0.10, 1.0];
/// Link 2's colour.
pub const LINK2_COLOR: Rgba = [0.15, 0.45, 0.90, 1.0];
/// Joint housings and the pen carriage.
pub const HOUSING_COLOR: Rgba = [0.30, 0.31, 0.34, 1.0];
/// Length of each drawn DH frame axis, m (a third of link 2, clear of the 0.04 m links).
pub const DH_AXIS_LENGTH_M: f32 = 0.12;
/// Width of each drawn DH frame axis, m.
pub const DH_AXIS_WIDTH_M: f32 = 0.008;

/// Index of link 1 in [`ArmBodies::bodies`] (links first, so picking maps to links directly).
pub const LINK1: usize = 0;
/// Index of link 2 in [`ArmBodies::bodies`].
pub const LINK2: usize = 1;
/// Index of the pen in [`ArmBodies::bodies`].
pub const PEN: usize = 2;

/// A rigid pose from a rotation and an origin (f64, frame 0) to the renderer's f32.
fn pose(rot: &Matrix3<f64>, origin: &Vector3<f64>) -> Matrix4<f32> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot.cast::<f32>());
    m.fixed_view_mut::<3, 1>(0, 3)
        .copy_from(&origin.cast::<f32>());
    m
}

/// A robot, its kinematics workspace and the bodies drawn for it.
#[derive(Debug, Clone)]
pub struct ArmBodies {
    robot: Robot,
    ws: Workspace,
    /// Links, pen, housings, in the order of the index constants above.
    pub bodies: Vec<Body>,
    /// The DH frames 0..n (seed Fig. 6) at the last pose: origins and axes from the core's
    /// forward kinematics.
    pub dh_frames: Vec<Axes>,
}

impl ArmBodies {
    /// A three-joint SCARA (RRP) `robot`'s bodies at joint values `q`, the pen in `pen_color`.
    pub fn new(robot: Robot, q: &[f64], pen_color: Rgba) -> ArmBodies {
        let ws = Workspace::new(&robot);
        let mut arm = ArmBodies {
            robot,
            ws,
            bodies: Vec::with_capacity(8),
            dh_frames: Vec::with_capacity(4),
        };
        arm.set_pose(q, pen_color);
        arm
    }

    /// The kinematics workspace of the last [`ArmBodies::set_pose`].
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// Places every body for joint values `q` (forward kinematics, then boxes between frame
    /// origins: link i spans frame i-1's origin to frame i's) and the DH frames 0..n.
    pub fn set_pose(&mut self, q: &[f64], pen_color: Rgba) {
        forward_kinematics(&self.robot, &mut self.ws, q);
        let (rot, pos) = (&self.ws.rot, &self.ws.pos);
        self.dh_frames.clear();
        for (r, o) in rot.iter().zip(pos).take(self.robot.dof() + 1) {
            self.dh_frames
                .push(Axes::new(pose(r, o), DH_AXIS_LENGTH_M, DH_AXIS_WIDTH_M));
        }
        let links = self.robot.links();
        let s = LINK_SECTION_M as f32;
        let link_body = |i: usize, color| {
            let mid = (pos[i - 1] + pos[i]) * 0.5;
            Body::cuboid([links[i - 1].a as f32, s, s], pose(&rot[i], &mid), color)
        };
        self.bodies.clear();
        self.bodies.push(link_body(1, LINK1_COLOR));
        self.bodies.push(link_body(2, LINK2_COLOR));
        let pen = PEN_SIZE_M.map(|v| v as f32);
        self.bodies
            .push(Body::cuboid(pen, pose(&rot[3], &pos[3]), pen_color));
        // Housings, axes along frame 0's z (the SCARA's joint axes are all vertical).
        let up = Matrix3::identity();
        // The base column from the table top to just above link 1.
        let base_top = 0.04;
        let base_len = base_top - TABLE_TOP_Z_M;
        let base_centre = Vector3::new(0.0, 0.0, base_top - 0.5 * base_len);
        self.bodies.push(Body::cylinder(
            0.09,
            base_len as f32,
            pose(&up, &base_centre),
            HOUSING_COLOR,
        ));
        self.bodies.push(Body::cylinder(
            0.07,
            0.07,
            pose(&up, &pos[1]),
            HOUSING_COLOR,
        ));
        // The pen carriage at the end of link 2 (the prismatic joint's guide), above the pen
        // so that the pen shows below it even when up.
        let carriage = pos[2] + Vector3::new(0.0, 0.0, 0.015);
        self.bodies.push(Body::cuboid(
            [0.05, 0.05, 0.05],
            pose(&up, &carriage),
            HOUSING_COLOR,
        ));
    }
}
