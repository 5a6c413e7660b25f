// law: wrong
// mistake: gravity-orientation
// fails: 2c-set-point, 2d-overshoot, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the student ports IDPhiMatHorizontalSCARA and IDPhiMatVerticalSCARA by hand but swaps the branches of the Vertical test.

fn control(s) {
    let g = 9.8;
    let m1 = 0.2;
    let m2 = 0.2;
    let m3 = 0.1;
    let l1 = 0.6;
    let l2 = 0.4;
    let lc1 = 0.3;
    let lc2 = 0.2;
    let phi = zeros(3);
    if s.vertical {
        phi[2] = -g * m3;
    } else {
        let c1 = cos(s.q[0]);
        let c12 = cos(s.q[0] + s.q[1]);
        phi[0] = g * lc1 * c1 * m1 + g * (l1 * c1 + lc2 * c12) * m2 + g * (l1 * c1 + l2 * c12) * m3;
        phi[1] = g * lc2 * c12 * m2 + g * l2 * c12 * m3;
    }
    let K0 = diag(s.wn) * diag(s.wn);
    let K1 = 2.0 * diag(s.wn);
    let aq = s.qdd_d + K0 * (s.q_d - s.q) + K1 * (s.qd_d - s.qd);
    s.M * aq + s.C * s.qd + s.B * s.qd + phi
}
