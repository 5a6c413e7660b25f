//! Picking: which body is under a pixel, and where the ray meets it (ray against oriented
//! boxes; a cylinder is picked by its bounding box).

use nalgebra::{Matrix4, Point3, Vector3};

use crate::camera::Viewport;
use crate::frame::Frame;

/// A body under the cursor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pick {
    /// Index into [`Frame::bodies`].
    pub body: usize,
    /// Where the ray enters the body, in the lab frame (robot frame 0), m.
    pub point_lab: Point3<f32>,
    /// Distance from the ray's origin to the hit, m.
    pub distance_m: f32,
}

/// Where a ray (`origin`, unit `dir`) enters the box of edges `size` centred at `pose` (rigid),
/// as the distance along the ray; None if it misses or the box is behind the origin.
pub fn ray_obb(
    origin: &Point3<f32>,
    dir: &Vector3<f32>,
    pose: &Matrix4<f32>,
    size: [f32; 3],
) -> Option<f32> {
    let inv = pose.try_inverse()?;
    let o = inv.transform_point(origin);
    let d = inv.transform_vector(dir);
    let mut t_min = f32::NEG_INFINITY;
    let mut t_max = f32::INFINITY;
    for axis in 0..3 {
        let half = 0.5 * size[axis];
        if d[axis].abs() < 1e-12 {
            if o[axis].abs() > half {
                return None;
            }
            continue;
        }
        let t1 = (-half - o[axis]) / d[axis];
        let t2 = (half - o[axis]) / d[axis];
        t_min = t_min.max(t1.min(t2));
        t_max = t_max.min(t1.max(t2));
        if t_min > t_max {
            return None;
        }
    }
    if t_max < 0.0 {
        return None;
    }
    // Inside the box: the hit is the origin itself.
    Some(t_min.max(0.0))
}

impl Frame<'_> {
    /// The pixel (x right, y down) where a lab-frame point appears, or None behind the eye.
    pub fn project(&self, point_lab: &Point3<f32>, viewport: Viewport) -> Option<[f32; 2]> {
        let world = self.world_from_lab().transform_point(point_lab);
        self.camera.project(&world, viewport)
    }

    /// The nearest body under a pixel and the lab-frame point where the ray enters it. The
    /// table is not pickable.
    pub fn pick(&self, pixel: [f32; 2], viewport: Viewport) -> Option<Pick> {
        let (origin_w, dir_w) = self.camera.ray(pixel, viewport)?;
        let lab_from_world = self.world_from_lab().transpose();
        let origin = lab_from_world.transform_point(&origin_w);
        let dir = lab_from_world.transform_vector(&dir_w);
        self.bodies
            .iter()
            .enumerate()
            .filter_map(|(i, b)| ray_obb(&origin, &dir, &b.pose, b.size).map(|t| (i, t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(body, t)| Pick {
                body,
                point_lab: origin + dir * t,
                distance_m: t,
            })
    }
}
