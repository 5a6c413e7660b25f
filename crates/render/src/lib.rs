//! # idlab-render
//!
//! The lab's 3D view in wgpu: the table with its drawing surface, the links, the joint
//! housings, the pen and its trace, coordinate frames as axes ([`Axes`]), an orbit camera, and
//! picking. It knows nothing of the DOM or of the dynamics: the page builds a [`Frame`] of
//! plain poses, sizes and colours each animation tick (from the core's forward kinematics) and
//! hands it to [`Renderer::render`].
//!
//! Frames: bodies and the table are posed in the *lab frame*, the robot's frame 0. The
//! *world frame* (the camera's, z up) is the lab frame turned by SimTwo's RotUp angle
//! ([`Frame::rot_up_rad`]) about the lab's x axis, so the vertical SCARA (RotUp 90 deg,
//! gravity along -y0) stands up with its table.
//!
//! The camera math ([`Camera`]), [`Frame::project`] and [`Frame::pick`] are pure functions,
//! tested natively without a GPU.
//!
//! ```
//! use idlab_render::{Body, Camera, Frame, Table, Viewport};
//! use nalgebra::{Matrix4, Point3, Vector3};
//! let link = Body::cuboid([0.6, 0.04, 0.04], Matrix4::new_translation(&Vector3::new(0.3, 0.0, 0.0)),
//!     [0.9, 0.4, 0.1, 1.0]);
//! let frame = Frame {
//!     table: Table::lab(-0.1), bodies: &[link], rot_up_rad: 0.0, trace: &[], trace_generation: 0,
//!     trace_dot_m: 0.004, axes: &[], ghost: None, camera: Camera::home(0.0), background: [0.1, 0.1, 0.1, 1.0],
//! };
//! let viewport = Viewport { width: 800, height: 600 };
//! let pixel = frame.project(&Point3::new(0.3, 0.0, 0.0), viewport).unwrap();
//! assert_eq!(frame.pick(pixel, viewport).map(|p| p.body), Some(0));
//! ```
#![cfg_attr(not(test), warn(clippy::unwrap_used))]

mod axes;
mod camera;
mod frame;
pub mod mesh;
mod pick;
mod renderer;

pub use axes::{Axes, AXIS_COLORS};
pub use camera::{
    Camera, Viewport, MAX_DISTANCE_M, MAX_PITCH_RAD, MIN_DISTANCE_M, ORBIT_RAD_PER_PX,
};
pub use frame::{
    pose_origin, srgb_to_linear, world_from_lab, Body, Frame, FrameKey, GhostFrame, Rgba, Shape,
    Table, TracePoint,
};
pub use pick::{ray_obb, Pick};
pub use renderer::{
    Renderer, AMBIENT, DEPTH_FORMAT, MIN_DOT_RADIUS_PX, SAMPLE_COUNT, SURFACE_THICKNESS_M,
    TRACE_LIFT_M,
};

/// The wgpu this crate draws with, for the page to create devices of the same version.
pub use wgpu;

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests;
