// law: wrong
// mistake: gains-fixed
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: wn is a local constant, let wn = 5.0, copied from the sheet instead of read from s.wn, and the gains are computed from it.

fn control(s) {
    let wn = 5.0;
    let K0 = wn * wn * identity(s.n);
    let K1 = 2.0 * wn * identity(s.n);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
