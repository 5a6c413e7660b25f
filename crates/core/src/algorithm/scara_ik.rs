//! Analytic inverse kinematics of the SCARA (seed eq. 34-37), with elbow choice and a
//! reachability check.

use core::f64::consts::PI;

use crate::algorithm::IkError;
use crate::math::{atan2, sqrt};
use crate::model::{JointKind, Robot};

/// Which of the two arm solutions to take, by the sign of q2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Elbow {
    /// q2 >= 0.
    Positive,
    /// q2 <= 0 (the lab script's choice).
    #[default]
    Negative,
}

/// The planar geometry of an RRP SCARA chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scara {
    /// Link 1 length a1, m.
    pub l1: f64,
    /// Link 2 length a2, m.
    pub l2: f64,
    theta1: f64,
    theta2: f64,
    /// z of the pen tip when q3 = 0.
    z0: f64,
    q3_limits: Option<(f64, f64)>,
}

/// Tolerance on the alpha pattern that makes a chain a SCARA, rad.
const ALPHA_TOL: f64 = 1e-9;

impl Scara {
    /// The geometry of `robot` if it is an RRP chain with alpha1 = 0 and alpha2 = +-pi
    /// (the pen axis pointing down), else `None`.
    pub fn from_robot(robot: &Robot) -> Option<Scara> {
        let l = robot.links();
        if l.len() != 3
            || l[0].joint != JointKind::Revolute
            || l[1].joint != JointKind::Revolute
            || l[2].joint != JointKind::Prismatic
            || l[0].alpha.abs() > ALPHA_TOL
            || (l[1].alpha.abs() - PI).abs() > ALPHA_TOL
            || l[2].alpha.abs() > ALPHA_TOL
            || l[2].a.abs() > ALPHA_TOL
        {
            return None;
        }
        Some(Scara {
            l1: l[0].a,
            l2: l[1].a,
            theta1: l[0].theta,
            theta2: l[1].theta,
            z0: l[0].d + l[1].d - l[2].d,
            q3_limits: l[2].limits.map(|lim| (lim.min, lim.max)),
        })
    }

    /// Pen tip position for joint values q (the DK of seed eq. 33).
    pub fn forward(&self, q: [f64; 3]) -> [f64; 3] {
        let (s1, c1) = crate::math::sin_cos(q[0] + self.theta1);
        let (s12, c12) = crate::math::sin_cos(q[0] + self.theta1 + q[1] + self.theta2);
        [
            self.l1 * c1 + self.l2 * c12,
            self.l1 * s1 + self.l2 * s12,
            self.z0 - q[2],
        ]
    }

    /// Joint values that put the pen tip at (x, y, z):
    /// c2 = (x^2 + y^2 - l1^2 - l2^2) / (2 l1 l2), q2 = atan2(+-sqrt(1 - c2^2), c2),
    /// q1 = atan2(y, x) - atan2(l2 s2, l1 + l2 c2), q3 = z0 - z.
    ///
    /// Errors (never NaN) when the point lies outside the annulus |l1 - l2| <= r <= l1 + l2,
    /// or when q3 leaves the joint's limits.
    pub fn inverse(&self, x: f64, y: f64, z: f64, elbow: Elbow) -> Result<[f64; 3], IkError> {
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            return Err(IkError::NonFinite);
        }
        let (l1, l2) = (self.l1, self.l2);
        let r2 = x * x + y * y;
        let r = sqrt(r2);
        let (min, max) = ((l1 - l2).abs(), l1 + l2);
        let c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        // Allow round-off at the boundary, reject the rest.
        if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&c2) {
            return Err(IkError::Unreachable {
                x_m: x,
                y_m: y,
                r_m: r,
                min_m: min,
                max_m: max,
            });
        }
        let c2 = c2.clamp(-1.0, 1.0);
        let s2_abs = sqrt(1.0 - c2 * c2);
        let s2 = match elbow {
            Elbow::Positive => s2_abs,
            Elbow::Negative => -s2_abs,
        };
        let q2 = atan2(s2, c2);
        let q1 = atan2(y, x) - atan2(l2 * s2, l1 + l2 * c2);
        let q3 = self.z0 - z;
        if let Some((lo, hi)) = self.q3_limits {
            if !(lo..=hi).contains(&q3) {
                return Err(IkError::PenOutOfTravel {
                    z_m: z,
                    q3_m: q3,
                    min_m: lo,
                    max_m: hi,
                });
            }
        }
        Ok([wrap(q1 - self.theta1), wrap(q2 - self.theta2), q3])
    }
}

/// Angle in (-pi, pi].
fn wrap(a: f64) -> f64 {
    let (s, c) = crate::math::sin_cos(a);
    atan2(s, c)
}
