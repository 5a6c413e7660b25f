//! The sheet's buttons, with SimTwo's meaning: ID on switches the joint PIDs off; Change Ref
//! re-reads wn and the set point; Zero, Up, Down and DK put the PIDs back on towards a joint
//! target; the manual [Set] buttons switch the PIDs off and give a one-period pulse.

use alloc::format;
use core::f64::consts::PI;

use super::cells::CellError;
use super::ids::Button;
use super::readouts::DkResult;
use super::{Lab, Mode};
use crate::algorithm::forward_kinematics;
use crate::algorithm::scara_ik::Elbow;
use crate::control::{CommandKind, Controller, Manual};

impl Lab {
    /// Presses a button. Only IK can be refused (an unreachable point); the error names it.
    pub fn press(&mut self, button: Button) -> Result<(), CellError> {
        match button {
            Button::IdToggle => {
                if self.mode == Mode::InverseDynamics {
                    self.pid_towards(self.setpoint_joints());
                } else {
                    self.read_reference();
                    self.inverse_dynamics_on();
                }
            }
            Button::ChangeRef => {
                self.read_reference();
                match self.mode {
                    Mode::InverseDynamics => self.inverse_dynamics_on(),
                    _ => self.pid_towards(self.setpoint_joints()),
                }
            }
            Button::Zero => self.pid_towards([0.0; 3]),
            Button::PenUp | Button::PenDown => {
                let mut target = self.pid_target;
                if self.mode != Mode::Pid {
                    let q = self.session.q();
                    target = [q[0], q[1], q[2]];
                }
                target[2] = if button == Button::PenUp {
                    self.cells.pen_up
                } else {
                    self.cells.pen_down
                };
                self.pid_towards(target);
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
                    Ok(q) => self.ik = Some(q),
                    Err(e) => {
                        self.ik = None;
                        return Err(CellError::new(
                            Button::IkGo.id(),
                            format!("({}, {}, {}) m: {e}", p[0], p[1], p[2]),
                        ));
                    }
                }
            }
            Button::VoltStop | Button::TorqueStop => {
                let kind = if button == Button::VoltStop {
                    CommandKind::Voltage
                } else {
                    CommandKind::Torque
                };
                self.mode = Mode::Manual;
                self.session
                    .set_controller(Controller::Manual(Manual::hold(kind, &[0.0; 3])));
            }
            Button::VoltSet(j) | Button::TorqueSet(j) => {
                let (kind, values) = if matches!(button, Button::VoltSet(_)) {
                    (CommandKind::Voltage, self.cells.volt)
                } else {
                    (CommandKind::Torque, self.cells.torque)
                };
                let mut pulse = [0.0; 3];
                pulse[j.index()] = values[j.index()];
                self.mode = Mode::Manual;
                self.session
                    .set_controller(Controller::Manual(Manual::pulse(kind, &pulse)));
            }
            Button::TraceClear => self.session.clear_trace(),
        }
        Ok(())
    }
}

impl Lab {
    /// The joint PIDs on, holding the joints where they are now (a front end's fallback when
    /// a controller of its own fails: the arm stays put and the run goes on).
    pub fn hold_here(&mut self) {
        let q = self.session.q();
        let here = [q[0], q[1], q[2]];
        self.pid_towards(here);
    }

    /// Puts the sheet's own controller for its mode back into the session (computed torque or
    /// gravity only with ID on, the PIDs towards their target, nothing new in manual mode),
    /// after a front end drove the session with a controller of its own.
    pub fn restore_controller(&mut self) {
        match self.mode {
            Mode::InverseDynamics => self.inverse_dynamics_on(),
            Mode::Pid => self.pid_towards(self.pid_target),
            Mode::Manual => {}
        }
    }
}
