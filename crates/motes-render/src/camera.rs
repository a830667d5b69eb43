//! Cameras: perspective or orthographic, fixed or orbiting, looking at a target.

use glam::{Mat4, Vec3, Vec4};

/// How the camera projects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Perspective with a vertical field of view in degrees.
    Perspective {
        /// Vertical field of view, degrees. Default 45.
        fov_y_deg: f32,
    },
    /// Orthographic, showing `height` metres vertically.
    Orthographic {
        /// Visible height in metres.
        height: f32,
    },
}

/// A look-at camera; with `orbit_period` it circles the target about `up`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Projection. Default perspective, 45°.
    pub projection: Projection,
    /// Eye position in metres (at time 0 when orbiting). Default (0, 2, 8).
    pub eye: Vec3,
    /// The point looked at. Default (0, 1, 0).
    pub target: Vec3,
    /// Up direction. Default +Y.
    pub up: Vec3,
    /// Seconds per orbit about the target (0: fixed). Default 0.
    pub orbit_period: f32,
    /// Near plane distance in metres. Default 0.05.
    pub near: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            projection: Projection::Perspective { fov_y_deg: 45.0 },
            eye: Vec3::new(0.0, 2.0, 8.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            orbit_period: 0.0,
            near: 0.05,
        }
    }
}

/// A camera fixed at one time, ready to project points.
#[derive(Clone, Copy, Debug)]
pub struct View {
    view: Mat4,
    view_proj: Mat4,
    /// Image size in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Pixels per metre at unit depth (perspective) or everywhere (orthographic).
    scale: f32,
    perspective: bool,
    near: f32,
}

/// A point on screen: pixel coordinates, view depth (metres) and pixels per metre there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenPoint {
    /// Horizontal pixel coordinate (0 at the left edge).
    pub x: f32,
    /// Vertical pixel coordinate (0 at the top edge).
    pub y: f32,
    /// Distance in front of the camera, metres.
    pub depth: f32,
    /// Pixels per metre at this depth.
    pub px_per_m: f32,
}

impl Camera {
    /// The camera at simulation time `t` for a `width × height` image.
    #[must_use]
    pub fn view(&self, t: f32, width: u32, height: u32) -> View {
        let mut eye = self.eye;
        if self.orbit_period > 0.0 {
            let angle = std::f32::consts::TAU * t / self.orbit_period;
            let up = self.up.normalize_or(Vec3::Y);
            eye = self.target + glam::Quat::from_axis_angle(up, angle) * (self.eye - self.target);
        }
        let view = glam::camera::rh::view::look_at_mat4(eye, self.target, self.up);
        let aspect = width as f32 / height.max(1) as f32;
        let (proj, scale, perspective) = match self.projection {
            Projection::Perspective { fov_y_deg } => {
                let fov = fov_y_deg.to_radians().clamp(1e-3, 3.1);
                (
                    glam::camera::rh::proj::opengl::perspective(fov, aspect, self.near, 1e6),
                    0.5 * height as f32 / (0.5 * fov).tan(),
                    true,
                )
            }
            Projection::Orthographic { height: h } => {
                let hh = 0.5 * h;
                (
                    glam::camera::rh::proj::opengl::orthographic(-hh * aspect, hh * aspect, -hh, hh, -1e6, 1e6),
                    height as f32 / h,
                    false,
                )
            }
        };
        View { view, view_proj: proj * view, width, height, scale, perspective, near: self.near }
    }
}

impl View {
    /// The ray through pixel `(x, y)`: origin on the near plane, unit direction.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        let inv = self.view_proj.inverse();
        let (nx, ny) = (2.0 * x / self.width as f32 - 1.0, 1.0 - 2.0 * y / self.height as f32);
        let a = inv * Vec4::new(nx, ny, -1.0, 1.0);
        let b = inv * Vec4::new(nx, ny, 1.0, 1.0);
        let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
        (a, (b - a).normalize_or(Vec3::NEG_Z))
    }

    /// Projects a world point; `None` behind the camera.
    #[must_use]
    pub fn project(&self, p: Vec3) -> Option<ScreenPoint> {
        let c = self.view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        // In a perspective projection the clip w is the view depth; orthographic needs the view z.
        let depth = if self.perspective { c.w } else { -(self.view.row(2).dot(Vec4::new(p.x, p.y, p.z, 1.0))) };
        if self.perspective && depth < self.near {
            return None;
        }
        let (nx, ny) = (c.x / c.w, c.y / c.w);
        let px_per_m = if self.perspective { self.scale / depth } else { self.scale };
        Some(ScreenPoint {
            x: (nx * 0.5 + 0.5) * self.width as f32,
            y: (0.5 - ny * 0.5) * self.height as f32,
            depth,
            px_per_m,
        })
    }
}
