// law: wrong
// mistake: k1-wn
// fails: 2d-overshoot, 2d-critical-damping, 3d-overshoot, 3d-critical-damping
// wrong-in: both
// Why: the derivative gain is set to K1 = wn instead of 2 wn, so each joint is underdamped (zeta = 0.5) and overshoots.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
