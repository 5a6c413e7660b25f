// PD control plus gravity compensation: u = Kp (q_d - q) + Kd (qd_d - qd) + B qd + phi(q).
//
// Kp = M_kk(q0) wn^2 and Kd = 2 M_kk(q0) wn, from the diagonal of M at the first call (kept
// in s.memory), so that each joint alone, frozen there, would be critically damped at wn.
// B qd cancels the motors' back-EMF braking. The inertia coupling and its change with q are
// not compensated: that is what sets PD + gravity apart from computed torque.

fn control(s) {
    if !("m0" in s.memory) {
        s.memory.m0 = diag(s.M);
    }
    let n = len(s.q);
    let kp = zeros(n);
    let kd = zeros(n);
    for k in 0..n {
        kp[k] = s.memory.m0[k] * s.wn[k] * s.wn[k];
        kd[k] = 2.0 * s.memory.m0[k] * s.wn[k];
    }
    diag(kp) * (s.q_d - s.q) + diag(kd) * (s.qd_d - s.qd) + s.B * s.qd + s.phi
}
