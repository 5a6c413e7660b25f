//! The pen and its trace on the table: a point wherever the pen point has moved far enough
//! while the pen touches, kept in a ring reserved once (so drawing never allocates).

use alloc::collections::VecDeque;
use nalgebra::Vector3;

/// One point of the pen's trace, in table (frame 0) coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TracePoint {
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Pen colour, RGB.
    pub color: [u8; 3],
    /// True for the first point after the pen touched down.
    pub stroke_start: bool,
}

/// The pen's state and its trace.
#[derive(Debug, Clone)]
pub(super) struct PenTrace {
    pub(super) points: VecDeque<TracePoint>,
    pub(super) capacity: usize,
    pub(super) added: u64,
    pub(super) clears: u64,
    pub(super) color: [u8; 3],
    pub(super) down: bool,
}

impl PenTrace {
    /// An empty trace that keeps at most `capacity` points (reserved now).
    pub(super) fn new(capacity: usize) -> PenTrace {
        PenTrace {
            points: VecDeque::with_capacity(capacity),
            capacity,
            added: 0,
            clears: 0,
            color: [128, 0, 0],
            down: false,
        }
    }

    /// After a step: while the pen touches, records the pen point `p()` (frame 0) when it has
    /// moved at least `spacing_m` from the last point, or starts a stroke.
    pub(super) fn update(
        &mut self,
        touching: bool,
        spacing_m: f64,
        p: impl FnOnce() -> Vector3<f64>,
    ) {
        if !touching {
            self.down = false;
            return;
        }
        let p = p();
        let far_enough = match self.points.back() {
            Some(b) if self.down => {
                let (dx, dy) = (p.x - b.x_m, p.y - b.y_m);
                dx * dx + dy * dy >= spacing_m * spacing_m
            }
            _ => true,
        };
        if far_enough {
            if self.points.len() >= self.capacity {
                self.points.pop_front();
            }
            if self.capacity > 0 {
                self.points.push_back(TracePoint {
                    x_m: p.x,
                    y_m: p.y,
                    color: self.color,
                    stroke_start: !self.down,
                });
                self.added += 1;
            }
        }
        self.down = true;
    }

    /// Empties the trace (the next point starts a stroke).
    pub(super) fn clear(&mut self) {
        self.points.clear();
        self.clears += 1;
        self.down = false;
    }
}
