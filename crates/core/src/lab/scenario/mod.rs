//! Scenarios: everything one run of the lab takes (robot, plant, controller, reference, timing,
//! initial state), as a serde value that instructors keep in JSON files and `idlab simulate`
//! builds from its flags.
//!
//! ```
//! use idlab_core::lab::scenario::Scenario;
//! let s = Scenario::from_json(r#"{
//!     "robot": "scara-vertical",
//!     "controller": { "kind": "computed-torque", "wn": [5, 5, 5] },
//!     "reference": { "circle": { "center": [0.6, 0.2], "radius": 0.15, "period_s": 4 } },
//!     "control_period_s": 0.01,
//!     "duration_s": 0.5
//! }"#).unwrap();
//! let session = s.run().unwrap();
//! assert!(session.error().is_none());
//! assert_eq!(session.log().len(), 50);
//! ```
//!
//! Every field has a default ([`Scenario::default`]: the lab's vertical SCARA on SimTwo's plant,
//! computed torque with wn = 5, the set point (0.6, 0.4, 0) m from q = 0, 1 ms physics, 40 ms
//! control, 5 s); unknown keys are an error that names them. [`Scenario::build`] checks every
//! value and names the one that is wrong, e.g. `reference.circle.radius must be a finite number
//! > 0, got -1`; unreachable points are found before the run and named.

mod build;
mod error;
mod spec;

pub use error::ScenarioError;
pub use spec::{
    CircleSpec, ControllerKind, ControllerSpec, GainSet, PathSpec, ReferenceSpec, RobotPreset,
};

use crate::model::json_shape::{objects_where_expected, without_bom};
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec;
use alloc::vec::Vec;

use crate::algorithm::scara_ik::Elbow;
use crate::control::PID_PERIOD_S;
use crate::model::presets::PlantOptions;

/// The longest run a scenario may ask for, s (the log keeps every control sample of it).
pub const MAX_DURATION_S: f64 = 600.0;
/// The rule of `duration_s` as its error states it (a test keeps it equal to [`MAX_DURATION_S`]).
pub const DURATION_RULE: &str = "in (0, 600] s";
/// Default natural frequency of the model-based controllers, rad/s.
pub const DEFAULT_WN: f64 = 5.0;
/// Default speed along a path, m/s.
pub const DEFAULT_PATH_SPEED: f64 = 0.1;

/// Everything one run takes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Free text for the instructor's notes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The robot (default `scara-vertical`).
    pub robot: RobotPreset,
    /// The plant's unmodelled effects (default SimTwo's scene: g = 9.81, Coulomb friction on,
    /// no payload). Ignored with `exact_model`.
    pub plant: PlantOptions,
    /// Makes the plant the controller's own model: g = 9.8, no friction, no payload.
    pub exact_model: bool,
    /// The controller.
    pub controller: ControllerSpec,
    /// The desired motion (default the set point (0.6, 0.4, 0) m).
    pub reference: ReferenceSpec,
    /// Arm solution of the task-space references (default `negative`, the lab script's).
    pub elbow: Elbow,
    /// Physics step, s (default 0.001).
    pub dt_s: f64,
    /// Control period of every controller but the PID (which runs every 10 ms), s
    /// (default 0.04, SimTwo's script).
    pub control_period_s: f64,
    /// Length of the run, s (default 5).
    pub duration_s: f64,
    /// Initial joint values, at rest (default zero).
    pub q0: Vec<f64>,
}

impl Default for Scenario {
    fn default() -> Scenario {
        Scenario {
            description: None,
            robot: RobotPreset::ScaraVertical,
            plant: PlantOptions::default(),
            exact_model: false,
            controller: ControllerSpec::default(),
            reference: ReferenceSpec::default(),
            elbow: Elbow::Negative,
            dt_s: 1e-3,
            control_period_s: 0.04,
            duration_s: 5.0,
            q0: vec![0.0; 3],
        }
    }
}

/// Where a scenario file has objects (`json_shape`): serde would take arrays there by position.
const SCENARIO_OBJECTS: &[&str] = &[
    "",
    "plant",
    "controller",
    "reference.circle",
    "reference.path",
];

impl Scenario {
    /// A scenario from its JSON text. An error names the field where the text goes wrong
    /// (`duration_s: invalid type: string "3", expected f64 at line 1 column 18`). Text past
    /// [`crate::model::bounds::MAX_INPUT_BYTES`] is refused unread.
    pub fn from_json(text: &str) -> Result<Scenario, ScenarioError> {
        if text.len() as u64 > crate::model::bounds::MAX_INPUT_BYTES {
            return Err(ScenarioError::Json {
                message: format!(
                    "{} bytes is more than the {} bytes allowed",
                    text.len(),
                    crate::model::bounds::MAX_INPUT_BYTES
                ),
            });
        }
        let text = without_bom(text);
        let scenario = serde_json::from_str(text).map_err(|e| {
            let path = crate::model::json::json_path(text, e.line(), e.column());
            ScenarioError::Json {
                message: if path.is_empty() {
                    e.to_string()
                } else {
                    format!("{path}: {e}")
                },
            }
        })?;
        objects_where_expected(text, SCENARIO_OBJECTS)
            .map_err(|message| ScenarioError::Json { message })?;
        Ok(scenario)
    }

    /// The scenario as JSON text. Fails only for a non-finite number, which JSON cannot hold.
    pub fn to_json(&self) -> Result<String, ScenarioError> {
        serde_json::to_string_pretty(self).map_err(|e| ScenarioError::Json {
            message: e.to_string(),
        })
    }

    /// The plant's options after `exact_model`.
    pub fn plant_options(&self) -> PlantOptions {
        if self.exact_model {
            PlantOptions::exact()
        } else {
            self.plant
        }
    }

    /// The period at which the controller samples (and the log records), s: 10 ms for the PID,
    /// `control_period_s` for the others.
    pub fn sample_period_s(&self) -> f64 {
        match self.controller.kind {
            ControllerKind::Pid => PID_PERIOD_S,
            _ => self.control_period_s,
        }
    }
}
