// law: wrong
// mistake: k1-zero
// fails: 2c-set-point, 2d-overshoot, 2d-critical-damping, 3c-set-point, 3d-overshoot, 3d-critical-damping
// wrong-in: both
// Why: the damping ratio is written as a fraction, zeta = 7/10, which Rhai computes as the integer 0, so K1 = 2 zeta wn is zero and the joints oscillate.

fn control(s) {
    let zeta = 7/10;
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * zeta * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
