//! Desired motions: set points, quintic point-to-point moves, circles and polylines, in joint or
//! task space, each giving q_d, qd_d, qdd_d and the tool's X_d, Xd_d, Xdd_d consistently.

use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::algorithm::scara_ik::{Elbow, Scara};
use crate::math::sin_cos;
use crate::model::Workspace;
use crate::model::{JointKind, Robot};

mod error;
mod rates;
mod reach;
mod timing;

pub use error::ReferenceError;
use rates::{joint_to_task, task_to_joint_rates};
use reach::{check_point, check_segment, distance, SEGMENT_CHECKS};
use timing::{quintic, task_motion};

/// The desired motion at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSample {
    /// q_d.
    pub q: Vec<f64>,
    /// qd_d.
    pub qd: Vec<f64>,
    /// qdd_d.
    pub qdd: Vec<f64>,
    /// X_d: desired tool position in frame 0, m.
    pub x: [f64; 3],
    /// Xd_d, m/s.
    pub xd: [f64; 3],
    /// Xdd_d, m/s^2.
    pub xdd: [f64; 3],
    started: bool,
}

impl ReferenceSample {
    /// A sample for `n` joints, all zero.
    pub fn new(n: usize) -> ReferenceSample {
        ReferenceSample {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            x: [0.0; 3],
            xd: [0.0; 3],
            xdd: [0.0; 3],
            started: false,
        }
    }
}

/// A task-space path of the tool point.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskPath {
    /// Hold one point.
    SetPoint([f64; 3]),
    /// Straight line with quintic timing, at rest at both ends.
    Quintic {
        /// Start point.
        from: [f64; 3],
        /// End point.
        to: [f64; 3],
        /// When the move starts, s.
        start_s: f64,
        /// How long it takes, s.
        duration_s: f64,
    },
    /// x = cx + r cos(2 pi t / T), y = cy + r sin(2 pi t / T), constant z.
    Circle {
        /// Centre (x, y), m.
        center: [f64; 2],
        /// Height, m.
        z: f64,
        /// Radius, m.
        radius: f64,
        /// Time of one turn, s.
        period_s: f64,
    },
    /// Straight segments, each with quintic timing whose mean speed is `speed`.
    Polyline {
        /// The vertices.
        points: Vec<[f64; 3]>,
        /// Mean speed along each segment, m/s.
        speed: f64,
        /// Start time of each segment, s (one more entry: the end).
        times: Vec<f64>,
    },
}

/// The desired motion of a session.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Hold joint values.
    JointSetPoint(Vec<f64>),
    /// Joint-space quintic from `from` to `to`.
    JointQuintic {
        /// Start joint values.
        from: Vec<f64>,
        /// End joint values.
        to: Vec<f64>,
        /// Start time, s.
        start_s: f64,
        /// Duration, s.
        duration_s: f64,
    },
    /// A tool path through the SCARA's analytic IK.
    Task {
        /// The path.
        path: TaskPath,
        /// Which arm solution.
        elbow: Elbow,
        /// The geometry used for the IK.
        scara: Scara,
    },
}

fn positive(name: &'static str, value: f64) -> Result<(), ReferenceError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ReferenceError::BadParameter {
            name,
            rule: "a finite number > 0",
            value,
        })
    }
}

fn finite(name: &'static str, values: &[f64]) -> Result<(), ReferenceError> {
    for &value in values {
        if !value.is_finite() {
            return Err(ReferenceError::BadParameter {
                name,
                rule: "finite",
                value,
            });
        }
    }
    Ok(())
}

impl Reference {
    /// Hold joint values `q`.
    pub fn joint_set_point(model: &Robot, q: &[f64]) -> Result<Reference, ReferenceError> {
        check_len("set point", model, q)?;
        finite("set point", q)?;
        Ok(Reference::JointSetPoint(q.to_vec()))
    }

    /// A joint-space quintic move.
    pub fn joint_quintic(
        model: &Robot,
        from: &[f64],
        to: &[f64],
        start_s: f64,
        duration_s: f64,
    ) -> Result<Reference, ReferenceError> {
        check_len("start", model, from)?;
        check_len("end", model, to)?;
        finite("joint values", from)?;
        finite("joint values", to)?;
        finite("start time", &[start_s])?;
        positive("duration", duration_s)?;
        Ok(Reference::JointQuintic {
            from: from.to_vec(),
            to: to.to_vec(),
            start_s,
            duration_s,
        })
    }

    /// A task-space path, checked for reachability before it is used.
    pub fn task(model: &Robot, path: TaskPath, elbow: Elbow) -> Result<Reference, ReferenceError> {
        let scara = Scara::from_robot(model).ok_or_else(|| ReferenceError::NotScara {
            robot: String::from(model.name()),
        })?;
        let path = match path {
            TaskPath::SetPoint(p) => {
                check_point(&scara, String::from("set point"), p, elbow)?;
                TaskPath::SetPoint(p)
            }
            TaskPath::Quintic {
                from,
                to,
                start_s,
                duration_s,
            } => {
                finite("start time", &[start_s])?;
                positive("duration", duration_s)?;
                check_segment(&scara, 1, from, to, elbow)?;
                TaskPath::Quintic {
                    from,
                    to,
                    start_s,
                    duration_s,
                }
            }
            TaskPath::Circle {
                center,
                z,
                radius,
                period_s,
            } => {
                finite("circle centre", &[center[0], center[1], z])?;
                positive("radius", radius)?;
                positive("period", period_s)?;
                for k in 0..SEGMENT_CHECKS * 4 {
                    let a = 2.0 * PI * k as f64 / (SEGMENT_CHECKS * 4) as f64;
                    let (s, c) = sin_cos(a);
                    let p = [center[0] + radius * c, center[1] + radius * s, z];
                    check_point(&scara, String::from("circle point"), p, elbow)?;
                }
                TaskPath::Circle {
                    center,
                    z,
                    radius,
                    period_s,
                }
            }
            TaskPath::Polyline { points, speed, .. } => {
                if points.len() < 2 {
                    return Err(ReferenceError::TooFewPoints { got: points.len() });
                }
                positive("speed", speed)?;
                let mut times = Vec::with_capacity(points.len());
                times.push(0.0);
                for (i, p) in points.iter().enumerate() {
                    finite("path point", p)?;
                    check_point(&scara, format!("point {}", i + 1), *p, elbow)?;
                }
                for i in 1..points.len() {
                    check_segment(&scara, i, points[i - 1], points[i], elbow)?;
                    let len = distance(points[i - 1], points[i]);
                    let last = times[i - 1];
                    times.push(last + (len / speed).max(1e-3));
                }
                TaskPath::Polyline {
                    points,
                    speed,
                    times,
                }
            }
        };
        Ok(Reference::Task { path, elbow, scara })
    }

    /// The time at which the reference stops moving (infinite for a circle).
    pub fn end_s(&self) -> f64 {
        match self {
            Reference::JointSetPoint(_) => 0.0,
            Reference::JointQuintic {
                start_s,
                duration_s,
                ..
            } => start_s + duration_s,
            Reference::Task { path, .. } => match path {
                TaskPath::SetPoint(_) => 0.0,
                TaskPath::Quintic {
                    start_s,
                    duration_s,
                    ..
                } => start_s + duration_s,
                TaskPath::Circle { .. } => f64::INFINITY,
                TaskPath::Polyline { times, .. } => times.last().copied().unwrap_or(0.0),
            },
        }
    }

    /// True for a reference that moves (a trajectory), false for a set point.
    pub fn is_trajectory(&self) -> bool {
        !matches!(
            self,
            Reference::JointSetPoint(_)
                | Reference::Task {
                    path: TaskPath::SetPoint(_),
                    ..
                }
        )
    }

    /// The desired tool position at `t_s` for a task path (None for joint references).
    pub fn task_point(&self, t_s: f64) -> Option<[f64; 3]> {
        match self {
            Reference::Task { path, .. } => Some(task_motion(path, t_s).0),
            _ => None,
        }
    }

    /// The desired motion at `t_s` into `out`. `ws` is a workspace of `model` for the
    /// kinematics (not the controller's: the sheet reads that one).
    pub fn sample(&self, model: &Robot, ws: &mut Workspace, t_s: f64, out: &mut ReferenceSample) {
        let n = model.dof();
        match self {
            Reference::JointSetPoint(q) => {
                out.q.copy_from_slice(q);
                out.qd.fill(0.0);
                out.qdd.fill(0.0);
                joint_to_task(model, ws, out);
            }
            Reference::JointQuintic {
                from,
                to,
                start_s,
                duration_s,
            } => {
                let (s, ds, dds) = quintic(t_s, *start_s, *duration_s);
                for k in 0..n {
                    let delta = to[k] - from[k];
                    out.q[k] = from[k] + delta * s;
                    out.qd[k] = delta * ds;
                    out.qdd[k] = delta * dds;
                }
                joint_to_task(model, ws, out);
            }
            Reference::Task { path, elbow, scara } => {
                let (x, xd, xdd) = task_motion(path, t_s);
                out.x = x;
                out.xd = xd;
                out.xdd = xdd;
                // Reachability was checked when the reference was made.
                let q = scara.inverse(x[0], x[1], x[2], *elbow).unwrap_or([0.0; 3]);
                for k in 0..3 {
                    let mut v = q[k];
                    if out.started && model.links()[k].joint == JointKind::Revolute {
                        // Keep revolute references continuous across +-pi.
                        v += 2.0 * PI * libm::round((out.q[k] - v) / (2.0 * PI));
                    }
                    out.q[k] = v;
                }
                task_to_joint_rates(model, ws, out);
            }
        }
        out.started = true;
    }
}

fn check_len(what: &'static str, model: &Robot, q: &[f64]) -> Result<(), ReferenceError> {
    if q.len() == model.dof() {
        Ok(())
    } else {
        Err(ReferenceError::WrongLength {
            what,
            expected: model.dof(),
            got: q.len(),
        })
    }
}
