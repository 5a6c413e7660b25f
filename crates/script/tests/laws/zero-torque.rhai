// law: wrong
// mistake: zero-torque
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: the starting point is handed in unchanged, returning zero torque on every joint.

fn control(s) {
    let u = zeros(s.n);
    u
}
