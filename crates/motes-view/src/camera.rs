//! The viewer's camera: orbit, pan and zoom about a target, or a first-person walk (keys and
//! mouse) like the fountain and bus programs of lecture 001; reset to the scene's camera.

use glam::{Mat4, Vec3};

/// The steepest the camera looks up or down, radians (just short of straight).
const PITCH_LIMIT: f32 = std::f32::consts::FRAC_PI_2 - 1e-3;

/// Orbit about `target`, or walk from `eye`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewCamera {
    /// What the orbit turns about, metres.
    pub target: Vec3,
    /// Distance from the target, metres.
    pub distance: f32,
    /// Angle about +Y, radians.
    pub yaw: f32,
    /// Angle above the horizon, radians.
    pub pitch: f32,
    /// Vertical field of view, degrees.
    pub fov_deg: f32,
    /// First-person walk instead of orbiting.
    pub walk: bool,
}

impl ViewCamera {
    /// The camera looking from `eye` at `target`.
    #[must_use]
    pub fn looking(eye: Vec3, target: Vec3, fov_deg: f32) -> Self {
        let d = eye - target;
        let distance = d.length().max(1e-3);
        ViewCamera {
            target,
            distance,
            yaw: d.x.atan2(d.z),
            // Straight down (or up) would leave look-at without a sideways direction.
            pitch: (d.y / distance).clamp(-1.0, 1.0).asin().clamp(-PITCH_LIMIT, PITCH_LIMIT),
            fov_deg,
            walk: false,
        }
    }

    /// Where the camera is, metres.
    #[must_use]
    pub fn eye(&self) -> Vec3 {
        self.target + self.back() * self.distance
    }

    /// Unit vector from the target to the eye.
    fn back(&self) -> Vec3 {
        Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos())
    }

    /// World to camera.
    #[must_use]
    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Camera to clip space (OpenGL depth range), for a viewport of this aspect (width/height).
    #[must_use]
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 1e-3).max(1e-3);
        glam::camera::rh::proj::opengl::perspective(self.fov_deg.to_radians(), aspect.max(1e-3), near, near * 1e5)
    }

    /// Turns the orbit (or the walker's head) by these angles, radians.
    pub fn turn(&mut self, dyaw: f32, dpitch: f32) {
        let limit = PITCH_LIMIT;
        if self.walk {
            // Turn the head: the eye stays, the target moves.
            let eye = self.eye();
            self.yaw += dyaw;
            self.pitch = (self.pitch + dpitch).clamp(-limit, limit);
            self.target = eye - self.back() * self.distance;
        } else {
            self.yaw -= dyaw;
            self.pitch = (self.pitch + dpitch).clamp(-limit, limit);
        }
    }

    /// Moves the target (and the eye with it) by screen fractions of the view height.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let view_height = 2.0 * self.distance * (self.fov_deg.to_radians() * 0.5).tan();
        let right = Vec3::Y.cross(self.back()).normalize_or(Vec3::X);
        let up = self.back().cross(right);
        self.target += (-right * dx + up * dy) * view_height;
    }

    /// Zooms by a factor (< 1 closer).
    pub fn zoom(&mut self, factor: f32) {
        self.distance = (self.distance * factor).clamp(1e-3, 1e6);
    }

    /// Walks: forward, right and up, metres.
    pub fn walk_by(&mut self, forward: f32, right: f32, up: f32) {
        let f = -self.back();
        let flat = Vec3::new(f.x, 0.0, f.z).normalize_or(Vec3::NEG_Z);
        let r = flat.cross(Vec3::Y);
        self.target += flat * forward + r * right + Vec3::Y * up;
    }

    /// Projects a world point to viewport pixels (x right, y down) with its view depth, or
    /// `None` behind the camera.
    #[must_use]
    pub fn project(&self, p: Vec3, width: f32, height: f32) -> Option<(f32, f32, f32)> {
        let clip = self.projection(width / height) * self.view() * p.extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(((ndc.x * 0.5 + 0.5) * width, (0.5 - ndc.y * 0.5) * height, clip.w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn issue_7_camera_round_trips_eye_and_target() {
        let c = ViewCamera::looking(Vec3::new(2.6, 1.8, 3.6), Vec3::new(0.0, 0.5, 0.0), 45.0);
        assert!((c.eye() - Vec3::new(2.6, 1.8, 3.6)).length() < 1e-4);
        let (x, y, _) = c.project(c.target, 640.0, 480.0).unwrap();
        assert!((x - 320.0).abs() < 1e-2 && (y - 240.0).abs() < 1e-2);
    }

    #[test]
    fn issue_7_a_top_down_scene_camera_gives_a_finite_view() {
        let c = ViewCamera::looking(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, 45.0);
        assert!(c.view().to_cols_array().iter().all(|x| x.is_finite()));
        assert!(c.project(Vec3::new(0.5, 0.0, 0.5), 640.0, 480.0).is_some());
    }

    #[test]
    fn issue_7_walking_keeps_the_view_direction() {
        let mut c = ViewCamera::looking(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.0, 0.0), 60.0);
        c.walk = true;
        let dir = (c.target - c.eye()).normalize();
        c.walk_by(1.0, 0.0, 0.0);
        assert!((c.eye() - Vec3::new(0.0, 1.0, 4.0)).length() < 1e-4);
        assert!(((c.target - c.eye()).normalize() - dir).length() < 1e-5);
        c.turn(0.3, 0.0);
        assert!((c.eye() - Vec3::new(0.0, 1.0, 4.0)).length() < 1e-4, "turning the head keeps the eye");
    }
}
