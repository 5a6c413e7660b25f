// law: wrong
// mistake: coriolis-transposed
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: the student reads C's (k, j) element of the seed's eq. 22 as row j, column k and uses transpose(C) qd.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + transpose(s.C) * s.qd + s.B * s.qd + s.phi
}
