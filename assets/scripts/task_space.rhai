// Inverse dynamics with the outer loop in task space (seed section 5.5, eq. 45-46).
//
// aX = Xdd_d + Kp (X_d - X) + Kd (Xd_d - Xd) on the pen position, Kp = wn^2, Kd = 2 wn per axis
// (s.wn: one per axis x, y, z); aq = J^+ (aX - Jdot qd) with the damped pseudo-inverse
// J^+ = J^T (J J^T + lambda^2 I)^-1, whose damping turns on near a singularity (the arm
// stretched or folded): lambda^2 = 0.05^2 (1 - (sigma_min / 0.05)^2) when the smallest singular
// value sigma_min of J is below 0.05 m. Then the same inner loop as computed torque.

// The smallest eigenvalue of a symmetric 3x3 matrix whose third row and column are (0, 0, a)
// (J J^T of the SCARA: the pen axis moves only z), = sigma_min^2.
fn smallest_eigenvalue(a) {
    let half_trace = (a[0][0] + a[1][1]) / 2.0;
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let planar = half_trace - sqrt(max(half_trace * half_trace - det, 0.0));
    min(planar, a[2][2])
}

fn control(s) {
    let eps = 0.05;
    let lambda_max = 0.05;
    let J = jacobian(s.q);
    let x = DK(s.q).pen;
    let xd = J * s.qd;
    let jjt = J * transpose(J);
    let ratio2 = max(smallest_eigenvalue(jjt), 0.0) / (eps * eps);
    if ratio2 < 1.0 {
        jjt = jjt + lambda_max * lambda_max * (1.0 - ratio2) * identity(3);
    }
    let Kp = diag(s.wn) * diag(s.wn);
    let Kd = 2.0 * diag(s.wn);
    let aX = s.xdd_d + Kp * (s.x_d - x) + Kd * (s.xd_d - xd);
    let aq = transpose(J) * (inverse(jjt) * (aX - jdot_qd(s.q, s.qd)));
    s.M * aq + s.C * s.qd + s.B * s.qd + s.phi
}
