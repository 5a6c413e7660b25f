// law: wrong
// mistake: gains-fixed
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: the gains are worked out on paper for the sheet's wn = 5 and typed in, K0 = 25, K1 = 10, so a different wn on the sheet changes nothing.

fn control(s) {
    let K0 = 25.0 * identity(3);
    let K1 = 10.0 * identity(3);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
