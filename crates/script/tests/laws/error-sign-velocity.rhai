// law: wrong
// mistake: error-sign
// fails: 2c-set-point, 2d-overshoot, 2d-critical-damping, 3c-set-point, 3d-overshoot, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: only the velocity error is flipped, ed = qd - qd_d, while the position error is written q_d - q as in the guide.

fn control(s) {
    let e = s.q_d - s.q;
    let ed = s.qd - s.qd_d;
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * e + K1 * ed;
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
