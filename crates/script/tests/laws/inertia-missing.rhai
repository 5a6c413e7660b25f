// law: wrong
// mistake: inertia-missing
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the outer loop's aq is added to the inner loop as if it were a torque, u = aq + C qd + B qd + phi, so M(q) never multiplies it.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    aq + s.C * s.qd + s.B * s.qd + s.phi
}
