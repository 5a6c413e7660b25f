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
mod restore;
mod rot_up;
#[cfg(feature = "serde")]
pub mod scenario;
mod switches;

pub use cells::{
    CellError, Cells, CONTROL_PERIOD_MS, DK_ANGLE_MAX_DEG, PAYLOAD_MAX_KG, TORQUE_MAX, VOLT_MAX,
    WN_MAX,
};
pub use ids::{Axis, Button, Cell, Joint, Switch, UnknownId};
pub use readouts::{DkResult, Readouts};
pub use rot_up::{rot_up_angle, rot_up_hinge, ROT_UP_KD, ROT_UP_KP};
pub use switches::PidSetting;

use crate::algorithm::scara_ik::{Elbow, Scara};
use crate::control::{CommandKind, ComputedTorque, Controller, GravityCompensation, Manual};
use crate::model::presets::{self, Orientation, PlantOptions};
use crate::model::{ModelError, Workspace};
use crate::reference::{Reference, ReferenceSample};
use crate::sim::{Session, SessionConfig, SessionError};

/// Control samples the lab's log keeps (at 40 ms, over 13 minutes).
pub const LOG_CAPACITY: usize = 20_000;

/// Who drives the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Independent joint PIDs towards their references (ID off).
    Pid,
    /// Inverse dynamics on (computed torque, or gravity only); the PIDs may be on as well
    /// (after Zero, Up, Down, DK or IK while ID is on, as in SimTwo).
    InverseDynamics,
    /// PIDs off after a manual [Set] or [Stop], ID off: the motors sit at 0 V.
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

/// The lab: a session of the SCARA and the sheet that drives it, as the seed's Control
/// procedure (Appendix D.2) does: the joint PIDs are SimTwo's axis controllers
/// ([`crate::sim::AxisControllers`]), inverse dynamics is the script's torque on top.
#[derive(Debug, Clone)]
pub struct Lab {
    session: Session,
    orientation: Orientation,
    plant_options: PlantOptions,
    id_on: bool,
    gravity_only: bool,
    pid_setting: PidSetting,
    cells: Cells,
    active_wn: [f64; 3],
    active_setpoint: [f64; 3],
    q_desired: [f64; 3],
    written: Option<readouts::IdCells>,
    dk: Option<DkResult>,
    ik: Option<[f64; 3]>,
    scara: Scara,
    sheet_ws: Workspace,
}

impl Lab {
    /// The lab as SimTwo opens it: horizontal SCARA at q = 0, joint PIDs on towards q = 0 (the
    /// scene's gains, SimTwo's derivative), SimTwo's plant (Coulomb friction on), 40 ms.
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
        let reference = Reference::JointSetPoint(q0.to_vec());
        let config = SessionConfig {
            log_capacity: LOG_CAPACITY,
            ..config
        };
        let sheet_ws = Workspace::new(&model);
        let pid = PidSetting::default().pid(&model);
        let mut session = Session::new(plant, model, script_idle(), reference, config, &q0)?;
        session.set_axis_controllers(Some(pid));
        let cells = Cells {
            payload_kg: plant_options.payload_kg,
            control_period_ms: session.config().control_period_s * 1000.0,
            ..Cells::default()
        };
        let mut lab = Lab {
            session,
            orientation,
            plant_options,
            id_on: false,
            gravity_only: false,
            pid_setting: PidSetting::default(),
            active_wn: cells.wn,
            active_setpoint: cells.setpoint,
            q_desired: q0,
            written: None,
            cells,
            dk: None,
            ik: None,
            scara,
            sheet_ws,
        };
        lab.cells.rot_up_deg = rot_up_angle(orientation).to_degrees();
        lab.mount_on_rot_up(orientation);
        Ok(lab)
    }

    fn read_reference(&mut self) {
        self.active_wn = self.cells.wn;
        self.active_setpoint = self.cells.setpoint;
        self.q_desired = self.setpoint_joints();
    }

    /// The joints of the set point in force (checked reachable when it was typed).
    fn setpoint_joints(&self) -> [f64; 3] {
        let p = self.active_setpoint;
        self.scara
            .inverse(p[0], p[1], p[2], Elbow::Negative)
            .expect("the set point in force was checked reachable when it was typed")
    }

    /// The script's part while ID is on: computed torque (or phi only) towards Q_desir.
    fn start_inverse_dynamics(&mut self) {
        self.session
            .set_reference(Reference::JointSetPoint(self.q_desired.to_vec()));
        let controller = if self.gravity_only {
            Controller::Gravity(GravityCompensation)
        } else {
            Controller::ComputedTorque(ComputedTorque::new(&self.active_wn))
        };
        self.session.set_controller(controller);
    }

    /// The script applies no torque (ID off); the log's q_d follows the PIDs' references.
    fn stop_inverse_dynamics(&mut self) {
        self.session.set_controller(script_idle());
        self.follow_pid_references();
    }

    /// SetJointsControllerState(true/false).
    fn set_pids(&mut self, on: bool) {
        self.session.set_axis_pid_active(on);
    }

    /// SetAxisPosRef of every joint (SetValuesJoints), the PIDs on.
    fn pid_towards(&mut self, target: [f64; 3]) {
        for (k, v) in target.iter().enumerate() {
            self.session.set_axis_reference(k, *v);
        }
        self.set_pids(true);
        self.follow_pid_references();
    }

    fn follow_pid_references(&mut self) {
        if !self.id_on {
            let target = self.pid_target();
            self.session
                .set_reference(Reference::JointSetPoint(target.to_vec()));
        }
    }

    /// Back to rest at q = 0 with the PIDs on towards q = 0 and ID off; the cells and
    /// switches stay.
    pub fn reset(&mut self) {
        self.session
            .reset(&[0.0; 3])
            .expect("q = 0 has the lab's three joints and is finite");
        self.session.set_force(None);
        self.id_on = false;
        self.written = None;
        self.stop_inverse_dynamics();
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
        let mut session = scenario.build_with_log(LOG_CAPACITY)?;
        self.orientation = scenario.robot.orientation();
        self.plant_options = scenario.plant_options();
        self.id_on = scenario.controller.kind != ControllerKind::Pid;
        self.gravity_only = scenario.controller.kind == ControllerKind::Gravity;
        self.written = None;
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
        // The scenario's controller drives; the axis PIDs wait, off, with the reference at
        // t = 0 (the session has not sampled it yet) as their references.
        let mut start = ReferenceSample::new(3);
        let mut ws = Workspace::new(session.model());
        session
            .reference()
            .sample(session.model(), &mut ws, 0.0, &mut start);
        self.q_desired = readouts::to3(&start.q);
        session.set_axis_controllers(Some(self.pid_setting.pid(session.model())));
        session.set_axis_pid_active(false);
        for (k, v) in self.q_desired.iter().enumerate() {
            session.set_axis_reference(k, *v);
        }
        self.sheet_ws = ws;
        self.session = session;
        self.cells.rot_up_deg = rot_up_angle(self.orientation).to_degrees();
        self.mount_on_rot_up(self.orientation);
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
        let pids = self.session.axis_controllers().is_some_and(|a| a.active())
            || matches!(self.session.controller(), Controller::Pid(_));
        if self.id_on {
            Mode::InverseDynamics
        } else if pids {
            Mode::Pid
        } else {
            Mode::Manual
        }
    }

    /// True while inverse dynamics is on (InvDynON).
    pub fn id_on(&self) -> bool {
        self.id_on
    }

    /// True while the joint PIDs drive the motors (SimTwo's controller state).
    pub fn pids_on(&self) -> bool {
        self.session.axis_controllers().is_some_and(|a| a.active())
    }

    /// The Vertical cell: which phi the controller's model uses.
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

    /// The PIDs' references: q = 0 at the start, or the last Zero, DK, IK, Up or Down.
    pub fn pid_target(&self) -> [f64; 3] {
        self.session
            .axis_controllers()
            .map_or([0.0; 3], |a| readouts::to3(a.reference()))
    }

    /// Q_desir of inverse dynamics: the IK of the set point read at ID on or Change Ref.
    pub fn q_desired(&self) -> [f64; 3] {
        self.q_desired
    }
}

/// The script's torque while ID is off: none (the motors are the PIDs' or at 0 V).
pub(super) fn script_idle() -> Controller {
    Controller::Manual(Manual::hold(CommandKind::Torque, &[0.0; 3]))
}

impl Default for Lab {
    fn default() -> Lab {
        Lab::new()
    }
}
