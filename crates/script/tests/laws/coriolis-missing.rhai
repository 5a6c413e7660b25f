// law: wrong
// mistake: coriolis-missing
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: the Coriolis and centrifugal term C qd is left out of the inner loop, u = M aq + B qd + phi, since it is zero at rest.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.B * s.qd + s.phi
}
