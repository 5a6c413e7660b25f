// law: wrong
// mistake: gravity-missing
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: phi is left out of the inner loop, u = M aq + C qd + B qd, as if the outer loop's stiffness would hold the arm up by itself.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd
}
