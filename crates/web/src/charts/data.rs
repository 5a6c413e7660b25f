//! What a chart shows, as numbers: its series (which log columns, labelled, in which unit:
//! revolute joints in degrees and prismatic ones in mm for positions, errors and speeds, read
//! from the robot's [`JointKind`]), and the newest [`VISIBLE_SAMPLES`] rows of the log as
//! columns laid end to end (time, then one column per series), the one buffer the page copies
//! to the JavaScript chart per refresh. Pure; `panel.rs` only hands it over.

use idlab_core::sim::{Log, LogColumn};
use idlab_core::JointKind;

use crate::shell::ids::Chart;

/// Samples a chart keeps: 20 s of the PIDs' 10 ms samples (SimTwo keeps 400); drag to zoom in.
pub const VISIBLE_SAMPLES: usize = 2000;

/// Joint colours (CSS), by joint index.
pub const JOINT_COLORS: [&str; 3] = ["#e8892a", "#3b82d6", "#3fae5a"];

/// One curve of a chart.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Series {
    /// The legend's label with its unit, e.g. "q1 (deg)".
    pub label: String,
    /// Joint index (0-based), for its colour.
    pub joint: usize,
    /// Drawn dashed (the desired q, the ghost run's errors).
    pub dashed: bool,
    /// The ghost run's (gaps without one): filled by [`Columns::fill_ghost`].
    pub ghost: bool,
}

impl Series {
    /// The joint's colour.
    pub fn color(&self) -> &'static str {
        JOINT_COLORS[self.joint % JOINT_COLORS.len()]
    }
}

/// What a chart is: its title, the y axis's unit label and its series.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChartSpec {
    /// The chart.
    pub chart: Chart,
    /// Its title.
    pub title: &'static str,
    /// The y axis's label: the units of its joints, e.g. "deg, mm".
    pub unit: String,
    /// Its curves, in column order.
    pub series: Vec<Series>,
}

/// The quantity a chart plots for a joint of `kind`, in its unit: the unit's name.
pub fn unit(chart: Chart, kind: JointKind) -> &'static str {
    use JointKind::{Prismatic, Revolute};
    match (chart, kind) {
        (Chart::Position | Chart::Error, Revolute) => "deg",
        (Chart::Position | Chart::Error, Prismatic) => "mm",
        (Chart::Speed, Revolute) => "deg/s",
        (Chart::Speed, Prismatic) => "mm/s",
        (Chart::Torque, Revolute) => "N m",
        (Chart::Torque, Prismatic) => "N",
        (Chart::Voltage, _) => "V",
        (Chart::Current, _) => "A",
        (Chart::Power, _) => "W",
    }
}

/// `v` from the log (SI: rad, m, rad/s, m/s, N m, V, A, W) in the chart's unit for a joint of
/// `kind` ([`unit`]): so that one axis reads for all three joints, positions, errors and
/// speeds of revolute joints are in degrees and those of prismatic joints in mm.
pub fn display(chart: Chart, kind: JointKind, v: f64) -> f64 {
    match (chart, kind) {
        (Chart::Position | Chart::Error | Chart::Speed, JointKind::Revolute) => v.to_degrees(),
        (Chart::Position | Chart::Error | Chart::Speed, JointKind::Prismatic) => v * 1000.0,
        _ => v,
    }
}

/// The symbol of a chart's quantity in the legend (the joint's number follows).
fn symbol(chart: Chart) -> &'static str {
    match chart {
        Chart::Position => "q",
        Chart::Error => "e",
        Chart::Speed => "qd",
        Chart::Torque => "u",
        Chart::Voltage => "V",
        Chart::Current => "I",
        Chart::Power => "P",
    }
}

/// The chart's title.
pub fn title(chart: Chart) -> &'static str {
    match chart {
        Chart::Position => "q (solid) and q_d (dashed)",
        Chart::Error => "error e = q - q_d",
        Chart::Speed => "joint speed qd",
        Chart::Torque => "joint torque u",
        Chart::Voltage => "motor voltage V",
        Chart::Current => "motor current I",
        Chart::Power => "motor power P = V I",
    }
}

impl ChartSpec {
    /// The chart for joints of `kinds`: one series per joint (two for [`Chart::Position`]: q,
    /// then the dashed q_d).
    pub fn new(chart: Chart, kinds: &[JointKind]) -> ChartSpec {
        let mut series = Vec::new();
        let groups: &[(&str, bool)] = match chart {
            Chart::Position => &[("q", false), ("q_d", true)],
            _ => &[("", false)],
        };
        for &(name, dashed) in groups {
            let name = if name.is_empty() { symbol(chart) } else { name };
            for (joint, &kind) in kinds.iter().enumerate() {
                series.push(Series {
                    label: format!("{name}{} ({})", joint + 1, unit(chart, kind)),
                    joint,
                    dashed,
                    ghost: false,
                });
            }
        }
        // The ghost run's errors over the main run's, dashed.
        if chart == Chart::Error {
            for (joint, &kind) in kinds.iter().enumerate() {
                series.push(Series {
                    label: format!("ghost e{} ({})", joint + 1, unit(chart, kind)),
                    joint,
                    dashed: true,
                    ghost: true,
                });
            }
        }
        let mut units: Vec<&str> = Vec::new();
        for &kind in kinds {
            let u = unit(chart, kind);
            if !units.contains(&u) {
                units.push(u);
            }
        }
        ChartSpec {
            chart,
            title: title(chart),
            unit: units.join(", "),
            series,
        }
    }
}

/// The value of `series` of `chart` in log row `row`, raw SI.
fn raw(chart: Chart, log: &Log, row: &[f64], series: &Series) -> f64 {
    let at = |group: LogColumn| row[log.column(group) + series.joint];
    match chart {
        Chart::Position if series.dashed => at(LogColumn::QDesired),
        Chart::Position => at(LogColumn::Q),
        Chart::Error => at(LogColumn::Q) - at(LogColumn::QDesired),
        Chart::Speed => at(LogColumn::Qd),
        Chart::Torque => at(LogColumn::U),
        Chart::Voltage => at(LogColumn::Voltage),
        Chart::Current => at(LogColumn::Current),
        Chart::Power => at(LogColumn::Voltage) * at(LogColumn::Current),
    }
}

/// A chart's numbers: the newest rows of the log as columns laid end to end (time in s, then
/// each series in the chart's unit), in one buffer reused from refresh to refresh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    rows: usize,
    series: usize,
    values: Vec<f64>,
    gaps: bool,
}

impl Columns {
    /// Empty columns with room for [`VISIBLE_SAMPLES`] rows of `series` series, so that filling
    /// them never allocates.
    pub fn with_capacity(series: usize) -> Columns {
        Columns {
            rows: 0,
            series,
            values: Vec::with_capacity((series + 1) * VISIBLE_SAMPLES),
            gaps: false,
        }
    }

    /// Rewrites the columns from the newest [`VISIBLE_SAMPLES`] rows of `log` for `spec`, with
    /// joints of `kinds` (missing joints read as gaps).
    pub fn fill(&mut self, spec: &ChartSpec, log: &Log, kinds: &[JointKind]) {
        // The log's joints (t, six groups of n, the pen's three); a series past them, or past
        // `kinds`, is a gap.
        let n = kinds.len().min(log.width().saturating_sub(4) / 6);
        let first = log.len().saturating_sub(VISIBLE_SAMPLES);
        let rows = log.len() - first;
        self.rows = rows;
        self.series = spec.series.len();
        self.values.clear();
        self.values.resize((self.series + 1) * rows, f64::NAN);
        let t = log.column(LogColumn::Time);
        for r in 0..rows {
            let row = log.row(first + r);
            self.values[r] = row[t];
            for (s, series) in spec.series.iter().enumerate() {
                if series.joint < n && !series.ghost {
                    let v = raw(spec.chart, log, row, series);
                    self.values[(s + 1) * rows + r] = display(spec.chart, kinds[series.joint], v);
                }
            }
        }
        self.gaps = self.values.iter().any(|v| !v.is_finite());
    }

    /// After [`Columns::fill`]: the ghost series from the ghost run's `log`, whose t = 0 is
    /// the main run's `t0_s`: at each main row, the ghost's newest sample at or before that
    /// time (a gap before the ghost started or past its last sample).
    pub fn fill_ghost(
        &mut self,
        spec: &ChartSpec,
        ghost: Option<(&Log, f64)>,
        kinds: &[JointKind],
    ) {
        let rows = self.rows;
        let Some((log, t0_s)) = ghost else {
            return;
        };
        let n = kinds.len().min(log.width().saturating_sub(4) / 6);
        let (tc, q, qd) = (
            log.column(LogColumn::Time),
            log.column(LogColumn::Q),
            log.column(LogColumn::QDesired),
        );
        let len = log.len();
        let last_t = if len > 0 {
            log.row(len - 1)[tc]
        } else {
            f64::NEG_INFINITY
        };
        for r in 0..rows {
            let t = self.values[r] - t0_s;
            // The newest ghost row at or before t (1 us of slack for the clocks' round-off).
            let after = partition(len, |k| log.row(k)[tc] <= t + 1e-6);
            if after == 0 || t > last_t + 1e-6 {
                continue;
            }
            let row = log.row(after - 1);
            for (s, series) in spec.series.iter().enumerate() {
                if series.ghost && series.joint < n {
                    let e = row[q + series.joint] - row[qd + series.joint];
                    self.values[(s + 1) * rows + r] = display(spec.chart, kinds[series.joint], e);
                }
            }
        }
        self.gaps = self.values.iter().any(|v| !v.is_finite());
    }

    /// Rows in each column.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Column `k`: 0 the time, s; k >= 1 series k - 1. Empty past the last.
    pub fn column(&self, k: usize) -> &[f64] {
        self.values
            .get(k * self.rows..(k + 1) * self.rows)
            .unwrap_or(&[])
    }

    /// Every column, end to end (what the page copies to the chart).
    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }

    /// True if some value is not finite (the chart must draw a gap there).
    pub fn has_gaps(&self) -> bool {
        self.gaps
    }
}

/// What a chart was last handed: the page hands it new columns only when they differ, so that
/// the charts of a paused lab are not redrawn ten times a second with the same numbers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shown {
    last: Option<Columns>,
}

impl Shown {
    /// True if `columns` differ from those last kept (always before the first), bit for bit
    /// (a gap's NaN equals itself), and keeps them (in its own buffer: no allocation once it
    /// is big enough). The rows and series fix the values' length, and the values the gaps.
    pub fn changed(&mut self, columns: &Columns) -> bool {
        if let Some(last) = &self.last {
            let same = last.rows == columns.rows
                && last.series == columns.series
                && last
                    .values
                    .iter()
                    .zip(&columns.values)
                    .all(|(a, b)| a.to_bits() == b.to_bits());
            if same {
                return false;
            }
        }
        match &mut self.last {
            Some(last) => last.clone_from(columns),
            None => self.last = Some(columns.clone()),
        }
        true
    }
}

/// The first index in 0..len where `below` is false (it holds before, fails after).
fn partition(len: usize, below: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if below(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
#[path = "data_tests.rs"]
mod tests;
