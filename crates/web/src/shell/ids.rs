//! The page's own element ids, written once, in the style of the core's `lab::ids`: the lab's
//! controls are the core's [`Cell`], [`Button`] and [`Switch`]; everything else the page names
//! (its own controls, its outputs, its regions and its chart canvases) is here. Every lookup of
//! an element goes through [`PageId`], so no id is spelt anywhere else in the crate.
//!
//! The one derived id is a refused control's message span, `<id>-msg` ([`message_id`]), which
//! the sheet creates beside the control on first use; `index.html` does not carry it.

use core::fmt;
use core::str::FromStr;

use idlab_core::lab::{Axis, Button, Cell, Joint, Switch};

/// An element id of the page.
pub trait PageId: Copy + fmt::Debug + 'static {
    /// The id on the page.
    fn id(self) -> &'static str;
}

impl PageId for Cell {
    fn id(self) -> &'static str {
        Cell::id(self)
    }
}

impl PageId for Button {
    fn id(self) -> &'static str {
        Button::id(self)
    }
}

impl PageId for Switch {
    fn id(self) -> &'static str {
        Switch::id(self)
    }
}

/// The id of the message span beside a refused control (made on first use).
pub fn message_id(control: impl PageId) -> String {
    format!("{}-msg", control.id())
}

/// An id that names no element of this kind.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownPageId {
    /// "control", "output", "region" or "chart".
    pub kind: &'static str,
    /// The id given.
    pub id: String,
}

impl fmt::Display for UnknownPageId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the page has no {} with id {:?}", self.kind, self.id)
    }
}

impl std::error::Error for UnknownPageId {}

/// `ALL`, `id()`, [`PageId`], `FromStr` and `Display` of one enum, from one list of pairs.
macro_rules! page_ids {
    ($ty:ident, $kind:literal, $n:literal, [$(($v:expr, $id:literal)),* $(,)?]) => {
        impl $ty {
            /// Every value, in the page's order.
            pub const ALL: [$ty; $n] = [$($v),*];
            const IDS: [&'static str; $n] = [$($id),*];

            /// The element id on the page.
            pub fn id(self) -> &'static str {
                let k = Self::ALL
                    .iter()
                    .position(|v| *v == self)
                    .expect("every value is in ALL (checked by the id tests)");
                Self::IDS[k]
            }
        }

        impl PageId for $ty {
            fn id(self) -> &'static str {
                $ty::id(self)
            }
        }

        impl FromStr for $ty {
            type Err = UnknownPageId;
            fn from_str(id: &str) -> Result<$ty, UnknownPageId> {
                Self::IDS
                    .iter()
                    .position(|known| *known == id)
                    .map(|k| Self::ALL[k])
                    .ok_or_else(|| UnknownPageId {
                        kind: $kind,
                        id: id.to_string(),
                    })
            }
        }

        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.id())
            }
        }
    };
}

/// A control of the page itself (the clock, the view, the charts, the control script), not of
/// the lab's sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Control {
    /// Pause / Run.
    RunToggle,
    /// Step: one control period while paused.
    StepOnce,
    /// Reset: back to rest.
    SimReset,
    /// The speed slider (log10 of the speed).
    Speed,
    /// The pen colour picker.
    PenColor,
    /// Freeze / Unfreeze the charts.
    ChartFreeze,
    /// Empty the log.
    ChartClear,
    /// The log as CSV.
    ExportCsv,
    /// The charts as PNG.
    ExportPng,
    /// The camera back to its home view.
    ViewReset,
    /// Draw the robot's DH frames (seed Fig. 6) on the view.
    DhFrames,
    /// Apply the editor's script (Ctrl-Enter in the editor too).
    ScriptApply,
    /// Stop the script: ID runs the built-in computed torque again.
    ScriptStop,
    /// The shipped scripts' menu (a `<select>`).
    ScriptExamples,
    /// The script as a `.rhai` download.
    ScriptDownload,
    /// A `.rhai` file into the editor (an `<input type="file">`).
    ScriptUpload,
    /// An instructor's guide file (an `<input type="file">`).
    GuideUpload,
    /// The ghost run's controller (a `<select>`: none, the joint PIDs, the built-in computed
    /// torque, a shipped script, an uploaded one).
    CompareWith,
    /// A `.rhai` file as the ghost run's controller (an `<input type="file">`).
    CompareUpload,
    /// The link that reopens the lab as it is (copied, and shown in `#share-link-url`).
    ShareLink,
    /// Empties the script's console.
    ScriptConsoleClear,
    /// Copies the script's console's lines.
    ScriptConsoleCopy,
    /// Which watched number or Vector `#script-chart` plots (a `<select>`).
    ScriptPlot,
}

/// An element the page writes into.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// Measured q (deg, deg, m).
    Q(Joint),
    /// Measured pen point, m.
    Pen(Axis),
    /// q - q_d (deg, deg, m).
    Error(Joint),
    /// Inverse dynamics' r.
    R(Joint),
    /// Inverse dynamics' aq.
    Aq(Joint),
    /// Inverse dynamics' u.
    U(Joint),
    /// The table of M(q).
    MatM,
    /// The table of C(q, qd).
    MatC,
    /// The table of B.
    MatB,
    /// The column of phi(q).
    Phi,
    /// ID ON / OFF.
    IdState,
    /// Simulated time, s.
    SimTime,
    /// DK's pen point, m.
    DkPen(Axis),
    /// DK's R03 table.
    DkR03,
    /// IK's joint solution.
    IkQ(Joint),
    /// Why IK refused the point.
    IkMsg,
    /// The speed as text ("1.0x").
    SpeedValue,
    /// The simulation's status line (stopped, or a notice).
    SimStatus,
    /// The 3D view's backend.
    Backend,
    /// The error banner.
    ErrorBanner,
    /// The warning that the robot's orientation (RotUp) and the controller's phi (Vertical)
    /// disagree.
    PhiWarning,
    /// Why the charts cannot be drawn (their bundle did not load), hidden otherwise.
    ChartStatus,
    /// The script's status line.
    ScriptStatus,
    /// The guide's title.
    GuideTitle,
    /// The current step's "what to do".
    GuideDo,
    /// The current step's "what to watch".
    GuideWatch,
    /// The guide's status line (a refused guide file's message).
    GuideStatus,
    /// The applied script's grade at the current step, as `idlab check` gives it, with hints.
    GuideGrade,
    /// The ghost run's metrics beside the page's run (a table), or why there is none.
    CompareMetrics,
    /// The last link made by `#share-link` (a read-only field).
    ShareLinkUrl,
    /// What became of the link the page was opened with (opened, values refused, or why not).
    LinkStatus,
    /// The arm in one sentence (joints, pen, who drives it): the 3D view's text.
    ArmSummary,
    /// The live region a screen reader speaks from (ID on/off, a script's error, a check).
    Announce,
    /// What the script prints, each line stamped with its simulated time.
    ScriptConsole,
    /// The console's heading.
    ScriptConsoleLabel,
    /// The values the script watches ("Your values").
    ScriptValues,
    /// That table's caption.
    ScriptValuesLabel,
    /// How to leave the editor by keyboard (Escape, then Tab).
    ScriptKeys,
}

/// A structural element of the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// The 3D view's canvas.
    View,
    /// The sheet (every panel).
    Sheet,
    /// The simulation panel.
    PanelSim,
    /// The inverse dynamics panel.
    PanelId,
    /// The live values panel.
    PanelLive,
    /// The kinematics panel.
    PanelKin,
    /// The manual panel.
    PanelManual,
    /// The charts' section.
    Charts,
    /// The control script panel.
    PanelScript,
    /// The code editor's host element.
    ScriptEditor,
    /// The lab guide panel.
    Guide,
    /// The guide's steps (one button each, made from the guide).
    GuideSteps,
    /// The current step's checks (one row each, made from the guide).
    GuideChecks,
    /// The "Equations" panel: M, C, phi and B in closed form beside the core's numbers.
    Equations,
    /// The ghost run's panel ("Compare with").
    PanelCompare,
    /// The list of the page's shortcut keys (a `<details>`).
    Keys,
    /// Its summary line.
    KeysHelp,
    /// The chart of a watched value.
    ScriptChart,
}

/// A chart (the container the chart library draws in), named after the series it shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Chart {
    /// q (solid) and q_d (dashed).
    Position,
    /// q - q_d.
    Error,
    /// Joint speed qd.
    Speed,
    /// Joint-side actuator torque.
    Torque,
    /// Motor voltage.
    Voltage,
    /// Motor current.
    Current,
    /// Motor power V I.
    Power,
}

use Axis::{X, Y, Z};
use Joint::{J1, J2, J3};

page_ids!(
    Control,
    "control",
    23,
    [
        (Control::RunToggle, "run-toggle"),
        (Control::StepOnce, "step-once"),
        (Control::SimReset, "sim-reset"),
        (Control::Speed, "speed"),
        (Control::PenColor, "pen-color"),
        (Control::ChartFreeze, "chart-freeze"),
        (Control::ChartClear, "chart-clear"),
        (Control::ExportCsv, "export-csv"),
        (Control::ExportPng, "export-png"),
        (Control::ViewReset, "view-reset"),
        (Control::DhFrames, "dh-frames"),
        (Control::ScriptApply, "script-apply"),
        (Control::ScriptStop, "script-stop"),
        (Control::ScriptExamples, "script-examples"),
        (Control::ScriptDownload, "script-download"),
        (Control::ScriptUpload, "script-upload"),
        (Control::GuideUpload, "guide-upload"),
        (Control::CompareWith, "compare-with"),
        (Control::CompareUpload, "compare-upload"),
        (Control::ShareLink, "share-link"),
        (Control::ScriptConsoleClear, "script-console-clear"),
        (Control::ScriptConsoleCopy, "script-console-copy"),
        (Control::ScriptPlot, "script-plot"),
    ]
);

page_ids!(
    Output,
    "output",
    54,
    [
        (Output::Q(J1), "q-1"),
        (Output::Q(J2), "q-2"),
        (Output::Q(J3), "q-3"),
        (Output::Pen(X), "pen-x"),
        (Output::Pen(Y), "pen-y"),
        (Output::Pen(Z), "pen-z"),
        (Output::Error(J1), "error-1"),
        (Output::Error(J2), "error-2"),
        (Output::Error(J3), "error-3"),
        (Output::R(J1), "vec-r-1"),
        (Output::R(J2), "vec-r-2"),
        (Output::R(J3), "vec-r-3"),
        (Output::Aq(J1), "vec-aq-1"),
        (Output::Aq(J2), "vec-aq-2"),
        (Output::Aq(J3), "vec-aq-3"),
        (Output::U(J1), "vec-u-1"),
        (Output::U(J2), "vec-u-2"),
        (Output::U(J3), "vec-u-3"),
        (Output::MatM, "mat-M"),
        (Output::MatC, "mat-C"),
        (Output::MatB, "mat-B"),
        (Output::Phi, "vec-phi"),
        (Output::IdState, "id-state"),
        (Output::SimTime, "sim-time"),
        (Output::DkPen(X), "dk-x"),
        (Output::DkPen(Y), "dk-y"),
        (Output::DkPen(Z), "dk-z"),
        (Output::DkR03, "dk-r03"),
        (Output::IkQ(J1), "ik-q1"),
        (Output::IkQ(J2), "ik-q2"),
        (Output::IkQ(J3), "ik-q3"),
        (Output::IkMsg, "ik-msg"),
        (Output::SpeedValue, "speed-value"),
        (Output::SimStatus, "sim-status"),
        (Output::Backend, "backend"),
        (Output::ErrorBanner, "error-banner"),
        (Output::PhiWarning, "phi-warning"),
        (Output::ChartStatus, "chart-status"),
        (Output::ScriptStatus, "script-status"),
        (Output::GuideTitle, "guide-title"),
        (Output::GuideDo, "guide-do"),
        (Output::GuideWatch, "guide-watch"),
        (Output::GuideStatus, "guide-status"),
        (Output::GuideGrade, "guide-grade"),
        (Output::CompareMetrics, "compare-metrics"),
        (Output::ShareLinkUrl, "share-link-url"),
        (Output::LinkStatus, "link-status"),
        (Output::ArmSummary, "arm-summary"),
        (Output::Announce, "announce"),
        (Output::ScriptConsole, "script-console"),
        (Output::ScriptConsoleLabel, "script-console-label"),
        (Output::ScriptValues, "script-values"),
        (Output::ScriptValuesLabel, "script-values-label"),
        (Output::ScriptKeys, "script-keys"),
    ]
);

page_ids!(
    Region,
    "region",
    18,
    [
        (Region::View, "view"),
        (Region::Sheet, "sheet"),
        (Region::PanelSim, "panel-sim"),
        (Region::PanelId, "panel-id"),
        (Region::PanelLive, "panel-live"),
        (Region::PanelKin, "panel-kin"),
        (Region::PanelManual, "panel-manual"),
        (Region::Charts, "charts"),
        (Region::PanelScript, "panel-script"),
        (Region::ScriptEditor, "script-editor"),
        (Region::Guide, "guide"),
        (Region::GuideSteps, "guide-steps"),
        (Region::GuideChecks, "guide-checks"),
        (Region::Equations, "equations"),
        (Region::PanelCompare, "panel-compare"),
        (Region::Keys, "keys"),
        (Region::KeysHelp, "keys-help"),
        (Region::ScriptChart, "script-chart"),
    ]
);

page_ids!(
    Chart,
    "chart",
    7,
    [
        (Chart::Position, "chart-q"),
        (Chart::Error, "chart-error"),
        (Chart::Speed, "chart-qd"),
        (Chart::Torque, "chart-u"),
        (Chart::Voltage, "chart-v"),
        (Chart::Current, "chart-i"),
        (Chart::Power, "chart-p"),
    ]
);

/// The three joints, in order (the core's [`Joint`] has no list of its own).
pub const JOINTS: [Joint; 3] = [J1, J2, J3];
/// The three axes, in order.
pub const AXES: [Axis; 3] = [X, Y, Z];

/// Every id the page must have: the lab's cells, buttons and switches, then the page's
/// controls, outputs, regions and charts.
pub fn all_ids() -> impl Iterator<Item = &'static str> {
    let lab = Cell::ALL
        .into_iter()
        .map(Cell::id)
        .chain(Button::ALL.into_iter().map(Button::id))
        .chain(Switch::ALL.into_iter().map(Switch::id));
    let page = Control::ALL
        .into_iter()
        .map(Control::id)
        .chain(Output::ALL.into_iter().map(Output::id))
        .chain(Region::ALL.into_iter().map(Region::id))
        .chain(Chart::ALL.into_iter().map(Chart::id));
    lab.chain(page)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
#[path = "ids_tests.rs"]
mod tests;
