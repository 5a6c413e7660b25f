// law: wrong
// mistake: pd-gravity
// fails: 2d-critical-damping, 3d-critical-damping
// wrong-in: both
// Why: each joint gets its own PD, gains M_kk wn^2 and 2 M_kk wn from the diagonal of M at the start, plus B qd and phi, with no inertia coupling.

fn control(s) {
    if !("mkk" in s.memory) {
        s.memory.mkk = diag(s.M);
    }
    let u = s.B * s.qd + s.phi;
    for k in 0..s.n {
        let m = s.memory.mkk[k];
        let w = s.wn[k];
        u[k] += m * w * w * (s.q_d[k] - s.q[k]) + 2.0 * m * w * (s.qd_d[k] - s.qd[k]);
    }
    u
}
