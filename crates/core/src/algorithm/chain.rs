//! The dynamics in joint frames (Featherstone's body coordinates, ch. 5-6), the fast path of
//! the forward dynamics: every quantity of link i is expressed in its *joint frame*
//! B_i = F_{i-1} Rz(theta_i) Tz(d_i), where the joint axis is z through the origin and the
//! link's inertia is constant, so no frame-0 rotation, centre of mass or R I R^T is needed.
//! Parent to child, B_i = B_{i-1} Tx(a_{i-1}) Rx(alpha_{i-1}) Rz(theta_i) Tz(d_i): a rotation
//! Q_i = Rx(alpha_{i-1}) Rz(theta_i) (two plane rotations) and the offset
//! p_i = (a_{i-1}, -sin(alpha_{i-1}) d_i, cos(alpha_{i-1}) d_i).
//!
//! Any DH chain takes this one path (revolute and prismatic joints alike); the results equal
//! the frame-0 algorithms' ([`super::crba`], [`super::rnea`]) up to rounding.

use nalgebra::Vector3;

use super::small::{cross, Len};
use super::spatial::{AnyAxes, Axes, JointTransform, JointTrig, SpatialInertia};
pub(crate) use super::trig::{joint_trig, joint_trig_len};
use crate::model::{JointKind, Robot, Workspace};

/// The transform of each joint frame from its parent's at `ws.joint_trig` (into
/// `ws.joint_transform`): the kinematics of the joint-frame recursions.
#[inline(always)]
pub(crate) fn joint_transforms<L: Len>(len: L, robot: &Robot, ws: &mut Workspace) {
    let n = len.get();
    let constants = &robot.joint_frame()[..n];
    let joints = &ws.joint_trig[..n];
    let transforms = &mut ws.joint_transform[..n];
    for k in 0..n {
        joint_transform::<AnyAxes>(k, constants, &joints[k]).store(&mut transforms[k]);
    }
}

/// Joint k's transform from its parent's joint frame, for its `[theta, sin, cos, d]`.
#[inline(always)]
fn joint_transform<A: Axes>(
    k: usize,
    constants: &[[f64; 13]],
    joint: &[f64; 4],
) -> JointTransform<A> {
    let parent = if k == 0 {
        None
    } else {
        Some(&constants[k - 1])
    };
    let joint = JointTrig {
        st: joint[1],
        ct: joint[2],
        d: joint[3],
    };
    JointTransform::new(parent, &joint)
}

/// Where [`inverse_dynamics_and_mass`] puts D(q).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum MassInto {
    /// `ws.d`.
    D,
    /// `ws.chol`, to be factored in place (the step's solve).
    Factor,
}

/// Newton-Euler in joint frames: `ws.tau` = D qdd + C qd + phi for gravity `g` (qdd = None:
/// the bias C qd + phi). Then, if `mass` says where, D(q) by the composite rigid body
/// algorithm. Needs `ws.joint_trig` at q ([`joint_trig`] or the kinematics). Returns the
/// wrench (moment about the base frame's origin, force) the fixed base exerts on the first
/// link, in the base frame.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_dynamics_and_mass<L: Len, A: Axes>(
    len: L,
    axes: A,
    robot: &Robot,
    ws: &mut Workspace,
    qd: &[f64],
    qdd: Option<&[f64]>,
    g: &Vector3<f64>,
    mass: Option<MassInto>,
) -> (Vector3<f64>, Vector3<f64>) {
    let n = len.get();
    // Short chains keep the per-link transforms and forces on the stack (in registers once
    // unrolled); longer ones use the workspace's buffers.
    let mut local_transform = len.array([0.0; 7]);
    let mut local_force = len.array([0.0; 6]);
    let (transforms, force) = if local_transform.as_ref().len() == n {
        (local_transform.as_mut(), local_force.as_mut())
    } else {
        (&mut ws.joint_transform[..n], &mut ws.spatial_force[..n])
    };
    let joints = &ws.joint_trig[..n];
    let tau = &mut ws.tau.as_mut_slice()[..n];
    let base = newton_euler(len, axes, robot, joints, transforms, force, qd, qdd, g, tau);
    let d = match mass {
        None => return base,
        Some(MassInto::D) => &mut ws.d,
        Some(MassInto::Factor) => &mut ws.chol,
    };
    composite_inertia_into(len, axes, robot, transforms, &mut d.as_mut_slice()[..n * n]);
    base
}

/// The joint force of joint k from the spatial force (moment n, force f) on its frame.
#[inline(always)]
fn along_axis(kind: JointKind, n: &Vector3<f64>, f: &Vector3<f64>) -> f64 {
    match kind {
        JointKind::Revolute => n[2],
        JointKind::Prismatic => f[2],
    }
}

/// Newton-Euler in joint frames (see [`inverse_dynamics_and_mass`]) into `tau`, placing the
/// joint transforms of [`joint_transforms`] in `transforms` on its way out (`force` is
/// scratch).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn newton_euler<L: Len, A: Axes>(
    len: L,
    _axes: A,
    robot: &Robot,
    joints: &[[f64; 4]],
    transforms: &mut [[f64; 7]],
    force: &mut [[f64; 6]],
    qd: &[f64],
    qdd: Option<&[f64]>,
    g: &Vector3<f64>,
    tau: &mut [f64],
) -> (Vector3<f64>, Vector3<f64>) {
    let n = len.get();
    let links = &robot.links()[..n];
    let constants = &robot.joint_frame()[..n];
    let (joints, transforms, force) = (&joints[..n], &mut transforms[..n], &mut force[..n]);
    let (qd, tau) = (&qd[..n], &mut tau[..n]);
    // Each link's angular velocity and acceleration and its origin's linear acceleration, in
    // its joint frame (Luh, Walker and Paul's recursion; with the first moment h = m c and the
    // inertia I about the origin, f = m a + wd x h + w x (w x h) and n = I wd + w x I w + h x a,
    // fewer products than the spatial-vector form and no linear velocity needed).
    let (mut w, mut wd, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for k in 0..n {
        let x = joint_transform::<A>(k, constants, &joints[k]);
        x.store(&mut transforms[k]);
        let rate = qd[k];
        let accel = qdd.map_or(0.0, |a| a[k]);
        let inertia = &SpatialInertia::load(&constants[k][3..]);
        if k == 0 {
            // The base does not move and accelerates at -g (so that gravity is included):
            // the first joint frame sees its joint's motion alone, the zero terms left out.
            a = x.in_child(&-g);
            let (nk, fk) = match links[0].joint {
                JointKind::Revolute => {
                    w = Vector3::new(0.0, 0.0, rate);
                    wd = Vector3::new(0.0, 0.0, accel);
                    first_revolute(inertia, rate, accel, &a)
                }
                JointKind::Prismatic => {
                    a[2] += accel;
                    // w = wd = 0: f = m a, n = h x a.
                    (cross(&inertia.h, &a), inertia.m * a)
                }
            };
            force[0] = [nk[0], nk[1], nk[2], fk[0], fk[1], fk[2]];
            continue;
        }
        if A::PARALLEL {
            let motion = [rate, accel];
            let (wz, wdz, nk, fk) =
                parallel_link(x, links[k].joint, inertia, [w[2], wd[2]], &mut a, motion);
            (w, wd) = (Vector3::new(0.0, 0.0, wz), Vector3::new(0.0, 0.0, wdz));
            force[k] = [nk[0], nk[1], nk[2], fk[0], fk[1], fk[2]];
            continue;
        }
        // The parent's point at this origin: a + wd x p + w x (w x p), in this frame.
        let wp = cross(&w, &x.p);
        let a_point = x.in_child(&(a + cross(&wd, &x.p) + cross(&w, &wp)));
        let (w_in, wd_in) = (x.in_child(&w), x.in_child(&wd));
        match links[k].joint {
            JointKind::Revolute => {
                // w = w' + z qd, wd = wd' + w' x z qd + z qdd.
                w = Vector3::new(w_in[0], w_in[1], w_in[2] + rate);
                wd = Vector3::new(
                    wd_in[0] + w_in[1] * rate,
                    wd_in[1] - w_in[0] * rate,
                    wd_in[2] + accel,
                );
                a = a_point;
            }
            JointKind::Prismatic => {
                // a = a' + 2 w x z qd + z qdd.
                (w, wd) = (w_in, wd_in);
                let two_rate = 2.0 * rate;
                a = Vector3::new(
                    a_point[0] + w[1] * two_rate,
                    a_point[1] - w[0] * two_rate,
                    a_point[2] + accel,
                );
            }
        }
        let (i, h, m) = (&inertia.i, &inertia.h, inertia.m);
        let fk = m * a + cross(&wd, h) + cross(&w, &cross(&w, h));
        let nk = i.mul(&wd) + cross(&w, &i.mul(&w)) + cross(h, &a);
        force[k] = [nk[0], nk[1], nk[2], fk[0], fk[1], fk[2]];
    }
    // Backward: tau_i = s_i . f_i, the parent takes X^T f_i.
    let (mut n_acc, mut f_acc) = (Vector3::zeros(), Vector3::zeros());
    for k in (0..n).rev() {
        let fk = &force[k];
        let nk = Vector3::new(fk[0], fk[1], fk[2]) + n_acc;
        let fk = Vector3::new(fk[3], fk[4], fk[5]) + f_acc;
        tau[k] = along_axis(links[k].joint, &nk, &fk);
        // (At k = 0: the base's wrench on the first link, in the base frame; dropped, and so
        // not computed, where it is not asked for.)
        (n_acc, f_acc) = JointTransform::<A>::load(&transforms[k]).force(&nk, &fk);
    }
    (n_acc, f_acc)
}

/// The force of joint 0 of `chain` while it rests and is held (no speed, no acceleration)
/// under the rest of the chain, whose wrench from link 0 is (moment `n`, force `f`) in the
/// rest's own base frame: a frame `offset` = (sin, cos, d) of a turn and a slide along joint
/// 1's axis short of joint 1's joint frame (the rest's DH theta and d less its own). `trig0`
/// is joint 0's `[theta, sin, cos, d]`. Link 0's own weight (its origin accelerating at -g)
/// and that wrench carried to joint 0's frame: the chain's Newton-Euler of joint 0 at
/// qd_0 = qdd_0 = 0 with the rest moving as it does.
pub(crate) fn held_first_joint_force(
    chain: &Robot,
    trig0: &[f64; 4],
    offset: [f64; 3],
    n: &Vector3<f64>,
    f: &Vector3<f64>,
) -> f64 {
    let constants = &chain.joint_frame()[..2];
    let rest = JointTransform::<AnyAxes>::new(
        Some(&constants[0]),
        &JointTrig {
            st: offset[0],
            ct: offset[1],
            d: offset[2],
        },
    );
    let (n_rest, f_rest) = rest.force(n, f);
    let own = joint_transform::<AnyAxes>(0, constants, trig0);
    let a = own.in_child(&-chain.gravity());
    let link = SpatialInertia::load(&constants[0][3..]);
    let (n0, f0) = (cross(&link.h, &a) + n_rest, link.m * a + f_rest);
    along_axis(chain.links()[0].joint, &n0, &f0)
}

/// One link of the forward recursion of [`newton_euler`] when all joint axes are parallel
/// ([`super::spatial::ParallelAxes`]): every angular velocity and acceleration is then along z
/// (the general form's other components are exact zeros), so the products are written for
/// w = (0, 0, wz) and wd = (0, 0, wdz), the parent's; and p = (p_x, 0, p_z). Updates the
/// origin's acceleration `a` from the parent's to this link's; returns this link's wz and wdz
/// and the moment and force on it.
#[inline(always)]
fn parallel_link<A: Axes>(
    x: JointTransform<A>,
    joint: JointKind,
    inertia: &SpatialInertia,
    [wz, wdz]: [f64; 2],
    a: &mut Vector3<f64>,
    [rate, accel]: [f64; 2],
) -> (f64, f64, Vector3<f64>, Vector3<f64>) {
    let px = x.p[0];
    // a + wd x p + w x (w x p) = a + (-wz (wz p_x), wdz p_x, 0), in this frame.
    let mut a_child = x.in_child(&Vector3::new(a[0] - wz * (wz * px), a[1] + wdz * px, a[2]));
    // Turned by the twist (cos alpha = +-1), then the joint's own motion along z.
    let (mut wz, mut wdz) = (x.ca * wz, x.ca * wdz);
    match joint {
        JointKind::Revolute => (wz, wdz) = (wz + rate, wdz + accel),
        // w x z qd = 0: a = a' + z qdd.
        JointKind::Prismatic => a_child[2] += accel,
    }
    *a = a_child;
    let (i, h, m) = (&inertia.i, &inertia.h, inertia.m);
    // f = m a + wd x h + w x (w x h).
    let f = Vector3::new(
        m * a[0] - wdz * h[1] - wz * (wz * h[0]),
        m * a[1] + wdz * h[0] - wz * (wz * h[1]),
        m * a[2],
    );
    // n = I wd + w x I w + h x a.
    let ha = cross(h, a);
    let n = Vector3::new(
        i.xz * wdz - wz * (wz * i.yz) + ha[0],
        i.yz * wdz + wz * (wz * i.xz) + ha[1],
        i.zz * wdz + ha[2],
    );
    (wz, wdz, n, f)
}

/// The force on a first link on a revolute joint: w = (0, 0, rate), wd = (0, 0, accel) and
/// its origin's acceleration vd, the zero products left out.
#[inline(always)]
fn first_revolute(
    inertia: &SpatialInertia,
    rate: f64,
    accel: f64,
    vd: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let (i, h, m) = (&inertia.i, &inertia.h, inertia.m);
    // I (w, 0) = (I w, -h x w) and I (wd, vd) = (I wd + h x vd, m vd - h x wd), w, wd on z.
    let n1 = Vector3::new(i.xz * rate, i.yz * rate, i.zz * rate);
    let f1 = Vector3::new(-h[1] * rate, h[0] * rate, 0.0);
    let hv = cross(h, vd);
    let n2 = Vector3::new(
        i.xz * accel + hv[0],
        i.yz * accel + hv[1],
        i.zz * accel + hv[2],
    );
    let f2 = Vector3::new(
        m * vd[0] - h[1] * accel,
        m * vd[1] + h[0] * accel,
        m * vd[2],
    );
    // + w x n1 and w x f1 (w on z; v = 0).
    (
        Vector3::new(n2[0] - rate * n1[1], n2[1] + rate * n1[0], n2[2]),
        Vector3::new(f2[0] - rate * f1[1], f2[1] + rate * f1[0], f2[2]),
    )
}

/// D(q) by the composite rigid body algorithm in joint frames, into `ws.d`; needs
/// [`joint_transforms`].
#[inline(always)]
pub(crate) fn composite_inertia<L: Len>(len: L, robot: &Robot, ws: &mut Workspace) {
    let n = len.get();
    composite_inertia_into(
        len,
        AnyAxes,
        robot,
        &ws.joint_transform[..n],
        &mut ws.d.as_mut_slice()[..n * n],
    );
}

/// [`composite_inertia`] from the joint transforms `transforms` into the column-major `d`.
#[inline(always)]
fn composite_inertia_into<L: Len, A: Axes>(
    len: L,
    _axes: A,
    robot: &Robot,
    transforms: &[[f64; 7]],
    d: &mut [f64],
) {
    let n = len.get();
    let links = &robot.links()[..n];
    let constants = &robot.joint_frame()[..n];
    let (transforms, d) = (&transforms[..n], &mut d[..n * n]);
    // Composite inertias from the tip: I^c_i = I_i + X_{i+1}^T I^c_{i+1} X_{i+1}.
    let mut child: Option<SpatialInertia> = None;
    for k in (0..n).rev() {
        let mut c = SpatialInertia::load(&constants[k][3..]);
        if let Some(up) = child {
            c.add(&up);
        }
        // F = I^c_k s_k, carried to each parent j: D_jk = s_j . F.
        let (mut fn_, mut ff) = match links[k].joint {
            JointKind::Revolute => (
                Vector3::new(c.i.xz, c.i.yz, c.i.zz),
                Vector3::new(-c.h[1], c.h[0], 0.0),
            ),
            JointKind::Prismatic => (
                Vector3::new(c.h[1], -c.h[0], 0.0),
                Vector3::new(0.0, 0.0, c.m),
            ),
        };
        d[k + k * n] = along_axis(links[k].joint, &fn_, &ff);
        for j in (0..k).rev() {
            (fn_, ff) = JointTransform::<A>::load(&transforms[j + 1]).force(&fn_, &ff);
            let v = along_axis(links[j].joint, &fn_, &ff);
            d[j + k * n] = v;
            d[k + j * n] = v;
        }
        child = if k > 0 {
            Some(JointTransform::<A>::load(&transforms[k]).inertia(&c))
        } else {
            None
        };
    }
}

#[cfg(test)]
#[path = "chain_tests.rs"]
mod tests;
