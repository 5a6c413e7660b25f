// law: right
// Why: the guide's r form, aq = -K0 q - K1 qd + r with r = qdd_d + K0 q_d + K1 qd_d, the reference terms gathered in r first.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let r = s.qdd_d + K0 * s.q_d + K1 * s.qd_d;
    let aq = -(K0 * s.q) - K1 * s.qd + r;
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
