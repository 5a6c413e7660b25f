//! Every check the program can measure, once: its id, the guide step it grades, how its value
//! compares with its threshold, the unit, the default threshold and its name for that
//! threshold. A guide file picks checks from here by id and may set their thresholds; the
//! experiments (`idlab check`) and the page's live log both measure them.

use idlab_core::Orientation;

use super::experiments::{
    BAND, BAND_HELD_S, DRIFT, GIVES_WAY_DEG, HOLD_S, OVERSHOOT_PCT, PID_RUN_S, PUSH_FORCE_N,
    PUSH_S, RATIO_TOLERANCE, SET_POINT_S, STAY_S, WINDOW_WN,
};
use super::Comparison;

/// What a check measures (each has its experiment and its live reading).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The largest |e| of any joint (deg, mm for the pen axis) over the last [`BAND_HELD_S`]
    /// of each condition's [`SET_POINT_S`].
    SetPoint,
    /// The largest overshoot beyond zero, % of the step, over the joints stepped.
    Overshoot,
    /// The largest |e(t) - e*(t)| / |e(0)| over each joint's [0, 6/wn], e* critically damped.
    CriticalDamping,
    /// |e1| after [`PID_RUN_S`] against the joint PIDs' (the threshold is theirs).
    BeatsPid,
    /// Gravity only: the largest drift of the pose over [`HOLD_S`].
    Holds,
    /// Gravity only: how far a push moved link 1 or 2, deg.
    GivesWay,
    /// Gravity only: the drift over [`STAY_S`] after the push.
    Stays,
}

impl Kind {
    /// True for the gravity-only checks (step 4, their own script).
    pub fn gravity_only(self) -> bool {
        matches!(self, Kind::Holds | Kind::GivesWay | Kind::Stays)
    }
}

/// One check the program can measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measure {
    /// A stable id for graders and guide files, e.g. `3d-overshoot`.
    pub id: &'static str,
    /// The guide's sub-step it grades: `2c`, `2d`, `3c`, `3d`, `3e`, `4`.
    pub step: &'static str,
    /// What it measures.
    pub kind: Kind,
    /// The robot's orientation it is measured in.
    pub orientation: Orientation,
    /// How the measured value must compare with the threshold.
    pub comparison: Comparison,
    /// The unit of both.
    pub unit: &'static str,
    /// The default threshold; `None` where the threshold is measured (3e: the joint PIDs').
    pub threshold: Option<f64>,
}

const fn measure(
    id: &'static str,
    step: &'static str,
    kind: Kind,
    orientation: Orientation,
    (comparison, threshold, unit): (Comparison, Option<f64>, &'static str),
) -> Measure {
    Measure {
        id,
        step,
        kind,
        orientation,
        comparison,
        unit,
        threshold,
    }
}

use Comparison::{AtLeast, AtMost, Below};
use Kind::*;
use Orientation::{Horizontal as H, Vertical as V};

/// Every check, in the default guide's order.
pub const MEASURES: [Measure; 13] = [
    measure(
        "2c-set-point",
        "2c",
        SetPoint,
        H,
        (Below, Some(BAND), "deg (mm)"),
    ),
    measure(
        "2d-overshoot",
        "2d",
        Overshoot,
        H,
        (AtMost, Some(OVERSHOOT_PCT), "%"),
    ),
    measure(
        "2d-critical-damping",
        "2d",
        CriticalDamping,
        H,
        (AtMost, Some(RATIO_TOLERANCE), ""),
    ),
    measure(
        "3c-set-point",
        "3c",
        SetPoint,
        V,
        (Below, Some(BAND), "deg (mm)"),
    ),
    measure(
        "3d-overshoot",
        "3d",
        Overshoot,
        V,
        (AtMost, Some(OVERSHOOT_PCT), "%"),
    ),
    measure(
        "3d-critical-damping",
        "3d",
        CriticalDamping,
        V,
        (AtMost, Some(RATIO_TOLERANCE), ""),
    ),
    measure("3e-beats-pid", "3e", BeatsPid, V, (Below, None, "deg")),
    measure(
        "4-horizontal-holds",
        "4",
        Holds,
        H,
        (Below, Some(DRIFT), "deg (mm)"),
    ),
    measure(
        "4-horizontal-gives-way",
        "4",
        GivesWay,
        H,
        (AtLeast, Some(GIVES_WAY_DEG), "deg"),
    ),
    measure(
        "4-horizontal-stays",
        "4",
        Stays,
        H,
        (Below, Some(DRIFT), "deg (mm)"),
    ),
    measure(
        "4-vertical-holds",
        "4",
        Holds,
        V,
        (Below, Some(DRIFT), "deg (mm)"),
    ),
    measure(
        "4-vertical-gives-way",
        "4",
        GivesWay,
        V,
        (AtLeast, Some(GIVES_WAY_DEG), "deg"),
    ),
    measure(
        "4-vertical-stays",
        "4",
        Stays,
        V,
        (Below, Some(DRIFT), "deg (mm)"),
    ),
];

/// The check with this id.
pub fn find(id: &str) -> Option<&'static Measure> {
    MEASURES.iter().find(|m| m.id == id)
}

/// Every id, for messages.
pub fn ids() -> String {
    MEASURES.iter().map(|m| m.id).collect::<Vec<_>>().join(", ")
}

fn orientation_name(o: Orientation) -> &'static str {
    match o {
        Orientation::Horizontal => "horizontal",
        Orientation::Vertical => "vertical",
    }
}

impl Measure {
    /// What it checks, with this threshold (`idlab check`'s wording).
    pub fn name(&self, threshold: f64) -> String {
        let o = orientation_name(self.orientation);
        let t = threshold;
        match self.kind {
            SetPoint => format!(
                "{o} set point, exact model, 40 ms, three conditions: every joint's |e| < {t} \
                 deg (mm for the pen axis) over the last {BAND_HELD_S} s of each condition's \
                 {SET_POINT_S} s"
            ),
            Overshoot => format!(
                "{o}, exact model, 1 ms, three conditions: no joint overshoots beyond {t} % of \
                 its step"
            ),
            CriticalDamping => format!(
                "{o}, exact model, 1 ms, three conditions: every joint's transient within {t} \
                 of its step of computed torque's own run (critically damped, each joint at \
                 its wn) over t in [0, {WINDOW_WN}/wn]"
            ),
            BeatsPid => format!(
                "{o}, SimTwo's plant (g = 9.81, friction), 40 ms: |e1| after {PID_RUN_S} s \
                 below the joint PIDs'"
            ),
            Holds => format!("gravity only, {o}, SimTwo's plant: holds its pose for {HOLD_S} s"),
            GivesWay => format!(
                "gravity only, {o}: a {PUSH_FORCE_N} N push on link 2 for {PUSH_S} s moves it"
            ),
            Stays => format!(
                "gravity only, {o}: stays where it was pushed to (drift over the next \
                 {STAY_S} s)"
            ),
        }
    }

    /// What it checks on the student's own run in the page, with this threshold.
    pub fn live_name(&self, threshold: f64) -> String {
        let t = threshold;
        match self.kind {
            SetPoint => format!(
                "your script: every joint's |e| < {t} deg (mm for the pen axis, beyond what the \
                 plant's g = 9.81 against the model's 9.8 leaves) over the last {BAND_HELD_S} s \
                 of the first {SET_POINT_S} s after ID on"
            ),
            Overshoot => format!("the transient does not overshoot: at most {t} % of e(0)"),
            CriticalDamping => format!(
                "the transient is critically damped: e({} s)/e(0) within {t} of \
                 (1 + wn t) e^(-wn t), each joint with its wn",
                super::reading::LIVE_TRANSIENT_T_S
            ),
            BeatsPid => format!(
                "after {PID_RUN_S} s your script's |e1| is below the joint PIDs' (IK Go to the \
                 set point, ID off)"
            ),
            Holds => String::from("your gravity-only script holds the arm for the first second"),
            GivesWay => format!("dragging link 2 moves the arm at least {t} deg"),
            Stays => {
                format!("it holds the arm where you left it: drift below {t} deg over {STAY_S} s")
            }
        }
    }
}
