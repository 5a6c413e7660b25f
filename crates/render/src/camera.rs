//! The orbit camera and the pure math the page needs without a GPU: view and projection
//! matrices, projecting a point to a pixel, and the ray under a pixel.

use core::f32::consts::FRAC_PI_2;

use nalgebra::{Matrix4, Point3, Vector3, Vector4};

/// The drawable's size in physical pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Viewport {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
}

impl Viewport {
    /// Width over height (1 for an empty viewport).
    pub fn aspect(&self) -> f32 {
        if self.width == 0 || self.height == 0 {
            1.0
        } else {
            self.width as f32 / self.height as f32
        }
    }
}

/// Closest the camera may come to its target, m.
pub const MIN_DISTANCE_M: f32 = 0.2;
/// Farthest the camera may go from its target, m.
pub const MAX_DISTANCE_M: f32 = 12.0;
/// Highest and lowest pitch, rad (just short of the poles, where yaw is undefined).
pub const MAX_PITCH_RAD: f32 = FRAC_PI_2 - 0.01;
/// Orbit rate of a mouse drag, rad per pixel.
pub const ORBIT_RAD_PER_PX: f32 = 0.008;

/// An orbit camera in the world frame (z up): it looks at `target` from `distance_m` away,
/// `yaw_rad` around the world z axis (0 looks from -y towards +y) and `pitch_rad` above the
/// horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Angle about world z, rad; 0 puts the eye on the -y side of the target.
    pub yaw_rad: f32,
    /// Elevation above the target's horizontal plane, rad.
    pub pitch_rad: f32,
    /// Eye-to-target distance, m.
    pub distance_m: f32,
    /// Point looked at (world frame).
    pub target: Point3<f32>,
    /// Vertical field of view, rad.
    pub fov_y_rad: f32,
    /// Near clipping distance, m.
    pub near_m: f32,
    /// Far clipping distance, m.
    pub far_m: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera::home(0.0)
    }
}

impl Camera {
    /// The reset view for an orientation (rad about the lab's x axis): the whole table in
    /// view, from the front and above; lower when the table stands up.
    pub fn home(rot_up_rad: f32) -> Camera {
        let vertical = rot_up_rad.abs() > 0.25 * FRAC_PI_2;
        Camera {
            yaw_rad: -0.35,
            pitch_rad: if vertical { 0.3 } else { 0.75 },
            distance_m: 2.6,
            // The table's centre, a little below the base (top at -0.1 m in the lab frame).
            target: if vertical {
                Point3::new(0.0, 0.1, 0.0)
            } else {
                Point3::new(0.0, 0.0, -0.1)
            },
            fov_y_rad: 0.7,
            near_m: 0.02,
            far_m: 40.0,
        }
    }

    /// Back to [`Camera::home`] for this orientation.
    pub fn reset(&mut self, rot_up_rad: f32) {
        *self = Camera::home(rot_up_rad);
    }

    /// Unit vector from the target towards the eye.
    pub fn back(&self) -> Vector3<f32> {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vector3::new(sy * cp, -cy * cp, sp)
    }

    /// The eye position (world frame).
    pub fn eye(&self) -> Point3<f32> {
        self.target + self.back() * self.distance_m
    }

    /// Turns the view by a drag of (`dx_px`, `dy_px`): right drags spin the scene right, down
    /// drags look from higher up.
    pub fn orbit(&mut self, dx_px: f32, dy_px: f32) {
        self.yaw_rad -= dx_px * ORBIT_RAD_PER_PX;
        self.pitch_rad =
            (self.pitch_rad + dy_px * ORBIT_RAD_PER_PX).clamp(-MAX_PITCH_RAD, MAX_PITCH_RAD);
    }

    /// Moves the target so that the point under the cursor follows a drag of
    /// (`dx_px`, `dy_px`) at the target's depth.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, viewport: Viewport) {
        let h = viewport.height.max(1) as f32;
        let m_per_px = 2.0 * self.distance_m * (0.5 * self.fov_y_rad).tan() / h;
        let (right, up) = self.right_up();
        self.target += (-right * dx_px + up * dy_px) * m_per_px;
    }

    /// Multiplies the distance by `factor` (< 1 zooms in), within the allowed range.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_m = (self.distance_m * factor).clamp(MIN_DISTANCE_M, MAX_DISTANCE_M);
        }
    }

    /// The camera's right and up unit vectors (world frame).
    fn right_up(&self) -> (Vector3<f32>, Vector3<f32>) {
        let back = self.back();
        let right = Vector3::z().cross(&back).normalize();
        let up = back.cross(&right);
        (right, up)
    }

    /// World-to-eye transform (right-handed, the eye looks along its -z).
    pub fn view(&self) -> Matrix4<f32> {
        Matrix4::look_at_rh(&self.eye(), &self.target, &Vector3::z())
    }

    /// Perspective projection to wgpu's clip space (depth 0 at near, 1 at far).
    pub fn projection(&self, aspect: f32) -> Matrix4<f32> {
        let f = 1.0 / (0.5 * self.fov_y_rad).tan();
        let (n, fa) = (self.near_m, self.far_m);
        #[rustfmt::skip]
        let p = Matrix4::new(
            f / aspect, 0.0, 0.0, 0.0,
            0.0, f, 0.0, 0.0,
            0.0, 0.0, fa / (n - fa), n * fa / (n - fa),
            0.0, 0.0, -1.0, 0.0,
        );
        p
    }

    /// Projection times view: world point to clip space.
    pub fn view_projection(&self, viewport: Viewport) -> Matrix4<f32> {
        self.projection(viewport.aspect()) * self.view()
    }

    /// The pixel (x right, y down, from the top-left corner) where a world point appears, or
    /// None if it is behind the eye.
    pub fn project(&self, world: &Point3<f32>, viewport: Viewport) -> Option<[f32; 2]> {
        let clip = self.view_projection(viewport) * world.to_homogeneous();
        if clip.w <= 1e-6 {
            return None;
        }
        let (nx, ny) = (clip.x / clip.w, clip.y / clip.w);
        Some([
            (nx + 1.0) * 0.5 * viewport.width as f32,
            (1.0 - ny) * 0.5 * viewport.height as f32,
        ])
    }

    /// The ray through a pixel (x right, y down): origin on the near plane and unit
    /// direction, in the world frame.
    pub fn ray(&self, pixel: [f32; 2], viewport: Viewport) -> Option<(Point3<f32>, Vector3<f32>)> {
        let (w, h) = (viewport.width.max(1) as f32, viewport.height.max(1) as f32);
        let nx = 2.0 * pixel[0] / w - 1.0;
        let ny = 1.0 - 2.0 * pixel[1] / h;
        let inv = self.view_projection(viewport).try_inverse()?;
        let unproject = |z: f32| {
            let p = inv * Vector4::new(nx, ny, z, 1.0);
            Point3::new(p.x / p.w, p.y / p.w, p.z / p.w)
        };
        let near = unproject(0.0);
        let far = unproject(1.0);
        let dir = (far - near).try_normalize(1e-9)?;
        Some((near, dir))
    }
}
