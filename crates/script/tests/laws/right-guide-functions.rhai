// law: right
// Why: written with the guide's Pascal names only, MAdd, MSub and MMult, as the SimTwo listing builds U_mat.

fn control(s) {
    let K0 = MMult(diag(s.wn), diag(s.wn));
    let K1 = MMult(2.0, diag(s.wn));
    let e = MSub(s.q_d, s.q);
    let ed = MSub(s.qd_d, s.qd);
    let aq = MAdd(s.qdd_d, MAdd(MMult(K0, e), MMult(K1, ed)));
    let u = MMult(s.M, aq);
    u = MAdd(u, MMult(s.C, s.qd));
    u = MAdd(u, MMult(s.B, s.qd));
    u = MAdd(u, s.phi);
    u
}
