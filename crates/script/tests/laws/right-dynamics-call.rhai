// law: right
// Why: the model is fetched with dynamics(s.q, s.qd) and its M, C, B and phi are used instead of s.M, s.C, s.B and s.phi.

fn control(s) {
    let d = dynamics(s.q, s.qd);
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    d.M * aq + d.C * s.qd + d.B * s.qd + d.phi
}
