//! The scenario file's parts: the name enums and the specs of the controller and the reference.

use alloc::string::ToString;
use alloc::vec::Vec;
use core::str::FromStr;

use super::{ScenarioError, DEFAULT_PATH_SPEED};
use crate::control::Derivative;
use crate::model::presets::Orientation;

/// A name enum of the scenario file, written once: each variant with its JSON name gives the
/// serde name, `name()`, `ALL`, `NAMES` (for messages and the CLI's choices) and `FromStr`.
macro_rules! names {
    (
        $(#[$meta:meta])*
        $ty:ident, field $field:literal, default $default:ident,
        { $( $(#[$vmeta:meta])* $variant:ident = $name:literal ),+ $(,)? }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        pub enum $ty {
            $( $(#[$vmeta])* #[serde(rename = $name)] $variant, )+
        }

        impl Default for $ty {
            fn default() -> $ty {
                $ty::$default
            }
        }

        impl $ty {
            /// Every value, in the order of [`Self::NAMES`].
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];
            /// The accepted names, for messages.
            pub const NAMES: &'static str = names!(@join $($name),+);

            /// The name as the JSON file and the command line write it.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)+
                }
            }
        }

        impl FromStr for $ty {
            type Err = ScenarioError;
            fn from_str(s: &str) -> Result<$ty, ScenarioError> {
                $ty::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| ScenarioError::UnknownName {
                        field: $field,
                        expected: $ty::NAMES,
                        got: s.to_string(),
                    })
            }
        }
    };
    (@join $first:literal $(, $rest:literal)*) => { concat!($first $(, ", ", $rest)*) };
}

names!(
    /// Which preset robot (the lab's SCARA, standing horizontal or vertical).
    RobotPreset, field "robot", default ScaraVertical,
    {
        /// Gravity along -z0.
        ScaraHorizontal = "scara-horizontal",
        /// Gravity along -y0 (SimTwo's RotUp 90 deg).
        ScaraVertical = "scara-vertical",
    }
);

impl RobotPreset {
    /// How the SCARA stands.
    pub fn orientation(self) -> Orientation {
        match self {
            RobotPreset::ScaraHorizontal => Orientation::Horizontal,
            RobotPreset::ScaraVertical => Orientation::Vertical,
        }
    }
}

names!(
    /// Which controller.
    ControllerKind, field "controller.kind", default ComputedTorque,
    {
        /// Independent joint PID on voltage (SimTwo's pidposition, every 10 ms).
        Pid = "pid",
        /// Computed torque with K0 = diag(wn^2), K1 = diag(2 wn).
        ComputedTorque = "computed-torque",
        /// u = phi(q) only.
        Gravity = "gravity",
        /// PD on the joint error plus phi(q), gains from wn at q0.
        PdGravity = "pd-gravity",
        /// Inverse dynamics with the outer loop in task space, wn per axis.
        TaskSpace = "task-space",
    }
);

names!(
    /// The PID's gain set.
    GainSet, field "controller.gains", default Simtwo,
    {
        /// The scene's gains as the lab ran them: Kp (3, 4, 5), Ki = 0, Kd (25, 50, 1), per
        /// sample with the default derivative ([`crate::control::PidGains::simtwo`]).
        Simtwo = "simtwo",
        /// The scene's Kp, Ki = 0 and a textbook Kd (V s/rad) that damps each joint's nominal
        /// model critically at q0 ([`crate::control::PidGains::critically_damped`]): idlab's
        /// option, meant for the `textbook` derivative.
        CriticallyDamped = "critically-damped",
    }
);

impl GainSet {
    /// The derivative form the set's Kd is meant for.
    pub fn derivative(self) -> Derivative {
        match self {
            GainSet::Simtwo => Derivative::PerSample,
            GainSet::CriticallyDamped => Derivative::Textbook,
        }
    }
}

/// The controller and its gains.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerSpec {
    /// Which controller (default computed torque).
    pub kind: ControllerKind,
    /// Natural frequencies, rad/s: per joint for computed torque and PD + gravity, per task
    /// axis (x, y, z) for task space; default 5 each. Not used by the PID and gravity-only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wn: Option<Vec<f64>>,
    /// The PID's gain set (default: the scene's, `simtwo`).
    pub gains: GainSet,
    /// PID proportional gains, V/rad or V/m, replacing the set's; with `critically-damped`, Kd
    /// is then the critically damped one for these Kp unless `kd` is given too.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kp: Option<Vec<f64>>,
    /// PID integral gains (default 0): per sample, or V/(rad s) with the textbook derivative.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ki: Option<Vec<f64>>,
    /// PID derivative gains: per sample (V per rad of change over one 10 ms sample), or
    /// V s/rad with the textbook derivative.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<Vec<f64>>,
    /// The PID's derivative: `per-sample` (SimTwo's as the lab ran it, Kd (e_k - e_k-1)),
    /// `textbook` (the difference over the 10 ms period) or `physics-step` (over the 1 ms
    /// physics step, SimTwo's 2022 change). Default: the gain set's own, `per-sample` for
    /// `simtwo`, `textbook` for `critically-damped`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub derivative: Option<Derivative>,
}

/// A circle in a plane of constant z.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// Centre (x, y), m.
    pub center: [f64; 2],
    /// Height of the pen tip, m (default 0: pen up).
    #[serde(default)]
    pub z: f64,
    /// Radius, m.
    pub radius: f64,
    /// Time of one turn, s.
    pub period_s: f64,
}

/// A polyline of tool points followed at a mean speed (what a drawing is).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// The vertices (x, y, z), m.
    pub points: Vec<[f64; 3]>,
    /// Mean speed along each segment, m/s (default 0.1).
    #[serde(default = "default_speed")]
    pub speed: f64,
}

fn default_speed() -> f64 {
    DEFAULT_PATH_SPEED
}

/// The desired motion. In JSON, one key: `{"target": [x, y, z]}`, `{"joint": [q1, q2, q3]}`,
/// `{"circle": {...}}` or `{"path": {...}}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceSpec {
    /// Hold a tool position (through the analytic IK with the scenario's elbow), m.
    Target([f64; 3]),
    /// Hold joint values, rad or m.
    Joint(Vec<f64>),
    /// Trace a circle.
    Circle(CircleSpec),
    /// Follow a polyline.
    Path(PathSpec),
}

impl Default for ReferenceSpec {
    /// The lab's set point (0.6, 0.4, 0) m.
    fn default() -> ReferenceSpec {
        ReferenceSpec::Target([0.6, 0.4, 0.0])
    }
}
