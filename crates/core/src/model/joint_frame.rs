//! What the joint-frame recursions (`algorithm/chain.rs`) need of each link, constant for a
//! robot and so computed once, when the robot is built.
//!
//! Link i's joint frame is B_i = F_{i-1} Rz(theta_i) Tz(d_i): its z axis is the joint axis and
//! the link's body is fixed in it, at F_i = B_i Tx(a_i) Rx(alpha_i). Stored per link as
//! `[a, sin alpha, cos alpha, m, h_x, h_y, h_z, Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`: the DH offsets to
//! the next joint frame, the mass, the first moment h = m c and the rotational inertia about
//! B_i's origin, all in B_i.

use super::robot::Link;

/// The 13 constants of one link (see the module doc), for (sin alpha, cos alpha) = (`sa`, `ca`).
pub(crate) fn joint_frame_constants(link: &Link, sa: f64, ca: f64) -> [f64; 13] {
    // The centre of mass in B_i: Tx(a) Rx(alpha) applied to c (given in F_i).
    let c = link.com;
    let c = [c[0] + link.a, ca * c[1] - sa * c[2], sa * c[1] + ca * c[2]];
    // The tensor about the centre, Rx I Rx^T (its symmetric part).
    let t = &link.inertia;
    let sym = |r: usize, s: usize| 0.5 * (t[(r, s)] + t[(s, r)]);
    let (xx, yy, zz, xy, xz, yz) = (
        t[(0, 0)],
        t[(1, 1)],
        t[(2, 2)],
        sym(0, 1),
        sym(0, 2),
        sym(1, 2),
    );
    let (cc, ss, cs) = (ca * ca, sa * sa, ca * sa);
    let r_yy = cc * yy - 2.0 * cs * yz + ss * zz;
    let (r_xx, r_zz) = (xx, yy + zz - r_yy);
    let (r_xy, r_xz) = (ca * xy - sa * xz, sa * xy + ca * xz);
    let r_yz = cs * (yy - zz) + (cc - ss) * yz;
    // About the origin (parallel axes): + m (|c|^2 1 - c c^T).
    let m = link.mass;
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    [
        link.a,
        sa,
        ca,
        m,
        m * c[0],
        m * c[1],
        m * c[2],
        r_xx + m * (c2 - c[0] * c[0]),
        r_yy + m * (c2 - c[1] * c[1]),
        r_zz + m * (c2 - c[2] * c[2]),
        r_xy - m * c[0] * c[1],
        r_xz - m * c[0] * c[2],
        r_yz - m * c[1] * c[2],
    ]
}
