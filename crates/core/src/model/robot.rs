//! The robot model: a validated, immutable serial chain in standard DH form.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::math::sin_cos;
use crate::model::bounds;
use crate::model::joint_frame::joint_frame_constants;
use crate::model::ModelError;

/// How a joint moves: its variable adds to the DH `theta` (revolute) or `d` (prismatic).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum JointKind {
    /// Rotation about z_{i-1}; q in rad.
    Revolute,
    /// Translation along z_{i-1}; q in m.
    Prismatic,
}

/// The motor and gear that drive one joint (seed section 4.1, eq. 23).
///
/// `gear_ratio` r relates motor and joint: theta_m = r q. Torques and speeds are joint-side
/// unless a name says otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Gear ratio r (motor turns per joint turn), > 0.
    pub gear_ratio: f64,
    /// Torque constant Km, N m / A.
    pub km: f64,
    /// Back-EMF constant Kb, V s / rad.
    pub kb: f64,
    /// Rotor inertia Jm, kg m^2 (motor side).
    pub jm: f64,
    /// Viscous friction Bm, N m s / rad.
    pub bm: f64,
    /// Armature resistance R, ohm, > 0.
    pub resistance: f64,
    /// Supply voltage limit, V.
    pub v_max: f64,
    /// Current limit, A.
    pub i_max: f64,
    /// Coulomb friction torque, N m (joint side).
    pub coulomb: f64,
    /// Largest change of current per second, A/s (SimTwo: 0.5 A per 1 ms step = 500 A/s);
    /// infinite when there is no such limit.
    pub current_rate_max: f64,
}

impl Motor {
    /// The SCARA's motor in the SimTwo scene: Km = Kb = 0.56, R = 0.12 ohm, Bm = 0.1 N m s,
    /// Jm = 0, gear 1, 24 V, 20 A, 0.03 N m Coulomb friction, 0.5 A/ms current slew.
    pub const SIMTWO: Motor = Motor {
        gear_ratio: 1.0,
        km: 0.56,
        kb: 0.56,
        jm: 0.0,
        bm: 0.1,
        resistance: 0.12,
        v_max: 24.0,
        i_max: 20.0,
        coulomb: 0.03,
        current_rate_max: 500.0,
    };

    /// An ideal torque actuator, for a robot without motor data (a robot file without `motor`,
    /// every URDF): the joint torque is the command, a torque command exactly, and a voltage
    /// command of 1 V as 1 N m (Km = 1, R = 1, gear 1; no back-EMF, rotor inertia, friction or
    /// slew, so B = 0 and M = D), within +-[`bounds::MOTOR_VALUE_MAX`].
    pub const IDEAL: Motor = Motor {
        gear_ratio: 1.0,
        km: 1.0,
        kb: 0.0,
        jm: 0.0,
        bm: 0.0,
        resistance: 1.0,
        v_max: bounds::MOTOR_VALUE_MAX,
        i_max: bounds::MOTOR_VALUE_MAX,
        coulomb: 0.0,
        current_rate_max: f64::INFINITY,
    };

    /// Whether this is [`Motor::IDEAL`].
    pub fn is_ideal(&self) -> bool {
        *self == Motor::IDEAL
    }

    /// Viscous coefficient seen by the controller's model, joint side:
    /// B_k = r^2 (Bm + Kb Km / R) (seed eq. 23-24).
    pub fn damping(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * (self.bm + self.kb * self.km / self.resistance)
    }

    /// Reflected rotor inertia r^2 Jm (seed eq. 24).
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.jm
    }
}

/// Joint travel limits (rad or m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower limit.
    pub min: f64,
    /// Upper limit.
    pub max: f64,
}

/// One link of the chain: the DH constants of the joint that moves it, its mass properties in
/// frame i, its motor and its travel.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Joint type.
    pub joint: JointKind,
    /// DH theta (rad); a revolute joint's q adds to it.
    pub theta: f64,
    /// DH d (m); a prismatic joint's q adds to it.
    pub d: f64,
    /// DH a (m).
    pub a: f64,
    /// DH alpha (rad).
    pub alpha: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in frame i, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, axes parallel to frame i, kg m^2.
    pub inertia: Matrix3<f64>,
    /// Actuator.
    pub motor: Motor,
    /// Travel limits, if any.
    pub limits: Option<Limits>,
}

/// The tensor of a uniform box of mass `mass` and sides `lx, ly, lz` about its centre
/// (seed section 3.3.1): I = m/12 diag(ly^2 + lz^2, lx^2 + lz^2, lx^2 + ly^2).
pub fn box_inertia(mass: f64, size: [f64; 3]) -> Matrix3<f64> {
    let [lx, ly, lz] = size;
    let k = mass / 12.0;
    Matrix3::from_diagonal(&Vector3::new(
        k * (ly * ly + lz * lz),
        k * (lx * lx + lz * lz),
        k * (lx * lx + ly * ly),
    ))
}

/// Below this, the sine or cosine of a link twist is the library's rounding of an exact zero.
const TWIST_ZERO: f64 = 1e-15;

/// sin alpha and cos alpha of a link twist, a value below [`TWIST_ZERO`] taken as the exact 0 it
/// rounds: at a multiple of a right angle (the twists DH tables use: 0, pi/2, pi, -pi/2) the
/// frames' axes then map onto each other exactly, and the recursions take their short forms
/// for sin alpha = 0 (`algorithm/spatial.rs`). The other value is then +-1 in floating point
/// already.
pub(crate) fn twist_sin_cos(alpha: f64) -> (f64, f64) {
    let (s, c) = sin_cos(alpha);
    let exact = |x: f64| if x.abs() < TWIST_ZERO { 0.0 } else { x };
    (exact(s), exact(c))
}

/// A validated serial robot. Immutable: build a new one to change it.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    name: String,
    gravity: Vector3<f64>,
    links: Vec<Link>,
    /// (sin alpha_i, cos alpha_i), computed once.
    alpha_trig: Vec<(f64, f64)>,
    /// Per link, the joint-frame constants of `joint_frame.rs`, computed once.
    joint_frame: Vec<[f64; 13]>,
    /// Per link, the motor's reflected inertia r^2 Jm and damping B, computed once.
    motor_terms: Vec<[f64; 2]>,
    /// Whether every twist but the last has sin alpha = 0 ([`Robot::parallel_axes`]).
    parallel_axes: bool,
}

/// Relative tolerance of the inertia checks (symmetry, semi-definiteness, triangle inequality).
const INERTIA_RTOL: f64 = 1e-9;

impl Robot {
    /// Checks every number and builds the robot. `gravity` is the acceleration of gravity in
    /// frame 0 (m/s^2), e.g. (0, 0, -9.81).
    pub fn new(
        name: impl Into<String>,
        gravity: Vector3<f64>,
        links: Vec<Link>,
    ) -> Result<Robot, ModelError> {
        if links.is_empty() {
            return Err(ModelError::NoLinks);
        }
        if links.len() > bounds::MAX_LINKS {
            return Err(ModelError::TooManyLinks {
                got: links.len(),
                max: bounds::MAX_LINKS,
            });
        }
        if !gravity.iter().all(|g| g.is_finite()) {
            return Err(ModelError::NonFinite {
                field: String::from("gravity"),
            });
        }
        if gravity.norm() > bounds::G_MAX {
            return Err(ModelError::OutOfRange {
                field: String::from("gravity (magnitude)"),
                value: gravity.norm(),
                min: 0.0,
                max: bounds::G_MAX,
            });
        }
        for (i, link) in links.iter().enumerate() {
            validate_link(i + 1, link)?;
        }
        let alpha_trig: Vec<(f64, f64)> = links.iter().map(|l| twist_sin_cos(l.alpha)).collect();
        let joint_frame = links
            .iter()
            .zip(&alpha_trig)
            .map(|(link, &(sa, ca))| joint_frame_constants(link, sa, ca))
            .collect();
        let motor_terms = links
            .iter()
            .map(|l| [l.motor.reflected_inertia(), l.motor.damping()])
            .collect();
        // The last twist places only the tool: the joint frames never turn by it.
        let parallel_axes = alpha_trig
            .split_last()
            .is_some_and(|(_, inner)| inner.iter().all(|&(sa, _)| sa == 0.0));
        Ok(Robot {
            name: name.into(),
            gravity,
            links,
            parallel_axes,
            alpha_trig,
            joint_frame,
            motor_terms,
        })
    }

    /// A copy with another gravity vector (validated).
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Result<Robot, ModelError> {
        Robot::new(self.name.clone(), gravity, self.links.clone())
    }

    /// A copy with link `index` (0-based) replaced, validated again.
    pub fn with_link(&self, index: usize, link: Link) -> Result<Robot, ModelError> {
        let mut links = self.links.clone();
        if let Some(slot) = links.get_mut(index) {
            *slot = link;
        }
        Robot::new(self.name.clone(), self.gravity, links)
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Gravity in frame 0, m/s^2.
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The links, from the base out.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Whether all joint axes are parallel: every link twist but the last (which turns only the
    /// tool frame) a multiple of pi, its sine exactly 0 (a SCARA, a planar arm). The
    /// joint-frame recursions then take their short forms (`algorithm/spatial.rs`).
    pub fn parallel_axes(&self) -> bool {
        self.parallel_axes
    }

    /// (sin alpha_i, cos alpha_i) of link i (0-based).
    #[inline]
    pub(crate) fn alpha_trig(&self, i: usize) -> (f64, f64) {
        self.alpha_trig[i]
    }

    /// Per link, the constants of the joint-frame recursions (`model/joint_frame.rs`).
    #[inline]
    pub(crate) fn joint_frame(&self) -> &[[f64; 13]] {
        &self.joint_frame
    }

    /// Per link, the motor's `[r^2 Jm, B]` ([`Motor::reflected_inertia`], [`Motor::damping`]),
    /// computed once.
    #[inline]
    pub(crate) fn motor_terms(&self) -> &[[f64; 2]] {
        &self.motor_terms
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }
}

fn check_finite(link: usize, field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NonFinite {
            field: format!("link {link} {field}"),
        })
    }
}

fn validate_link(n: usize, link: &Link) -> Result<(), ModelError> {
    for (field, v) in [
        ("theta", link.theta),
        ("d", link.d),
        ("a", link.a),
        ("alpha", link.alpha),
        ("mass", link.mass),
    ] {
        check_finite(n, field, v)?;
    }
    for (k, v) in link.com.iter().enumerate() {
        check_finite(n, ["com[0]", "com[1]", "com[2]"][k], *v)?;
    }
    for v in link.inertia.iter() {
        check_finite(n, "inertia", *v)?;
    }
    if link.mass <= 0.0 {
        return Err(ModelError::NonPositiveMass {
            link: n,
            mass: link.mass,
        });
    }
    let range = |field: &str, value: f64, min: f64, max: f64| {
        if bounds::within(value, min, max) {
            Ok(())
        } else {
            Err(ModelError::OutOfRange {
                field: format!("links[{}].{field} (link {n})", n - 1),
                value,
                min,
                max,
            })
        }
    };
    let l = bounds::LENGTH_MAX_M;
    range("mass", link.mass, bounds::MASS_MIN_KG, bounds::MASS_MAX_KG)?;
    range("a", link.a, -l, l)?;
    range("d", link.d, -l, l)?;
    for (k, v) in link.com.iter().enumerate() {
        range(["com[0]", "com[1]", "com[2]"][k], *v, -l, l)?;
    }
    let i_max = link.inertia.abs().max();
    range("inertia (largest entry)", i_max, 0.0, bounds::INERTIA_MAX)?;
    validate_inertia(n, &link.inertia)?;
    validate_motor(n, &link.motor)?;
    if let Some(lim) = link.limits {
        check_finite(n, "limits.min", lim.min)?;
        check_finite(n, "limits.max", lim.max)?;
        if lim.min > lim.max {
            return Err(ModelError::BadLimits {
                link: n,
                min: lim.min,
                max: lim.max,
            });
        }
    }
    Ok(())
}

fn validate_inertia(n: usize, i: &Matrix3<f64>) -> Result<(), ModelError> {
    let scale = i.abs().max().max(f64::MIN_POSITIVE);
    for r in 0..3 {
        for c in (r + 1)..3 {
            if (i[(r, c)] - i[(c, r)]).abs() > INERTIA_RTOL * scale {
                return Err(ModelError::InertiaNotSymmetric {
                    link: n,
                    row: r + 1,
                    col: c + 1,
                });
            }
        }
    }
    let eig = SymmetricEigen::new(*i).eigenvalues;
    let min = eig.min();
    if min < -INERTIA_RTOL * scale {
        return Err(ModelError::InertiaNotPositiveSemiDefinite {
            link: n,
            min_moment: min,
        });
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let tol = INERTIA_RTOL * scale;
    if a > b + c + tol || b > a + c + tol || c > a + b + tol {
        return Err(ModelError::InertiaTriangleInequality {
            link: n,
            i1: a,
            i2: b,
            i3: c,
        });
    }
    Ok(())
}

fn validate_motor(n: usize, m: &Motor) -> Result<(), ModelError> {
    let positive = "a finite number > 0";
    let non_negative = "a finite number >= 0";
    let checks: [(&'static str, f64, bool, &'static str); 10] = [
        ("gear_ratio", m.gear_ratio, m.gear_ratio > 0.0, positive),
        ("km", m.km, m.km >= 0.0, non_negative),
        ("kb", m.kb, m.kb >= 0.0, non_negative),
        ("jm", m.jm, m.jm >= 0.0, non_negative),
        ("bm", m.bm, m.bm >= 0.0, non_negative),
        ("resistance", m.resistance, m.resistance > 0.0, positive),
        ("v_max", m.v_max, m.v_max > 0.0, positive),
        ("i_max", m.i_max, m.i_max > 0.0, positive),
        ("coulomb", m.coulomb, m.coulomb >= 0.0, non_negative),
        (
            "current_rate_max",
            m.current_rate_max,
            m.current_rate_max > 0.0,
            "> 0 (or infinite)",
        ),
    ];
    for (field, value, ok, rule) in checks {
        let finite_ok =
            value.is_finite() || (field == "current_rate_max" && value == f64::INFINITY);
        if !ok || !finite_ok {
            return Err(ModelError::BadMotor {
                link: n,
                field,
                rule,
                value,
            });
        }
        let (min, max) = match field {
            "resistance" => (bounds::RESISTANCE_MIN_OHM, bounds::MOTOR_VALUE_MAX),
            "current_rate_max" => (0.0, f64::INFINITY),
            _ => (0.0, bounds::MOTOR_VALUE_MAX),
        };
        if !(min..=max).contains(&value) {
            return Err(ModelError::OutOfRange {
                field: format!("links[{}].motor.{field} (link {n})", n - 1),
                value,
                min,
                max,
            });
        }
    }
    Ok(())
}
