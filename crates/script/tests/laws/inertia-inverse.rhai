// law: wrong
// mistake: inertia-inverse
// fails: 2c-set-point, 2d-overshoot, 2d-critical-damping, 3c-set-point, 3d-overshoot, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the student remembers that the inertia "undoes" the arm's dynamics and multiplies aq by inverse(M) instead of M.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    inverse(s.M) * aq + s.C * s.qd + s.B * s.qd + s.phi
}
