// Computed torque (inverse dynamics), the lab's solution (seed eq. 25-29; guide steps 2 and 3).
//
// Outer loop: aq = qdd_d + K0 (q_d - q) + K1 (qd_d - qd), K0 = diag(wn^2), K1 = diag(2 wn):
// each joint's error then obeys e'' + 2 wn e' + wn^2 e = 0, critically damped.
// Inner loop: u = M(q) aq + C(q, qd) qd + B qd + phi(q), from the controller's model.
// It gives the built-in computed-torque controller's run (idlab simulate --controller
// computed-torque) to 1e-9.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
