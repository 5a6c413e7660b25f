//! What one rendered frame shows: plain poses, sizes, colours and the pen trace.

use nalgebra::{Matrix4, Point3, Rotation3, Vector3};

use crate::axes::Axes;
use crate::camera::Camera;

/// An sRGB colour with alpha, each channel 0..1.
pub type Rgba = [f32; 4];

/// The shape of a [`Body`]; both are centred on the body's pose origin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// A box whose edges along the local x, y, z axes are `size`.
    Box,
    /// A cylinder along the local z axis: `size` is (diameter in x, diameter in y, length).
    Cylinder,
}

/// One solid of the scene: a link, a joint housing, the pen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Box or cylinder.
    pub shape: Shape,
    /// Extent along the local x, y, z axes, m.
    pub size: [f32; 3],
    /// Rigid pose (rotation and translation only) of the body's centre in the lab frame, the
    /// robot's frame 0 before the orientation turns it ([`Frame::rot_up_rad`]).
    pub pose: Matrix4<f32>,
    /// Colour (sRGB).
    pub color: Rgba,
}

impl Body {
    /// A box of `size` (m) centred at `pose`.
    pub fn cuboid(size: [f32; 3], pose: Matrix4<f32>, color: Rgba) -> Body {
        Body {
            shape: Shape::Box,
            size,
            pose,
            color,
        }
    }

    /// A cylinder of `diameter` and `length` (m) along the local z axis of `pose`.
    pub fn cylinder(diameter: f32, length: f32, pose: Matrix4<f32>, color: Rgba) -> Body {
        Body {
            shape: Shape::Cylinder,
            size: [diameter, diameter, length],
            pose,
            color,
        }
    }
}

/// The table the robot stands on, with its drawing surface on the top face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table {
    /// Rigid pose of the table box's centre in the lab frame.
    pub pose: Matrix4<f32>,
    /// Table box size (x, y, thickness), m: SimTwo's 1.2 x 1.2 x 0.1.
    pub size: [f32; 3],
    /// Colour of the table's sides.
    pub color: Rgba,
    /// Colour of the drawing surface (the top face).
    pub surface_color: Rgba,
}

impl Table {
    /// The lab's table (1.2 x 1.2 x 0.1 m) with its top face at height `top_z_m` in the lab
    /// frame, centred under the robot's base (SimTwo's canvas mapping puts x = y = 0 at the
    /// canvas centre).
    pub fn lab(top_z_m: f32) -> Table {
        let size = [1.2, 1.2, 0.1];
        Table {
            pose: Matrix4::new_translation(&Vector3::new(0.0, 0.0, top_z_m - size[2] / 2.0)),
            size,
            color: [0.55, 0.45, 0.35, 1.0],
            surface_color: [0.96, 0.96, 0.93, 1.0],
        }
    }

    /// Pose of the drawing surface in the lab frame: origin at the centre of the top face,
    /// axes parallel to the table's. Trace points are (x, y) in this frame.
    pub fn surface_pose(&self) -> Matrix4<f32> {
        self.pose * Matrix4::new_translation(&Vector3::new(0.0, 0.0, self.size[2] / 2.0))
    }
}

/// One dot of the pen trace, at (x, y) on the drawing surface (m, [`Table::surface_pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracePoint {
    /// Position along the table's x axis from the surface centre, m.
    pub x: f32,
    /// Position along the table's y axis from the surface centre, m.
    pub y: f32,
    /// Colour (sRGB).
    pub rgb: [f32; 3],
}

/// Everything one frame draws. Borrowed, so that the page can keep its bodies and trace in
/// its own buffers and build a frame each animation tick without copying.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// The table and its drawing surface.
    pub table: Table,
    /// Links, joint housings, pen; picking returns indices into this slice.
    pub bodies: &'a [Body],
    /// SimTwo's RotUp, rad: the whole robot and table turn by this angle about the lab's x
    /// axis (0 horizontal SCARA, pi/2 vertical).
    pub rot_up_rad: f32,
    /// The pen trace, oldest first. The renderer uploads only points it has not seen, so keep
    /// appending; clear by emptying the list and changing [`Frame::trace_generation`].
    pub trace: &'a [TracePoint],
    /// Changes whenever the trace is cleared or rewritten (not when points are appended).
    pub trace_generation: u64,
    /// Edge of one trace dot, m (SimTwo's 2-3 px dots on a 1.2 m / 256 px canvas are ~12 mm;
    /// a few mm gives a fine line).
    pub trace_dot_m: f32,
    /// Coordinate frames drawn as red, green, blue axes over the scene (the robot's DH
    /// frames on request); empty for none.
    pub axes: &'a [Axes],
    /// A second arm drawn translucent over the scene (the page's ghost run), and its trace.
    pub ghost: Option<GhostFrame<'a>>,
    /// Orbit camera.
    pub camera: Camera,
    /// Clear colour behind the scene (sRGB).
    pub background: Rgba,
}

/// The ghost run's arm and trace: bodies drawn alpha-blended (their colour's alpha, below 1 for
/// a translucent arm), depth-tested against the scene but not hiding what is behind them.
#[derive(Debug, Clone, Copy)]
pub struct GhostFrame<'a> {
    /// Its links, housings and pen (not picked).
    pub bodies: &'a [Body],
    /// Its pen trace, oldest first (appended, as [`Frame::trace`]).
    pub trace: &'a [TracePoint],
    /// Changes whenever the ghost's trace is cleared or rewritten.
    pub trace_generation: u64,
}

impl Frame<'_> {
    /// World-from-lab transform: rotation by [`Frame::rot_up_rad`] about the lab's x axis.
    /// The camera lives in the world frame (z up).
    pub fn world_from_lab(&self) -> Matrix4<f32> {
        world_from_lab(self.rot_up_rad)
    }
}

/// World-from-lab transform for an orientation angle (rad about the lab's x axis).
pub fn world_from_lab(rot_up_rad: f32) -> Matrix4<f32> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), rot_up_rad).to_homogeneous()
}

/// The origin of a pose matrix (its translation column).
pub fn pose_origin(pose: &Matrix4<f32>) -> Point3<f32> {
    Point3::new(pose[(0, 3)], pose[(1, 3)], pose[(2, 3)])
}

/// Converts an sRGB channel (0..1) to linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// What a [`Frame`] shows, kept from one frame to the next: two frames that match the same key
/// draw the same picture. The traces are matched by generation and length (they only grow
/// between generations, as the renderer uploads them); everything else by value. A float that
/// is NaN never matches, so such a frame is always drawn. Kept by the page to skip drawing a
/// frame that would repaint the one on screen (a paused lab under a still camera): the canvas
/// keeps showing the last picture presented.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrameKey {
    table: Option<Table>,
    bodies: Vec<Body>,
    rot_up_rad: f32,
    trace: (u64, usize),
    trace_dot_m: f32,
    axes: Vec<Axes>,
    ghost: Option<(u64, usize)>,
    ghost_bodies: Vec<Body>,
    camera: Option<Camera>,
    background: Rgba,
}

impl FrameKey {
    /// True when `frame` shows what the key was last [`FrameKey::set`] to; never before that.
    pub fn matches(&self, frame: &Frame<'_>) -> bool {
        let ghost = frame.ghost.as_ref();
        self.table == Some(frame.table)
            && self.bodies == frame.bodies
            && self.rot_up_rad == frame.rot_up_rad
            && self.trace == (frame.trace_generation, frame.trace.len())
            && self.trace_dot_m == frame.trace_dot_m
            && self.axes == frame.axes
            && self.ghost == ghost.map(|g| (g.trace_generation, g.trace.len()))
            && self.ghost_bodies == ghost.map_or(&[][..], |g| g.bodies)
            && self.camera == Some(frame.camera)
            && self.background == frame.background
    }

    /// Keeps what `frame` shows (in the key's own buffers: no allocation once they are big
    /// enough).
    pub fn set(&mut self, frame: &Frame<'_>) {
        let ghost = frame.ghost.as_ref();
        self.table = Some(frame.table);
        self.bodies.clear();
        self.bodies.extend_from_slice(frame.bodies);
        self.rot_up_rad = frame.rot_up_rad;
        self.trace = (frame.trace_generation, frame.trace.len());
        self.trace_dot_m = frame.trace_dot_m;
        self.axes.clear();
        self.axes.extend_from_slice(frame.axes);
        self.ghost = ghost.map(|g| (g.trace_generation, g.trace.len()));
        self.ghost_bodies.clear();
        self.ghost_bodies
            .extend_from_slice(ghost.map_or(&[][..], |g| g.bodies));
        self.camera = Some(frame.camera);
        self.background = frame.background;
    }

    /// Forgets the frame kept: the next frame matches nothing (after the surface was resized
    /// or lost).
    pub fn clear(&mut self) {
        self.table = None;
    }
}
