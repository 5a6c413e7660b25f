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

use super::small::{cross, dot, with_len, Len};
use crate::math::sin_cos;
use crate::model::{JointKind, Robot, Workspace};

/// A symmetric 3x3 matrix by its six entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Sym3 {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

/// A rigid body's spatial inertia about a frame's origin, in that frame: mass, first moment
/// h = m c and rotational inertia about the origin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct SpatialInertia {
    m: f64,
    h: Vector3<f64>,
    i: Sym3,
}

impl SpatialInertia {
    #[inline(always)]
    fn load(a: &[f64]) -> SpatialInertia {
        SpatialInertia {
            m: a[0],
            h: Vector3::new(a[1], a[2], a[3]),
            i: Sym3 {
                xx: a[4],
                yy: a[5],
                zz: a[6],
                xy: a[7],
                xz: a[8],
                yz: a[9],
            },
        }
    }

    #[inline(always)]
    fn store(&self, a: &mut [f64]) {
        let i = &self.i;
        a[..10].copy_from_slice(&[
            self.m, self.h[0], self.h[1], self.h[2], i.xx, i.yy, i.zz, i.xy, i.xz, i.yz,
        ]);
    }
}

// What the recursions need of link i, constant for a robot, is stored as
// `[a, sin alpha, cos alpha, m, h, Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (`Workspace::link_constants`,
// or a session's copy for its plant): the DH offsets to the next joint frame and the link's
// spatial inertia in its joint frame.

/// A joint's theta, its sine and cosine, and d (`Workspace::joint_trig`).
#[derive(Debug, Clone, Copy)]
struct JointTrig {
    st: f64,
    ct: f64,
    d: f64,
}

/// The transform from joint frame i-1 to joint frame i: Q = Rx(alpha_{i-1}) Rz(theta_i) by its
/// sines and cosines, and the offset p of frame i's origin in frame i-1.
#[derive(Debug, Clone, Copy)]
struct JointTransform {
    ct: f64,
    st: f64,
    ca: f64,
    sa: f64,
    p: Vector3<f64>,
}

impl Sym3 {
    /// The symmetric part of `m`.
    fn from_matrix(m: &nalgebra::Matrix3<f64>) -> Sym3 {
        Sym3 {
            xx: m[(0, 0)],
            yy: m[(1, 1)],
            zz: m[(2, 2)],
            xy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
            xz: 0.5 * (m[(0, 2)] + m[(2, 0)]),
            yz: 0.5 * (m[(1, 2)] + m[(2, 1)]),
        }
    }

    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v[0] + self.xy * v[1] + self.xz * v[2],
            self.xy * v[0] + self.yy * v[1] + self.yz * v[2],
            self.xz * v[0] + self.yz * v[1] + self.zz * v[2],
        )
    }

    /// Rz S Rz^T for Rz the rotation by (c, s) = (cos, sin) about z.
    #[inline(always)]
    fn rot_z(&self, c: f64, s: f64) -> Sym3 {
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let xx = cc * self.xx - 2.0 * cs * self.xy + ss * self.yy;
        Sym3 {
            xx,
            yy: self.xx + self.yy - xx,
            zz: self.zz,
            xy: cs * (self.xx - self.yy) + (cc - ss) * self.xy,
            xz: c * self.xz - s * self.yz,
            yz: s * self.xz + c * self.yz,
        }
    }

    /// Rx S Rx^T for Rx the rotation by (c, s) about x.
    #[inline(always)]
    fn rot_x(&self, c: f64, s: f64) -> Sym3 {
        let (cc, ss, cs) = (c * c, s * s, c * s);
        let yy = cc * self.yy - 2.0 * cs * self.yz + ss * self.zz;
        Sym3 {
            xx: self.xx,
            yy,
            zz: self.yy + self.zz - yy,
            xy: c * self.xy - s * self.xz,
            xz: s * self.xy + c * self.xz,
            yz: cs * (self.yy - self.zz) + (cc - ss) * self.yz,
        }
    }
}

impl SpatialInertia {
    /// The momentum (angular about the origin, linear) of the body moving with (w, v).
    #[inline(always)]
    fn apply(&self, w: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (
            self.i.mul(w) + cross(&self.h, v),
            self.m * v - cross(&self.h, w),
        )
    }

    #[inline(always)]
    fn add(&mut self, o: &SpatialInertia) {
        self.m += o.m;
        self.h += o.h;
        self.i.xx += o.i.xx;
        self.i.yy += o.i.yy;
        self.i.zz += o.i.zz;
        self.i.xy += o.i.xy;
        self.i.xz += o.i.xz;
        self.i.yz += o.i.yz;
    }
}

/// The joint-frame constants of each link of `robot` into `out` (one per link).
pub(crate) fn link_constants(robot: &Robot, out: &mut [[f64; 13]]) {
    for (i, (link, out)) in robot.links().iter().zip(out.iter_mut()).enumerate() {
        let (sa, ca) = robot.alpha_trig(i);
        // F_i = B_i Tx(a) Rx(alpha): the centre of mass and the tensor's axes in B_i.
        let c = link.com;
        let c = Vector3::new(c[0] + link.a, ca * c[1] - sa * c[2], sa * c[1] + ca * c[2]);
        let ic = Sym3::from_matrix(&link.inertia).rot_x(ca, sa);
        let m = link.mass;
        // About the origin: I_c + m (|c|^2 1 - c c^T).
        let cc = dot(&c, &c);
        let i = Sym3 {
            xx: ic.xx + m * (cc - c[0] * c[0]),
            yy: ic.yy + m * (cc - c[1] * c[1]),
            zz: ic.zz + m * (cc - c[2] * c[2]),
            xy: ic.xy - m * c[0] * c[1],
            xz: ic.xz - m * c[0] * c[2],
            yz: ic.yz - m * c[1] * c[2],
        };
        out[..3].copy_from_slice(&[link.a, sa, ca]);
        SpatialInertia { m, h: m * c, i }.store(&mut out[3..]);
    }
}

/// theta_i, d_i and one sine-cosine pair per joint for `q`, into `out` (`[theta, sin, cos,
/// d]`); a joint whose theta is the one already there (a prismatic joint always, a revolute one
/// at the same q) keeps its pair, so each q costs its sines and cosines once.
pub(crate) fn joint_trig(robot: &Robot, q: &[f64], out: &mut [[f64; 4]]) {
    with_len!(robot.dof(), len => joint_trig_len(len, robot, q, out))
}

/// [`joint_trig`] for n = `len` joints.
#[inline(always)]
pub(crate) fn joint_trig_len<L: Len>(len: L, robot: &Robot, q: &[f64], out: &mut [[f64; 4]]) {
    let n = len.get();
    let links = &robot.links()[..n];
    let (q, out) = (&q[..n], &mut out[..n]);
    for (i, link) in links.iter().enumerate() {
        let (theta, d) = match link.joint {
            JointKind::Revolute => (link.theta + q[i], link.d),
            JointKind::Prismatic => (link.theta, link.d + q[i]),
        };
        let t = &mut out[i];
        // Bitwise: -0.0 and 0.0 have different sines.
        if theta.to_bits() != t[0].to_bits() {
            let (st, ct) = sin_cos(theta);
            *t = [theta, st, ct, d];
        } else {
            t[3] = d;
        }
    }
}

impl JointTransform {
    #[inline(always)]
    fn load(a: &[f64; 7]) -> JointTransform {
        JointTransform {
            ct: a[0],
            st: a[1],
            ca: a[2],
            sa: a[3],
            p: Vector3::new(a[4], a[5], a[6]),
        }
    }

    #[inline(always)]
    fn store(&self, a: &mut [f64; 7]) {
        *a = [
            self.ct, self.st, self.ca, self.sa, self.p[0], self.p[1], self.p[2],
        ];
    }

    #[inline(always)]
    fn new(parent: Option<&[f64; 13]>, joint: &JointTrig) -> JointTransform {
        // The parent's [a, sin alpha, cos alpha]; the base is frame 0 itself.
        let (a, sa, ca) = parent.map_or((0.0, 0.0, 1.0), |l| (l[0], l[1], l[2]));
        JointTransform {
            ct: joint.ct,
            st: joint.st,
            ca,
            sa,
            p: Vector3::new(a, -sa * joint.d, ca * joint.d),
        }
    }

    /// Q^T x: parent coordinates to child coordinates.
    #[inline(always)]
    fn in_child(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let y1 = self.ca * x[1] + self.sa * x[2];
        let y2 = self.ca * x[2] - self.sa * x[1];
        Vector3::new(
            self.ct * x[0] + self.st * y1,
            self.ct * y1 - self.st * x[0],
            y2,
        )
    }

    /// Q x: child coordinates to parent coordinates.
    #[inline(always)]
    fn in_parent(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let y0 = self.ct * x[0] - self.st * x[1];
        let y1 = self.st * x[0] + self.ct * x[1];
        Vector3::new(
            y0,
            self.ca * y1 - self.sa * x[2],
            self.sa * y1 + self.ca * x[2],
        )
    }

    /// A motion vector (w, v at the parent's origin) in the child's frame at its origin.
    #[inline(always)]
    fn motion(&self, w: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (self.in_child(w), self.in_child(&(v + cross(w, &self.p))))
    }

    /// A force (moment about the child's origin, force) in the parent's frame at its origin.
    #[inline(always)]
    fn force(&self, n: &Vector3<f64>, f: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let f = self.in_parent(f);
        (self.in_parent(n) + cross(&self.p, &f), f)
    }

    /// The child's spatial inertia in the parent's frame about the parent's origin.
    #[inline(always)]
    fn inertia(&self, c: &SpatialInertia) -> SpatialInertia {
        let h = self.in_parent(&c.h);
        let i = c.i.rot_z(self.ct, self.st).rot_x(self.ca, self.sa);
        let (p, m) = (self.p, c.m);
        // Shift from p to the origin: I + (2 p.h + m |p|^2) 1 - (p h^T + h p^T + m p p^T).
        let diag = 2.0 * dot(&p, &h) + m * dot(&p, &p);
        let mp = m * p;
        let off = |r: usize, s: usize| p[r] * h[s] + h[r] * p[s] + mp[r] * p[s];
        SpatialInertia {
            m,
            h: h + mp,
            i: Sym3 {
                xx: i.xx + diag - off(0, 0),
                yy: i.yy + diag - off(1, 1),
                zz: i.zz + diag - off(2, 2),
                xy: i.xy - off(0, 1),
                xz: i.xz - off(0, 2),
                yz: i.yz - off(1, 2),
            },
        }
    }
}

/// Newton-Euler in joint frames: `ws.tau` = D qdd + C qd + phi for gravity `g` (qdd = None:
/// the bias C qd + phi). Then, if `mass`, `ws.d` = D(q) by the composite rigid body algorithm.
/// Needs `ws.joint_trig` at q ([`joint_trig`] or the kinematics) and the robot's `constants`
/// ([`link_constants`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_dynamics_and_mass<L: Len>(
    len: L,
    robot: &Robot,
    constants: &[[f64; 13]],
    ws: &mut Workspace,
    qd: &[f64],
    qdd: Option<&[f64]>,
    g: &Vector3<f64>,
    mass: bool,
) {
    let n = len.get();
    let links = &robot.links()[..n];
    let constants = &constants[..n];
    let joints = &ws.joint_trig[..n];
    let transforms = &mut ws.joint_transform[..n];
    let force = &mut ws.spatial_force[..n];
    let (qd, tau) = (&qd[..n], &mut ws.tau.as_mut_slice()[..n]);
    // The base accelerates at -g so that gravity is included; it does not move, so the first
    // joint frame sees (0, 0) and (0, Q^T (-g)).
    let (mut w, mut v) = (Vector3::zeros(), Vector3::zeros());
    let (mut wd, mut vd) = (Vector3::zeros(), -g);
    for k in 0..n {
        let j = &joints[k];
        let x = JointTransform::new(
            if k == 0 {
                None
            } else {
                Some(&constants[k - 1])
            },
            &JointTrig {
                st: j[1],
                ct: j[2],
                d: j[3],
            },
        );
        x.store(&mut transforms[k]);
        if k == 0 {
            vd = x.in_child(&vd);
        } else {
            (w, v) = x.motion(&w, &v);
            (wd, vd) = x.motion(&wd, &vd);
        }
        let rate = qd[k];
        let accel = qdd.map_or(0.0, |a| a[k]);
        // a_i = X a_{i-1} + s qdd + v_i x s qd, s = (z, 0) or (0, z).
        match links[k].joint {
            JointKind::Revolute => {
                wd += Vector3::new(w[1] * rate, -w[0] * rate, accel);
                vd += Vector3::new(v[1] * rate, -v[0] * rate, 0.0);
                w[2] += rate;
            }
            JointKind::Prismatic => {
                vd += Vector3::new(w[1] * rate, -w[0] * rate, accel);
                v[2] += rate;
            }
        }
        // f_i = I a_i + v_i x* I v_i.
        let inertia = &SpatialInertia::load(&constants[k][3..]);
        let (n1, f1) = inertia.apply(&w, &v);
        let (n2, f2) = inertia.apply(&wd, &vd);
        let nk = n2 + cross(&w, &n1) + cross(&v, &f1);
        let fk = f2 + cross(&w, &f1);
        force[k] = [nk[0], nk[1], nk[2], fk[0], fk[1], fk[2]];
    }
    let axis = |k: usize, n: &Vector3<f64>, f: &Vector3<f64>| match links[k].joint {
        JointKind::Revolute => n[2],
        JointKind::Prismatic => f[2],
    };
    // Backward: tau_i = s_i . f_i, the parent takes X^T f_i.
    let (mut n_acc, mut f_acc) = (Vector3::zeros(), Vector3::zeros());
    for k in (0..n).rev() {
        let fk = &force[k];
        let nk = Vector3::new(fk[0], fk[1], fk[2]) + n_acc;
        let fk = Vector3::new(fk[3], fk[4], fk[5]) + f_acc;
        tau[k] = axis(k, &nk, &fk);
        (n_acc, f_acc) = JointTransform::load(&transforms[k]).force(&nk, &fk);
    }
    if !mass {
        return;
    }
    let d = &mut ws.d.as_mut_slice()[..n * n];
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
        d[k + k * n] = axis(k, &fn_, &ff);
        for j in (0..k).rev() {
            (fn_, ff) = JointTransform::load(&transforms[j + 1]).force(&fn_, &ff);
            let v = axis(j, &fn_, &ff);
            d[j + k * n] = v;
            d[k + j * n] = v;
        }
        child = (k > 0).then(|| JointTransform::load(&transforms[k]).inertia(&c));
    }
}
