//! The SCARA as the renderer sees it: the arm's bodies ([`crate::view::arm`]) on the table,
//! turned by the lab's orientation, with the pen trace kept in step
//! with the session's ([`crate::view::trace_sync`]). Plain math, compiled and tested natively too.

use idlab_core::lab::Lab;
use idlab_core::presets::TABLE_TOP_Z_M;
use idlab_core::scara_ik::{Elbow, Scara};
use idlab_core::{Robot, Workspace};
use idlab_render::{Camera, Frame, Rgba, Table, TracePoint};

use crate::view::arm::{ArmBodies, PEN_COLOR};
use crate::view::ghost_arm::GhostArm;
use crate::view::trace_sync::{Synced, TraceFeed, TraceSync};

/// Behind the scene.
pub const BACKGROUND: Rgba = [0.11, 0.12, 0.14, 1.0];

/// The sheet's default set point X, Y, Z, m (SimTwo cells (12..14, 9)).
pub const SET_POINT_M: [f64; 3] = [0.6, 0.4, 0.0];

/// Joint values that put the pen at `p` (m, frame 0) with the lab script's elbow (q2 <= 0), or
/// None if the robot is not a SCARA or `p` is out of reach.
pub fn pose_at(robot: &Robot, p: [f64; 3]) -> Option<[f64; 3]> {
    Scara::from_robot(robot)?
        .inverse(p[0], p[1], p[2], Elbow::Negative)
        .ok()
}

/// Diameter of a trace dot, m: a fine pen line (SimTwo's 2-3 px dots on its 256 px canvas
/// are about 12 mm).
pub const TRACE_DOT_M: f32 = 0.004;

/// The arm, the table, the trace and the camera: what the view draws.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The arm's bodies and DH frames at the last pose.
    pub arm: ArmBodies,
    /// Whether [`Scene::frame`] draws the arm's DH frames (the view's checkbox).
    pub show_dh_frames: bool,
    /// The pen trace (grows while the pen touches the table).
    pub trace: Vec<TracePoint>,
    /// Bumped when the trace is cleared.
    pub trace_generation: u64,
    /// The view.
    pub camera: Camera,
    /// SimTwo's RotUp, rad.
    pub rot_up_rad: f32,
    /// Pen colour (also the trace's).
    pub pen_color: Rgba,
    /// Diameter of one trace dot, m.
    pub trace_dot_m: f32,
    /// How much of the session's trace [`Scene::trace`] holds.
    trace_sync: TraceSync,
    /// The ghost run's translucent arm and trace ([`crate::ghost::run`]).
    pub ghost: GhostArm,
}

impl Scene {
    /// A scene for a three-joint SCARA (RRP) `robot` at joint values `q`.
    pub fn new(robot: Robot, q: &[f64]) -> Scene {
        Scene {
            arm: ArmBodies::new(robot, q, PEN_COLOR),
            show_dh_frames: false,
            trace: Vec::new(),
            trace_generation: 0,
            camera: Camera::home(0.0),
            rot_up_rad: 0.0,
            pen_color: PEN_COLOR,
            trace_dot_m: TRACE_DOT_M,
            trace_sync: TraceSync::default(),
            ghost: GhostArm::default(),
        }
    }

    /// The kinematics workspace of the last [`Scene::set_pose`].
    pub fn workspace(&self) -> &Workspace {
        self.arm.workspace()
    }

    /// Places the arm's bodies and DH frames for joint values `q` ([`ArmBodies::set_pose`]).
    pub fn set_pose(&mut self, q: &[f64]) {
        self.arm.set_pose(q, self.pen_color);
    }

    /// Follows the lab: the pen colour, the bodies at the plant's joints, the orientation
    /// (SimTwo's RotUp) and the new trace points (the whole trace when it was rewritten).
    pub fn sync(&mut self, lab: &Lab) {
        let session = lab.session();
        let rgb = session.pen_color();
        self.pen_color = [
            f32::from(rgb[0]) / 255.0,
            f32::from(rgb[1]) / 255.0,
            f32::from(rgb[2]) / 255.0,
            1.0,
        ];
        self.set_pose(session.q());
        // The hinge's angle as it turns (its PID's transient), not the Vertical cell.
        self.rot_up_rad = lab.rot_up_rad() as f32;
        self.sync_trace(&TraceFeed::of(session));
    }

    /// Brings [`Scene::trace`] up to `feed`, bumping [`Scene::trace_generation`] on a rewrite.
    pub fn sync_trace(&mut self, feed: &TraceFeed<'_>) {
        if self.trace_sync.sync(feed, &mut self.trace) == Synced::Rewritten {
            self.trace_generation += 1;
        }
    }

    /// The frame to render now.
    pub fn frame(&self) -> Frame<'_> {
        Frame {
            table: Table::lab(TABLE_TOP_Z_M as f32),
            bodies: &self.arm.bodies,
            rot_up_rad: self.rot_up_rad,
            trace: &self.trace,
            trace_generation: self.trace_generation,
            trace_dot_m: self.trace_dot_m,
            axes: if self.show_dh_frames {
                &self.arm.dh_frames
            } else {
                &[]
            },
            ghost: self.ghost.frame(),
            camera: self.camera,
            background: BACKGROUND,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::view::arm::{LINK1, LINK2, PEN};
    use idlab_core::forward_kinematics;
    use idlab_core::{presets, Orientation};
    use idlab_render::Body;
    use idlab_render::{pose_origin, Viewport};
    use nalgebra::Point3;
    use nalgebra::Vector3;

    #[test]
    fn links_span_the_frame_origins_and_the_pen_sits_at_frame_3() {
        let q = [0.5, -0.3, 0.02];
        let scene = Scene::new(presets::scara(Orientation::Horizontal), &q);
        let ws = scene.workspace();
        let tip_of = |b: &Body, sign: f32| {
            pose_origin(&b.pose)
                + b.pose.fixed_view::<3, 1>(0, 0).into_owned() * (sign * 0.5 * b.size[0])
        };
        let p = |i: usize| Point3::from(ws.pos[i].cast::<f32>());
        let l1 = &scene.arm.bodies[LINK1];
        let l2 = &scene.arm.bodies[LINK2];
        assert!((tip_of(l1, -1.0) - p(0)).norm() < 1e-6);
        assert!((tip_of(l1, 1.0) - p(1)).norm() < 1e-6);
        assert!((tip_of(l2, -1.0) - p(1)).norm() < 1e-6);
        assert!((tip_of(l2, 1.0) - p(2)).norm() < 1e-6);
        assert!((pose_origin(&scene.arm.bodies[PEN].pose) - p(3)).norm() < 1e-6);
        assert_eq!(l1.size, [0.6, 0.04, 0.04]);
        assert_eq!(l2.size, [0.4, 0.04, 0.04]);
    }

    /// The drawn frames are the seed's Fig. 6 (Table 1's DH): frame 0 at the base with z up,
    /// frame 1 at the elbow with x along link 1, frame 2 at link 2's end with z down (alpha2 =
    /// 180 deg), frame 3 q3 below it (d3 = q3) with frame 2's axes; and the frame shows them
    /// only on request.
    #[test]
    fn the_dh_frames_follow_the_seeds_figure_6() {
        let (q1, q2, q3) = (0.5f64, -0.3f64, 0.04f64);
        let mut scene = Scene::new(presets::scara(Orientation::Horizontal), &[q1, q2, q3]);
        let f = &scene.arm.dh_frames;
        assert_eq!(f.len(), 4, "frames 0..3");
        let close =
            |a: Vector3<f32>, b: [f64; 3]| (a - Vector3::from(b.map(|v| v as f32))).norm() < 1e-6;
        let o = |i: usize| f[i].origin().coords;
        let (l1, l2) = (0.6, 0.4);
        let (c1, s1) = (q1.cos(), q1.sin());
        let (c12, s12) = ((q1 + q2).cos(), (q1 + q2).sin());
        assert!(close(o(0), [0.0, 0.0, 0.0]));
        assert!(close(o(1), [l1 * c1, l1 * s1, 0.0]));
        let elbow = [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12];
        assert!(close(o(2), [elbow[0], elbow[1], 0.0]));
        assert!(close(o(3), [elbow[0], elbow[1], -q3]), "{}", o(3));
        assert!(close(f[0].direction(2), [0.0, 0.0, 1.0]));
        assert!(close(f[1].direction(0), [c1, s1, 0.0]));
        assert!(close(f[1].direction(2), [0.0, 0.0, 1.0]));
        assert!(close(f[2].direction(0), [c12, s12, 0.0]));
        assert!(close(f[2].direction(2), [0.0, 0.0, -1.0]));
        for k in 0..3 {
            assert!((f[3].direction(k) - f[2].direction(k)).norm() < 1e-6);
        }
        // The same frames as the kinematics' R_i and o_i.
        for (i, axes) in f.iter().enumerate() {
            assert!((axes.origin().coords - scene.workspace().pos[i].cast::<f32>()).norm() < 1e-6);
        }
        assert!(scene.frame().axes.is_empty(), "hidden unless asked for");
        scene.show_dh_frames = true;
        assert_eq!(scene.frame().axes, &scene.arm.dh_frames[..]);
        scene.set_pose(&[0.0, 0.0, 0.0]);
        assert!(close(
            scene.frame().axes[2].origin().coords,
            [1.0, 0.0, 0.0]
        ));
    }

    #[test]
    fn pose_at_puts_the_pen_over_the_set_point() {
        let robot = presets::scara(Orientation::Horizontal);
        let q = pose_at(&robot, SET_POINT_M).expect("the default set point is reachable");
        let scene = Scene::new(robot, &q);
        let pen = pose_origin(&scene.arm.bodies[PEN].pose);
        let want = Point3::from(SET_POINT_M.map(|v| v as f32));
        assert!((pen - want).norm() < 1e-5, "{pen}");
    }

    #[test]
    fn the_pen_touches_the_table_at_pen_down() {
        let scene = Scene::new(presets::scara(Orientation::Horizontal), &[0.0, 0.0, 0.075]);
        let pen = &scene.arm.bodies[PEN];
        let bottom = pose_origin(&pen.pose).z - 0.5 * pen.size[2];
        assert!((f64::from(bottom) - TABLE_TOP_Z_M).abs() < 1e-6);
    }

    #[test]
    fn sync_follows_the_labs_joints_orientation_pen_colour_and_trace() {
        let mut lab = Lab::new();
        let mut scene = Scene::new(lab.session().plant().clone(), lab.session().q());
        lab.set_cell(idlab_core::lab::Cell::RotUp, "90").unwrap();
        lab.press(idlab_core::lab::Button::RotUpSet).unwrap();
        lab.set_pen_color([0, 255, 0]);
        lab.press(idlab_core::lab::Button::PenDown).unwrap();
        lab.press(idlab_core::lab::Button::DkGo).unwrap();
        lab.advance(2.0).unwrap();
        scene.sync(&lab);
        assert!((scene.rot_up_rad - core::f32::consts::FRAC_PI_2).abs() < 1e-3);
        assert_eq!(scene.pen_color, [0.0, 1.0, 0.0, 1.0]);
        let mut ws = Workspace::new(lab.session().plant());
        forward_kinematics(lab.session().plant(), &mut ws, lab.session().q());
        let pen = pose_origin(&scene.arm.bodies[PEN].pose);
        assert!((pen - Point3::from(ws.pos[3].cast::<f32>())).norm() < 1e-6);
        let trace = lab.session().trace();
        assert!(!trace.is_empty(), "the pen drew");
        assert_eq!(scene.trace.len(), trace.len());
        let generation = scene.trace_generation;
        lab.press(idlab_core::lab::Button::TraceClear).unwrap();
        scene.sync(&lab);
        assert!(scene.trace.is_empty());
        assert_eq!(scene.trace_generation, generation + 1);
    }

    #[test]
    fn each_link_is_picked_at_its_projected_centre() {
        let scene = Scene::new(presets::scara(Orientation::Horizontal), &[0.9, -0.4, 0.0]);
        let frame = scene.frame();
        let viewport = Viewport {
            width: 640,
            height: 480,
        };
        for i in [LINK1, LINK2] {
            let centre = pose_origin(&scene.arm.bodies[i].pose);
            let pixel = frame
                .project(&centre, viewport)
                .expect("in front of the camera");
            assert_eq!(frame.pick(pixel, viewport).map(|p| p.body), Some(i));
        }
    }
}
