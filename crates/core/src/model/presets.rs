//! Sample robots shared by the tests, the docs, the command line and the page.

use alloc::vec::Vec;
use core::f64::consts::PI;
use nalgebra::{Matrix3, Vector3};

use crate::model::{box_inertia, JointKind, Limits, Link, ModelError, Motor, Robot};

/// Gravity in the lab script's model, m/s^2 (the SimTwo engine itself uses 9.81).
pub const G_SCRIPT: f64 = 9.8;
/// Gravity of the SimTwo engine, m/s^2.
pub const G_ENGINE: f64 = 9.81;

/// How the SCARA stands on its table (SimTwo's hinge "RotUp" about the base x axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Orientation {
    /// RotUp 0 deg: gravity along -z0.
    Horizontal,
    /// RotUp 90 deg: gravity along -y0.
    Vertical,
}

impl Orientation {
    /// Gravity in frame 0 for acceleration magnitude `g`.
    pub fn gravity(self, g: f64) -> Vector3<f64> {
        match self {
            Orientation::Horizontal => Vector3::new(0.0, 0.0, -g),
            Orientation::Vertical => Vector3::new(0.0, -g, 0.0),
        }
    }
}

/// The pen's length, m: a 0.02 x 0.02 x 0.05 m box centred on frame 3.
///
/// The *pen point* that DK, IK, set points, the log and the trace speak of is frame 3's origin,
/// the pen's centre (the seed's DK, eq. 33). The pen touches the table with its lower end,
/// `PEN_LENGTH_M / 2` below that point; since the pen stays perpendicular to the table, the
/// trace's (x, y) is exactly where it touches.
pub const PEN_LENGTH_M: f64 = 0.05;
/// Height of the table's top face in frame 0, m.
pub const TABLE_TOP_Z_M: f64 = -0.1;
/// The sheet's Up value of the pen joint, m.
pub const PEN_UP_M: f64 = 0.0;
/// The sheet's Down value of the pen joint, m: the pen's lower end on the table top,
/// `-TABLE_TOP_Z_M - PEN_LENGTH_M / 2`.
pub const PEN_DOWN_M: f64 = 0.075;
/// The sheet's default set point X, Y, Z of the pen point, m (SimTwo's cells (12..14, 9)).
pub const LAB_SET_POINT: [f64; 3] = [0.6, 0.4, 0.0];

/// Travel of the SCARA's pen axis, m: the pen meets the table top at q3 = [`PEN_DOWN_M`], and
/// the table stops it 5 mm further; upwards the carriage allows 0.05 m.
pub const PEN_TRAVEL: Limits = Limits {
    min: -0.05,
    max: 0.08,
};

/// Link lengths of the lab's SCARA, m.
pub const SCARA_L1: f64 = 0.6;
/// Second link length, m.
pub const SCARA_L2: f64 = 0.4;

/// The lab's SCARA (RRP) as the controller models it (seed Table 1, g = 9.8): links as uniform
/// boxes 0.6 x 0.04 x 0.04 m and 0.4 x 0.04 x 0.04 m of 0.2 kg with lc = l/2, the pen as a
/// 0.02 x 0.02 x 0.05 m box of 0.1 kg, SimTwo's motors ([`Motor::SIMTWO`]).
pub fn scara(orientation: Orientation) -> Robot {
    scara_with_gravity(orientation, G_SCRIPT)
}

/// [`scara`] with gravity of magnitude `g` (9.81 for the SimTwo engine's plant).
///
/// # Panics
/// If `g` is not a finite number within [`crate::model::bounds::G_MAX`] ([`scara_plant`]
/// returns that as an error instead).
pub fn scara_with_gravity(orientation: Orientation, g: f64) -> Robot {
    try_scara_with_gravity(orientation, g).expect("the SCARA preset is valid for a finite g")
}

/// [`scara_with_gravity`], refusing a bad `g` with the error [`Robot::new`] gives.
fn try_scara_with_gravity(orientation: Orientation, g: f64) -> Result<Robot, ModelError> {
    let link = |joint, a: f64, alpha, mass: f64, com: Vector3<f64>, size| Link {
        joint,
        theta: 0.0,
        d: 0.0,
        a,
        alpha,
        mass,
        com,
        inertia: box_inertia(mass, size),
        motor: Motor::SIMTWO,
        limits: None,
    };
    let links = alloc::vec![
        link(
            JointKind::Revolute,
            SCARA_L1,
            0.0,
            0.2,
            Vector3::new(-SCARA_L1 / 2.0, 0.0, 0.0),
            [SCARA_L1, 0.04, 0.04]
        ),
        link(
            JointKind::Revolute,
            SCARA_L2,
            PI,
            0.2,
            Vector3::new(-SCARA_L2 / 2.0, 0.0, 0.0),
            [SCARA_L2, 0.04, 0.04]
        ),
        Link {
            limits: Some(PEN_TRAVEL),
            ..link(
                JointKind::Prismatic,
                0.0,
                0.0,
                0.1,
                Vector3::zeros(),
                [0.02, 0.02, 0.05],
            )
        },
    ];
    let name = match orientation {
        Orientation::Horizontal => "scara-horizontal",
        Orientation::Vertical => "scara-vertical",
    };
    Robot::new(name, orientation.gravity(g), links)
}

/// A planar two-link arm moving in a vertical plane (gravity along -y0): two 1 m, 1 kg rods
/// (boxes 1 x 0.05 x 0.05 m) on direct-drive motors.
pub fn planar_2r() -> Robot {
    let motor = Motor {
        gear_ratio: 1.0,
        km: 1.0,
        kb: 1.0,
        jm: 0.0,
        bm: 0.0,
        resistance: 1.0,
        v_max: 100.0,
        i_max: 100.0,
        coulomb: 0.0,
        current_rate_max: f64::INFINITY,
    };
    let rod = Link {
        joint: JointKind::Revolute,
        theta: 0.0,
        d: 0.0,
        a: 1.0,
        alpha: 0.0,
        mass: 1.0,
        com: Vector3::new(-0.5, 0.0, 0.0),
        inertia: box_inertia(1.0, [1.0, 0.05, 0.05]),
        motor,
        limits: None,
    };
    Robot::new(
        "planar-2r",
        Vector3::new(0.0, -G_ENGINE, 0.0),
        alloc::vec![rod.clone(), rod],
    )
    .expect("the planar 2R preset is valid")
}

/// The classic PUMA 560 (standard DH, Armstrong/Corke inertial parameters, gravity -z0).
///
/// The published tensors are made physical without changing M(q), C(q, qd) or phi(q) at all.
/// Link 1, whose centre of mass is on the fixed base axis, gets a nominal 1 kg mass and
/// Ixx = Izz = 0.175 kg m^2 beside its Iyy (only Iyy acts: the link turns about y1, which is
/// z0). Link 3's published (Ixx, Iyy, Izz) = (0.066, 0.086, 0.0125) breaks the triangle
/// inequality (Ixx + Izz < Iyy); 0.004 kg m^2 is added to its Ixx and Izz and taken off link 1's
/// Iyy (0.35 -> 0.346). That is exact: joint 2 and 3 turn link 3 about y3, which neither moment
/// touches, and joint 1's axis z0 lies in link 3's x3-z3 plane, so the two added moments add
/// 0.004 (cos^2 + sin^2) = 0.004 to M11 whatever q, the amount link 1 gives back. A test holds M,
/// C and phi at the nominal pose to Robotics Toolbox's published values (`tests/puma560.rs`).
/// Gear ratios, rotor inertias, viscous and Coulomb friction are the published motor-side
/// values; Km = Kb = 0.22 and R = 2.1 ohm are nominal.
pub fn puma560() -> Robot {
    // (d, a, alpha, mass, com, [Ixx, Iyy, Izz], gear, jm, bm, coulomb)
    type Row = (f64, f64, f64, f64, [f64; 3], [f64; 3], f64, f64, f64, f64);
    let rows: [Row; 6] = [
        (
            0.0,
            0.0,
            PI / 2.0,
            1.0,
            [0.0, 0.0, 0.0],
            [0.175, 0.346, 0.175],
            62.6111,
            200e-6,
            1.48e-3,
            0.395,
        ),
        (
            0.0,
            0.4318,
            0.0,
            17.4,
            [-0.3638, 0.006, 0.2275],
            [0.13, 0.524, 0.539],
            107.815,
            200e-6,
            0.817e-3,
            0.126,
        ),
        (
            0.15005,
            0.0203,
            -PI / 2.0,
            4.8,
            [-0.0203, -0.0141, 0.070],
            [0.070, 0.086, 0.0165],
            53.7063,
            200e-6,
            1.38e-3,
            0.132,
        ),
        (
            0.4318,
            0.0,
            PI / 2.0,
            0.82,
            [0.0, 0.019, 0.0],
            [1.8e-3, 1.3e-3, 1.8e-3],
            76.0364,
            33e-6,
            71.2e-6,
            11.2e-3,
        ),
        (
            0.0,
            0.0,
            -PI / 2.0,
            0.34,
            [0.0, 0.0, 0.0],
            [0.3e-3, 0.4e-3, 0.3e-3],
            71.923,
            33e-6,
            82.6e-6,
            9.26e-3,
        ),
        (
            0.0,
            0.0,
            0.0,
            0.09,
            [0.0, 0.0, 0.032],
            [0.15e-3, 0.15e-3, 0.04e-3],
            76.686,
            33e-6,
            36.7e-6,
            3.96e-3,
        ),
    ];
    let links: Vec<Link> = rows
        .iter()
        .map(
            |&(d, a, alpha, mass, com, inertia, gear, jm, bm, coulomb)| Link {
                joint: JointKind::Revolute,
                theta: 0.0,
                d,
                a,
                alpha,
                mass,
                com: Vector3::from(com),
                inertia: Matrix3::from_diagonal(&Vector3::from(inertia)),
                motor: Motor {
                    gear_ratio: gear,
                    km: 0.22,
                    kb: 0.22,
                    jm,
                    bm,
                    resistance: 2.1,
                    v_max: 40.0,
                    i_max: 6.0,
                    coulomb,
                    current_rate_max: f64::INFINITY,
                },
                limits: Some(Limits { min: -PI, max: PI }),
            },
        )
        .collect();
    Robot::new("puma560", Vector3::new(0.0, 0.0, -G_ENGINE), links)
        .expect("the PUMA 560 preset is valid")
}

/// One revolute or prismatic link of a published DH table with a diagonal tensor.
/// (joint, theta, d, a, alpha, mass, com, [Ixx, Iyy, Izz], motor, limits)
type PublishedRow = (
    JointKind,
    f64,
    f64,
    f64,
    f64,
    f64,
    [f64; 3],
    [f64; 3],
    Motor,
    Limits,
);

fn published(name: &str, rows: &[PublishedRow]) -> Result<Robot, ModelError> {
    let links = rows
        .iter()
        .map(
            |&(joint, theta, d, a, alpha, mass, com, inertia, motor, limits)| Link {
                joint,
                theta,
                d,
                a,
                alpha,
                mass,
                com: Vector3::from(com),
                inertia: Matrix3::from_diagonal(&Vector3::from(inertia)),
                motor,
                limits: Some(limits),
            },
        )
        .collect();
    Robot::new(name, Vector3::new(0.0, 0.0, -G_ENGINE), links)
}

/// The Universal Robots UR5 (CB3), gravity -z0, ideal torque actuators ([`Motor::IDEAL`]).
/// DH table, masses and centres of mass as Universal Robots publishes them ("DH parameters
/// for calculations of kinematics and dynamics"); the tensors are the cylinder approximations
/// of Universal Robots' ROS 2 description (`config/ur5/physical_parameters.yaml`) in the DH
/// frames, as the manufacturer publishes none. Limits +-360 deg. `assets/robots/ur5.json` is
/// this robot, and `assets/robots/ur5.urdf` converts to the same M(q) (crates/urdf's tests).
pub fn ur5() -> Robot {
    use JointKind::Revolute as R;
    let m = Motor::IDEAL;
    let lim = Limits {
        min: -2.0 * PI,
        max: 2.0 * PI,
    };
    let h = PI / 2.0;
    #[rustfmt::skip]
    let rows: [PublishedRow; 6] = [
        (R, 0.0, 0.089159, 0.0, h, 3.7, [0.0, -0.02561, 0.00193],
         [0.014972358333333331, 0.01040625, 0.014972358333333331], m, lim),
        (R, 0.0, 0.0, -0.425, 0.0, 8.393, [0.2125, 0.0, 0.11336],
         [0.0151074, 0.13388583541666665, 0.13388583541666665], m, lim),
        (R, 0.0, 0.0, -0.39225, 0.0, 2.33, [0.15, 0.0, 0.0265],
         [0.004095, 0.031216803515624995, 0.031216803515624995], m, lim),
        (R, 0.0, 0.10915, 0.0, h, 1.219, [0.0, -0.0018, 0.01634],
         [0.002013889583333333, 0.0021942, 0.002013889583333333], m, lim),
        (R, 0.0, 0.09465, 0.0, -h, 1.219, [0.0, 0.0018, 0.01634],
         [0.0018310395833333333, 0.0021942, 0.0018310395833333333], m, lim),
        (R, 0.0, 0.0823, 0.0, 0.0, 0.1879, [0.0, 0.0, -0.001159],
         [8.062475833333332e-05, 8.062475833333332e-05, 0.0001321171875], m, lim),
    ];
    published("ur5", &rows).expect("the UR5 preset is valid")
}

/// The Stanford (Scheinman) arm as Robotics Toolbox for MATLAB models it (`mdl_stanford.m`):
/// kinematics from Stanford AIM-177, masses, centres of mass, tensors and armature inertias from
/// Paul (1981), tables 6.5-6.6, gear ratios 1, limits from Dobrotin and Scheinman (1973).
/// Link 5's published tensor (0.003, 0.0004, 0) breaks the triangle inequality: its Izz is
/// 0.0026 kg m^2 here, the least that satisfies it. Each motor is [`Motor::IDEAL`] with the
/// published Jm (no motor constants are published), so M = D + diag(Jm) as in the toolbox.
pub fn stanford() -> Robot {
    use JointKind::{Prismatic as P, Revolute as R};
    let jm = |jm: f64| Motor { jm, ..Motor::IDEAL };
    let deg170 = 2.9670597283903604;
    let lim = Limits {
        min: -deg170,
        max: deg170,
    };
    let h = PI / 2.0;
    #[rustfmt::skip]
    let rows: [PublishedRow; 6] = [
        (R, 0.0, 0.412, 0.0, -h, 9.29, [0.0, 0.0175, -0.1105], [0.276, 0.255, 0.071], jm(0.953), lim),
        (R, 0.0, 0.154, 0.0, h, 5.01, [0.0, -1.054, 0.0], [0.108, 0.018, 0.1], jm(2.193), lim),
        (P, -h, 0.0, 0.0, 0.0, 4.25, [0.0, 0.0, -6.447], [2.51, 2.51, 0.006], jm(0.782),
         Limits { min: 0.3048, max: 1.27 }),
        (R, 0.0, 0.0, 0.0, -h, 1.08, [0.0, 0.092, -0.054], [0.002, 0.001, 0.001], jm(0.106), lim),
        (R, 0.0, 0.0, 0.0, h, 0.63, [0.0, 0.566, 0.003], [0.003, 0.0004, 0.0026], jm(0.097),
         Limits { min: -h, max: h }),
        (R, 0.0, 0.263, 0.0, 0.0, 0.51, [0.0, 0.0, 1.554], [0.013, 0.013, 0.0003], jm(0.02), lim),
    ];
    published("stanford", &rows).expect("the Stanford arm preset is valid")
}

/// The preset names the command line and the page accept.
pub const NAMES: [&str; 6] = [
    "scara-horizontal",
    "scara-vertical",
    "planar-2r",
    "puma560",
    "ur5",
    "stanford",
];

/// A preset by name (see [`NAMES`]).
pub fn by_name(name: &str) -> Option<Robot> {
    match name {
        "scara-horizontal" => Some(scara(Orientation::Horizontal)),
        "scara-vertical" => Some(scara(Orientation::Vertical)),
        "planar-2r" => Some(planar_2r()),
        "puma560" => Some(puma560()),
        "ur5" => Some(ur5()),
        "stanford" => Some(stanford()),
        _ => None,
    }
}

/// The unmodelled effects of a SCARA plant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct PlantOptions {
    /// Gravity magnitude, m/s^2 (SimTwo's engine: 9.81).
    pub g: f64,
    /// Coulomb friction on every joint (SimTwo: 0.03 N m).
    pub coulomb: bool,
    /// Extra mass carried at the pen tip, kg.
    pub payload_kg: f64,
}

impl Default for PlantOptions {
    /// SimTwo's scene: g = 9.81, Coulomb friction on, no payload.
    fn default() -> PlantOptions {
        PlantOptions {
            g: G_ENGINE,
            coulomb: true,
            payload_kg: 0.0,
        }
    }
}

impl PlantOptions {
    /// The controller's own model as the plant: g = 9.8, no friction, no payload.
    pub fn exact() -> PlantOptions {
        PlantOptions {
            g: G_SCRIPT,
            coulomb: false,
            payload_kg: 0.0,
        }
    }
}

/// The lab's SCARA as the simulated plant: [`scara`] with the options' gravity, Coulomb
/// friction on or off and a payload added to the pen's mass (at its tip, the pen's centre of
/// mass, so it adds no rotational inertia about it).
pub fn scara_plant(
    orientation: Orientation,
    options: PlantOptions,
) -> Result<Robot, crate::model::ModelError> {
    let base = try_scara_with_gravity(orientation, options.g)?;
    let mut links: Vec<Link> = base.links().to_vec();
    for link in links.iter_mut() {
        if !options.coulomb {
            link.motor.coulomb = 0.0;
        }
    }
    if let Some(pen) = links.last_mut() {
        pen.mass += options.payload_kg;
    }
    Robot::new(base.name(), base.gravity(), links)
}

/// The controller's model of the SCARA: the lab script's g = 9.8 and no friction, so that
/// [`PlantOptions::exact`] makes the plant equal to it.
pub fn scara_model(orientation: Orientation) -> Robot {
    scara_plant(orientation, PlantOptions::exact()).expect("the SCARA model is valid")
}
