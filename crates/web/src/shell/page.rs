//! What the page keeps besides the GPU: the lab, the student's script, the clock, the switches
//! of the page itself and the frame accounting. Shared as `Rc<RefCell<Page>>` by the runner, the sheet's listeners and
//! the script API (single-threaded).

use idlab_core::lab::Lab;
use idlab_render::Camera;
use idlab_script::ScriptError;

use crate::ghost::run::Ghost;
use crate::guide::grade::ScriptGrade;
use crate::guide::live::LiveGuide;
use crate::script::scripted::Scripted;
use crate::shell::frames::FrameHistory;

/// Slowest and fastest simulation speed, times real time.
pub const SPEED_RANGE: (f64, f64) = (0.1, 10.0);
/// Most simulated time one animation frame may advance, s: a slow frame slows the clock
/// instead of freezing the tab.
pub const MAX_FRAME_SIM_S: f64 = 0.25;

/// The page's lab and clock.
#[derive(Debug)]
pub struct Page {
    /// The lab itself.
    pub lab: Lab,
    /// The student's control script (the "Control script" panel), driving the lab while
    /// applied with ID on.
    pub script: Scripted,
    /// The lab guide and its live checks, read on this lab's own log.
    pub guide: LiveGuide,
    /// The applied script graded as `idlab check` grades it (steps 2 and 3).
    pub grade: ScriptGrade,
    /// False while paused.
    pub running: bool,
    /// Simulated seconds per real second.
    pub speed: f64,
    /// Simulated time owed to the clock, s.
    pub pending_s: f64,
    /// Charts stop redrawing while frozen (the log goes on).
    pub charts_frozen: bool,
    /// The view draws the robot's DH frames (the view's checkbox).
    pub dh_frames: bool,
    /// The message of a stopped (diverged) simulation, shown until reset.
    pub stopped: Option<String>,
    /// A page action that failed (an export), shown in the status line until the next one.
    pub notice: Option<String>,
    /// The ghost run ("compare with"), stepped with the lab.
    pub ghost: Ghost,
    /// Frames and physics steps, for the budgets (`idlab.frameMs`, `idlab.stepsPerSecond`).
    pub frames: FrameHistory,
    /// The 3D view's camera as last drawn (without a view: the one a link asked for).
    pub camera: Camera,
    /// A camera asked for (by a link), which the view takes before its next frame.
    pub camera_request: Option<Camera>,
    /// Simulated time the sheet last showed, s; None when it must be redrawn.
    shown_t_s: Option<f64>,
}

impl Page {
    /// The lab as SimTwo opens it, running at real time.
    pub fn new() -> Page {
        Page {
            lab: Lab::new(),
            script: Scripted::default(),
            guide: LiveGuide::default(),
            grade: ScriptGrade::default(),
            running: true,
            speed: 1.0,
            pending_s: 0.0,
            charts_frozen: false,
            dh_frames: false,
            stopped: None,
            notice: None,
            ghost: Ghost::default(),
            frames: FrameHistory::default(),
            camera: Camera::home(0.0),
            camera_request: None,
            shown_t_s: None,
        }
    }

    /// Advances the simulation by `real_dt_s` of wall time at the set speed (capped), or by
    /// nothing while paused. `clock_ms` times the stepping. Returns true if time moved.
    pub fn tick(&mut self, real_dt_s: f64, clock_ms: impl Fn() -> f64) -> bool {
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
        self.advance(steps * dt, clock_ms);
        true
    }

    /// Runs `duration_s` of simulated time now (the Step button, the script API). A diverged
    /// run stops the clock and keeps its message in [`Page::stopped`].
    pub fn advance(&mut self, duration_s: f64, clock_ms: impl Fn() -> f64) {
        let start = clock_ms();
        let before = self.lab.session().steps();
        self.guide.observe(&self.lab, &self.script);
        if let Err(e) = self.script.advance(&mut self.lab, duration_s) {
            self.stopped = Some(e.to_string());
            self.running = false;
        }
        self.guide.after(&self.lab, &self.script);
        self.ghost.follow(&self.lab);
        let steps = self.lab.session().steps().saturating_sub(before);
        self.frames.on_steps(steps, clock_ms() - start);
    }

    /// The Step button: pause, then one control period.
    pub fn step_once(&mut self, clock_ms: impl Fn() -> f64) {
        self.running = false;
        let period = self.lab.session().config().control_period_s;
        self.advance(period, clock_ms);
        self.invalidate();
    }

    /// Pause / Run; a stopped run stays stopped until reset.
    pub fn toggle_running(&mut self) {
        if self.stopped.is_none() {
            self.running = !self.running;
        }
    }

    /// Sets the speed, clamped to [`SPEED_RANGE`]; a non-number is ignored.
    pub fn set_speed(&mut self, speed: f64) {
        if speed.is_finite() {
            self.speed = speed.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
        }
    }

    /// Apply: compiles the script's text; on ID it then drives the joints (see [`Scripted`]).
    /// A refused script's line and message go to the status; the run goes on.
    pub fn apply_script(&mut self, text: &str) -> Result<(), ScriptError> {
        let result = self.script.apply(&mut self.lab, text);
        self.regrade();
        self.invalidate();
        result
    }

    /// Stop: no script applied; ID runs the built-in computed torque again.
    pub fn stop_script(&mut self) {
        self.script.stop(&mut self.lab);
        self.regrade();
        self.invalidate();
    }

    /// Grades the applied script on the guide shown (again), or clears the grade without one.
    pub fn regrade(&mut self) {
        match self.script.applied_text().map(str::to_string) {
            Some(text) => self.grade.start(self.guide.guide(), &text),
            None => self.grade.clear(),
        }
    }

    /// After a sheet action changed the lab (a button, a switch, a scenario): the script takes
    /// or leaves the joints with ID.
    pub fn sheet_changed(&mut self) {
        self.script.sync(&mut self.lab);
        self.ghost.follow(&self.lab);
        self.invalidate();
    }

    /// Back to rest, the error cleared. A run that had stopped on an error starts again (as its
    /// banner says); a run the student paused stays paused.
    pub fn reset(&mut self) {
        self.lab.reset();
        self.script.sync(&mut self.lab);
        self.ghost.restart(&self.lab);
        self.clear_stop();
        self.notice = None;
        self.pending_s = 0.0;
        self.invalidate();
    }

    /// Forgets a stopped run's error (Reset, a new scenario) and lets the clock run again if
    /// the error had stopped it.
    pub fn clear_stop(&mut self) {
        if self.stopped.take().is_some() {
            self.running = true;
        }
    }

    /// The sheet must be redrawn at the next refresh (something changed besides time).
    pub fn invalidate(&mut self) {
        self.guide.observe(&self.lab, &self.script);
        self.shown_t_s = None;
    }

    /// True if the sheet should be redrawn now: it was invalidated, a control period of
    /// simulated time has passed since it was drawn, or time went back. Marks it drawn.
    pub fn take_refresh(&mut self) -> bool {
        let t = self.lab.session().t_s();
        let period = self.lab.session().config().control_period_s;
        let due = match self.shown_t_s {
            None => true,
            Some(shown) => t - shown >= period * 0.999 || t < shown,
        };
        if due {
            self.shown_t_s = Some(t);
        }
        due
    }
}

impl Default for Page {
    fn default() -> Page {
        Page::new()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use idlab_core::lab::{Button, Cell, Joint, Switch};

    fn clock() -> f64 {
        0.0
    }

    #[test]
    fn the_clock_follows_real_time_at_the_set_speed() {
        let mut s = Page::new();
        s.set_speed(2.0);
        for _ in 0..60 {
            s.tick(1.0 / 60.0, clock);
        }
        // 1 s of wall time at 2x: 2 s simulated, to a physics step.
        let t = s.lab.session().t_s();
        assert!((t - 2.0).abs() <= 1e-3 + 1e-9, "{t}");
    }

    #[test]
    fn a_slow_frame_slows_the_clock_instead_of_freezing() {
        let mut s = Page::new();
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
        let mut s = Page::new();
        s.toggle_running();
        assert!(!s.tick(0.1, clock));
        assert_eq!(s.lab.session().t_s(), 0.0);
        s.toggle_running();
        // An unstable gain at the 40 ms period.
        s.lab.set_switch(Switch::Vertical, true).unwrap();
        s.lab.set_cell(Cell::Wn(Joint::J1), "40").unwrap();
        s.lab.set_cell(Cell::Wn(Joint::J2), "40").unwrap();
        s.lab.press(Button::IdToggle).unwrap();
        s.advance(5.0, clock);
        let stopped = s.stopped.clone().unwrap_or_default();
        assert!(stopped.contains("diverged"), "{stopped:?}");
        assert!(!s.running);
        s.toggle_running();
        assert!(!s.running, "a stopped run does not resume");
        s.reset();
        assert!(s.stopped.is_none());
        assert_eq!(s.lab.session().t_s(), 0.0);
        // The banner says "Press Reset to start again" (the reliability review's L7: Reset
        // used to leave the clock paused).
        assert!(s.running, "Reset starts a stopped run again");
        assert!(s.tick(0.1, clock), "time moves after Reset");
        // Paused by the student, Reset keeps the pause.
        s.toggle_running();
        s.reset();
        assert!(!s.running, "a pause is the student's choice");
    }

    #[test]
    fn step_once_pauses_and_runs_one_control_period() {
        let mut s = Page::new();
        s.step_once(clock);
        assert!(!s.running);
        let period = s.lab.session().config().control_period_s;
        assert!((s.lab.session().t_s() - period).abs() < 1e-9);
    }

    #[test]
    fn steps_are_counted_with_the_clock_given() {
        let mut s = Page::new();
        let ticks = std::cell::Cell::new(0.0);
        // A clock that moves 10 ms per reading.
        let clock = || {
            ticks.set(ticks.get() + 10.0);
            ticks.get()
        };
        s.advance(0.5, clock);
        // 500 steps of 1 ms in 10 ms of real time.
        assert_eq!(s.frames.steps_per_second(), 50_000.0);
    }

    #[test]
    fn the_sheet_is_redrawn_once_per_control_period_or_when_invalidated() {
        let mut s = Page::new();
        assert!(s.take_refresh(), "the first refresh draws");
        assert!(!s.take_refresh(), "nothing changed");
        s.advance(0.02, clock);
        assert!(!s.take_refresh(), "half a control period");
        s.advance(0.02, clock);
        assert!(s.take_refresh(), "a whole control period");
        s.invalidate();
        assert!(s.take_refresh());
        s.lab.reset();
        assert!(s.take_refresh(), "time went back");
    }
}
