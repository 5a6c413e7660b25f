//! The small types of the joint-frame recursions (`chain.rs`): symmetric 3x3 tensors, spatial
//! inertias about a frame's origin and the transform between consecutive joint frames, each
//! written out for the hot loops.

use core::marker::PhantomData;

use nalgebra::Vector3;

use super::small::{cross, dot};

/// The link twists a kernel is compiled for, as [`super::small::Len`] is its length: any
/// ([`AnyAxes`]), or every sin alpha exactly 0 ([`ParallelAxes`]: all joint axes parallel, as
/// in a SCARA or a planar arm), where the twist's rotation Rx(alpha) is diag(1, +-1, +-1) and
/// its products with sin alpha, being zeros, are left out. The same source and the same
/// results up to rounding (the short form skips some of the general one's: a product with a
/// zero sine adds an exact zero, but its inertia rotation's zz = yy + zz - yy' rounds);
/// [`with_axes!`] picks one.
pub(crate) trait Axes: Copy {
    const PARALLEL: bool;
}

/// Any link twists.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AnyAxes;

impl Axes for AnyAxes {
    const PARALLEL: bool = false;
}

/// Every link twist a multiple of pi ([`crate::model::Robot::parallel_axes`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ParallelAxes;

impl Axes for ParallelAxes {
    const PARALLEL: bool = true;
}

/// `with_axes!(robot, n, axes => body)`: runs `body` with `axes` a [`ParallelAxes`] for a
/// chain of at most 4 joints whose axes are all parallel, an [`AnyAxes`] otherwise (the short
/// form is compiled only where it pays: the lab's arms).
macro_rules! with_axes {
    ($robot:expr, $n:expr, $axes:ident => $body:expr) => {
        if $n <= 4 && $robot.parallel_axes() {
            let $axes = $crate::algorithm::ParallelAxes;
            $body
        } else {
            let $axes = $crate::algorithm::AnyAxes;
            $body
        }
    };
}
pub(crate) use with_axes;

/// A symmetric 3x3 matrix by its six entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Sym3 {
    pub(super) xx: f64,
    pub(super) yy: f64,
    pub(super) zz: f64,
    pub(super) xy: f64,
    pub(super) xz: f64,
    pub(super) yz: f64,
}

/// A rigid body's spatial inertia about a frame's origin, in that frame: mass, first moment
/// h = m c and rotational inertia about the origin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct SpatialInertia {
    pub(super) m: f64,
    pub(super) h: Vector3<f64>,
    pub(super) i: Sym3,
}

impl SpatialInertia {
    #[inline(always)]
    pub(super) fn load(a: &[f64]) -> SpatialInertia {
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
}

// What the recursions need of link i, constant for a robot, is `Robot::joint_frame` (computed
// once, in `model/joint_frame.rs`): `[a, sin alpha, cos alpha, m, h, Ixx, Iyy, Izz, Ixy, Ixz,
// Iyz]`, the DH offsets to the next joint frame and the link's spatial inertia in its joint frame.

/// A joint's theta, its sine and cosine, and d (`Workspace::joint_trig`).
#[derive(Debug, Clone, Copy)]
pub(super) struct JointTrig {
    pub(super) st: f64,
    pub(super) ct: f64,
    pub(super) d: f64,
}

/// The transform from joint frame i-1 to joint frame i: Q = Rx(alpha_{i-1}) Rz(theta_i) by its
/// sines and cosines, and the offset p of frame i's origin in frame i-1.
#[derive(Debug, Clone, Copy)]
pub(super) struct JointTransform<A: Axes> {
    pub(super) ct: f64,
    pub(super) st: f64,
    pub(super) ca: f64,
    pub(super) sa: f64,
    pub(super) p: Vector3<f64>,
    axes: PhantomData<A>,
}

impl Sym3 {
    #[inline(always)]
    pub(super) fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v[0] + self.xy * v[1] + self.xz * v[2],
            self.xy * v[0] + self.yy * v[1] + self.yz * v[2],
            self.xz * v[0] + self.yz * v[1] + self.zz * v[2],
        )
    }

    /// Rz S Rz^T for Rz the rotation by (c, s) = (cos, sin) about z.
    #[inline(always)]
    pub(super) fn rot_z(&self, c: f64, s: f64) -> Sym3 {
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
    pub(super) fn rot_x<A: Axes>(&self, c: f64, s: f64) -> Sym3 {
        if A::PARALLEL {
            // s = 0, c = +-1: only the products of x with one other axis change sign.
            return Sym3 {
                xy: c * self.xy,
                xz: c * self.xz,
                ..*self
            };
        }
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
    #[inline(always)]
    pub(super) fn add(&mut self, o: &SpatialInertia) {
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

impl<A: Axes> JointTransform<A> {
    #[inline(always)]
    pub(super) fn load(a: &[f64; 7]) -> JointTransform<A> {
        JointTransform {
            ct: a[0],
            st: a[1],
            ca: a[2],
            sa: a[3],
            // With parallel axes the offset has no y (-sin alpha d).
            p: Vector3::new(a[4], if A::PARALLEL { 0.0 } else { a[5] }, a[6]),
            axes: PhantomData,
        }
    }

    #[inline(always)]
    pub(super) fn store(&self, a: &mut [f64; 7]) {
        *a = [
            self.ct, self.st, self.ca, self.sa, self.p[0], self.p[1], self.p[2],
        ];
    }

    #[inline(always)]
    pub(super) fn new(parent: Option<&[f64; 13]>, joint: &JointTrig) -> JointTransform<A> {
        // The parent's [a, sin alpha, cos alpha]; the base is frame 0 itself.
        let (a, sa, ca) = parent.map_or((0.0, 0.0, 1.0), |l| (l[0], l[1], l[2]));
        let p = if A::PARALLEL {
            Vector3::new(a, 0.0, ca * joint.d)
        } else {
            Vector3::new(a, -sa * joint.d, ca * joint.d)
        };
        JointTransform {
            ct: joint.ct,
            st: joint.st,
            ca,
            sa,
            p,
            axes: PhantomData,
        }
    }

    /// Q^T x: parent coordinates to child coordinates.
    #[inline(always)]
    pub(super) fn in_child(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let (y1, y2) = if A::PARALLEL {
            (self.ca * x[1], self.ca * x[2])
        } else {
            (
                self.ca * x[1] + self.sa * x[2],
                self.ca * x[2] - self.sa * x[1],
            )
        };
        Vector3::new(
            self.ct * x[0] + self.st * y1,
            self.ct * y1 - self.st * x[0],
            y2,
        )
    }

    /// Q x: child coordinates to parent coordinates.
    #[inline(always)]
    pub(super) fn in_parent(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let y0 = self.ct * x[0] - self.st * x[1];
        let y1 = self.st * x[0] + self.ct * x[1];
        if A::PARALLEL {
            return Vector3::new(y0, self.ca * y1, self.ca * x[2]);
        }
        Vector3::new(
            y0,
            self.ca * y1 - self.sa * x[2],
            self.sa * y1 + self.ca * x[2],
        )
    }

    /// A force (moment about the child's origin, force) in the parent's frame at its origin.
    #[inline(always)]
    pub(super) fn force(&self, n: &Vector3<f64>, f: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let f = self.in_parent(f);
        (self.in_parent(n) + self.offset_cross(&f), f)
    }

    /// p x f, for parallel axes with p = (p_x, 0, p_z) and the zero products left out.
    #[inline(always)]
    fn offset_cross(&self, f: &Vector3<f64>) -> Vector3<f64> {
        let p = &self.p;
        if A::PARALLEL {
            return Vector3::new(-(p[2] * f[1]), p[2] * f[0] - p[0] * f[2], p[0] * f[1]);
        }
        cross(p, f)
    }

    /// The child's spatial inertia in the parent's frame about the parent's origin.
    #[inline(always)]
    pub(super) fn inertia(&self, c: &SpatialInertia) -> SpatialInertia {
        let h = self.in_parent(&c.h);
        let i = c.i.rot_z(self.ct, self.st).rot_x::<A>(self.ca, self.sa);
        let (p, m) = (self.p, c.m);
        if A::PARALLEL {
            return shift_parallel(i, h, m, [p[0], p[2]]);
        }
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

/// [`JointTransform::inertia`]'s shift from p to the parent's origin for p = (p_x, 0, p_z)
/// (parallel axes), the products with p_y = 0 left out: of rotational inertia `i`, first moment
/// `h` and mass `m`, all in the parent's frame.
#[inline(always)]
fn shift_parallel(i: Sym3, h: Vector3<f64>, m: f64, [px, pz]: [f64; 2]) -> SpatialInertia {
    let diag = 2.0 * (px * h[0] + pz * h[2]) + m * (px * px + pz * pz);
    let (mx, mz) = (m * px, m * pz);
    SpatialInertia {
        m,
        h: Vector3::new(h[0] + mx, h[1], h[2] + mz),
        i: Sym3 {
            xx: i.xx + diag - (px * h[0] + h[0] * px + mx * px),
            yy: i.yy + diag,
            zz: i.zz + diag - (pz * h[2] + h[2] * pz + mz * pz),
            xy: i.xy - px * h[1],
            xz: i.xz - (px * h[2] + h[0] * pz + mx * pz),
            yz: i.yz - h[1] * pz,
        },
    }
}
