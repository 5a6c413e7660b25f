//! What a chart shows, as numbers: which log columns, in which unit (revolute joints in degrees
//! and prismatic ones in mm for positions and errors, read from the robot's [`JointKind`]), over
//! the newest [`VISIBLE_SAMPLES`] rows, and the y range. Pure; `charts.rs` only draws it.

use idlab_core::sim::{Log, LogColumn};
use idlab_core::JointKind;

use crate::ids::Chart;

/// Samples visible in a chart (SimTwo keeps 400).
pub const VISIBLE_SAMPLES: usize = 500;
/// Margin above and below the data, as a fraction of its range.
pub const RANGE_PAD: f64 = 0.08;

/// One curve: a joint's values, oldest first.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Joint index (0-based), for its colour.
    pub joint: usize,
    /// Drawn dashed (the desired q).
    pub dashed: bool,
    /// The values in the chart's unit, one per visible sample.
    pub values: Vec<f64>,
}

/// A chart's curves and the range they span.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartData {
    /// Solid curves first, then dashed ones.
    pub lines: Vec<Line>,
    /// Lowest value (one below the value of a flat chart).
    pub lo: f64,
    /// Highest value (one above the value of a flat chart).
    pub hi: f64,
}

/// `v` from the log (SI: rad, m, N m, V, A) in the chart's unit for a joint of `kind`: so that
/// one axis reads for all three joints, positions and errors of revolute joints are in degrees
/// and those of prismatic joints in mm.
pub fn display(chart: Chart, kind: JointKind, v: f64) -> f64 {
    match (chart, kind) {
        (Chart::Position | Chart::Error, JointKind::Revolute) => v.to_degrees(),
        (Chart::Position | Chart::Error, JointKind::Prismatic) => v * 1000.0,
        _ => v,
    }
}

/// The lowest and highest of `values`, one either side of a flat set; None if there is no
/// finite value.
pub fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    if hi - lo < 1e-9 {
        lo -= 1.0;
        hi += 1.0;
    }
    Some((lo, hi))
}

impl ChartData {
    /// The chart of the newest [`VISIBLE_SAMPLES`] rows of `log` for joints of `kinds`; None
    /// while there is nothing finite to show.
    pub fn new(chart: Chart, log: &Log, kinds: &[JointKind]) -> Option<ChartData> {
        let first = log.len().saturating_sub(VISIBLE_SAMPLES);
        let q_d = log.column(LogColumn::QDesired);
        let columns: &[(LogColumn, bool)] = match chart {
            Chart::Position => &[(LogColumn::Q, false), (LogColumn::QDesired, true)],
            Chart::Error => &[(LogColumn::Q, false)],
            Chart::Torque => &[(LogColumn::U, false)],
            Chart::Voltage => &[(LogColumn::Voltage, false)],
            Chart::Current => &[(LogColumn::Current, false)],
        };
        let mut lines = Vec::new();
        for &(group, dashed) in columns {
            let col = log.column(group);
            for (joint, &kind) in kinds.iter().enumerate() {
                let values = (first..log.len())
                    .map(|i| {
                        let row = log.row(i);
                        let raw = match chart {
                            Chart::Error => row[col + joint] - row[q_d + joint],
                            _ => row[col + joint],
                        };
                        display(chart, kind, raw)
                    })
                    .collect();
                lines.push(Line {
                    joint,
                    dashed,
                    values,
                });
            }
        }
        let (lo, hi) = range(lines.iter().flat_map(|l| l.values.iter().copied()))?;
        Some(ChartData { lines, lo, hi })
    }

    /// The y range drawn: the data's with [`RANGE_PAD`] above and below.
    pub fn padded(&self) -> (f64, f64) {
        let pad = RANGE_PAD * (self.hi - self.lo);
        (self.lo - pad, self.hi + pad)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use idlab_core::lab::{Button, Lab};

    const SCARA: [JointKind; 3] = [
        JointKind::Revolute,
        JointKind::Revolute,
        JointKind::Prismatic,
    ];

    /// A lab that moved: DK's joints, then a while.
    fn moved_lab(seconds: f64) -> Lab {
        let mut lab = Lab::new();
        lab.press(Button::DkGo).unwrap();
        lab.advance(seconds).unwrap();
        lab
    }

    #[test]
    fn positions_are_in_degrees_and_mm_by_joint_kind() {
        let lab = moved_lab(1.0);
        let log = lab.session().log();
        let kinds: Vec<JointKind> = lab
            .session()
            .model()
            .links()
            .iter()
            .map(|l| l.joint)
            .collect();
        assert_eq!(kinds, SCARA);
        let data = ChartData::new(Chart::Position, log, &kinds).unwrap();
        assert_eq!(data.lines.len(), 6, "q and q_d of three joints");
        let q = log.column(LogColumn::Q);
        let last = log.row(log.len() - 1);
        let newest = |line: &Line| *line.values.last().unwrap();
        assert_eq!(newest(&data.lines[0]), last[q].to_degrees());
        assert_eq!(newest(&data.lines[2]), last[q + 2] * 1000.0);
        assert!(data.lines[3..].iter().all(|l| l.dashed) && !data.lines[0].dashed);
        // The same log read for another robot: the units follow the kinds, not the index.
        let other = [
            JointKind::Prismatic,
            JointKind::Revolute,
            JointKind::Revolute,
        ];
        let data = ChartData::new(Chart::Position, log, &other).unwrap();
        assert_eq!(newest(&data.lines[0]), last[q] * 1000.0);
        assert_eq!(newest(&data.lines[2]), last[q + 2].to_degrees());
    }

    #[test]
    fn the_error_is_q_minus_q_desired_and_torques_stay_in_si() {
        let lab = moved_lab(0.5);
        let log = lab.session().log();
        let (q, q_d, u) = (
            log.column(LogColumn::Q),
            log.column(LogColumn::QDesired),
            log.column(LogColumn::U),
        );
        let row = log.row(3);
        let error = ChartData::new(Chart::Error, log, &SCARA).unwrap();
        assert_eq!(error.lines.len(), 3);
        assert_eq!(
            error.lines[1].values[3],
            (row[q + 1] - row[q_d + 1]).to_degrees()
        );
        let torque = ChartData::new(Chart::Torque, log, &SCARA).unwrap();
        assert_eq!(torque.lines[2].values[3], row[u + 2]);
    }

    #[test]
    fn the_range_spans_every_value_and_is_padded() {
        let lab = moved_lab(1.0);
        let data = ChartData::new(Chart::Voltage, lab.session().log(), &SCARA).unwrap();
        for v in data.lines.iter().flat_map(|l| &l.values) {
            assert!((data.lo..=data.hi).contains(v));
        }
        let all: Vec<f64> = data.lines.iter().flat_map(|l| l.values.clone()).collect();
        assert_eq!(data.lo, all.iter().copied().fold(f64::INFINITY, f64::min));
        assert_eq!(
            data.hi,
            all.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        );
        let (lo, hi) = data.padded();
        let pad = RANGE_PAD * (data.hi - data.lo);
        assert!((data.lo - lo - pad).abs() < 1e-12 && (hi - data.hi - pad).abs() < 1e-12);
    }

    #[test]
    fn a_flat_chart_gets_a_unit_range_and_an_empty_log_none() {
        let lab = Lab::new();
        assert!(ChartData::new(Chart::Position, lab.session().log(), &SCARA).is_none());
        assert_eq!(range([2.0, 2.0, 2.0].into_iter()), Some((1.0, 3.0)));
        assert_eq!(range([-1.0, 4.0].into_iter()), Some((-1.0, 4.0)));
        assert_eq!(range([f64::NAN].into_iter()), None);
        assert_eq!(range(std::iter::empty()), None);
    }

    #[test]
    fn only_the_newest_samples_are_shown() {
        // The lab logs once per script period (40 ms), as SimTwo's charts sample: the joint
        // PIDs are the engine's axis controllers now, not the session's 10 ms controller.
        // 24 s is 600 samples.
        let lab = moved_lab(24.0);
        let log = lab.session().log();
        assert!(log.len() > VISIBLE_SAMPLES, "{} rows", log.len());
        let data = ChartData::new(Chart::Current, log, &SCARA).unwrap();
        assert!(data.lines.iter().all(|l| l.values.len() == VISIBLE_SAMPLES));
        let i = log.column(LogColumn::Current);
        let first_shown = log.row(log.len() - VISIBLE_SAMPLES)[i];
        assert_eq!(data.lines[0].values[0], first_shown);
    }
}
