// law: right
// Why: the velocity terms are factored as (C + B) qd and the outer loop's gains kept as vectors, K0 and K1 made into matrices with diag only where used.

fn control(s) {
    let k0 = zeros(s.n);
    let k1 = zeros(s.n);
    for i in 0..s.n {
        k0[i] = s.wn[i] * s.wn[i];
        k1[i] = s.wn[i] + s.wn[i];
    }
    let aq = s.qdd_d + diag(k0) * (s.q_d - s.q) + diag(k1) * (s.qd_d - s.qd);
    s.M * aq + (s.C + s.B) * s.qd + s.phi
}
