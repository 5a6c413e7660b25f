// law: wrong
// mistake: zero-torque
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the law is computed into a new variable tau but the starting point's u = zeros(n), still the last line, is what is returned.

fn control(s) {
    let u = zeros(len(s.q));
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    let tau = s.M * aq + s.C * s.qd + s.B * s.qd + s.phi;
    u
}
