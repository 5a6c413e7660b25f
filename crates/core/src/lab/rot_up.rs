//! RotUp: the hinge under the lab's table (the scene's joint `RotUp`, axis x at z = 0.02 m,
//! limits 0 to 90 deg, motor ri 0.1, ki 0.56, vmax 24, imax 40, controller pidposition kp 20,
//! kd 200 every 10 ms). The guide's "Config > Control > Axis > RotUp = 90 > SetRef" moves its
//! reference; its PID turns robot and table together, a transient of its own. The sheet's
//! Vertical cell only picks the controller's phi ([`Lab::set_vertical`]).

use core::f64::consts::FRAC_PI_2;
use nalgebra::Vector3;

use super::Lab;
use crate::control::{Pid, PidGains};
use crate::model::presets::{Orientation, TABLE_TOP_Z_M};
use crate::model::{box_inertia, JointKind, Limits, Link, Motor};
use crate::sim::{BaseHinge, TurningBase};

/// The table's mass, kg (the scene's `Base`, 1.2 x 1.2 x 0.1 m).
pub const TABLE_MASS_KG: f64 = 2.0;
/// The table's size, m.
pub const TABLE_SIZE_M: [f64; 3] = [1.2, 1.2, 0.1];
/// Depth of RotUp's axis below the table top, m (the scene: axis at z = 0.02, top at 0.1).
pub const ROT_UP_AXIS_BELOW_TOP_M: f64 = 0.08;
/// RotUp's PID gains: Kp V/rad, Kd per sample (the scene's `kp='20' kd='200'`).
pub const ROT_UP_KP: f64 = 20.0;
/// See [`ROT_UP_KP`].
pub const ROT_UP_KD: f64 = 200.0;
/// RotUp's motor: the lab's, with the scene's ri = 0.1 ohm and imax = 40 A.
pub const ROT_UP_MOTOR: Motor = Motor {
    resistance: 0.1,
    i_max: 40.0,
    coulomb: 0.0,
    ..Motor::SIMTWO
};

/// The RotUp hinge of the lab's scene for gravity of magnitude `g`.
///
/// The chain's fixed base frame has z along frame 0's x (the hinge axis), x along frame 0's y
/// at RotUp 0; the hinge's DH (theta = RotUp, alpha = -90 deg) gives a frame whose z is the
/// table's normal; the arm's first joint then sits `-TABLE_TOP_Z_M + axis depth` above the axis
/// with theta - 90 deg, so the chain's later frames are the arm's. Gravity (0, -g, 0) in the
/// base frame is -z of frame 0 at RotUp 0 and -y0 at RotUp 90 deg (the presets' two
/// orientations).
pub fn rot_up_hinge(g: f64) -> BaseHinge {
    let axis_z = TABLE_TOP_Z_M - ROT_UP_AXIS_BELOW_TOP_M;
    let table_centre_z = TABLE_TOP_Z_M - TABLE_SIZE_M[2] / 2.0;
    let mut pid = Pid::new(PidGains {
        kp: alloc::vec![ROT_UP_KP],
        ki: alloc::vec![0.0],
        kd: alloc::vec![ROT_UP_KD],
    });
    pid.reset();
    BaseHinge {
        link: Link {
            joint: JointKind::Revolute,
            theta: 0.0,
            d: 0.0,
            a: 0.0,
            alpha: -FRAC_PI_2,
            mass: TABLE_MASS_KG,
            com: Vector3::new(0.0, 0.0, table_centre_z - axis_z),
            inertia: box_inertia(TABLE_MASS_KG, TABLE_SIZE_M),
            motor: ROT_UP_MOTOR,
            limits: Some(Limits {
                min: 0.0,
                max: FRAC_PI_2,
            }),
        },
        arm_theta: -FRAC_PI_2,
        arm_d: -axis_z,
        gravity: Vector3::new(0.0, -g, 0.0),
        pid,
    }
}

/// RotUp's angle for an orientation, rad.
pub fn rot_up_angle(orientation: Orientation) -> f64 {
    match orientation {
        Orientation::Horizontal => 0.0,
        Orientation::Vertical => FRAC_PI_2,
    }
}

impl Lab {
    /// Puts the session's plant on RotUp at `orientation`'s angle, at rest there.
    pub(super) fn mount_on_rot_up(&mut self, orientation: Orientation) {
        let g = self.session.plant().gravity().norm();
        let base = TurningBase::new(
            rot_up_hinge(g),
            self.session.plant(),
            rot_up_angle(orientation),
        )
        .expect("the lab's SCARA on its hinge is a valid robot");
        self.session.set_turning_base(Some(base));
    }

    /// RotUp's SetRef: its PID's reference from the RotUp cell (deg).
    pub(super) fn set_rot_up(&mut self) {
        let angle = self.cells.rot_up_deg.to_radians();
        if let Some(b) = self.session.turning_base_mut() {
            b.set_reference(angle);
        }
    }

    /// RotUp's angle now, rad (0: horizontal SCARA, pi/2: vertical).
    pub fn rot_up_rad(&self) -> f64 {
        self.session.turning_base().map_or(0.0, TurningBase::angle)
    }

    /// RotUp's reference, rad.
    pub fn rot_up_reference_rad(&self) -> f64 {
        self.session
            .turning_base()
            .map_or(0.0, TurningBase::reference)
    }

    /// How the plant stands: the orientation nearest RotUp's reference.
    pub fn plant_orientation(&self) -> Orientation {
        if self.rot_up_reference_rad() > FRAC_PI_2 / 2.0 {
            Orientation::Vertical
        } else {
            Orientation::Horizontal
        }
    }
}
