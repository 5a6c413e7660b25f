// law: wrong
// mistake: outer-loop-missing
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: only the inner loop's velocity and gravity terms are written, u = C qd + B qd + phi, and the M aq term with the errors is never added.

fn control(s) {
    s.C * s.qd + s.B * s.qd + s.phi
}
