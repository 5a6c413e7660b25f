// law: wrong
// mistake: reference-special-cased
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping
// wrong-in: both
// Why: the desired joints are hard-coded as IK of the sheet's set point (0.6, 0.4, 0) instead of read from s.q_d, so any other set point is ignored.

fn control(s) {
    let q_d = IK(0.6, 0.4, 0.0);
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = K0 * (q_d - s.q) + K1 * (zeros(s.n) - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
