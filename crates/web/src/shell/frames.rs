//! Frame-time accounting (egui's `FrameHistory`): how many animation frames the page handled and
//! the main-thread time they took, how many physics steps ran and how long they took.

/// Counts and durations of the page's frames and physics steps, since the page started.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameHistory {
    frames: u64,
    frame_ms: f64,
    steps: u64,
    step_ms: f64,
}

impl FrameHistory {
    /// One animation frame handled in `busy_ms` of main-thread time (stepping, sheet, charts
    /// and drawing).
    pub fn on_frame(&mut self, busy_ms: f64) {
        self.frames += 1;
        self.frame_ms += busy_ms.max(0.0);
    }

    /// `steps` physics steps run in `ms` of real time.
    pub fn on_steps(&mut self, steps: u64, ms: f64) {
        self.steps += steps;
        self.step_ms += ms.max(0.0);
    }

    /// Frames handled so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Mean main-thread ms per frame over every frame so far; 0 before the first.
    pub fn mean_frame_ms(&self) -> f64 {
        if self.frames > 0 {
            self.frame_ms / self.frames as f64
        } else {
            0.0
        }
    }

    /// Physics steps per second of real time so far; 0 before any measurable stepping.
    pub fn steps_per_second(&self) -> f64 {
        if self.step_ms > 0.0 {
            self.steps as f64 / (self.step_ms / 1000.0)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_and_step_means() {
        let mut h = FrameHistory::default();
        assert_eq!((h.mean_frame_ms(), h.steps_per_second()), (0.0, 0.0));
        h.on_frame(2.0);
        h.on_frame(4.0);
        assert_eq!(h.frames(), 2);
        assert_eq!(h.mean_frame_ms(), 3.0);
        h.on_steps(500, 100.0);
        h.on_steps(500, 150.0);
        assert_eq!(h.steps_per_second(), 4000.0);
        // Zero-time stepping (a coarse clock) counts steps without dividing by zero.
        let mut coarse = FrameHistory::default();
        coarse.on_steps(10, 0.0);
        assert_eq!(coarse.steps_per_second(), 0.0);
    }
}
