//! Coordinate frames drawn as their axes: three bars from the frame's origin along its x, y
//! and z axes, red, green and blue (the usual convention), drawn unlit and over the scene so
//! that a frame inside a link still shows. The page draws the robot's DH frames with them.

use nalgebra::{Matrix4, Point3, Vector3};

use crate::frame::{pose_origin, Body, Rgba};

/// The colours of the x, y and z axes (sRGB): red, green, blue.
pub const AXIS_COLORS: [Rgba; 3] = [
    [0.92, 0.16, 0.16, 1.0],
    [0.12, 0.80, 0.22, 1.0],
    [0.20, 0.42, 1.00, 1.0],
];

/// One coordinate frame to draw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// Rigid pose of the frame in the lab frame: its columns are the axes, its translation
    /// the origin.
    pub pose: Matrix4<f32>,
    /// Length of each axis bar, m.
    pub length_m: f32,
    /// Width of each bar (a square section), m.
    pub width_m: f32,
}

impl Axes {
    /// The frame at `pose` with bars `length_m` long and `width_m` wide.
    pub fn new(pose: Matrix4<f32>, length_m: f32, width_m: f32) -> Axes {
        Axes {
            pose,
            length_m,
            width_m,
        }
    }

    /// The frame's origin in the lab frame.
    pub fn origin(&self) -> Point3<f32> {
        pose_origin(&self.pose)
    }

    /// Unit vector of axis `k` (0 x, 1 y, 2 z; clamped to 2) in the lab frame.
    pub fn direction(&self, k: usize) -> Vector3<f32> {
        self.pose.fixed_view::<3, 1>(0, k.min(2)).into_owned()
    }

    /// The lab-frame point a `fraction` of the way along axis `k` from the origin (1 is the
    /// bar's tip).
    pub fn along(&self, k: usize, fraction: f32) -> Point3<f32> {
        self.origin() + self.direction(k) * (fraction * self.length_m)
    }

    /// The three bars, x, y, z, as boxes in [`AXIS_COLORS`]: bar k runs from the origin to the
    /// tip of axis k, its long edge along the frame's axis k.
    pub fn bars(&self) -> [Body; 3] {
        core::array::from_fn(|k| {
            let mut size = [self.width_m; 3];
            size[k] = self.length_m;
            let mut offset = Vector3::zeros();
            offset[k] = 0.5 * self.length_m;
            Body::cuboid(
                size,
                self.pose * Matrix4::new_translation(&offset),
                AXIS_COLORS[k],
            )
        })
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    const TOL_M: f32 = 1e-6;

    #[test]
    fn each_bar_runs_from_the_origin_to_its_axis_tip_in_its_colour() {
        let rot = Rotation3::from_euler_angles(0.3, -1.1, 2.0).to_homogeneous();
        let pose = Matrix4::new_translation(&Vector3::new(0.6, -0.2, 0.05)) * rot;
        let axes = Axes::new(pose, 0.12, 0.01);
        for (k, bar) in axes.bars().iter().enumerate() {
            assert_eq!(bar.color, AXIS_COLORS[k]);
            assert_eq!(bar.size[k], 0.12);
            assert_eq!(bar.size[(k + 1) % 3], 0.01);
            // The bar's own axis k is the frame's axis k.
            let long = bar.pose.fixed_view::<3, 1>(0, k).into_owned();
            assert!((long - axes.direction(k)).norm() < TOL_M);
            let centre = pose_origin(&bar.pose);
            let near = centre - long * (0.5 * bar.size[k]);
            let far = centre + long * (0.5 * bar.size[k]);
            assert!(
                (near - axes.origin()).norm() < TOL_M,
                "bar {k} starts at {near}"
            );
            assert!(
                (far - axes.along(k, 1.0)).norm() < TOL_M,
                "bar {k} ends at {far}"
            );
        }
        // The directions are the pose's columns: x y z, right-handed.
        let (x, y, z) = (axes.direction(0), axes.direction(1), axes.direction(2));
        assert!((x.cross(&y) - z).norm() < TOL_M);
        assert!((axes.along(1, 0.5) - axes.origin() - y * 0.06).norm() < TOL_M);
    }

    #[test]
    fn the_colours_are_red_green_blue() {
        for (k, c) in AXIS_COLORS.iter().enumerate() {
            let strongest = (0..3).max_by(|&a, &b| c[a].total_cmp(&c[b])).unwrap();
            assert_eq!(strongest, k, "axis {k}'s colour {c:?}");
        }
    }
}
