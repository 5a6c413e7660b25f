// law: right
// Why: the gains are cached in s.memory but recomputed whenever s.wn differs from the wn they were computed from, so Change Ref's new wn is picked up.

fn control(s) {
    if !("wn" in s.memory) || s.memory.wn != s.wn {
        s.memory.wn = s.wn;
        s.memory.K0 = diag(s.wn) * diag(s.wn);
        s.memory.K1 = 2.0 * diag(s.wn);
    }
    let aq = s.qdd_d + s.memory.K0 * (s.q_d - s.q) + s.memory.K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
