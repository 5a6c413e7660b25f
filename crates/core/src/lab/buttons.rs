//! The sheet's buttons, each as the seed's Control procedure (Appendix D.2, Listing 12) has it:
//!
//! - ID (10, 7): on: `SetJointsControllerState(false)`, wn and the set point read, Q_desir =
//!   IK3(set point); off: only `SetJointsControllerState(true)`, so the PIDs take back their
//!   old references (q = 0 at the start, or the last Zero, DK, IK, Up or Down).
//! - Change Ref (10, 9): `if InvDynON AND RCButtonPressed(10, 9)`: nothing while ID is off.
//! - Zero, DK, IK: PIDs on and SetValuesJoints (all three references); Up, Down: PIDs on and
//!   only the pen axis's reference. None of them touches InvDynON: pressed while ID is on, the
//!   PIDs' voltage and ID's torque act together.
//! - Voltage [Set]: PIDs off, one pulse on that joint; torque [Set]: PIDs off, one torque pulse
//!   (while ID is on, ID's `SetTorque` later in the same cycle overwrites it). [Stop]: PIDs off.

use alloc::format;
use core::f64::consts::PI;

use super::cells::CellError;
use super::ids::Button;
use super::readouts::DkResult;
use super::{script_idle, Lab};
use crate::algorithm::forward_kinematics;
use crate::algorithm::scara_ik::Elbow;
use crate::control::{CommandKind, Controller, Manual};

impl Lab {
    /// Presses a button. Only IK can be refused (an unreachable point, where SimTwo gave NaN
    /// references); the error names it and nothing changes.
    pub fn press(&mut self, button: Button) -> Result<(), CellError> {
        match button {
            Button::IdToggle => {
                if self.id_on {
                    self.keep_id_cells();
                    self.id_on = false;
                    self.set_pids(true);
                    self.stop_inverse_dynamics();
                } else {
                    self.id_on = true;
                    self.set_pids(false);
                    self.read_reference();
                    self.start_inverse_dynamics();
                }
            }
            Button::ChangeRef => {
                if self.id_on {
                    self.read_reference();
                    self.start_inverse_dynamics();
                }
            }
            Button::Zero => self.pid_towards([0.0; 3]),
            Button::PenUp | Button::PenDown => {
                let value = if button == Button::PenUp {
                    self.cells.pen_up
                } else {
                    self.cells.pen_down
                };
                self.session.set_axis_reference(2, value);
                self.set_pids(true);
                self.follow_pid_references();
            }
            Button::DkGo => {
                let d = self.cells.dk;
                let q = [d[0] * PI / 180.0, d[1] * PI / 180.0, d[2]];
                forward_kinematics(self.session.model(), &mut self.sheet_ws, &q);
                let r = self.sheet_ws.rot[3];
                let p = self.sheet_ws.pos[3];
                self.dk = Some(DkResult {
                    pen: [p.x, p.y, p.z],
                    r03: [
                        [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
                        [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
                        [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
                    ],
                });
                self.pid_towards(q);
            }
            Button::IkGo => {
                let p = self.cells.ik;
                match self.scara.inverse(p[0], p[1], p[2], Elbow::Negative) {
                    Ok(q) => {
                        self.ik = Some(q);
                        self.pid_towards(q);
                    }
                    Err(e) => {
                        self.ik = None;
                        return Err(CellError::new(
                            Button::IkGo.id(),
                            format!("({}, {}, {}) m: {e}", p[0], p[1], p[2]),
                        ));
                    }
                }
            }
            Button::VoltStop => self.set_pids(false),
            Button::TorqueStop => {
                self.set_pids(false);
                if !self.id_on {
                    self.stop_inverse_dynamics();
                }
            }
            Button::VoltSet(j) => {
                self.set_pids(false);
                let mut pulse = [0.0; 3];
                pulse[j.index()] = self.cells.volt[j.index()];
                self.session.axis_voltage_pulse(&pulse);
            }
            Button::TorqueSet(j) => {
                self.set_pids(false);
                if !self.id_on {
                    let mut pulse = [0.0; 3];
                    pulse[j.index()] = self.cells.torque[j.index()];
                    self.session
                        .set_controller(Controller::Manual(Manual::pulse(
                            CommandKind::Torque,
                            &pulse,
                        )));
                }
            }
            Button::TraceClear => self.session.clear_trace(),
            Button::RotUpSet => self.set_rot_up(),
        }
        Ok(())
    }
}

impl Lab {
    /// ID off and the joint PIDs on, holding the joints where they are now, with no script
    /// torque (a front end's fallback when a controller of its own fails: the arm stays put,
    /// the ID button says the script is no longer in control, and the run goes on).
    pub fn hold_here(&mut self) {
        let q = self.session.q();
        let here = [q[0], q[1], q[2]];
        self.id_on = false;
        self.session.set_controller(script_idle());
        self.pid_towards(here);
    }

    /// Puts the sheet's own controller back into the session after a front end drove it with
    /// one of its own: computed torque (or phi only) while ID is on, no script torque while
    /// it is off (the joint PIDs, the engine's axis controllers, are left as they are).
    pub fn restore_controller(&mut self) {
        if self.id_on {
            self.start_inverse_dynamics();
        } else {
            self.session.set_controller(script_idle());
        }
    }
}
