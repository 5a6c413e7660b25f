// law: wrong
// mistake: error-sign
// fails: 2c-set-point, 2d-overshoot, 2d-critical-damping, 3c-set-point, 3d-overshoot, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: only the position error is flipped, e = q - q_d, while the velocity error is written qd_d - qd as in the guide.

fn control(s) {
    let e = s.q - s.q_d;
    let ed = s.qd_d - s.qd;
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * e + K1 * ed;
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
