//! The DH frames of a chain of joint axes (Spong's standard DH): frame i-1's z on joint i's
//! axis, x_i along the common normal from axis i to axis i+1, the last frame at the tool point.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Below this, m, two axes meet (their common normal has no length) or a point is on an axis.
const LENGTH_EPS_M: f64 = 1e-12;
/// Below this |sin| between two axes, they are parallel.
const PARALLEL_EPS: f64 = 1e-9;

/// A joint axis at the home configuration, in the root frame: a point on it and its unit
/// direction (the joint's positive sense).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Axis {
    pub point: Vector3<f64>,
    pub dir: Vector3<f64>,
}

/// One row of the DH table and the frame it ends in (root frame, home configuration).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Row {
    pub theta: f64,
    pub d: f64,
    pub a: f64,
    pub alpha: f64,
    pub frame: Isometry3<f64>,
}

/// The signed angle from `from` to `to` about `about` (all unit, `from` and `to` normal to it).
fn angle(from: &Vector3<f64>, to: &Vector3<f64>, about: &Vector3<f64>) -> f64 {
    from.cross(to).dot(about).atan2(from.dot(to))
}

/// A frame from its x and z axes (unit, orthogonal) and origin.
fn frame(x: Vector3<f64>, z: Vector3<f64>, origin: Vector3<f64>) -> Isometry3<f64> {
    let y = z.cross(&x);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Isometry3::from_parts(
        Translation3::from(origin),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// `v` less its component along unit `axis`, normalised, if it is not (nearly) along the axis.
fn normal_part(v: &Vector3<f64>, axis: &Vector3<f64>) -> Option<Vector3<f64>> {
    let p = v - axis * v.dot(axis);
    let n = p.norm();
    (n > 1e-6).then(|| p / n)
}

/// Frame 0: z on the first axis, the origin the point of that axis nearest the root origin,
/// x the root's x (or, if the axis is along it, y) made normal to z, so that an arm whose first
/// axis is the root's z keeps the root's frame exactly.
pub(crate) fn base_frame(first: &Axis) -> Isometry3<f64> {
    let z = first.dir;
    let origin = first.point - z * first.point.dot(&z);
    let x = normal_part(&Vector3::x(), &z)
        .or_else(|| normal_part(&Vector3::y(), &z))
        .unwrap_or_else(Vector3::x);
    frame(x, z, origin)
}

/// The DH rows of the chain: `axes[i]` is joint i+1's axis, `tool` the tool link's frame
/// (root frame, home). Row i ends in frame i+1; the last frame's origin is the tool point, its
/// x and twist chosen to bring its axes as near the tool's as the convention allows.
pub(crate) fn dh_rows(base: &Isometry3<f64>, axes: &[Axis], tool: &Isometry3<f64>) -> Vec<Row> {
    let mut rows = Vec::with_capacity(axes.len());
    let mut prev = *base;
    for (i, axis) in axes.iter().enumerate() {
        let z_prev = axis.dir;
        let x_prev = prev.rotation * Vector3::x();
        let o_prev = prev.translation.vector;
        let (d, a, x, z) = match axes.get(i + 1) {
            Some(next) => common_normal(o_prev, z_prev, x_prev, next),
            None => tool_normal(o_prev, z_prev, x_prev, tool),
        };
        let origin = o_prev + z_prev * d + x * a;
        let row = Row {
            theta: angle(&x_prev, &x, &z_prev),
            d,
            a,
            alpha: angle(&z_prev, &z, &x),
            frame: frame(x, z, origin),
        };
        rows.push(row);
        prev = row.frame;
    }
    rows
}

/// d, a, x_i, z_i between axis i (through `o`, along `z`) and `next`.
fn common_normal(
    o: Vector3<f64>,
    z: Vector3<f64>,
    x_prev: Vector3<f64>,
    next: &Axis,
) -> (f64, f64, Vector3<f64>, Vector3<f64>) {
    let u = next.dir;
    let r = next.point - o;
    let w = z.cross(&u);
    let sin = w.norm();
    if sin > PARALLEL_EPS {
        let mut x = w / sin;
        let mut a = r.dot(&x);
        if a < 0.0 && a.abs() > LENGTH_EPS_M {
            x = -x;
            a = -a;
        }
        // o + s z + a x = next.point + t u: project onto z and u.
        let c = z.dot(&u);
        let (rz, ru) = (r.dot(&z), r.dot(&u));
        let d = (rz - c * ru) / (1.0 - c * c);
        (d, a, x, u)
    } else {
        // Parallel (or the same line): the normal through o, so d = 0.
        let perp = r - z * r.dot(&z);
        let a = perp.norm();
        if a > LENGTH_EPS_M {
            (0.0, a, perp / a, u)
        } else {
            (0.0, 0.0, x_prev, u)
        }
    }
}

/// d, a, x_n, z_n of the last frame: its origin at the tool point, x along the normal from the
/// last axis to it (the tool's x made normal to the axis when the point is on it), z the
/// tool's z turned about x_n as far as it can be.
fn tool_normal(
    o: Vector3<f64>,
    z: Vector3<f64>,
    x_prev: Vector3<f64>,
    tool: &Isometry3<f64>,
) -> (f64, f64, Vector3<f64>, Vector3<f64>) {
    let r = tool.translation.vector - o;
    let d = r.dot(&z);
    let perp = r - z * d;
    let a = perp.norm();
    let tool_x = tool.rotation * Vector3::x();
    let tool_y = tool.rotation * Vector3::y();
    let tool_z = tool.rotation * Vector3::z();
    let x = if a > LENGTH_EPS_M {
        perp / a
    } else {
        normal_part(&tool_x, &z)
            .or_else(|| normal_part(&tool_y, &z))
            .unwrap_or(x_prev)
    };
    let z_n = normal_part(&tool_z, &x).unwrap_or(z);
    (d, a, x, z_n)
}

/// The point `p` (root frame) in frame `f`'s coordinates.
pub(crate) fn in_frame(f: &Isometry3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    f.inverse_transform_point(&Point3::from(*p)).coords
}
