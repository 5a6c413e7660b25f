//! The lab's sheet: SimTwo's cells, buttons and switches over a [`Session`], with their
//! semantics and their checks, so that the page (and any other front end) only binds widgets
//! to it. This layer is SCARA-specific app logic (egui_demo_lib's role); everything below it
//! is general.
//!
//! A cell edit is checked at once ([`cells`]): a non-number, an out-of-range value or an
//! unreachable point is refused with a [`CellError`] that names the cell and says why, and the
//! last good value stays in force. The controls are typed ([`ids`]): front ends parse page ids
//! at their boundary.

mod buttons;
mod cells;
pub mod ids;
mod readouts;
#[cfg(feature = "serde")]
pub mod scenario;

pub use cells::{
    CellError, Cells, CONTROL_PERIOD_MS, DK_ANGLE_MAX_DEG, PAYLOAD_MAX_KG, TORQUE_MAX, VOLT_MAX,
    WN_MAX,
};
pub use ids::{Axis, Button, Cell, Joint, Switch, UnknownId};
pub use readouts::{DkResult, Readouts};

use crate::algorithm::scara_ik::{Elbow, Scara};
use crate::control::{ComputedTorque, Controller, GravityCompensation, Pid, PidGains, SIMTWO_KP};
use crate::model::presets::{self, Orientation, PlantOptions};
use crate::model::{ModelError, Workspace};
use crate::reference::{Reference, ReferenceSample, TaskPath};
use crate::sim::{Session, SessionConfig, SessionError};

/// Control samples the lab's log keeps (at 40 ms, over 13 minutes).
pub const LOG_CAPACITY: usize = 20_000;

/// Who drives the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Independent joint PIDs towards a joint target.
    Pid,
    /// Inverse dynamics (computed torque, or gravity only).
    InverseDynamics,
    /// PIDs off after a manual pulse: the motors sit at 0 V.
    Manual,
}

/// Why the lab could not be built or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LabError {
    /// The plant's options give no valid robot.
    #[error("the plant: {0}")]
    Plant(#[from] ModelError),
    /// The session refused the change.
    #[error(transparent)]
    Session(#[from] SessionError),
}

/// The wn and set point in force: read from the cells at ID on and Change Ref.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveReference {
    /// Natural frequencies, rad/s.
    pub wn: [f64; 3],
    /// Set point X, Y, Z, m.
    pub setpoint: [f64; 3],
}

/// The lab: a session of the SCARA and the sheet that drives it.
#[derive(Debug, Clone)]
pub struct Lab {
    session: Session,
    orientation: Orientation,
    plant_options: PlantOptions,
    mode: Mode,
    gravity_only: bool,
    cells: Cells,
    active_wn: [f64; 3],
    active_setpoint: [f64; 3],
    pid_target: [f64; 3],
    dk: Option<DkResult>,
    ik: Option<[f64; 3]>,
    scara: Scara,
    sheet_ws: Workspace,
}

impl Lab {
    /// The lab as SimTwo opens it: horizontal SCARA at q = 0, joint PIDs on, SimTwo's plant
    /// (Coulomb friction on), 40 ms control period.
    pub fn new() -> Lab {
        Lab::configured(
            Orientation::Horizontal,
            PlantOptions::default(),
            SessionConfig::default(),
        )
        .expect("the default plant and timing are valid")
    }

    /// A lab with another orientation, plant or timing; refused (never silently replaced)
    /// when the plant or the timing is invalid.
    pub fn configured(
        orientation: Orientation,
        plant_options: PlantOptions,
        config: SessionConfig,
    ) -> Result<Lab, LabError> {
        let model = presets::scara_model(orientation);
        let plant = presets::scara_plant(orientation, plant_options)?;
        let scara = Scara::from_robot(&model).expect("the lab's robot is a SCARA");
        let q0 = [0.0; 3];
        let pid = Controller::Pid(Pid::new(PidGains::critically_damped(
            &model, &SIMTWO_KP, &q0,
        )));
        let reference = Reference::JointSetPoint(q0.to_vec());
        let config = SessionConfig {
            log_capacity: LOG_CAPACITY,
            ..config
        };
        let sheet_ws = Workspace::new(&model);
        let session = Session::new(plant, model, pid, reference, config, &q0)?;
        let cells = Cells {
            payload_kg: plant_options.payload_kg,
            control_period_ms: session.config().control_period_s * 1000.0,
            ..Cells::default()
        };
        Ok(Lab {
            session,
            orientation,
            plant_options,
            mode: Mode::Pid,
            gravity_only: false,
            active_wn: cells.wn,
            active_setpoint: cells.setpoint,
            cells,
            pid_target: q0,
            dk: None,
            ik: None,
            scara,
            sheet_ws,
        })
    }

    fn read_reference(&mut self) {
        self.active_wn = self.cells.wn;
        self.active_setpoint = self.cells.setpoint;
    }

    /// The joints of the set point in force (checked reachable when it was typed).
    fn setpoint_joints(&self) -> [f64; 3] {
        let p = self.active_setpoint;
        self.scara
            .inverse(p[0], p[1], p[2], Elbow::Negative)
            .expect("the set point in force was checked reachable when it was typed")
    }

    fn inverse_dynamics_on(&mut self) {
        // The set point was checked reachable when typed (or loaded), so this cannot fail.
        let reference = Reference::task(
            self.session.model(),
            TaskPath::SetPoint(self.active_setpoint),
            Elbow::Negative,
        )
        .expect("the set point in force is reachable");
        self.session.set_reference(reference);
        let controller = if self.gravity_only {
            Controller::Gravity(GravityCompensation)
        } else {
            Controller::ComputedTorque(ComputedTorque::new(&self.active_wn))
        };
        self.mode = Mode::InverseDynamics;
        self.session.set_controller(controller);
    }

    fn pid_towards(&mut self, target: [f64; 3]) {
        self.pid_target = target;
        self.session
            .set_reference(Reference::JointSetPoint(target.to_vec()));
        let gains = PidGains::critically_damped(self.session.model(), &SIMTWO_KP, &[0.0; 3]);
        self.mode = Mode::Pid;
        self.session
            .set_controller(Controller::Pid(Pid::new(gains)));
    }

    // ----- switches -----

    /// Sets a switch of the sheet.
    pub fn set_switch(&mut self, switch: Switch, on: bool) -> Result<(), LabError> {
        match switch {
            Switch::Vertical => self.set_vertical(on),
            Switch::GravityOnly => {
                self.set_gravity_only(on);
                Ok(())
            }
            Switch::Friction => self.set_friction(on),
        }
    }

    /// The state of a switch.
    pub fn switch(&self, switch: Switch) -> bool {
        match switch {
            Switch::Vertical => self.orientation == Orientation::Vertical,
            Switch::GravityOnly => self.gravity_only,
            Switch::Friction => self.plant_options.coulomb,
        }
    }

    /// The Vertical switch: the robot and table turn about the base x axis (RotUp 90 deg) and
    /// the controller's phi(q) follows. On error nothing changes.
    pub fn set_vertical(&mut self, vertical: bool) -> Result<(), LabError> {
        let orientation = if vertical {
            Orientation::Vertical
        } else {
            Orientation::Horizontal
        };
        let plant = presets::scara_plant(orientation, self.plant_options)?;
        let model = presets::scara_model(orientation);
        self.session.set_plant(plant)?;
        self.session.set_model(model)?;
        self.orientation = orientation;
        // The current controller keeps running with the new model.
        match self.mode {
            Mode::InverseDynamics => self.inverse_dynamics_on(),
            Mode::Pid => self.pid_towards(self.pid_target),
            Mode::Manual => {}
        }
        Ok(())
    }

    /// Gravity compensation only (u = phi(q)) while inverse dynamics is on.
    pub fn set_gravity_only(&mut self, on: bool) {
        self.gravity_only = on;
        if self.mode == Mode::InverseDynamics {
            self.inverse_dynamics_on();
        }
    }

    /// The plant's Coulomb friction on or off (the controller's model never has it).
    pub fn set_friction(&mut self, on: bool) -> Result<(), LabError> {
        let options = PlantOptions {
            coulomb: on,
            ..self.plant_options
        };
        self.apply_plant(options)
    }

    fn apply_plant(&mut self, options: PlantOptions) -> Result<(), LabError> {
        let plant = presets::scara_plant(self.orientation, options)?;
        self.session.set_plant(plant)?;
        self.plant_options = options;
        Ok(())
    }

    /// The pen colour of new trace points.
    pub fn set_pen_color(&mut self, rgb: [u8; 3]) {
        self.session.set_pen_color(rgb);
    }

    /// Back to rest at q = 0 with the PIDs on; the cells and switches stay.
    pub fn reset(&mut self) {
        self.session
            .reset(&[0.0; 3])
            .expect("q = 0 has the lab's three joints and is finite");
        self.session.set_force(None);
        self.pid_towards([0.0; 3]);
    }

    // ----- running -----

    /// Advances the simulation by `duration_s` of simulated time (whole physics steps). On
    /// divergence the session stops and the error is returned (and kept until [`Lab::reset`]).
    pub fn advance(&mut self, duration_s: f64) -> Result<(), SessionError> {
        self.session.run_for(duration_s)
    }

    /// Replaces the run with a scenario's (robot orientation, plant, controller, reference,
    /// timing, initial state); the sheet's mode and cells follow the scenario. On error the
    /// current run stays.
    #[cfg(feature = "serde")]
    pub fn load_scenario(
        &mut self,
        scenario: &scenario::Scenario,
    ) -> Result<(), scenario::ScenarioError> {
        use scenario::ControllerKind;
        let session = scenario.build_with_log(LOG_CAPACITY)?;
        self.orientation = scenario.robot.orientation();
        self.plant_options = scenario.plant_options();
        self.mode = match scenario.controller.kind {
            ControllerKind::Pid => Mode::Pid,
            _ => Mode::InverseDynamics,
        };
        self.gravity_only = scenario.controller.kind == ControllerKind::Gravity;
        if let Some(wn) = scenario.controller.wn.as_deref().filter(|w| w.len() == 3) {
            self.active_wn = [wn[0], wn[1], wn[2]];
            self.cells.wn = self.active_wn;
        }
        if let Some(p) = session.reference().task_point(0.0) {
            self.active_setpoint = p;
            self.cells.setpoint = p;
        }
        self.cells.payload_kg = self.plant_options.payload_kg;
        self.cells.control_period_ms = session.config().control_period_s * 1000.0;
        // The joint target the PIDs hold after Vertical or Up/Down: the reference at t = 0
        // (the session has not sampled it yet).
        let mut start = ReferenceSample::new(3);
        let mut ws = Workspace::new(session.model());
        session
            .reference()
            .sample(session.model(), &mut ws, 0.0, &mut start);
        self.pid_target = readouts::to3(&start.q);
        self.sheet_ws = ws;
        self.session = session;
        Ok(())
    }

    // ----- what there is to read -----

    /// The session (log, trace, state).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The session, for external forces (the page's drag) and direct changes.
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }

    /// The cells as they stand.
    pub fn cells(&self) -> &Cells {
        &self.cells
    }

    /// Who drives the joints.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The orientation.
    pub fn orientation(&self) -> Orientation {
        self.orientation
    }

    /// The plant's unmodelled effects.
    pub fn plant_options(&self) -> PlantOptions {
        self.plant_options
    }

    /// True while only gravity is compensated.
    pub fn gravity_only(&self) -> bool {
        self.gravity_only
    }

    /// The last DK answer.
    pub fn dk(&self) -> Option<&DkResult> {
        self.dk.as_ref()
    }

    /// The last IK answer (q1, q2 in rad, q3 in m).
    pub fn ik(&self) -> Option<[f64; 3]> {
        self.ik
    }

    /// The wn and set point in force.
    pub fn active(&self) -> ActiveReference {
        ActiveReference {
            wn: self.active_wn,
            setpoint: self.active_setpoint,
        }
    }

    /// The joint target of the PIDs (the last Zero, DK, Up, Down or set point they took).
    pub fn pid_target(&self) -> [f64; 3] {
        self.pid_target
    }
}

impl Default for Lab {
    fn default() -> Lab {
        Lab::new()
    }
}
