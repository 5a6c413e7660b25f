// law: wrong
// mistake: gains-joint1
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: the gains are filled in a loop over the joints but the loop body indexes s.wn[0] instead of s.wn[i].

fn control(s) {
    let K0 = zeros(s.n, s.n);
    let K1 = zeros(s.n, s.n);
    for i in 0..s.n {
        K0[i][i] = s.wn[0] * s.wn[0];
        K1[i][i] = 2.0 * s.wn[0];
    }
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
