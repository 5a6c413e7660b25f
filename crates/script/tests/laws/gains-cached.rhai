// law: wrong
// mistake: gains-cached
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: the gains are computed once, at the first call, and kept in s.memory, so a new wn from Change Ref is never picked up.

fn control(s) {
    if !("K0" in s.memory) {
        s.memory.K0 = diag(s.wn) * diag(s.wn);
        s.memory.K1 = 2.0 * diag(s.wn);
    }
    let aq = s.qdd_d + s.memory.K0 * (s.q_d - s.q) + s.memory.K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
