//! Native tests of the camera, projection and picking math (no GPU).

use core::f32::consts::FRAC_PI_2;

use nalgebra::{Matrix4, Point3, Rotation3, Vector3};

use crate::{
    ray_obb, world_from_lab, Axes, Body, Camera, Frame, FrameKey, GhostFrame, Table, TracePoint,
    Viewport,
};

/// Pixel agreement between projecting a point and casting a ray back through it.
const PIXEL_TOL: f32 = 1e-2;
/// Metric agreement of ray hits, m.
const POSITION_TOL_M: f32 = 1e-4;

const VIEWPORT: Viewport = Viewport {
    width: 800,
    height: 600,
};

fn translation(x: f32, y: f32, z: f32) -> Matrix4<f32> {
    Matrix4::new_translation(&Vector3::new(x, y, z))
}

fn frame<'a>(bodies: &'a [Body], rot_up_rad: f32) -> Frame<'a> {
    Frame {
        table: Table::lab(-0.1),
        bodies,
        rot_up_rad,
        trace: &[],
        trace_generation: 0,
        trace_dot_m: 0.004,
        axes: &[],
        ghost: None,
        camera: Camera::home(rot_up_rad),
        background: [0.0, 0.0, 0.0, 1.0],
    }
}

/// Distance from point p to the line (o, unit d).
fn distance_to_ray(p: &Point3<f32>, o: &Point3<f32>, d: &Vector3<f32>) -> f32 {
    let v = p - o;
    (v - d * v.dot(d)).norm()
}

#[test]
fn the_target_projects_to_the_viewport_centre() {
    let camera = Camera::home(0.0);
    let [x, y] = camera.project(&camera.target, VIEWPORT).unwrap();
    assert!(
        (x - 400.0).abs() < PIXEL_TOL && (y - 300.0).abs() < PIXEL_TOL,
        "{x} {y}"
    );
}

#[test]
fn up_in_the_world_is_up_on_screen_and_right_is_right() {
    let camera = Camera {
        yaw_rad: 0.0,
        ..Camera::home(0.0)
    };
    let c = camera.project(&camera.target, VIEWPORT).unwrap();
    let up = camera
        .project(&(camera.target + Vector3::z() * 0.1), VIEWPORT)
        .unwrap();
    let right = camera
        .project(&(camera.target + Vector3::x() * 0.1), VIEWPORT)
        .unwrap();
    assert!(up[1] < c[1], "pixel y grows downwards");
    assert!(right[0] > c[0], "from -y, +x is to the right");
}

#[test]
fn points_behind_the_eye_do_not_project() {
    let camera = Camera::home(0.0);
    let behind = camera.eye() + camera.back() * 1.0;
    assert_eq!(camera.project(&behind, VIEWPORT), None);
}

#[test]
fn the_ray_through_a_projected_point_passes_through_it() {
    let camera = Camera {
        yaw_rad: 0.7,
        pitch_rad: 0.4,
        distance_m: 3.0,
        ..Camera::home(0.0)
    };
    for p in [
        Point3::new(0.3, -0.2, 0.1),
        Point3::new(-0.5, 0.5, -0.1),
        Point3::new(0.9, 0.1, 0.4),
    ] {
        let pixel = camera.project(&p, VIEWPORT).unwrap();
        let (o, d) = camera.ray(pixel, VIEWPORT).unwrap();
        assert!((d.norm() - 1.0).abs() < 1e-5);
        assert!(distance_to_ray(&p, &o, &d) < POSITION_TOL_M, "{p}");
        assert!(
            (p - o).dot(&d) > 0.0,
            "the point lies ahead of the ray origin"
        );
    }
}

#[test]
fn orbit_clamps_pitch_short_of_the_poles() {
    let mut camera = Camera::home(0.0);
    camera.orbit(0.0, 1e6);
    assert!(camera.pitch_rad <= crate::MAX_PITCH_RAD);
    camera.orbit(0.0, -1e7);
    assert!(camera.pitch_rad >= -crate::MAX_PITCH_RAD);
    let yaw = camera.yaw_rad;
    camera.orbit(10.0, 0.0);
    assert!((camera.yaw_rad - (yaw - 10.0 * crate::ORBIT_RAD_PER_PX)).abs() < 1e-6);
}

#[test]
fn zoom_stays_within_its_range_and_ignores_bad_factors() {
    let mut camera = Camera::home(0.0);
    camera.zoom(1e-6);
    assert_eq!(camera.distance_m, crate::MIN_DISTANCE_M);
    camera.zoom(1e9);
    assert_eq!(camera.distance_m, crate::MAX_DISTANCE_M);
    camera.zoom(f32::NAN);
    camera.zoom(-2.0);
    assert_eq!(camera.distance_m, crate::MAX_DISTANCE_M);
}

#[test]
fn pan_keeps_the_point_under_the_cursor() {
    let mut camera = Camera::home(0.0);
    let target = camera.target;
    let before = camera.project(&target, VIEWPORT).unwrap();
    camera.pan(40.0, -25.0, VIEWPORT);
    let after = camera.project(&target, VIEWPORT).unwrap();
    // The old target moved with the drag, and the view direction did not change.
    assert!((after[0] - before[0] - 40.0).abs() < 0.05, "{after:?}");
    assert!((after[1] - before[1] + 25.0).abs() < 0.05, "{after:?}");
    assert!((camera.target - target).dot(&camera.back()).abs() < 1e-6);
}

#[test]
fn reset_returns_to_the_home_view() {
    let mut camera = Camera::home(FRAC_PI_2);
    camera.orbit(100.0, 30.0);
    camera.zoom(0.5);
    camera.pan(10.0, 10.0, VIEWPORT);
    camera.reset(FRAC_PI_2);
    assert_eq!(camera, Camera::home(FRAC_PI_2));
}

#[test]
fn the_vertical_orientation_turns_lab_minus_y_into_world_down() {
    // Vertical SCARA: gravity is (0, -g, 0) in frame 0 and must point down in the world.
    let g = world_from_lab(FRAC_PI_2).transform_vector(&Vector3::new(0.0, -1.0, 0.0));
    assert!((g - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-6);
    let h = world_from_lab(0.0).transform_vector(&Vector3::new(0.0, 0.0, -1.0));
    assert!((h - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-6);
}

#[test]
fn ray_obb_hits_the_near_face_of_a_box() {
    let pose = translation(1.0, 0.0, 0.0);
    let t = ray_obb(&Point3::origin(), &Vector3::x(), &pose, [0.2, 0.2, 0.2]).unwrap();
    assert!((t - 0.9).abs() < 1e-6);
    assert_eq!(
        ray_obb(&Point3::origin(), &-Vector3::x(), &pose, [0.2, 0.2, 0.2]),
        None
    );
    assert_eq!(
        ray_obb(
            &Point3::new(0.0, 0.2, 0.0),
            &Vector3::x(),
            &pose,
            [0.2, 0.2, 0.2]
        ),
        None
    );
}

#[test]
fn ray_obb_respects_the_box_rotation() {
    // A long thin box along y once turned 90 deg about z: a ray along x at y = 0.25 misses
    // the unrotated box (extent 0.02 in y) but hits the rotated one... and the reverse.
    let size = [0.6, 0.02, 0.02];
    let turned = translation(0.0, 0.0, 0.0)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2).to_homogeneous();
    let origin = Point3::new(-1.0, 0.25, 0.0);
    assert!(ray_obb(&origin, &Vector3::x(), &Matrix4::identity(), size).is_none());
    let t = ray_obb(&origin, &Vector3::x(), &turned, size).unwrap();
    assert!((t - 0.99).abs() < 1e-5, "{t}");
}

#[test]
fn a_ray_starting_inside_a_box_hits_at_its_origin() {
    let t = ray_obb(
        &Point3::origin(),
        &Vector3::y(),
        &Matrix4::identity(),
        [1.0, 1.0, 1.0],
    );
    assert_eq!(t, Some(0.0));
}

#[test]
fn pick_finds_the_body_under_its_projected_centre() {
    let bodies = [
        Body::cuboid(
            [0.6, 0.04, 0.04],
            translation(0.3, 0.0, 0.0),
            [1.0, 0.0, 0.0, 1.0],
        ),
        Body::cuboid(
            [0.4, 0.04, 0.04],
            translation(0.6, 0.2, 0.0),
            [0.0, 0.0, 1.0, 1.0],
        ),
        Body::cylinder(0.08, 0.1, translation(0.0, 0.0, 0.0), [0.5, 0.5, 0.5, 1.0]),
    ];
    for rot_up in [0.0, FRAC_PI_2] {
        let frame = frame(&bodies, rot_up);
        for (i, centre) in [Point3::new(0.3, 0.0, 0.0), Point3::new(0.6, 0.2, 0.0)]
            .iter()
            .enumerate()
        {
            let pixel = frame.project(centre, VIEWPORT).unwrap();
            let pick = frame.pick(pixel, VIEWPORT).unwrap();
            assert_eq!(pick.body, i, "rot_up {rot_up}");
            // The hit lies on the body's surface, within half its thickness of the centre
            // line through the projected point.
            let local = bodies[i]
                .pose
                .try_inverse()
                .unwrap()
                .transform_point(&pick.point_lab);
            for axis in 0..3 {
                assert!(local[axis].abs() <= 0.5 * bodies[i].size[axis] + POSITION_TOL_M);
            }
            assert!(
                (pick.point_lab - centre).norm() < 0.05,
                "{}",
                pick.point_lab
            );
        }
    }
}

#[test]
fn pick_prefers_the_nearest_body_and_misses_empty_space() {
    let near = Body::cuboid([0.1, 0.1, 0.1], translation(0.0, 0.0, 0.3), [1.0; 4]);
    let far = Body::cuboid([0.1, 0.1, 0.1], translation(0.0, 0.0, 0.0), [1.0; 4]);
    let bodies = [far, near];
    let mut f = frame(&bodies, 0.0);
    // Look straight down at both.
    f.camera.pitch_rad = crate::MAX_PITCH_RAD;
    f.camera.target = Point3::origin();
    let pixel = f.project(&Point3::new(0.0, 0.0, 0.3), VIEWPORT).unwrap();
    let pick = f.pick(pixel, VIEWPORT).unwrap();
    assert_eq!(pick.body, 1);
    assert!((pick.point_lab.z - 0.35).abs() < 1e-3, "{}", pick.point_lab);
    assert_eq!(f.pick([1.0, 1.0], VIEWPORT), None);
}

#[test]
fn the_drawing_surface_sits_on_the_table_top() {
    let table = Table::lab(-0.1);
    let top = table.surface_pose().transform_point(&Point3::origin());
    assert!((top - Point3::new(0.0, 0.0, -0.1)).norm() < 1e-6);
    assert_eq!(table.size, [1.2, 1.2, 0.1]);
}

/// A frame matches the key set from an equal frame, and every change of what it shows (each
/// field, a grown or rewritten trace, a ghost) breaks the match; clear forgets it.
#[test]
fn a_frame_key_matches_only_the_picture_it_kept() {
    let link = Body::cuboid(
        [0.6, 0.04, 0.04],
        translation(0.3, 0.0, 0.0),
        [0.9, 0.4, 0.1, 1.0],
    );
    let bodies = [
        link,
        Body::cylinder(0.05, 0.1, translation(0.6, 0.0, 0.0), [1.0; 4]),
    ];
    let dot = |x: f32| TracePoint {
        x,
        y: 0.1,
        rgb: [0.0; 3],
    };
    let trace = [dot(0.0), dot(0.01), dot(0.02)];
    let axes = [Axes::new(translation(0.0, 0.0, 0.1), 0.1, 0.01)];
    let ghost_bodies = [link];
    let base = Frame {
        trace: &trace[..2],
        trace_generation: 3,
        ..frame(&bodies, 0.0)
    };
    let mut key = FrameKey::default();
    assert!(!key.matches(&base), "an empty key matched");
    key.set(&base);
    assert!(key.matches(&base));
    // The same picture built again (other buffers, equal values) matches.
    let copies = bodies;
    assert!(key.matches(&Frame {
        bodies: &copies,
        ..base
    }));

    let mut moved = bodies;
    moved[1].pose[(0, 3)] += 1e-6;
    let mut camera = base.camera;
    camera.yaw_rad += 0.01;
    let mut table = base.table;
    table.surface_color[0] = 0.5;
    let mut nan = bodies;
    nan[0].size[0] = f32::NAN;
    let ghost = GhostFrame {
        bodies: &ghost_bodies,
        trace: &trace[..1],
        trace_generation: 0,
    };
    let changed: [(&str, Frame<'_>); 14] = [
        (
            "a body moved",
            Frame {
                bodies: &moved,
                ..base
            },
        ),
        (
            "a body fewer",
            Frame {
                bodies: &bodies[..1],
                ..base
            },
        ),
        ("the camera", Frame { camera, ..base }),
        ("the table", Frame { table, ..base }),
        (
            "RotUp",
            Frame {
                rot_up_rad: 0.5,
                ..base
            },
        ),
        (
            "a trace dot more",
            Frame {
                trace: &trace,
                ..base
            },
        ),
        (
            "the trace rewritten",
            Frame {
                trace_generation: 4,
                ..base
            },
        ),
        (
            "the dot size",
            Frame {
                trace_dot_m: 0.005,
                ..base
            },
        ),
        (
            "the DH frames",
            Frame {
                axes: &axes,
                ..base
            },
        ),
        (
            "a ghost",
            Frame {
                ghost: Some(ghost),
                ..base
            },
        ),
        (
            "the background",
            Frame {
                background: [0.1, 0.0, 0.0, 1.0],
                ..base
            },
        ),
        (
            "a NaN",
            Frame {
                bodies: &nan,
                ..base
            },
        ),
        ("no trace", Frame { trace: &[], ..base }),
        (
            "a body more",
            Frame {
                bodies: &[link, link, link],
                ..base
            },
        ),
    ];
    for (what, f) in &changed {
        assert!(!key.matches(f), "{what}: still matched");
    }
    // With a ghost kept, its trace and its bodies count too.
    let with_ghost = Frame {
        ghost: Some(ghost),
        ..base
    };
    key.set(&with_ghost);
    assert!(key.matches(&with_ghost) && !key.matches(&base));
    let ghost_moved = [moved[1]];
    for (what, g) in [
        (
            "a ghost dot more",
            GhostFrame {
                trace: &trace[..2],
                ..ghost
            },
        ),
        (
            "the ghost's trace rewritten",
            GhostFrame {
                trace_generation: 1,
                ..ghost
            },
        ),
        (
            "the ghost moved",
            GhostFrame {
                bodies: &ghost_moved,
                ..ghost
            },
        ),
    ] {
        assert!(
            !key.matches(&Frame {
                ghost: Some(g),
                ..base
            }),
            "{what}: still matched"
        );
    }
    // A NaN frame kept never matches itself: it is drawn every time.
    let nan_frame = Frame {
        bodies: &nan,
        ..base
    };
    key.set(&nan_frame);
    assert!(!key.matches(&nan_frame));
    key.set(&base);
    key.clear();
    assert!(!key.matches(&base), "a cleared key matched");
}
