// law: wrong
// mistake: gravity-missing
// fails: 2c-set-point, 2d-critical-damping
// wrong-in: horizontal
// Why: the student thinks a horizontal SCARA feels no gravity and adds phi only when s.vertical, forgetting the pen axis's weight.

fn control(s) {
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    let u = s.M * aq + s.C * s.qd + s.B * s.qd;
    if s.vertical {
        u = u + s.phi;
    }
    u
}
