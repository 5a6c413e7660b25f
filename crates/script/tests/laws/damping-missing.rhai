// law: wrong
// mistake: damping-missing
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the motors' viscous friction and back-EMF, B qd, is forgotten, u = M aq + C qd + phi, as in the textbook equation without motors (seed eq. 21).

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.phi
}
