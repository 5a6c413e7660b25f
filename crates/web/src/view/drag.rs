//! SimTwo's body drag as geometry: the link under the cursor, the grabbed point in the link's
//! own frame, the plane the spring's end moves in (through the grabbed point, facing the
//! camera), and the spring force on the link. Pure; the page only feeds it pixels.

use idlab_core::sim::{ForceKind, PointForce};
use idlab_render::Viewport;
use nalgebra::{Point3, Vector3};

use crate::view::arm;
use crate::view::scene::Scene;

/// Stiffness of the mouse-drag spring, N/m (SimTwo drags bodies through a soft spring).
pub const DRAG_STIFFNESS_N_PER_M: f64 = 30.0;
/// Damping of the mouse-drag spring, N s/m.
pub const DRAG_DAMPING_N_S_PER_M: f64 = 1.0;

/// A link held by the mouse.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grab {
    /// Which link (0-based, the robot's link index).
    pub link: usize,
    /// The grabbed point in the link's frame (frame `link + 1`, at its distal joint), m.
    pub point_local: Vector3<f64>,
    /// A point of the drag plane, lab frame.
    pub plane_point: Point3<f32>,
    /// The drag plane's normal (towards the camera), lab frame.
    pub plane_normal: Vector3<f32>,
}

/// The robot link drawn as scene body `body`, if it is one that can be dragged.
pub fn link_of(body: usize) -> Option<usize> {
    match body {
        arm::LINK1 => Some(0),
        arm::LINK2 => Some(1),
        arm::PEN => Some(2),
        _ => None,
    }
}

impl Grab {
    /// Grabs the link under `pixel` (physical px) of `scene` as last posed; None if the pixel
    /// shows no link.
    pub fn at(scene: &Scene, pixel: [f32; 2], viewport: Viewport) -> Option<Grab> {
        let frame = scene.frame();
        let hit = frame.pick(pixel, viewport)?;
        let link = link_of(hit.body)?;
        let ws = scene.workspace();
        let p = hit.point_lab.coords.cast::<f64>();
        let point_local = ws.rot[link + 1].transpose() * (p - ws.pos[link + 1]);
        let lab_from_world = frame.world_from_lab().transpose();
        Some(Grab {
            link,
            point_local,
            plane_point: hit.point_lab,
            plane_normal: lab_from_world.transform_vector(&scene.camera.back()),
        })
    }

    /// Where the spring's end is with the cursor at `pixel`: the camera ray through it met with
    /// the drag plane, lab frame, m. None if the ray runs along the plane.
    pub fn target(
        &self,
        scene: &Scene,
        pixel: [f32; 2],
        viewport: Viewport,
    ) -> Option<Vector3<f64>> {
        let (origin_w, dir_w) = scene.camera.ray(pixel, viewport)?;
        let lab_from_world = scene.frame().world_from_lab().transpose();
        let origin = lab_from_world.transform_point(&origin_w);
        let dir = lab_from_world.transform_vector(&dir_w);
        let denom = dir.dot(&self.plane_normal);
        if denom.abs() < 1e-6 {
            return None;
        }
        let t = (self.plane_point - origin).dot(&self.plane_normal) / denom;
        Some((origin + dir * t).coords.cast::<f64>())
    }

    /// The spring from the grabbed point to `target` (lab frame).
    pub fn spring(&self, target: Vector3<f64>) -> PointForce {
        PointForce {
            link: self.link,
            point: self.point_local,
            kind: ForceKind::Spring {
                target,
                stiffness: DRAG_STIFFNESS_N_PER_M,
                damping: DRAG_DAMPING_N_S_PER_M,
            },
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use idlab_core::{presets, Orientation};
    use idlab_render::pose_origin;

    const VIEWPORT: Viewport = Viewport {
        width: 640,
        height: 480,
    };

    fn scene(orientation: Orientation) -> Scene {
        let mut s = Scene::new(presets::scara(orientation), &[0.9, -0.4, 0.0]);
        if orientation == Orientation::Vertical {
            s.rot_up_rad = core::f32::consts::FRAC_PI_2;
        }
        s.camera.reset(s.rot_up_rad);
        s
    }

    fn centre_pixel(s: &Scene, body: usize) -> [f32; 2] {
        let centre = pose_origin(&s.arm.bodies[body].pose);
        s.frame().project(&centre, VIEWPORT).unwrap()
    }

    #[test]
    fn a_link_is_grabbed_at_a_point_of_its_own_frame() {
        for orientation in [Orientation::Horizontal, Orientation::Vertical] {
            let s = scene(orientation);
            for (body, link) in [(arm::LINK1, 0), (arm::LINK2, 1)] {
                let g = Grab::at(&s, centre_pixel(&s, body), VIEWPORT).unwrap();
                assert_eq!(g.link, link);
                // Back to the lab frame, the local point is where the ray hit.
                let ws = s.workspace();
                let lab = ws.rot[link + 1] * g.point_local + ws.pos[link + 1];
                let hit = g.plane_point.coords.cast::<f64>();
                assert!((lab - hit).norm() < 1e-5, "{orientation:?} link {link}");
                // The hit is on the link's box: within half its length of its centre, along x.
                let a = s.arm.bodies[body].size[0] as f64;
                assert!(g.point_local.x.abs() <= a + 1e-6 && g.point_local.x <= 1e-6);
            }
        }
    }

    #[test]
    fn no_grab_off_the_arm() {
        let s = scene(Orientation::Horizontal);
        assert!(
            Grab::at(&s, [2.0, 2.0], VIEWPORT).is_none(),
            "the background"
        );
        assert_eq!(link_of(arm::PEN + 1), None, "a housing is not dragged");
    }

    #[test]
    fn the_target_under_the_grab_pixel_is_the_grabbed_point() {
        let s = scene(Orientation::Horizontal);
        let pixel = centre_pixel(&s, arm::LINK2);
        let g = Grab::at(&s, pixel, VIEWPORT).unwrap();
        let t = g.target(&s, pixel, VIEWPORT).unwrap();
        assert!((t - g.plane_point.coords.cast::<f64>()).norm() < 1e-4);
    }

    #[test]
    fn a_moved_cursor_gives_a_target_on_the_plane_under_the_cursor() {
        let s = scene(Orientation::Vertical);
        let pixel = centre_pixel(&s, arm::LINK1);
        let g = Grab::at(&s, pixel, VIEWPORT).unwrap();
        let moved = [pixel[0] + 60.0, pixel[1] - 40.0];
        let t = g.target(&s, moved, VIEWPORT).unwrap();
        let off_plane = (t.cast::<f32>() - g.plane_point.coords).dot(&g.plane_normal);
        assert!(off_plane.abs() < 1e-4, "{off_plane}");
        let seen = s
            .frame()
            .project(&Point3::from(t.cast::<f32>()), VIEWPORT)
            .unwrap();
        assert!((seen[0] - moved[0]).abs() < 0.05 && (seen[1] - moved[1]).abs() < 0.05);
    }

    #[test]
    fn a_ray_along_the_plane_gives_no_target() {
        let s = scene(Orientation::Horizontal);
        let pixel = centre_pixel(&s, arm::LINK2);
        let g = Grab::at(&s, pixel, VIEWPORT).unwrap();
        // A plane that contains the ray through the pixel (horizontal: lab = world).
        let (_, dir) = s.camera.ray(pixel, VIEWPORT).unwrap();
        let edge_on = Grab {
            plane_normal: dir.cross(&Vector3::x()).normalize(),
            ..g
        };
        assert!(edge_on.target(&s, pixel, VIEWPORT).is_none());
        assert!(g.target(&s, pixel, VIEWPORT).is_some());
    }

    #[test]
    fn the_spring_pulls_the_grabbed_point_with_the_drag_constants() {
        let g = Grab {
            link: 1,
            point_local: Vector3::new(-0.2, 0.0, 0.0),
            plane_point: Point3::origin(),
            plane_normal: Vector3::z(),
        };
        let f = g.spring(Vector3::new(0.5, 0.1, 0.0));
        assert_eq!(f.link, 1);
        assert_eq!(f.point, g.point_local);
        assert_eq!(
            f.kind,
            ForceKind::Spring {
                target: Vector3::new(0.5, 0.1, 0.0),
                stiffness: DRAG_STIFFNESS_N_PER_M,
                damping: DRAG_DAMPING_N_S_PER_M,
            }
        );
    }
}
