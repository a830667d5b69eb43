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

/// A look-at camera; with `orbit_period` it circles the target about `up`; with `eye_path` its
/// eye moves along keyframes.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Keyframed eye positions over simulation time (linear between keys); when set it replaces
    /// `eye`. Default none.
    pub eye_path: Option<motes::Curve<Vec3>>,
    /// Keyframed targets over simulation time; when set it replaces `target` (a walker
    /// looking where it goes). Default none.
    pub target_path: Option<motes::Curve<Vec3>>,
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
            eye_path: None,
            target_path: None,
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
    /// The camera's frame in world space, for rays.
    eye: Vec3,
    right: Vec3,
    up: Vec3,
    forward: Vec3,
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
        let mut eye = self.eye_path.as_ref().map_or(self.eye, |p| p.eval(t));
        let mut target = self.target_path.as_ref().map_or(self.target, |p| p.eval(t));
        if self.orbit_period > 0.0 {
            let angle = std::f32::consts::TAU * t / self.orbit_period;
            let up = self.up.normalize_or(Vec3::Y);
            eye = target + glam::Quat::from_axis_angle(up, angle) * (eye - target);
        }
        // A degenerate look-at (eye on the target, or looking along `up`) falls back to a
        // sensible frame instead of NaNs.
        if (target - eye).length_squared() < 1e-12 {
            target = eye + Vec3::NEG_Z;
        }
        let fwd = (target - eye).normalize();
        let mut up_hint = self.up.normalize_or(Vec3::Y);
        if fwd.cross(up_hint).length_squared() < 1e-10 {
            up_hint = if fwd.z.abs() < 0.9 { Vec3::Z } else { Vec3::X };
        }
        let view = glam::camera::rh::view::look_at_mat4(eye, target, up_hint);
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
        let forward = fwd;
        let right = forward.cross(up_hint).normalize_or(Vec3::X);
        let up = right.cross(forward);
        View {
            view,
            view_proj: proj * view,
            width,
            height,
            scale,
            perspective,
            near: self.near,
            eye,
            right,
            up,
            forward,
        }
    }
}

impl View {
    /// The ray through pixel `(x, y)`: origin on the near plane, unit direction.
    #[must_use]
    pub fn ray(&self, x: f32, y: f32) -> (Vec3, Vec3) {
        // Pixel offsets from the centre in metres at unit distance (perspective) or at the
        // image plane (orthographic), built in the camera's own frame: exact, unlike inverting a
        // projection with a far plane a million metres away.
        let (dx, dy) = ((x - 0.5 * self.width as f32) / self.scale, (0.5 * self.height as f32 - y) / self.scale);
        if self.perspective {
            let dir = (self.forward + self.right * dx + self.up * dy).normalize();
            (self.eye + dir * (self.near / dir.dot(self.forward)), dir)
        } else {
            (self.eye + self.right * dx + self.up * dy, self.forward)
        }
    }

    /// True for a perspective projection.
    #[must_use]
    pub fn is_perspective(&self) -> bool {
        self.perspective
    }

    /// The view depth of a world point (metres in front of the eye) and the near plane's: a
    /// perspective projection draws only what is beyond `near`; orthographic has no near plane
    /// (`None`).
    #[must_use]
    pub fn depth_and_near(&self, p: Vec3) -> Option<(f32, f32)> {
        self.perspective.then(|| (-(self.view.row(2).dot(Vec4::new(p.x, p.y, p.z, 1.0))), self.near))
    }

    /// The view depth of `p`, metres along the camera's forward axis (what the z-buffer holds).
    pub(crate) fn depth(&self, p: Vec3) -> f32 {
        -(self.view.row(2).dot(Vec4::new(p.x, p.y, p.z, 1.0)))
    }

    /// The camera's forward axis, world space, unit.
    pub(crate) fn forward(&self) -> Vec3 {
        self.forward
    }

    /// A world direction in the view's frame: x to the right of the image, y up it, z toward
    /// the camera.
    #[must_use]
    pub fn direction_in_view(&self, d: Vec3) -> Vec3 {
        Vec3::new(d.dot(self.right), d.dot(self.up), -d.dot(self.forward))
    }

    /// The volume it sees, for culling.
    #[must_use]
    pub fn frustum(&self) -> motes::Frustum {
        motes::Frustum::from_clip(self.view_proj, self.eye)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Rays start at the eye (on the near plane), so the eye can be read back from a view.
    fn eye_of(c: &Camera, t: f32) -> Vec3 {
        let v = c.view(t, 100, 100);
        let (o, d) = v.ray(50.0, 50.0);
        o - d * c.near
    }

    /// A ray through a pixel passes through whatever projects to that pixel.
    #[test]
    fn rays_invert_projection() {
        let c = Camera { eye: Vec3::new(1.0, 2.0, 6.0), target: Vec3::new(0.0, 0.5, 0.0), ..Default::default() };
        let v = c.view(0.0, 160, 120);
        let p = Vec3::new(0.7, -0.3, 0.4);
        let s = v.project(p).unwrap();
        let (o, d) = v.ray(s.x, s.y);
        let closest = o + d * (p - o).dot(d);
        assert!((closest - p).length() < 1e-4, "ray misses by {}", (closest - p).length());
    }

    #[test]
    fn keyframed_eye_path_and_orbit() {
        let path = motes::Curve::keys([(0.0, Vec3::new(0.0, 0.0, 5.0)), (2.0, Vec3::new(5.0, 0.0, 0.0))]);
        let c = Camera { target: Vec3::ZERO, eye_path: Some(path), ..Default::default() };
        assert!((eye_of(&c, 0.0) - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-3);
        assert!((eye_of(&c, 1.0) - Vec3::new(2.5, 0.0, 2.5)).length() < 1e-3);
        assert!((eye_of(&c, 3.0) - Vec3::new(5.0, 0.0, 0.0)).length() < 1e-3);
        // A quarter orbit about +Y turns the eye from +Z to +X.
        let o = Camera { eye: Vec3::new(0.0, 0.0, 5.0), target: Vec3::ZERO, orbit_period: 4.0, ..Default::default() };
        assert!((eye_of(&o, 1.0) - Vec3::new(5.0, 0.0, 0.0)).length() < 1e-3);
        // The target projects to the centre whatever the time.
        let p = o.view(1.0, 100, 100).project(Vec3::ZERO).unwrap();
        assert!((p.x - 50.0).abs() < 1e-3 && (p.y - 50.0).abs() < 1e-3);
    }
}
