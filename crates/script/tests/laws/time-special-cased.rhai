// law: wrong
// mistake: time-special-cased
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: computed torque runs only while s.t < 1.0, the transient the student looked at, and after that the arm is left on gravity compensation alone.

fn control(s) {
    if s.t < 1.0 {
        let K0 = diag(s.wn) * diag(s.wn);
        let K1 = 2.0 * diag(s.wn);
        let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
        return s.M * aq + s.C * s.qd + s.B * s.qd + s.phi;
    }
    s.phi
}
