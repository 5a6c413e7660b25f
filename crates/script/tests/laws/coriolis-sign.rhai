// law: wrong
// mistake: coriolis-sign
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: C qd is moved to the other side of the equation once too often and subtracted, u = M aq - C qd + B qd + phi.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq - s.C * s.qd + s.B * s.qd + s.phi
}
