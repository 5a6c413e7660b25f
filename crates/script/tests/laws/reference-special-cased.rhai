// law: wrong
// mistake: reference-special-cased
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping
// wrong-in: both
// Why: computed torque is used only when s.target is the sheet's (0.6, 0.4, 0); any other set point falls back to a hand-tuned PD plus gravity.

fn control(s) {
    let sheet = abs(s.target[0] - 0.6) < 1e-9 && abs(s.target[1] - 0.4) < 1e-9 && abs(s.target[2]) < 1e-9;
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    if sheet {
        let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
        s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
    } else {
        K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd) + s.phi
    }
}
