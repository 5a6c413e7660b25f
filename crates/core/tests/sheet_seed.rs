//! The sheet against the seed's Control procedure (Appendix D.2, Listing 12), button by button:
//! each test names the seed's line it pins.
#![allow(clippy::unwrap_used)]

use std::f64::consts::FRAC_PI_2;

use idlab_core::control::pid_droop;
use idlab_core::control::CommandKind;
use idlab_core::lab::{Button, Cell, Lab, Mode, Switch, ROT_UP_KD, ROT_UP_KP};
use idlab_core::presets::{self, Orientation, PlantOptions};
use idlab_core::SessionConfig;

fn press(lab: &mut Lab, id: &str) {
    lab.press(id.parse::<Button>().unwrap()).unwrap();
}

fn set(lab: &mut Lab, id: &str, text: &str) {
    lab.set_cell(id.parse::<Cell>().unwrap(), text).unwrap();
}

/// K = Km / R, volts to torque, of the lab's motors.
fn volt_gain() -> f64 {
    let m = idlab_core::Motor::SIMTWO;
    m.km / m.resistance
}

#[test]
fn id_off_gives_the_arm_back_to_the_pids_and_their_old_reference_q_0() {
    // `if InvDynON then begin InvDynON := false; SetJointsControllerState(true); end`: the
    // PIDs resume with the references they had, q = 0 at the start.
    let mut lab = Lab::new();
    press(&mut lab, "id-toggle");
    assert!(lab.id_on() && !lab.pids_on());
    lab.advance(5.0).unwrap();
    let pen = lab.readouts().pen;
    assert!(
        (pen[0] - 0.6).abs() < 0.02 && (pen[1] - 0.4).abs() < 0.02,
        "{pen:?}"
    );
    press(&mut lab, "id-toggle");
    assert!(!lab.id_on() && lab.pids_on());
    assert_eq!(lab.pid_target(), [0.0; 3], "the old references");
    lab.advance(5.0).unwrap();
    let q = lab.session().q();
    // Within the PIDs' friction band Fc / (Kp K) of q = 0 (horizontal: no gravity on them).
    for k in 0..2 {
        let band = 0.03 / (presets_kp(k) * volt_gain());
        assert!(q[k].abs() < 1.5 * band, "joint {} at {} rad", k + 1, q[k]);
    }
}

fn presets_kp(k: usize) -> f64 {
    idlab_core::control::SIMTWO_KP[k]
}

#[test]
fn ik_drives_the_arm_to_the_point_with_the_pids() {
    // `SetJointsControllerState(true); ReqJoints := IK3(XYZ); SetValuesJoints(ReqJoints)`.
    let mut lab = Lab::new();
    press(&mut lab, "ik-go");
    assert_eq!(lab.mode(), Mode::Pid);
    lab.advance(6.0).unwrap();
    let pen = lab.readouts().pen;
    let (dx, dy) = (pen[0] - 0.6, pen[1] - 0.2);
    assert!(dx.hypot(dy) < 0.002, "pen at {pen:?}");
    // The pen axis sags under gravity by the PID's fixed point m3 g / (Kp3 K) (horizontal:
    // the pen axis is vertical), no more than Fc / (Kp3 K) away.
    let k3 = presets_kp(2) * volt_gain();
    let sag = 0.1 * presets::G_ENGINE / k3;
    assert!(
        (-pen[2] - sag).abs() < 0.03 / k3 * 1.01,
        "z {} vs {}",
        pen[2],
        -sag
    );
    // An unreachable point is refused with the reason (SimTwo gave NaN), and nothing moves.
    set(&mut lab, "ik-x", "1.5");
    let before = lab.pid_target();
    let e = lab.press(Button::IkGo).unwrap_err();
    assert!(e.message.contains("out of reach"), "{e}");
    assert_eq!(lab.pid_target(), before);
}

#[test]
fn change_ref_with_id_off_changes_nothing() {
    // `if InvDynON AND RCButtonPressed(10, 9)`.
    let mut lab = Lab::new();
    set(&mut lab, "setpoint-x", "0.5");
    set(&mut lab, "wn-1", "9");
    let mut pressed = lab.clone();
    press(&mut pressed, "change-ref");
    assert_eq!(pressed.active(), lab.active());
    assert_eq!(pressed.mode(), lab.mode());
    lab.advance(1.0).unwrap();
    pressed.advance(1.0).unwrap();
    assert_eq!(pressed.session().q(), lab.session().q());
    // With ID on it re-reads them.
    press(&mut pressed, "id-toggle");
    set(&mut pressed, "wn-1", "7");
    press(&mut pressed, "change-ref");
    assert_eq!(pressed.active().wn[0], 7.0);
}

#[test]
fn the_first_pid_sample_after_a_set_point_step_puts_joint_2_at_the_24_v_limit() {
    // CalcPID keeps ek_1: the step from q = 0 to IK's q2 = -104.5 deg gives
    // Kp e + Kd (e - 0) = (4 + 50) (-1.82) V, clamped to -24 V.
    let mut lab = Lab::new();
    press(&mut lab, "ik-go");
    let q2 = lab.pid_target()[1];
    let unclamped = (presets_kp(1) + idlab_core::control::SIMTWO_KD[1]) * q2;
    assert!(unclamped < -24.0, "{unclamped}");
    lab.advance(0.001).unwrap();
    assert_eq!(lab.readouts().voltage[1], -24.0);
    // idlab's option (critically damped Kd for a textbook derivative: 0 on joint 2) does not
    // kick: its first voltage is Kp e.
    let mut option = Lab::new();
    option
        .set_switch(Switch::PidCriticallyDamped, true)
        .unwrap();
    press(&mut option, "ik-go");
    option.advance(0.001).unwrap();
    let v = option.readouts().voltage[1];
    assert!((v - presets_kp(1) * q2).abs() < 1e-9, "{v}");
}

#[test]
fn zero_up_down_dk_and_ik_while_id_is_on_add_the_pids_to_id() {
    // Zero: `SetJointsControllerState(true); SetValuesJoints(MZeros(3,1))`, InvDynON stays:
    // the PIDs' voltage and ID's torque act together and the sheet still says ON.
    let mut lab = Lab::new();
    press(&mut lab, "id-toggle");
    lab.advance(2.0).unwrap();
    for id in ["zero", "pen-up", "pen-down", "dk-go", "ik-go"] {
        press(&mut lab, id);
        assert!(lab.id_on() && lab.pids_on(), "{id}");
        assert_eq!(lab.mode(), Mode::InverseDynamics);
    }
    lab.advance(0.2).unwrap();
    let r = lab.readouts();
    assert!(r.id_on);
    assert_eq!(lab.session().command().kind, CommandKind::Torque);
    assert!(r.voltage.iter().any(|v| v.abs() > 0.1), "{:?}", r.voltage);
    // Up after ID (on, then off): only the pen axis's reference changes; joints 1 and 2 keep
    // theirs (IK's, the last SetValuesJoints).
    let ik = lab.pid_target();
    press(&mut lab, "id-toggle");
    press(&mut lab, "pen-up");
    let t = lab.pid_target();
    assert_eq!((t[0], t[1]), (ik[0], ik[1]));
    assert_eq!(t[2], presets::PEN_UP_M);
}

#[test]
fn the_sheet_writes_r_aq_u_error_and_the_matrices_only_while_id_is_on() {
    let mut lab = Lab::new();
    lab.advance(0.5).unwrap();
    let off = lab.readouts();
    assert_eq!((off.r, off.u, off.error), ([0.0; 3], [0.0; 3], [0.0; 3]));
    assert_eq!(off.m, [[0.0; 3]; 3]);
    press(&mut lab, "id-toggle");
    lab.advance(1.0).unwrap();
    let on = lab.readouts();
    assert!(on.m[0][0] > 0.1 && on.u.iter().any(|u| *u != 0.0));
    press(&mut lab, "id-toggle");
    lab.advance(2.0).unwrap();
    let after = lab.readouts();
    assert_eq!((after.r, after.aq), (on.r, on.aq), "kept as ID left them");
    assert_eq!((after.m, after.phi), (on.m, on.phi));
    assert_ne!(after.q, on.q, "while q is live");
}

#[test]
fn rot_up_turns_robot_and_table_through_its_pid_and_the_plants_gravity_with_them() {
    let mut lab = Lab::new();
    set(&mut lab, "rotup", "90");
    assert_eq!(lab.rot_up_rad(), 0.0, "the cell alone does nothing");
    press(&mut lab, "rotup-set");
    // The hinge's first PID sample: Kp e + Kd (e - 0) = 220 * pi/2 V, clamped to 24 V.
    let step = lab.rot_up_reference_rad() - lab.rot_up_rad();
    assert_eq!(step, FRAC_PI_2);
    assert!((ROT_UP_KP + ROT_UP_KD) * step > 24.0);
    lab.advance(0.001).unwrap();
    let base = lab.session().turning_base().unwrap();
    assert_eq!(base.motor().voltage, 24.0);
    // A transient, not a switch: a twentieth of a second in, not halfway yet; then there.
    lab.advance(0.049).unwrap();
    let early = lab.rot_up_rad();
    assert!(early > 0.0 && early < FRAC_PI_2 / 2.0, "{early}");
    lab.advance(4.0).unwrap();
    assert!(
        (lab.rot_up_rad() - FRAC_PI_2).abs() < 1e-3,
        "{}",
        lab.rot_up_rad()
    );
    // The turned gravity acts on the arm: the PIDs (towards q = 0) now droop by the vertical
    // plant's fixed point e = phi(q_d - e) / (Kp K).
    lab.advance(6.0).unwrap();
    let vertical = presets::scara_plant(Orientation::Vertical, PlantOptions::default()).unwrap();
    let e = pid_droop(&vertical, &[0.0; 3], &idlab_core::control::SIMTWO_KP);
    let q = lab.session().q();
    for k in 0..2 {
        let band = 0.03 / (presets_kp(k) * volt_gain());
        assert!(
            (-q[k] - e[k]).abs() < 1.5 * band + 0.02 * e[k].abs(),
            "joint {}: {} vs fixed point {}",
            k + 1,
            -q[k],
            e[k]
        );
    }
    // phi follows the Vertical cell only: ID's phi is still the horizontal one, and the sheet
    // flags the mismatch but lets it run.
    press(&mut lab, "id-toggle");
    lab.advance(0.04).unwrap();
    let r = lab.readouts();
    assert!(r.phi_mismatch);
    assert_eq!((r.phi[0], r.phi[1]), (0.0, 0.0));
    lab.set_switch(Switch::Vertical, true).unwrap();
    lab.advance(0.04).unwrap();
    let r = lab.readouts();
    assert!(!r.phi_mismatch && r.phi[0] > 1.0, "{:?}", r.phi);
}

#[test]
fn the_hinge_at_its_stop_leaves_the_arm_the_vertical_robots_dynamics() {
    // On RotUp's 90 deg stop the chain hinge + arm is the vertical SCARA: ID with the vertical
    // phi and an exact model brings the errors below a tenth of a degree.
    let options = PlantOptions {
        coulomb: false,
        ..PlantOptions::default()
    };
    let mut lab =
        Lab::configured(Orientation::Vertical, options, SessionConfig::default()).unwrap();
    press(&mut lab, "id-toggle");
    lab.advance(8.0).unwrap();
    let e = lab.readouts().error;
    assert!(e[0].abs() < 0.1 && e[1].abs() < 0.1, "{e:?}");
}
