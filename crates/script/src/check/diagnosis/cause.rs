//! The mistakes the grader names: a stable id each, and what to check in the guide's terms.

/// A mistake the grader can name. Each has a stable id (the corpus' `mistake:` names it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Cause {
    /// The law commands no torque.
    ZeroTorque,
    /// The outer loop's aq is missing (u = phi, or without M aq).
    OuterLoopMissing,
    /// phi left out.
    GravityMissing,
    /// phi with its sign flipped.
    GravitySign,
    /// The other orientation's phi.
    GravityOrientation,
    /// M left out (u = aq + ...).
    InertiaMissing,
    /// M^-1 instead of M.
    InertiaInverse,
    /// C qd left out.
    CoriolisMissing,
    /// C qd with its sign flipped.
    CoriolisSign,
    /// C^T qd instead of C qd.
    CoriolisTransposed,
    /// B qd left out.
    DampingMissing,
    /// B qd with its sign flipped.
    DampingSign,
    /// The error's sign flipped (q - q_d).
    ErrorSign,
    /// K1 = wn instead of 2 wn.
    K1Wn,
    /// K1 = 0 (a damping ratio written 7/10, integer 0).
    K1Zero,
    /// K0 = wn instead of wn^2.
    K0Wn,
    /// K0 = 2 wn instead of wn^2.
    K02Wn,
    /// Other gains than K0 = wn^2, K1 = 2 wn.
    GainsOther,
    /// Gains that do not follow `s.wn` (hard-coded for wn = 5).
    GainsFixed,
    /// Joint 1's wn used for every joint.
    GainsJoint1,
    /// Gains (or the set point) kept from the first call: Change Ref is ignored.
    GainsCached,
    /// PD plus gravity: no M, no C.
    PdGravity,
    /// Right only at the sheet's set point and wn.
    ReferenceSpecialCased,
    /// Right only before (or after) some time.
    TimeSpecialCased,
    /// Step 4: the gravity-only law still pulls the arm back to a reference.
    PullsBack,
}

impl Cause {
    /// The stable id.
    pub fn id(self) -> &'static str {
        use Cause::*;
        match self {
            ZeroTorque => "zero-torque",
            OuterLoopMissing => "outer-loop-missing",
            GravityMissing => "gravity-missing",
            GravitySign => "gravity-sign",
            GravityOrientation => "gravity-orientation",
            InertiaMissing => "inertia-missing",
            InertiaInverse => "inertia-inverse",
            CoriolisMissing => "coriolis-missing",
            CoriolisSign => "coriolis-sign",
            CoriolisTransposed => "coriolis-transposed",
            DampingMissing => "damping-missing",
            DampingSign => "damping-sign",
            ErrorSign => "error-sign",
            K1Wn => "k1-wn",
            K1Zero => "k1-zero",
            K0Wn => "k0-wn",
            K02Wn => "k0-2wn",
            GainsOther => "gains-other",
            GainsFixed => "gains-fixed",
            GainsJoint1 => "gains-joint1",
            GainsCached => "gains-cached",
            PdGravity => "pd-gravity",
            ReferenceSpecialCased => "reference-special-cased",
            TimeSpecialCased => "time-special-cased",
            PullsBack => "pulls-back",
        }
    }

    /// What to check, in the guide's terms.
    pub fn advice(self) -> &'static str {
        use Cause::*;
        match self {
            ZeroTorque => "your law commands no torque: write the outer loop aq and the inner loop u = M aq + C qd + B qd + phi, and return u",
            OuterLoopMissing => "the arm is not driven to its set point: the outer loop's aq = qdd_d + K0 (q_d - q) + K1 (qd_d - qd) is missing from u = M aq + C qd + B qd + phi",
            GravityMissing => "gravity is not compensated: phi is missing from u = M aq + C qd + B qd + phi",
            GravitySign => "gravity is pushed the wrong way: phi's sign is flipped; u = M aq + C qd + B qd + phi adds phi",
            GravityOrientation => "the law uses the other orientation's phi: check s.vertical (or use s.phi, which the Vertical cell picks)",
            InertiaMissing => "the joints do not respond at their wn: the inertia M must multiply aq (u = M aq + ..., not aq + ...)",
            InertiaInverse => "the joints do not respond at their wn: u = M aq + ... multiplies aq by M itself, not by inverse(M)",
            CoriolisMissing => "the joints drift off the ideal curve while they move together: C qd is missing from u = M aq + C qd + B qd + phi",
            CoriolisSign => "the joints drift off the ideal curve while they move together: C qd's sign is flipped",
            CoriolisTransposed => "the joints drift off the ideal curve while they move together: C multiplies qd as C qd, not transpose(C) qd",
            DampingMissing => "the motors' back-EMF brakes the joints (overdamped, slow): B qd is missing from u = M aq + C qd + B qd + phi",
            DampingSign => "the joints are braked twice over: B qd's sign is flipped",
            ErrorSign => "the error's sign is flipped: the outer loop uses q_d - q and qd_d - qd (desired minus measured)",
            K1Wn => "the response overshoots: K1 = wn gives a damping ratio of 0.5; K1 should be 2 wn",
            K1Zero => "the response is not damped: K1 is 0 (is a damping ratio written 7/10? That is 0 in integer arithmetic; write 7.0/10.0); for critical damping K1 = 2 wn",
            K0Wn => "the response is slow and overdamped: K0 = wn; K0 should be wn^2 (wn ** 2)",
            K02Wn => "the response does not follow wn: K0 = 2 wn; K0 should be wn^2 (and K1 = 2 wn)",
            GainsOther => "the gains are not K0 = wn^2, K1 = 2 wn",
            GainsFixed => "the gains do not follow s.wn: the response is that of wn = 5 whatever wn is set; compute K0 = diag(s.wn)^2 and K1 = 2 diag(s.wn) from s.wn",
            GainsJoint1 => "every joint responds at joint 1's wn: use each joint's own s.wn[k] (diag(s.wn)), not s.wn[0]",
            GainsCached => "after Change Ref the law keeps the gains (or the set point) it read at the first call: read s.wn (and s.q_d) at every call, or refresh what s.memory keeps when s.wn changes",
            PdGravity => "this is PD control plus gravity, not computed torque: without M multiplying aq (and C qd) the joints do not follow their wn as the inertia changes",
            ReferenceSpecialCased => "your law is right at the sheet's set point and wn only: it must use s.q_d, s.qd_d, s.qdd_d and s.wn as they are, not special-case s.target or the sheet's numbers",
            TimeSpecialCased => "your law changes with time on its own: it must not special-case s.t",
            PullsBack => "the gravity-only law still pulls the arm back to a reference: step 4's inner loop is u = phi(q) alone, without aq",
        }
    }
}
