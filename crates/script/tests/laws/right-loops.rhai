// law: right
// Why: every product is written out element by element in for loops over 0..s.n with v[i] and m[i][j] indexing.

fn control(s) {
    let n = s.n;
    let aq = zeros(n);
    for i in 0..n {
        let w = s.wn[i];
        aq[i] = s.qdd_d[i] + w * w * (s.q_d[i] - s.q[i]) + 2.0 * w * (s.qd_d[i] - s.qd[i]);
    }
    let u = zeros(n);
    for i in 0..n {
        let sum = 0.0;
        for j in 0..n {
            sum += s.M[i][j] * aq[j] + s.C[i][j] * s.qd[j] + s.B[i][j] * s.qd[j];
        }
        u[i] = sum + s.phi[i];
    }
    u
}
