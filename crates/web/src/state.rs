//! What the page keeps besides the GPU: the lab, the clock and the switches of the view.

use idlab_core::lab::Lab;

/// Slowest and fastest simulation speed, times real time.
pub const SPEED_RANGE: (f64, f64) = (0.1, 10.0);
/// Most simulated time one animation frame may advance, s: a slow frame slows the clock
/// instead of freezing the tab.
pub const MAX_FRAME_SIM_S: f64 = 0.25;

/// The page's lab state, shared by the animation loop, the sheet's listeners and the script
/// API (single-threaded: `Rc<RefCell<PageState>>`).
#[derive(Debug)]
pub struct PageState {
    /// The lab itself.
    pub lab: Lab,
    /// False while paused.
    pub running: bool,
    /// Simulated seconds per real second.
    pub speed: f64,
    /// Simulated time owed to the clock, s.
    pub pending_s: f64,
    /// Charts stop redrawing while frozen (the log goes on).
    pub charts_frozen: bool,
    /// Time of the last readout refresh, s (simulated).
    pub shown_t_s: f64,
    /// The message of a stopped (diverged) simulation, shown until reset.
    pub stopped: Option<String>,
    /// Physics steps run in the browser, and the real milliseconds they took (for the bench).
    pub steps_run: u64,
    /// Real time spent stepping, ms.
    pub step_ms: f64,
    /// Animation frames handled, and the main-thread ms they took (stepping, sheet, drawing).
    pub frames: u64,
    /// Main-thread time of those frames, ms.
    pub frame_ms: f64,
}

impl PageState {
    /// The lab as SimTwo opens it, running at real time.
    pub fn new() -> PageState {
        PageState {
            lab: Lab::new(),
            running: true,
            speed: 1.0,
            pending_s: 0.0,
            charts_frozen: false,
            shown_t_s: -1.0,
            stopped: None,
            steps_run: 0,
            step_ms: 0.0,
            frames: 0,
            frame_ms: 0.0,
        }
    }

    /// Advances the simulation by `real_dt_s` of wall time at the set speed (capped), or by
    /// nothing while paused. Returns true if time moved.
    pub fn tick(&mut self, real_dt_s: f64, now_ms: impl Fn() -> f64) -> bool {
        if !self.running || self.stopped.is_some() {
            return false;
        }
        let dt = self.lab.session().config().dt_s;
        self.pending_s = (self.pending_s + real_dt_s.max(0.0) * self.speed).min(MAX_FRAME_SIM_S);
        let steps = (self.pending_s / dt).floor();
        if steps < 1.0 {
            return false;
        }
        self.pending_s -= steps * dt;
        self.advance(steps * dt, now_ms);
        true
    }

    /// Runs `duration_s` of simulated time now (the Step button, the script API).
    pub fn advance(&mut self, duration_s: f64, now_ms: impl Fn() -> f64) {
        let start = now_ms();
        let before = self.lab.session().steps();
        if let Err(e) = self.lab.advance(duration_s) {
            self.stopped = Some(e.to_string());
            self.running = false;
        }
        self.steps_run += self.lab.session().steps().saturating_sub(before);
        self.step_ms += now_ms() - start;
    }

    /// Sets the speed, clamped to [`SPEED_RANGE`].
    pub fn set_speed(&mut self, speed: f64) {
        if speed.is_finite() {
            self.speed = speed.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
        }
    }

    /// Back to rest, the error cleared.
    pub fn reset(&mut self) {
        self.lab.reset();
        self.stopped = None;
        self.pending_s = 0.0;
        self.shown_t_s = -1.0;
    }
}

impl Default for PageState {
    fn default() -> PageState {
        PageState::new()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn clock() -> f64 {
        0.0
    }

    #[test]
    fn the_clock_follows_real_time_at_the_set_speed() {
        let mut s = PageState::new();
        s.set_speed(2.0);
        for _ in 0..60 {
            s.tick(1.0 / 60.0, clock);
        }
        // 1 s of wall time at 2x: 2 s simulated, to a physics step.
        assert!(
            (s.lab.session().t_s() - 2.0).abs() <= 1e-3 + 1e-9,
            "{}",
            s.lab.session().t_s()
        );
    }

    #[test]
    fn a_slow_frame_slows_the_clock_instead_of_freezing() {
        let mut s = PageState::new();
        s.set_speed(10.0);
        s.tick(5.0, clock);
        assert!(s.lab.session().t_s() <= MAX_FRAME_SIM_S + 1e-9);
        s.set_speed(1000.0);
        assert_eq!(s.speed, SPEED_RANGE.1);
        s.set_speed(f64::NAN);
        assert_eq!(s.speed, SPEED_RANGE.1);
    }

    #[test]
    fn pause_stops_the_clock_and_divergence_stops_the_run() {
        let mut s = PageState::new();
        s.running = false;
        assert!(!s.tick(0.1, clock));
        assert_eq!(s.lab.session().t_s(), 0.0);
        s.running = true;
        // An unstable gain at the 40 ms period.
        s.lab.set_vertical(true).unwrap();
        s.lab.set_cell("wn-1".parse().unwrap(), "40").unwrap();
        s.lab.set_cell("wn-2".parse().unwrap(), "40").unwrap();
        s.lab.press("id-toggle".parse().unwrap()).unwrap();
        s.advance(5.0, clock);
        assert!(
            s.stopped.as_deref().unwrap_or("").contains("diverged"),
            "{:?}",
            s.stopped
        );
        assert!(!s.running);
        s.reset();
        assert!(s.stopped.is_none());
        assert_eq!(s.lab.session().t_s(), 0.0);
    }
}
