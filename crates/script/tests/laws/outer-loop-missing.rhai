// law: wrong
// mistake: outer-loop-missing
// fails: 2c-set-point, 2d-critical-damping, 3c-set-point, 3d-critical-damping, 3e-beats-pid
// wrong-in: both
// Why: step 4's gravity compensation is handed in as the inverse-dynamics law, u = phi, with no outer loop to pull the arm to the reference.

fn control(s) {
    s.phi
}
