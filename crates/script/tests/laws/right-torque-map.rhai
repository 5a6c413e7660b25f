// law: right
// Why: per-joint scalar gains with the power operator, wn ** 2, and the result returned as #{ torque: to_array(u) }.

fn control(s) {
    let aq = s.qdd_d;
    for i in 0..s.n {
        let k0 = s.wn[i] ** 2;
        let k1 = 2.0 * s.wn[i];
        aq[i] += k0 * (s.q_d[i] - s.q[i]) + k1 * (s.qd_d[i] - s.qd[i]);
    }
    let u = s.M * aq + s.C * s.qd + s.B * s.qd + s.phi;
    #{ torque: to_array(u) }
}
