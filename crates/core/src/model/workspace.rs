//! Preallocated results and scratch space of every algorithm (the "data" of model/data).

use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector, Dyn, Matrix3, OMatrix, Vector3, U6};

use crate::model::Robot;

/// Everything the algorithms compute, sized once from a [`Robot`].
///
/// Frames are numbered as in the DH table: index 0 is the base frame, index i the frame at the
/// distal joint of link i. Joint i moves about or along `z` of frame i-1.
#[derive(Debug, Clone)]
pub struct Workspace {
    n: usize,
    /// Rotation of frame i in frame 0 (n + 1 entries).
    pub rot: Vec<Matrix3<f64>>,
    /// Origin of frame i in frame 0, m (n + 1 entries).
    pub pos: Vec<Vector3<f64>>,
    /// Centre of mass of link i in frame 0, m (n entries, link i at index i-1).
    pub com: Vec<Vector3<f64>>,
    /// Inertia tensor of link i about its centre of mass, in frame 0 axes: R I R^T.
    pub inertia_world: Vec<Matrix3<f64>>,
    /// Linear centre-of-mass Jacobians Jv_ci (eq. 12), column-major by link:
    /// column j of link i at `jv[i * n + j]` (0-based).
    pub jv: Vec<Vector3<f64>>,
    /// Angular Jacobians Jw_ci (eq. 13), same layout as `jv`.
    pub jw: Vec<Vector3<f64>>,
    /// Geometric Jacobian of the last frame's origin: rows 0-2 linear, 3-5 angular.
    pub jacobian: OMatrix<f64, U6, Dyn>,
    /// Rigid-body inertia matrix D(q).
    pub d: DMatrix<f64>,
    /// dD/dq_k, one matrix per joint k (for the Christoffel symbols).
    pub dd: Vec<DMatrix<f64>>,
    /// Christoffel symbols c_ijk (eq. 20) at `christoffel[(i * n + j) * n + k]` (0-based).
    pub christoffel: Vec<f64>,
    /// Coriolis and centrifugal matrix C(q, qd) (eq. 22).
    pub c: DMatrix<f64>,
    /// C(q, qd) qd.
    pub cqd: DVector<f64>,
    /// Gravity vector phi(q) = dP/dq (eq. 18).
    pub phi: DVector<f64>,
    /// M(q) = D(q) + diag(r^2 Jm) (eq. 24).
    pub m: DMatrix<f64>,
    /// B = diag(r^2 (Bm + Kb Km / R)) (eq. 24).
    pub b: DMatrix<f64>,
    /// Joint forces of the last inverse dynamics call (rnea).
    pub tau: DVector<f64>,
    /// Joint accelerations of the last forward dynamics call.
    pub qdd: DVector<f64>,
    pub(crate) omega: Vec<Vector3<f64>>,
    pub(crate) omega_dot: Vec<Vector3<f64>>,
    pub(crate) acc: Vec<Vector3<f64>>,
    pub(crate) force: Vec<Vector3<f64>>,
    pub(crate) moment: Vec<Vector3<f64>>,
    pub(crate) chol: DMatrix<f64>,
    /// Which factor `chol` holds.
    pub(crate) chol_factor: MassFactor,
    pub(crate) axis_w: Vec<Vector3<f64>>,
    pub(crate) axis_v: Vec<Vector3<f64>>,
    pub(crate) scratch_a: Vec<Vector3<f64>>,
    pub(crate) scratch_dv: Vec<Vector3<f64>>,
    pub(crate) scratch_dw: Vec<Vector3<f64>>,
    pub(crate) scratch_wk_iw: Vec<Vector3<f64>>,
    pub(crate) scratch_wk_w: Vec<Vector3<f64>>,
    /// Per joint, theta, sin theta, cos theta and d of the last kinematics (the joint-frame
    /// recursions of `algorithm/chain.rs` read them; a theta already there keeps its pair).
    pub(crate) joint_trig: Vec<[f64; 4]>,
    /// Per joint, the transform from the parent's joint frame (cos, sin theta, cos, sin alpha
    /// of the parent, offset).
    pub(crate) joint_transform: Vec<[f64; 7]>,
    /// Per link, the spatial force (moment, force) of joint-frame Newton-Euler.
    pub(crate) spatial_force: Vec<[f64; 6]>,
}

impl Workspace {
    /// Allocates every buffer for `robot`. This is the only allocation the algorithms need.
    pub fn new(robot: &Robot) -> Workspace {
        let n = robot.dof();
        let zero3 = Vector3::zeros();
        Workspace {
            n,
            rot: vec![Matrix3::identity(); n + 1],
            pos: vec![zero3; n + 1],
            com: vec![zero3; n],
            inertia_world: vec![Matrix3::zeros(); n],
            jv: vec![zero3; n * n],
            jw: vec![zero3; n * n],
            jacobian: OMatrix::<f64, U6, Dyn>::zeros(n),
            d: DMatrix::zeros(n, n),
            dd: vec![DMatrix::zeros(n, n); n],
            christoffel: vec![0.0; n * n * n],
            c: DMatrix::zeros(n, n),
            cqd: DVector::zeros(n),
            phi: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
            b: DMatrix::zeros(n, n),
            tau: DVector::zeros(n),
            qdd: DVector::zeros(n),
            omega: vec![zero3; n + 1],
            omega_dot: vec![zero3; n + 1],
            acc: vec![zero3; n + 1],
            force: vec![zero3; n + 1],
            moment: vec![zero3; n + 1],
            chol: DMatrix::zeros(n, n),
            chol_factor: MassFactor::Ldlt,
            axis_w: vec![zero3; n],
            axis_v: vec![zero3; n],
            scratch_a: vec![zero3; n],
            scratch_dv: vec![zero3; n],
            scratch_dw: vec![zero3; n],
            scratch_wk_iw: vec![zero3; n],
            scratch_wk_w: vec![zero3; n],
            joint_trig: vec![[0.0, 0.0, 1.0, 0.0]; n],
            joint_transform: vec![[0.0; 7]; n],
            spatial_force: vec![[0.0; 6]; n],
        }
    }

    /// Number of joints this workspace was sized for.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Christoffel symbol c_ijk (0-based indices), after [`crate::algorithm::christoffel`].
    pub fn christoffel_symbol(&self, i: usize, j: usize, k: usize) -> f64 {
        self.christoffel[(i * self.n + j) * self.n + k]
    }

    /// Position of the last frame's origin (the tool point) in frame 0, after
    /// [`crate::algorithm::forward_kinematics`].
    pub fn tool_position(&self) -> Vector3<f64> {
        self.pos[self.n]
    }
}

/// Which factor of M a solve leaves in `ws.chol` (nalgebra keeps that in its `Cholesky` type;
/// here the workspace records it, and the forward-dynamics solve `solve_last_mass_matrix` reads it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum MassFactor {
    /// L D L^T, from the first joint, with M itself kept in `ws.m`: for a factor that is read
    /// again after the solve (the friction solve, `solve_last_mass_matrix`), since its leading
    /// blocks are the factors of M's leading blocks (`solve_last_leading_block`).
    #[default]
    Ldlt,
    /// U D U^T, from the last joint, read by this solve alone (the later RK4 stages): the
    /// composite rigid body algorithm finds M's columns from the tip, so each pivot starts as
    /// its column arrives and qdd comes sooner. `ws.m` is left as it was.
    Udut,
}
