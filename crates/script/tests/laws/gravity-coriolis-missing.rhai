// law: wrong
// mistake: gravity-missing
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: both C qd and phi are dropped, u = M aq + B qd; the missing phi (the arm sags off the set point) dominates the small Coriolis error.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.B * s.qd
}
