//! Forward kinematics in standard DH (Spong ch. 3; seed eq. 30-33 and 39-41).

use super::small::{with_len, Len};
use nalgebra::{Matrix3, Vector3};

use super::chain::joint_trig_len;
use super::small::{mat_mul, mat_mul_transpose, mat_vec};
use crate::model::Robot;
use crate::model::Workspace;

/// Places every link frame and centre of mass in frame 0 for joint values `q`.
///
/// A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), H_i^0 = A_1 ... A_i, where a revolute joint's
/// q_i adds to theta_i and a prismatic joint's to d_i. Lands in `ws.rot`, `ws.pos` (frames 0..n),
/// `ws.com` and `ws.inertia_world` (links 1..n).
///
/// One sine-cosine pair per joint; the frames are composed as rotation and translation (no 4x4
/// products): with x, y, z the columns of R_{i-1}, R_i = [ct x + st y, -st ca x + ct ca y + sa z,
/// st sa x - ct sa y + ca z] and o_i = o_{i-1} + a ct x + a st y + d z.
///
/// # Panics
/// If `q.len()` differs from the robot's number of joints.
pub fn forward_kinematics(robot: &Robot, ws: &mut Workspace, q: &[f64]) {
    with_len!(robot.dof(), len => forward_kinematics_len(len, robot, ws, q))
}

#[inline(always)]
fn forward_kinematics_len<L: Len>(len: L, robot: &Robot, ws: &mut Workspace, q: &[f64]) {
    frames_len(len, robot, ws, q);
    let n = len.get();
    let links = &robot.links()[..n];
    let (rot, pos) = (&ws.rot[1..=n], &ws.pos[1..=n]);
    let com = &mut ws.com[..n];
    let inertia_world = &mut ws.inertia_world[..n];
    for (i, link) in links.iter().enumerate() {
        let r = &rot[i];
        com[i] = pos[i] + mat_vec(r, &link.com);
        inertia_world[i] = mat_mul_transpose(&mat_mul(r, &link.inertia), r);
    }
}

/// The frames alone: `ws.rot` and `ws.pos` (and the joints' sines and cosines) for `q`, as
/// [`forward_kinematics`] places them, without the centres of mass and inertia tensors (the
/// pen's point, the log's). Sines and cosines already there for a joint's theta are reused.
///
/// # Panics
/// If `q.len()` differs from the robot's number of joints.
pub(crate) fn frames(robot: &Robot, ws: &mut Workspace, q: &[f64]) {
    with_len!(robot.dof(), len => frames_len(len, robot, ws, q))
}

#[inline(always)]
fn frames_len<L: Len>(len: L, robot: &Robot, ws: &mut Workspace, q: &[f64]) {
    let n = len.get();
    assert_eq!(q.len(), n, "q has {} values for {} joints", q.len(), n);
    // All the sines and cosines first, so that no call interrupts the chain below.
    joint_trig_len(len, robot, q, &mut ws.joint_trig);
    let links = &robot.links()[..n];
    let trig = &ws.joint_trig[..n];
    let rot = &mut ws.rot[..=n];
    let pos = &mut ws.pos[..=n];
    rot[0] = Matrix3::identity();
    pos[0] = Vector3::zeros();
    // Frame 1 from the base's identity without its products by 0 and 1.
    let [_, st, ct, d] = trig[0];
    let mut o = Vector3::new(links[0].a * ct, links[0].a * st, d);
    let mut r = first_rotation(st, ct, robot.alpha_trig(0));
    rot[1] = r;
    pos[1] = o;
    for (i, link) in links.iter().enumerate().skip(1) {
        let [_, st, ct, d] = trig[i];
        o += origin_step(&r, link.a, st, ct, d);
        r = rotation_step(&r, st, ct, robot.alpha_trig(i));
        rot[i + 1] = r;
        pos[i + 1] = o;
    }
}

/// Rz(theta) Rx(alpha) for theta's (`st`, `ct`) and alpha's (sin, cos): frame 1's rotation
/// ([`rotation_step`] from the identity).
#[inline(always)]
fn first_rotation(st: f64, ct: f64, (sa, ca): (f64, f64)) -> Matrix3<f64> {
    #[rustfmt::skip]
    let r = Matrix3::new(
        ct, -st * ca, st * sa,
        st, ct * ca, -ct * sa,
        0.0, sa, ca,
    );
    r
}

/// R_{i-1} (a ct, a st, d): o_i - o_{i-1}.
#[inline(always)]
fn origin_step(r: &Matrix3<f64>, a: f64, st: f64, ct: f64, d: f64) -> Vector3<f64> {
    let (x, y, z) = (r.column(0), r.column(1), r.column(2));
    let (act, ast) = (a * ct, a * st);
    Vector3::new(
        x[0] * act + y[0] * ast + z[0] * d,
        x[1] * act + y[1] * ast + z[1] * d,
        x[2] * act + y[2] * ast + z[2] * d,
    )
}

/// R_i = R_{i-1} Rz(theta) Rx(alpha) for theta's (`st`, `ct`) and alpha's (sin, cos).
#[inline(always)]
fn rotation_step(r: &Matrix3<f64>, st: f64, ct: f64, (sa, ca): (f64, f64)) -> Matrix3<f64> {
    // The rotation part of A_i: [[ct, -st ca, st sa], [st, ct ca, -ct sa], [0, sa, ca]].
    let (m01, m02, m11, m12) = (-st * ca, st * sa, ct * ca, -ct * sa);
    let (x, y, z) = (r.column(0), r.column(1), r.column(2));
    // Columns of R_{i-1} Rz(theta) Rx(alpha); the third row of Rz Rx has a zero first entry.
    #[rustfmt::skip]
    let next = Matrix3::new(
        x[0] * ct + y[0] * st, x[0] * m01 + y[0] * m11 + z[0] * sa, x[0] * m02 + y[0] * m12 + z[0] * ca,
        x[1] * ct + y[1] * st, x[1] * m01 + y[1] * m11 + z[1] * sa, x[1] * m02 + y[1] * m12 + z[1] * ca,
        x[2] * ct + y[2] * st, x[2] * m01 + y[2] * m11 + z[2] * sa, x[2] * m02 + y[2] * m12 + z[2] * ca,
    );
    next
}

/// The last frame's origin in frame 0 (`ws.tool_position()` after [`frames`], the same bits)
/// from the joints' `[theta, sin, cos, d]` already in `trig` ([`joint_trig_len`] at q, which
/// the step's end has), without placing the frames: the pen's point each step.
#[inline(always)]
pub(crate) fn tool_position_at_trig_len<L: Len>(
    len: L,
    robot: &Robot,
    trig: &[[f64; 4]],
) -> Vector3<f64> {
    let n = len.get();
    let links = &robot.links()[..n];
    let trig = &trig[..n];
    let [_, st, ct, d] = trig[0];
    let mut o = Vector3::new(links[0].a * ct, links[0].a * st, d);
    if n == 1 {
        return o;
    }
    if robot.parallel_axes() {
        return parallel_tool_position(robot, trig, o);
    }
    let mut r = first_rotation(st, ct, robot.alpha_trig(0));
    for (i, link) in links.iter().enumerate().skip(1) {
        let [_, st, ct, d] = trig[i];
        o += origin_step(&r, link.a, st, ct, d);
        // The last frame's rotation is not needed for its origin.
        if i + 1 < n {
            r = rotation_step(&r, st, ct, robot.alpha_trig(i));
        }
    }
    o
}

/// [`tool_position_len`]'s chain when every twist is a multiple of pi (sin alpha exactly 0,
/// cos alpha +-1): each rotation is a turn about z with the z axis along +-z, so only x and y's
/// first two entries and z's last move; the general form's other products are exact zeros,
/// and the sums here are its sums without them (the same bits but for the sign of a zero).
/// `o` is frame 1's origin.
#[inline(always)]
fn parallel_tool_position(robot: &Robot, trig: &[[f64; 4]], mut o: Vector3<f64>) -> Vector3<f64> {
    let n = trig.len();
    let links = &robot.links()[..n];
    let [_, st, ct, _] = trig[0];
    let ca = robot.alpha_trig(0).1;
    // R's columns x = (x0, x1, 0), y = (y0, y1, 0), z = (0, 0, z2), from frame 1's.
    let (mut x0, mut x1, mut y0, mut y1, mut z2) = (ct, st, -st * ca, ct * ca, ca);
    for (i, link) in links.iter().enumerate().skip(1) {
        let [_, st, ct, d] = trig[i];
        let (act, ast) = (link.a * ct, link.a * st);
        o[0] += x0 * act + y0 * ast;
        o[1] += x1 * act + y1 * ast;
        o[2] += z2 * d;
        if i + 1 < n {
            let ca = robot.alpha_trig(i).1;
            let (m01, m11) = (-st * ca, ct * ca);
            (x0, x1, y0, y1) = (
                x0 * ct + y0 * st,
                x1 * ct + y1 * st,
                x0 * m01 + y0 * m11,
                x1 * m01 + y1 * m11,
            );
            z2 *= ca;
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{presets, Orientation};

    #[test]
    fn the_tool_position_is_the_last_frame_origin_to_the_bit() {
        for robot in [presets::scara(Orientation::Vertical), presets::puma560()] {
            let n = robot.dof();
            let mut ws = Workspace::new(&robot);
            let mut other = Workspace::new(&robot);
            for s in 0..20 {
                let q: alloc::vec::Vec<f64> =
                    (0..n).map(|k| 0.37 * (s * n + k) as f64 - 1.9).collect();
                frames(&robot, &mut ws, &q);
                crate::algorithm::joint_trig(&robot, &q, &mut other.joint_trig);
                let p =
                    with_len!(n, len => tool_position_at_trig_len(len, &robot, &other.joint_trig));
                assert_eq!(p, ws.pos[n], "{} at {q:?}", robot.name());
                assert_eq!(other.joint_trig[..n], ws.joint_trig[..n]);
            }
        }
    }
}
