// law: wrong
// mistake: pd-gravity
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the outer loop's gains are used directly as torque gains, u = K0 e + K1 ed + phi with K0 = wn^2 and K1 = 2 wn, without M, C qd or B qd.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd) + s.phi
}
