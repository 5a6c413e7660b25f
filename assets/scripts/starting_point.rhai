// The lab's starting point: implement inverse dynamics in control(s) (guide steps 2 and 3).
// The whole contract (every field of s, every function, what s.memory keeps across Change
// Ref) is in the book's Control scripts chapter, docs/scripts.md; the lab's Pascal names
// (Mzeros, MGetV, RangeToMatrix, MatrixToRangeF, ...) beside idlab's in docs/crib-sheet.md.
// See your own values: print("aq = " + aq) writes to the console under the editor, and
// watch("aq", aq) shows aq in "Your values" and in the sheet's aq row (and in --csv).
// Beware: 7/10 is 0 (integer division): write 7.0/10.0; x ** 2 is a power, x ^ 2 is not.
//
// control(s) is called once per control period (s.dt, 40 ms by default, as SimTwo's script)
// and returns the joint torques for that period: a Vector (or an array of numbers) of
// (N m, N m, N), one per joint. Return #{ voltage: [v1, v2, v3] } instead to command the motor
// voltages, which then go through the motor model (limits, back-EMF) as the PIDs' do.
//
// What s holds (SI units, radians):
//   s.t, s.dt            time and control period, s
//   s.q, s.qd            measured joint positions and velocities (Vector)
//   s.q_d, s.qd_d, s.qdd_d   the reference: desired q and its first two derivatives
//   s.wn                 the sheet's natural frequency per joint, rad/s (Vector)
//   s.vertical           true for the vertical SCARA (gravity in the arm's plane)
//   s.target             the set point of the pen, m (s.xd_d, s.xdd_d: its rates)
//   s.pen                the measured pen position, m
//   s.M, s.C, s.B, s.phi the controller model's M(q), C(q, qd), B and phi(q) at the measured
//                        state: the terms of u = M aq + C qd + B qd + phi (seed eq. 24)
//   s.memory             a map kept from one call to the next: s.memory.e = ...;
//
// Vector and Matrix have + - * (matrix times vector or matrix, number times either), v[i],
// m[i][j], len, diag(v), transpose(m), inverse(m), dot, norm, vector(...), zeros(n),
// identity(n), and the guide's MAdd(a, b), MSub(a, b), MMult(a, b).
// The model: DK(q) (#{ pen, R03 }), IK(x, y, z), dynamics(q, qd) (#{ M, C, B, phi }).
//
// The guide's outer loop:  aq = -K0 q - K1 qd + r,  r = qdd_d + K0 q_d + K1 qd_d,
//                          K0 = diag(wn^2), K1 = diag(2 wn)
// and inner loop:          u = M(q) aq + C(q, qd) qd + B qd + phi(q)

fn control(s) {
    // ID: write the outer and the inner loop here; until then the arm gets no torque.
    let u = zeros(len(s.q));
    u
}
