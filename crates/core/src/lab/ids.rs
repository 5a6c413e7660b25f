//! The sheet's page ids, written once: every cell, button and switch the lab takes, as a type.
//!
//! Front ends parse the ids they get (from the DOM, from `window.idlab`) into these enums at the
//! boundary, as rerun's `Panel::from_str`; the lab's API takes the enums, never strings. The
//! page's own controls (run, speed, charts) are the web crate's, not the lab's.

use core::fmt;
use core::str::FromStr;

/// A Cartesian axis of a sheet cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// One of the SCARA's three joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Joint {
    /// Joint 1 (revolute, the shoulder).
    J1,
    /// Joint 2 (revolute, the elbow).
    J2,
    /// Joint 3 (prismatic, the pen axis).
    J3,
}

impl Joint {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// An editable cell of the sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cell {
    /// The set point's coordinate, m.
    SetPoint(Axis),
    /// A joint's natural frequency wn, rad/s.
    Wn(Joint),
    /// A DK input: q1, q2 in degrees, q3 in m.
    Dk(Joint),
    /// An IK input, m.
    Ik(Axis),
    /// A manual voltage, V.
    Volt(Joint),
    /// A manual torque, N m (N for the pen axis).
    Torque(Joint),
    /// The pen joint value of Up, m.
    PenUp,
    /// The pen joint value of Down, m.
    PenDown,
    /// The payload at the pen, kg.
    Payload,
    /// The control period, ms.
    ControlPeriod,
    /// RotUp's angle for its SetRef, deg.
    RotUp,
}

/// A button of the sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Button {
    /// ID on / off.
    IdToggle,
    /// Change Ref: re-read wn and the set point.
    ChangeRef,
    /// Zero: every joint reference to 0.
    Zero,
    /// Up: the pen axis to the Up value.
    PenUp,
    /// Down: the pen axis to the Down value.
    PenDown,
    /// DK: the pen pose for the DK joints.
    DkGo,
    /// IK: the joint solution for the IK point.
    IkGo,
    /// [Set] of a manual voltage: one pulse on that joint.
    VoltSet(Joint),
    /// [Stop] of the manual voltages.
    VoltStop,
    /// [Set] of a manual torque: one pulse on that joint.
    TorqueSet(Joint),
    /// [Stop] of the manual torques.
    TorqueStop,
    /// Erase the pen's trace.
    TraceClear,
    /// RotUp's SetRef: the hinge under the table turns to the RotUp cell's angle.
    RotUpSet,
}

/// An on/off switch of the sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Switch {
    /// The sheet's Vertical cell (10, 2): the controller's phi is the vertical SCARA's. Only
    /// the phi: the robot turns with RotUp.
    Vertical,
    /// The inner loop u = phi(q) only.
    GravityOnly,
    /// The plant's Coulomb friction.
    Friction,
    /// idlab's PID option: the textbook derivative with critically damped Kd, in place of
    /// SimTwo's per-sample derivative with the scene's Kd.
    PidCriticallyDamped,
}

/// An id that names no control of the sheet.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the sheet has no {kind} with id {id:?}")]
pub struct UnknownId {
    /// "cell", "button" or "switch".
    pub kind: &'static str,
    /// The id given.
    pub id: alloc::string::String,
}

/// The id table of one enum: `ALL`, `id()`, `FromStr` and `Display`, from one list of pairs.
macro_rules! id_table {
    ($ty:ident, $kind:literal, $n:literal, [$(($v:expr, $id:literal)),* $(,)?]) => {
        impl $ty {
            /// Every value, in the sheet's order.
            pub const ALL: [$ty; $n] = [$($v),*];
            const IDS: [&'static str; $n] = [$($id),*];

            /// The element id on the page.
            pub fn id(self) -> &'static str {
                let mut k = 0;
                while k < $n {
                    if Self::ALL[k] == self {
                        return Self::IDS[k];
                    }
                    k += 1;
                }
                unreachable!("every value is in ALL (checked by the id tests)")
            }
        }

        impl FromStr for $ty {
            type Err = UnknownId;
            fn from_str(id: &str) -> Result<$ty, UnknownId> {
                Self::IDS
                    .iter()
                    .position(|known| *known == id)
                    .map(|k| Self::ALL[k])
                    .ok_or_else(|| UnknownId {
                        kind: $kind,
                        id: alloc::string::String::from(id),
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

use Axis::{X, Y, Z};
use Joint::{J1, J2, J3};

id_table!(
    Cell,
    "cell",
    23,
    [
        (Cell::SetPoint(X), "setpoint-x"),
        (Cell::SetPoint(Y), "setpoint-y"),
        (Cell::SetPoint(Z), "setpoint-z"),
        (Cell::Wn(J1), "wn-1"),
        (Cell::Wn(J2), "wn-2"),
        (Cell::Wn(J3), "wn-3"),
        (Cell::Dk(J1), "dk-q1"),
        (Cell::Dk(J2), "dk-q2"),
        (Cell::Dk(J3), "dk-q3"),
        (Cell::Ik(X), "ik-x"),
        (Cell::Ik(Y), "ik-y"),
        (Cell::Ik(Z), "ik-z"),
        (Cell::Volt(J1), "volt-1"),
        (Cell::Volt(J2), "volt-2"),
        (Cell::Volt(J3), "volt-3"),
        (Cell::Torque(J1), "torque-1"),
        (Cell::Torque(J2), "torque-2"),
        (Cell::Torque(J3), "torque-3"),
        (Cell::PenUp, "pen-up-value"),
        (Cell::PenDown, "pen-down-value"),
        (Cell::Payload, "payload"),
        (Cell::ControlPeriod, "control-period"),
        (Cell::RotUp, "rotup"),
    ]
);

id_table!(
    Button,
    "button",
    17,
    [
        (Button::IdToggle, "id-toggle"),
        (Button::ChangeRef, "change-ref"),
        (Button::Zero, "zero"),
        (Button::PenUp, "pen-up"),
        (Button::PenDown, "pen-down"),
        (Button::DkGo, "dk-go"),
        (Button::IkGo, "ik-go"),
        (Button::VoltSet(J1), "volt-set-1"),
        (Button::VoltSet(J2), "volt-set-2"),
        (Button::VoltSet(J3), "volt-set-3"),
        (Button::VoltStop, "volt-stop"),
        (Button::TorqueSet(J1), "torque-set-1"),
        (Button::TorqueSet(J2), "torque-set-2"),
        (Button::TorqueSet(J3), "torque-set-3"),
        (Button::TorqueStop, "torque-stop"),
        (Button::TraceClear, "trace-clear"),
        (Button::RotUpSet, "rotup-set"),
    ]
);

id_table!(
    Switch,
    "switch",
    4,
    [
        (Switch::Vertical, "vertical"),
        (Switch::GravityOnly, "gravity-only"),
        (Switch::Friction, "friction"),
        (Switch::PidCriticallyDamped, "pid-critically-damped"),
    ]
);

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use alloc::collections::BTreeSet;

    #[test]
    fn every_id_parses_back_to_its_value_and_ids_are_unique() {
        let mut seen = BTreeSet::new();
        for c in Cell::ALL {
            assert_eq!(c.id().parse::<Cell>(), Ok(c));
            assert!(seen.insert(c.id()), "{} twice", c.id());
        }
        for b in Button::ALL {
            assert_eq!(b.id().parse::<Button>(), Ok(b));
            assert!(seen.insert(b.id()), "{} twice", b.id());
        }
        for s in Switch::ALL {
            assert_eq!(s.id().parse::<Switch>(), Ok(s));
            assert!(seen.insert(s.id()), "{} twice", s.id());
        }
    }

    #[test]
    fn every_parametrised_value_is_in_all() {
        for j in [J1, J2, J3] {
            for c in [Cell::Wn(j), Cell::Dk(j), Cell::Volt(j), Cell::Torque(j)] {
                assert!(Cell::ALL.contains(&c), "{c:?}");
            }
            for b in [Button::VoltSet(j), Button::TorqueSet(j)] {
                assert!(Button::ALL.contains(&b), "{b:?}");
            }
        }
        for a in [X, Y, Z] {
            assert!(Cell::ALL.contains(&Cell::SetPoint(a)));
            assert!(Cell::ALL.contains(&Cell::Ik(a)));
        }
    }

    #[test]
    fn unknown_ids_are_refused_with_their_kind() {
        let e = "wn-4".parse::<Cell>().unwrap_err();
        assert_eq!(e.kind, "cell");
        assert_eq!(e.id, "wn-4");
        assert!("id-toggle".parse::<Cell>().is_err());
        assert!("no-such-button".parse::<Button>().is_err());
        assert!(
            "Vertical".parse::<Switch>().is_err(),
            "ids are case-sensitive"
        );
    }
}
