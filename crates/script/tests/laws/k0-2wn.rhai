// law: wrong
// mistake: k0-2wn
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: both gains are copied from the same line, K0 = K1 = 2 wn, so K0 is 2 wn instead of wn^2 and the joints are overdamped.

fn control(s) {
    let K0 = 2.0 * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
