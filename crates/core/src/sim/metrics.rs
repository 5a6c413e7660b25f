//! Run metrics from a session's log: what a student's lab report tabulates.

use alloc::vec;
use alloc::vec::Vec;

use crate::algorithm::forward_kinematics;
use crate::math::sqrt;
use crate::model::Workspace;
use crate::sim::{LogColumn, Session};

/// Smallest settling band, rad or m.
pub const SETTLING_FLOOR: f64 = 1e-4;
/// Settling band as a fraction of the largest error of the run.
pub const SETTLING_FRACTION: f64 = 0.02;

/// Per-joint metrics of a run; errors are q - q_d (rad or m), over the logged control samples.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Metrics {
    /// Error at the last sample.
    pub final_error: Vec<f64>,
    /// Root mean square error over the run.
    pub rms_error: Vec<f64>,
    /// Largest |error|.
    pub max_abs_error: Vec<f64>,
    /// Time after which |error| stays within max(2% of its largest value, 1e-4); `None` when it
    /// is still outside at the end.
    pub settling_time_s: Vec<Option<f64>>,
    /// Largest |u| (joint-side actuator torque), N m or N.
    pub max_abs_u: Vec<f64>,
    /// Time at the voltage or current limit, s.
    pub saturated_s: Vec<f64>,
    /// For a trajectory: RMS distance of the pen from the desired path over the second half of
    /// the run, m.
    pub path_rms_error_m: Option<f64>,
    /// Physics steps taken.
    pub steps: u64,
}

/// The metrics of everything the session's log holds.
pub fn metrics(session: &Session) -> Metrics {
    metrics_since(session, f64::NEG_INFINITY)
}

/// The metrics of the log's rows from time `t_from_s` on (a window of a longer run, as the
/// page's ghost run compares); settling times stay on the session's clock, and `saturated_s`
/// and `steps` are the whole run's.
pub fn metrics_since(session: &Session, t_from_s: f64) -> Metrics {
    let log = session.log();
    let rows_since = || log.rows().filter(move |r| r[0] >= t_from_s);
    let n = session.plant().dof();
    let (cq, cqd, cu, cpen) = (
        log.column(LogColumn::Q),
        log.column(LogColumn::QDesired),
        log.column(LogColumn::U),
        log.column(LogColumn::Pen),
    );
    let rows = rows_since().count().max(1) as f64;
    let mut m = Metrics {
        final_error: vec![0.0; n],
        rms_error: vec![0.0; n],
        max_abs_error: vec![0.0; n],
        settling_time_s: vec![Some(0.0); n],
        max_abs_u: vec![0.0; n],
        saturated_s: session.saturated_s().to_vec(),
        path_rms_error_m: None,
        steps: session.steps(),
    };
    for row in rows_since() {
        for k in 0..n {
            let e = row[cq + k] - row[cqd + k];
            m.final_error[k] = e;
            m.rms_error[k] += e * e;
            m.max_abs_error[k] = m.max_abs_error[k].max(e.abs());
            m.max_abs_u[k] = m.max_abs_u[k].max(row[cu + k].abs());
        }
    }
    for k in 0..n {
        m.rms_error[k] = sqrt(m.rms_error[k] / rows);
        let band = (SETTLING_FRACTION * m.max_abs_error[k]).max(SETTLING_FLOOR);
        let mut settled = Some(0.0);
        let mut rows_iter = rows_since().peekable();
        while let Some(row) = rows_iter.next() {
            if (row[cq + k] - row[cqd + k]).abs() > band {
                // Settled from the next sample on, if there is one.
                settled = rows_iter.peek().map(|next| next[0]);
            }
        }
        m.settling_time_s[k] = settled;
    }
    if session.reference().is_trajectory() && !log.is_empty() {
        let model = session.model();
        let mut ws = Workspace::new(model);
        let t_end = log.row(log.len() - 1)[0];
        let (mut sum, mut count) = (0.0, 0usize);
        for row in log.rows().filter(|r| r[0] >= t_end / 2.0) {
            let desired = match session.reference().task_point(row[0]) {
                Some(p) => p,
                None => {
                    forward_kinematics(model, &mut ws, &row[cqd..cqd + n]);
                    ws.tool_position().into()
                }
            };
            let d2: f64 = (0..3)
                .map(|a| (row[cpen + a] - desired[a]) * (row[cpen + a] - desired[a]))
                .sum();
            sum += d2;
            count += 1;
        }
        m.path_rms_error_m = Some(sqrt(sum / count.max(1) as f64));
    }
    m
}
