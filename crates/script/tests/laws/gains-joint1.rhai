// law: wrong
// mistake: gains-joint1
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: wn is read as one number, s.wn[0], and used for every joint, so joints 2 and 3 ignore their own wn.

fn control(s) {
    let w = s.wn[0];
    let K0 = w * w * identity(s.n);
    let K1 = 2.0 * w * identity(s.n);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
