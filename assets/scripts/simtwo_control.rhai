// The lab's SimTwo Control procedure (the seed's Appendix D, the inverse-dynamics part; guide
// steps 2 and 3), line for line in the lab's style: its names (Mzeros, MGetV, MSetV, MAdd,
// MSub, MMult, RangeToMatrix, GetRCValue, MatrixToRangeF) and its shapes (vectors as 3 x 1
// matrices). It gives the built-in computed-torque controller's run to 1e-9.
//
// docs/crib-sheet.md gives each Pascal construct and SimTwo function with its idlab form,
// docs/scripts.md the whole contract. What differs from the Pascal, and why:
// - `:=` is `=` (`let` for a new name); a string is "..." ('...' is one character in Rhai);
//   `=` in a condition is `==`; `begin ... end` is `{ ... }`.
// - Rhai's functions see no globals and no top-level constants: the lab's constants are
//   written in the functions that use them, its global matrices are made in control.
// - GetAxisPos(0, iJ1Axis) and GetAxisSpeed(0, iJ1Axis) are s.q[0] and s.qd[0].
// - The sheet's ID button (10,7) and Change Ref (10,9) are the page's #id-toggle and
//   #change-ref: control(s) runs only while ID is on (InvDynON), and SetIDParameters runs at
//   every call, so that a new wn is taken at the next call, as SimTwo re-read it on Change Ref.
// - IDMMat and IDCMat are idlab's model, dynamics(q, qd): the same M and C as the lab's closed
//   forms (the guide's step 1 reads them in the Equations panel). IDBMat and the two phi
//   functions are the lab's closed forms for the lab's SCARA (the vertical one with l_1 and
//   l_2 where the printed listing slips to lc_1 and lc_2, as the lab's scene has it).
// - SetTorque(U_mat) is control's result: the joint torques.
// - The sheet's other buttons (pen, Zero, DK, IK, voltage and torque pulses) are the page's
//   own controls; the error cells (20..22, 8) are its #error-1..3.
// - MatrixToRangeF(16, 8/9/10, ...) shows r, aq and u in the page's sheet (#vec-r, #vec-aq,
//   #vec-u) marked as the script's, and --csv logs them; the format is accepted and ignored.

// Inverse Dynamics (ID)
// - set inverse dynamics parameters
fn SetIDParameters() {
    // wn
    let W_mat = RangeToMatrix(12, 10, 3, 1);
    // K0 = wn ^ 2
    let K0_mat = Mzeros(3, 3);
    MSetV(K0_mat, 0, 0, MGetV(W_mat, 0, 0) * MGetV(W_mat, 0, 0));
    MSetV(K0_mat, 1, 1, MGetV(W_mat, 1, 0) * MGetV(W_mat, 1, 0));
    MSetV(K0_mat, 2, 2, MGetV(W_mat, 2, 0) * MGetV(W_mat, 2, 0));
    // K1 = 2 * wn
    let K1_mat = Mzeros(3, 3);
    MSetV(K1_mat, 0, 0, 2 * MGetV(W_mat, 0, 0));
    MSetV(K1_mat, 1, 1, 2 * MGetV(W_mat, 1, 0));
    MSetV(K1_mat, 2, 2, 2 * MGetV(W_mat, 2, 0));
    #{ K0_mat: K0_mat, K1_mat: K1_mat }
}

// - inertia matrix (M = D + Jm): the controller's model
fn IDMMat(_Q) {
    dynamics(_Q, Mzeros(3, 1)).M
}

// - Coriolis and centrifugal matrix: the controller's model
fn IDCMat(_Q, _Qd1) {
    dynamics(_Q, _Qd1).C
}

// - Diagonal matrix B
fn IDBMat() {
    let bm_1 = 0.10; let bm_2 = 0.10; let bm_3 = 0.10;    // viscous constant
    let km_1 = 0.56; let km_2 = 0.56; let km_3 = 0.56;    // torque constant
    let ri_1 = 0.12; let ri_2 = 0.12; let ri_3 = 0.12;    // internal resistance
    let result = Mzeros(3, 3);
    MSetV(result, 0, 0, bm_1 + km_1 * km_1 / ri_1);
    MSetV(result, 1, 1, bm_2 + km_2 * km_2 / ri_2);
    MSetV(result, 2, 2, bm_3 + km_3 * km_3 / ri_3);
    result
}

// - gravity influence (Phi matrix)
fn IDPhiMatHorizontalSCARA(_Q) {
    let gacc = 9.8;
    let m_3 = 0.1;
    let result = Mzeros(3, 1);
    MSetV(result, 2, 0, -gacc * m_3);
    result
}

fn IDPhiMatVerticalSCARA(_Q) {
    let gacc = 9.8;
    let l_1 = 0.6;   let l_2 = 0.4;                     // length
    let m_1 = 0.2;   let m_2 = 0.2;   let m_3 = 0.1;    // mass
    let lc_1 = l_1 / 2.0; let lc_2 = l_2 / 2.0;         // length to center of mass
    let q1_ = MGetV(_Q, 0, 0);
    let q2_ = MGetV(_Q, 1, 0);
    let cq1 = cos(q1_);
    let cq1pq2 = cos(q1_ + q2_);

    let result = Mzeros(3, 1);
    MSetV(result, 0, 0, gacc * lc_1 * cq1 * m_1 +
                gacc * l_1 * cq1 * m_2 + gacc * lc_2 * cq1pq2 * m_2 +
                gacc * l_1 * cq1 * m_3 + gacc * l_2 * cq1pq2 * m_3);
    MSetV(result, 1, 0, gacc * lc_2 * cq1pq2 * m_2 +
                gacc * l_2 * cq1pq2 * m_3);
    MSetV(result, 2, 0, 0);
    result
}

// Inverse kinematics: idlab's IK(x, y, z), the lab's closed form with its reachability
// checked, on the reference's arm solution (the lab's: q2 <= 0)
fn IK3(XYZ) {
    let q = IK(MGetV(XYZ, 0, 0), MGetV(XYZ, 1, 0), MGetV(XYZ, 2, 0));
    let result = Mzeros(3, 1);
    MSetV(result, 0, 0, q[0]);
    MSetV(result, 1, 0, q[1]);
    MSetV(result, 2, 0, q[2]);
    result
}

// Main Control Cycle: this procedure is called periodically
// (s.dt, 40 ms by default, as SimTwo's ScriptPeriod)
fn control(s) {
    // Initialization
    // - joint position
    let Q_meas = Mzeros(3, 1);
    MSetV(Q_meas, 0, 0, s.q[0]);     // GetAxisPos(0, iJ1Axis)
    MSetV(Q_meas, 1, 0, s.q[1]);     // GetAxisPos(0, iJ2Axis)
    MSetV(Q_meas, 2, 0, s.q[2]);     // GetAxisPos(0, iZAxis)
    // - joint speed
    let Qd1_meas = Mzeros(3, 1);
    MSetV(Qd1_meas, 0, 0, s.qd[0]);  // GetAxisSpeed(0, iJ1Axis)
    MSetV(Qd1_meas, 1, 0, s.qd[1]);  // GetAxisSpeed(0, iJ2Axis)
    MSetV(Qd1_meas, 2, 0, s.qd[2]);  // GetAxisSpeed(0, iZAxis)

    // Inverse Dynamics: ID on (and Change Ref)
    let ID = SetIDParameters();
    let K0_mat = ID.K0_mat;
    let K1_mat = ID.K1_mat;
    // Requested set point
    let XYZ_desir = RangeToMatrix(12, 9, 3, 1);
    let Q_desir = IK3(XYZ_desir);
    let Qd1_desir = Mzeros(3, 1);
    let Qd2_desir = Mzeros(3, 1);

    let M_mat = IDMMat(Q_meas);
    let C_mat = IDCMat(Q_meas, Qd1_meas);
    let B_mat = IDBMat();
    let Phi_mat = if GetRCValue(10, 2) == 0 {
        IDPhiMatHorizontalSCARA(Q_meas)
    } else {
        IDPhiMatVerticalSCARA(Q_meas)
    };
    MatrixToRangeF(24, 7, M_mat, "%.3f");
    MatrixToRangeF(28, 7, C_mat, "%.3f");
    MatrixToRangeF(32, 7, B_mat, "%.3f");
    MatrixToRangeF(24, 10, Phi_mat, "%.3f");

    // Outer loop
    // - reference
    let R_mat = Qd2_desir;
    R_mat = MAdd(R_mat, MMult(K1_mat, Qd1_desir));
    R_mat = MAdd(R_mat, MMult(K0_mat, Q_desir));
    // - output
    let Aq_mat = R_mat;
    Aq_mat = MSub(Aq_mat, MMult(K0_mat, Q_meas));
    Aq_mat = MSub(Aq_mat, MMult(K1_mat, Qd1_meas));
    MatrixToRangeF(16, 8, R_mat, "%.3f");
    MatrixToRangeF(16, 9, Aq_mat, "%.3f");

    // Inner loop - torque computation
    let U_mat = MZeros(3, 1);
    U_mat = MAdd(U_mat, MMult(M_mat, Aq_mat));
    U_mat = MAdd(U_mat, MMult(C_mat, Qd1_meas));
    U_mat = MAdd(U_mat, MMult(B_mat, Qd1_meas));
    U_mat = MAdd(U_mat, Phi_mat);
    MatrixToRangeF(16, 10, U_mat, "%.3f");

    // SetTorque(U_mat)
    U_mat
}
