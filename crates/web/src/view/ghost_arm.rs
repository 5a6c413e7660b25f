//! The ghost run as the view draws it: a second SCARA posed by the ghost's session, every body in
//! one translucent ghost colour, with its own pen trace (kept in step as the main arm's is).
//! Plain math, tested natively and in the browser's pixel tests.

use idlab_render::{Body, GhostFrame, Rgba, TracePoint};

use crate::ghost::run::Ghost;
use crate::view::arm::{ArmBodies, PEN_COLOR};
use crate::view::trace_sync::{Synced, TraceFeed, TraceSync};

/// The ghost's colour (a pale blue-white) and its opacity.
pub const GHOST_COLOR: Rgba = [0.70, 0.85, 1.0, 0.35];
/// The ghost's trace colour (its pen's, lighter than the main pen's dark red).
pub const GHOST_TRACE_RGB: [f32; 3] = [0.55, 0.80, 1.0];

/// The ghost's arm and trace, drawn when there is a ghost run.
#[derive(Debug, Clone, Default)]
pub struct GhostArm {
    /// The ghost's bodies (posed by its own [`ArmBodies`]), in [`GhostArm::color`].
    pub bodies: Vec<Body>,
    /// Its pen trace.
    pub trace: Vec<TracePoint>,
    /// Bumped when its trace is rewritten (a restart, a clear).
    pub trace_generation: u64,
    /// The colour and opacity every ghost body is drawn in ([`GHOST_COLOR`] unless changed).
    pub color: Option<Rgba>,
    arm: Option<ArmBodies>,
    sync: TraceSync,
    shown: bool,
}

impl GhostArm {
    /// Follows the ghost: hidden without a run, else its bodies at the ghost's joints and its
    /// trace's new points.
    pub fn sync(&mut self, ghost: &Ghost) {
        let Some(session) = ghost.session() else {
            self.shown = false;
            return;
        };
        let arm = self
            .arm
            .get_or_insert_with(|| ArmBodies::new(session.plant().clone(), session.q(), PEN_COLOR));
        arm.set_pose(session.q(), PEN_COLOR);
        let color = self.color.unwrap_or(GHOST_COLOR);
        self.bodies.clear();
        self.bodies
            .extend(arm.bodies.iter().map(|b| Body { color, ..*b }));
        let before = self.trace.len();
        let from = match self.sync.sync(&TraceFeed::of(session), &mut self.trace) {
            Synced::Rewritten => {
                self.trace_generation += 1;
                0
            }
            _ => before,
        };
        for p in &mut self.trace[from..] {
            p.rgb = GHOST_TRACE_RGB;
        }
        self.shown = true;
    }

    /// Poses the ghost's arm at `q` directly (for the view's tests), shown.
    pub fn show_at(&mut self, robot: &idlab_core::Robot, q: &[f64]) {
        let arm = self
            .arm
            .get_or_insert_with(|| ArmBodies::new(robot.clone(), q, PEN_COLOR));
        arm.set_pose(q, PEN_COLOR);
        let color = self.color.unwrap_or(GHOST_COLOR);
        self.bodies = arm.bodies.iter().map(|b| Body { color, ..*b }).collect();
        self.shown = true;
    }

    /// What the frame draws of the ghost: nothing without a run.
    pub fn frame(&self) -> Option<GhostFrame<'_>> {
        self.shown.then_some(GhostFrame {
            bodies: &self.bodies,
            trace: &self.trace,
            trace_generation: self.trace_generation,
        })
    }
}
