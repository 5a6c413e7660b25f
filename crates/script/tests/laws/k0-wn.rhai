// law: wrong
// mistake: k0-wn
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: the stiffness is set to K0 = wn instead of wn^2, so each joint is overdamped and creeps to the set point.

fn control(s) {
    let K0 = diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
