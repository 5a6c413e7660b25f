// law: right
// Why: the operator form with the errors and gains named first, e = q_d - q and ed = qd_d - qd, then u = M aq + C qd + B qd + phi.

fn control(s) {
    let e = s.q_d - s.q;
    let ed = s.qd_d - s.qd;
    let W = diag(s.wn);
    let K0 = W * W;
    let K1 = 2.0 * W;
    let aq = s.qdd_d + K0 * e + K1 * ed;
    let u = s.M * aq + s.C * s.qd + s.B * s.qd + s.phi;
    u
}
