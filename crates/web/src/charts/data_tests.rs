//! The chart data against the log it reads: labels and units by joint kind, each column the
//! log's column in the chart's unit, the newest rows only, gaps, and no allocation once sized.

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

fn filled(chart: Chart, log: &Log, kinds: &[JointKind]) -> (ChartSpec, Columns) {
    let spec = ChartSpec::new(chart, kinds);
    let mut columns = Columns::with_capacity(spec.series.len());
    columns.fill(&spec, log, kinds);
    (spec, columns)
}

#[test]
fn every_chart_labels_its_series_with_the_joints_units() {
    let spec = ChartSpec::new(Chart::Position, &SCARA);
    let labels: Vec<&str> = spec.series.iter().map(|s| s.label.as_str()).collect();
    assert_eq!(
        labels,
        [
            "q1 (deg)",
            "q2 (deg)",
            "q3 (mm)",
            "q_d1 (deg)",
            "q_d2 (deg)",
            "q_d3 (mm)"
        ]
    );
    assert!(spec.series[3..].iter().all(|s| s.dashed) && !spec.series[0].dashed);
    assert_eq!(spec.unit, "deg, mm");
    let speed = ChartSpec::new(Chart::Speed, &SCARA);
    assert_eq!(speed.series[2].label, "qd3 (mm/s)");
    assert_eq!(speed.unit, "deg/s, mm/s");
    let torque = ChartSpec::new(Chart::Torque, &SCARA);
    assert_eq!(torque.unit, "N m, N");
    let power = ChartSpec::new(Chart::Power, &SCARA);
    assert_eq!(power.series.len(), 3);
    assert_eq!(
        (power.series[1].label.as_str(), power.unit.as_str()),
        ("P2 (W)", "W")
    );
    // Joint colours follow the joint, not the column.
    assert_eq!(spec.series[4].color(), spec.series[1].color());
    assert_ne!(spec.series[0].color(), spec.series[1].color());
    // Every chart has a title of its own.
    let titles: std::collections::BTreeSet<_> = Chart::ALL.iter().map(|&c| title(c)).collect();
    assert_eq!(titles.len(), Chart::ALL.len());
}

#[test]
fn positions_and_speeds_are_in_degrees_and_mm_by_joint_kind() {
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
    let (_, c) = filled(Chart::Position, log, &kinds);
    let (q, q_d, qd) = (
        log.column(LogColumn::Q),
        log.column(LogColumn::QDesired),
        log.column(LogColumn::Qd),
    );
    let last = log.row(log.len() - 1);
    let newest = |k: usize| *c.column(k).last().unwrap();
    assert_eq!(newest(1), last[q].to_degrees());
    assert_eq!(newest(3), last[q + 2] * 1000.0);
    assert_eq!(newest(5), last[q_d + 1].to_degrees());
    assert_eq!(newest(0), last[0], "column 0 is the time");
    let (_, s) = filled(Chart::Speed, log, &kinds);
    let newest = |k: usize| *s.column(k).last().unwrap();
    assert_eq!(newest(1), last[qd].to_degrees());
    assert_eq!(newest(3), last[qd + 2] * 1000.0);
    // The same log read for another robot: the units follow the kinds, not the index.
    let other = [
        JointKind::Prismatic,
        JointKind::Revolute,
        JointKind::Revolute,
    ];
    let (spec, c) = filled(Chart::Position, log, &other);
    assert_eq!(spec.series[0].label, "q1 (mm)");
    assert_eq!(*c.column(1).last().unwrap(), last[q] * 1000.0);
    assert_eq!(*c.column(3).last().unwrap(), last[q + 2].to_degrees());
}

#[test]
fn the_error_is_q_minus_q_desired_the_power_v_times_i_and_torques_stay_in_si() {
    let lab = moved_lab(0.5);
    let log = lab.session().log();
    let (q, q_d, u, v, i) = (
        log.column(LogColumn::Q),
        log.column(LogColumn::QDesired),
        log.column(LogColumn::U),
        log.column(LogColumn::Voltage),
        log.column(LogColumn::Current),
    );
    let row = log.row(3);
    let (_, error) = filled(Chart::Error, log, &SCARA);
    assert_eq!(error.column(2)[3], (row[q + 1] - row[q_d + 1]).to_degrees());
    let (_, torque) = filled(Chart::Torque, log, &SCARA);
    assert_eq!(torque.column(3)[3], row[u + 2]);
    let (_, power) = filled(Chart::Power, log, &SCARA);
    assert_eq!(power.column(1)[3], row[v] * row[i]);
    assert!(
        power.column(1).iter().any(|p| p.abs() > 1.0),
        "joint 1's motor works while DK moves it"
    );
}

#[test]
fn columns_lie_end_to_end_in_one_buffer() {
    let lab = moved_lab(0.3);
    let log = lab.session().log();
    let (spec, c) = filled(Chart::Current, log, &SCARA);
    assert_eq!(c.rows(), log.len());
    assert_eq!(c.as_slice().len(), (spec.series.len() + 1) * c.rows());
    for k in 0..=spec.series.len() {
        assert_eq!(c.column(k), &c.as_slice()[k * c.rows()..(k + 1) * c.rows()]);
    }
    assert!(c.column(spec.series.len() + 1).is_empty());
    // Time rises through the window.
    assert!(c.column(0).windows(2).all(|w| w[1] > w[0]));
    assert!(!c.has_gaps());
}

#[test]
fn only_the_newest_samples_are_shown_and_filling_again_does_not_allocate() {
    // The lab logs once per script period (40 ms), as SimTwo's charts sample: 90 s is 2250
    // samples.
    let lab = moved_lab(90.0);
    let log = lab.session().log();
    assert!(log.len() > VISIBLE_SAMPLES, "{} rows", log.len());
    let (spec, mut c) = filled(Chart::Voltage, log, &SCARA);
    assert_eq!(c.rows(), VISIBLE_SAMPLES);
    let first_shown = log.row(log.len() - VISIBLE_SAMPLES);
    assert_eq!(c.column(0)[0], first_shown[0]);
    assert_eq!(c.column(1)[0], first_shown[log.column(LogColumn::Voltage)]);
    let (capacity, at) = (c.as_slice().len(), c.as_slice().as_ptr());
    c.fill(&spec, log, &SCARA);
    assert_eq!(
        (c.as_slice().len(), c.as_slice().as_ptr()),
        (capacity, at),
        "the buffer is reused"
    );
}

#[test]
fn an_empty_log_has_no_rows_and_missing_joints_are_gaps() {
    let lab = Lab::new();
    let (_, c) = filled(Chart::Position, lab.session().log(), &SCARA);
    assert_eq!(c.rows(), 0);
    assert!(c.column(0).is_empty() && c.as_slice().is_empty());
    // Four kinds for a three-joint log: the fourth joint's column is a gap, the others read.
    let lab = moved_lab(0.2);
    let kinds = [SCARA[0], SCARA[1], SCARA[2], JointKind::Revolute];
    let (spec, c) = filled(Chart::Torque, lab.session().log(), &kinds);
    assert_eq!(spec.series.len(), 4);
    assert!(c.has_gaps());
    assert!(c.column(4).iter().all(|v| v.is_nan()));
    assert!(c.column(1).iter().all(|v| v.is_finite()));
}

/// A chart is handed its columns the first time and then only when they differ: the same log
/// again is no change, a new row, another log of the same length and the ghost's rows are;
/// gaps (NaN) compare equal to themselves.
#[test]
fn columns_are_shown_again_only_when_they_change() {
    let mut lab = moved_lab(0.5);
    let kinds = SCARA;
    let (spec, mut columns) = filled(Chart::Position, lab.session().log(), &kinds);
    let mut shown = Shown::default();
    assert!(shown.changed(&columns), "the first columns were not shown");
    columns.fill(&spec, lab.session().log(), &kinds);
    assert!(!shown.changed(&columns), "the same log again");
    lab.advance(0.1).unwrap();
    columns.fill(&spec, lab.session().log(), &kinds);
    assert!(shown.changed(&columns), "new rows");
    assert!(!shown.changed(&columns));

    // The same number of rows from another run (the lab holding its start, no DK).
    let rows = columns.rows();
    let mut other = Lab::new();
    other.advance(0.6).unwrap();
    columns.fill(&spec, other.session().log(), &kinds);
    assert_eq!(columns.rows(), rows, "the runs differ in length");
    assert!(shown.changed(&columns), "another log of the same length");

    // A ghost's rows (the error chart's dashed series) are part of what is shown.
    let (errors, mut e) = filled(Chart::Error, other.session().log(), &kinds);
    let mut shown_e = Shown::default();
    assert!(shown_e.changed(&e));
    let ghost = lab.session().log();
    e.fill_ghost(&errors, Some((ghost, 0.0)), &kinds);
    assert!(shown_e.changed(&e), "the ghost's rows");
    e.fill(&errors, other.session().log(), &kinds);
    e.fill_ghost(&errors, Some((ghost, 0.0)), &kinds);
    assert!(!shown_e.changed(&e), "the same ghost again");

    // Missing joints are gaps (NaN): the same gaps again are no change.
    let four = [SCARA[0], SCARA[1], SCARA[2], JointKind::Revolute];
    let (spec4, mut gapped) = filled(Chart::Torque, lab.session().log(), &four);
    assert!(gapped.has_gaps());
    let mut shown4 = Shown::default();
    assert!(shown4.changed(&gapped));
    gapped.fill(&spec4, lab.session().log(), &four);
    assert!(!shown4.changed(&gapped), "gaps compared as not equal");
}
