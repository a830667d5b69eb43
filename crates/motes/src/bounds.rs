//! Bounds: the box each emitter's particles occupy, and the view volume a renderer culls them
//! against (the same volume tells the step which emitters are seen, for simulate-when-visible
//! and level of detail).

use glam::{Vec3, Vec4};

/// An axis-aligned box in world space, metres. [`Aabb::EMPTY`] holds nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Least corner.
    pub min: Vec3,
    /// Greatest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box (min above max), which [`Aabb::grow`] turns into a point's.
    pub const EMPTY: Aabb = Aabb { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    /// True if it holds nothing.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// Grows to hold the ball at `p` of radius `r`.
    pub fn grow(&mut self, p: Vec3, r: f32) {
        self.min = self.min.min(p - r);
        self.max = self.max.max(p + r);
    }

    /// The box holding both.
    #[must_use]
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }
}

/// How an emitter's bounds are found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Bounds {
    /// From its particles when asked: every particle's ball (position, half its size).
    #[default]
    Computed,
    /// A fixed box in the emitter's local frame (placed by its pose at the time asked), which
    /// costs nothing to find; particles outside it are culled with it.
    Fixed {
        /// Least corner, local metres.
        min: Vec3,
        /// Greatest corner, local metres.
        max: Vec3,
    },
}

/// A view volume: six planes facing inward, and the eye (for distances).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    /// The eye, metres.
    pub eye: Vec3,
    /// Planes `(n, d)` with n·x + d ≥ 0 inside.
    pub planes: [Vec4; 6],
}

impl Frustum {
    /// The volume a clip-space matrix sees (world → clip, OpenGL convention: −w ≤ x, y, z ≤ w),
    /// by Gribb and Hartmann's extraction; `eye` for distances.
    #[must_use]
    pub fn from_clip(view_proj: glam::Mat4, eye: Vec3) -> Frustum {
        let (r0, r1, r2, r3) = (view_proj.row(0), view_proj.row(1), view_proj.row(2), view_proj.row(3));
        let planes = [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2].map(|p| {
            let len = p.truncate().length();
            if len > 0.0 { p / len } else { p }
        });
        Frustum { eye, planes }
    }

    /// False only if `b` is wholly outside one plane (so a box near a corner may pass: the test
    /// is conservative, never culling what is seen). An empty box is never seen.
    #[must_use]
    pub fn intersects(&self, b: &Aabb) -> bool {
        if b.is_empty() {
            return false;
        }
        self.planes.iter().all(|p| {
            let n = p.truncate();
            // The corner farthest along the plane's normal.
            let far = Vec3::select(n.cmpge(Vec3::ZERO), b.max, b.min);
            n.dot(far) + p.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frustum_sees_boxes_in_front_and_not_behind_or_aside() {
        let view = glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
        let proj = glam::camera::rh::proj::opengl::perspective(60f32.to_radians(), 1.5, 0.1, 100.0);
        let f = Frustum::from_clip(proj * view, Vec3::new(0.0, 0.0, 5.0));
        let cube = |c: Vec3| Aabb { min: c - 0.5, max: c + 0.5 };
        assert!(f.intersects(&cube(Vec3::ZERO)));
        assert!(!f.intersects(&cube(Vec3::new(0.0, 0.0, 10.0))), "behind the eye");
        assert!(!f.intersects(&cube(Vec3::new(50.0, 0.0, 0.0))), "far to the side");
        assert!(!f.intersects(&cube(Vec3::new(0.0, 0.0, -200.0))), "beyond the far plane");
        // A box straddling the edge of the view is seen.
        let half_width = 5.0 * (30f32.to_radians()).tan() * 1.5;
        assert!(f.intersects(&cube(Vec3::new(half_width + 0.4, 0.0, 0.0))));
        assert!(!f.intersects(&Aabb::EMPTY));
    }
}
