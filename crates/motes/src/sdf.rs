//! Signed-distance primitives that lecture 001 draws and the analytic colliders lack: the
//! capsule, the tapered cylinder (a cone when the top radius is 0) with its caps, and the torus.
//! Each is given in its local frame (axis +Y), placed by the collider's transform. Distances are
//! exact (Euclidean), so sphere tracing along a particle's segment never steps through the
//! surface.

use glam::{Vec2, Vec3};

/// An analytic signed-distance primitive in its local frame (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// The points within `radius` of the segment `a`–`b`.
    Capsule {
        /// One end of the axis.
        a: Vec3,
        /// The other end of the axis.
        b: Vec3,
        /// Radius.
        radius: f32,
    },
    /// The tapered cylinder of lecture 001 along +Y from y = 0 to `height`: radius `radius` at
    /// the base and `top_radius` at the top (equal: a cylinder; 0: a cone), with flat caps. It
    /// has the same shape as the cylinder prop.
    Cylinder {
        /// Base radius.
        radius: f32,
        /// Top radius (0 for a cone).
        top_radius: f32,
        /// Height along +Y.
        height: f32,
    },
    /// The torus about +Y: the tube of radius `minor` around the circle of radius `major` in
    /// the XZ plane, the shape of the torus prop.
    Torus {
        /// Radius of the centre circle.
        major: f32,
        /// Radius of the tube.
        minor: f32,
    },
}

impl Primitive {
    /// Signed distance from `p`: positive outside, negative inside.
    #[must_use]
    pub fn distance(&self, p: Vec3) -> f32 {
        match *self {
            Primitive::Capsule { a, b, radius } => {
                let ab = b - a;
                let len2 = ab.length_squared();
                let t = if len2 > 0.0 { ((p - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
                (p - (a + ab * t)).length() - radius
            }
            Primitive::Cylinder { radius, top_radius, height } => capped_cone(p, height, radius, top_radius),
            Primitive::Torus { major, minor } => Vec2::new(Vec2::new(p.x, p.z).length() - major, p.y).length() - minor,
        }
    }

    /// The unit outward normal at (or near) `p`: the gradient of the distance, by central
    /// differences over a step small beside the shape.
    #[must_use]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        let e = 1e-4 * self.size();
        let g = Vec3::new(
            self.distance(p + Vec3::X * e) - self.distance(p - Vec3::X * e),
            self.distance(p + Vec3::Y * e) - self.distance(p - Vec3::Y * e),
            self.distance(p + Vec3::Z * e) - self.distance(p - Vec3::Z * e),
        );
        g.normalize_or(Vec3::Y)
    }

    /// A length of the order of the shape's size, metres.
    #[must_use]
    pub fn size(&self) -> f32 {
        match *self {
            Primitive::Capsule { a, b, radius } => (b - a).length() + radius,
            Primitive::Cylinder { radius, top_radius, height } => radius.max(top_radius).max(height),
            Primitive::Torus { major, minor } => major + minor,
        }
        .max(1e-6)
    }

    /// The local bounding box `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            Primitive::Capsule { a, b, radius } => (a.min(b) - radius, a.max(b) + radius),
            Primitive::Cylinder { radius, top_radius, height } => {
                let r = radius.max(top_radius);
                (Vec3::new(-r, 0.0, -r), Vec3::new(r, height, r))
            }
            Primitive::Torus { major, minor } => {
                let r = major + minor;
                (Vec3::new(-r, -minor, -r), Vec3::new(r, minor, r))
            }
        }
    }

    /// Where the segment `p0 → p1` first reaches the surface from outside: the fraction of the
    /// segment, by sphere tracing (each step the distance to the surface, which an exact
    /// distance never overshoots), stopping within a tolerance of 10⁻⁶ of the shape's size, on
    /// the outside. `None` if `p0` is inside or the segment stays outside.
    #[must_use]
    pub fn first_hit(&self, p0: Vec3, p1: Vec3) -> Option<f32> {
        let d = p1 - p0;
        let len = d.length();
        let mut dist = self.distance(p0);
        if dist < 0.0 || len == 0.0 {
            return None;
        }
        let tol = 1e-6 * self.size();
        let mut s = 0.0f32;
        // On the surface and leaving it: not an entry; march on.
        if dist <= tol && d.dot(self.normal(p0)) >= 0.0 {
            dist = tol * 1.0001;
        }
        for _ in 0..96 {
            if dist <= tol {
                return Some(s);
            }
            s += dist / len;
            if s > 1.0 {
                return None;
            }
            dist = self.distance(p0 + d * s);
        }
        // Grazing: the march slows along a surface it runs beside.
        settle_grazing(|t| self.distance(p0 + d * t), s)
    }
}

/// A sphere trace that ran out of steps at fraction `from` of its segment, along which the
/// signed distance is `dist(t)`: the entry found by the sign at the end and bisection from
/// the last outside point, or `None` if the end is outside.
pub(crate) fn settle_grazing(dist: impl Fn(f32) -> f32, from: f32) -> Option<f32> {
    if dist(1.0) >= 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (from, 1.0f32);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if dist(mid) >= 0.0 { lo = mid } else { hi = mid }
    }
    Some(lo)
}

/// The exact distance to the capped cone along +Y from 0 to `h`, radius `r1` at the base and
/// `r2` at the top: the nearer of the caps and the slanted side, in the (radial, axial) plane.
fn capped_cone(p: Vec3, h: f32, r1: f32, r2: f32) -> f32 {
    let half = 0.5 * h;
    // Centre the cone on its mid-height: axial coordinate in [−half, half].
    let q = Vec2::new(Vec2::new(p.x, p.z).length(), p.y - half);
    let k1 = Vec2::new(r2, half);
    let k2 = Vec2::new(r2 - r1, h);
    let cap_r = if q.y < 0.0 { r1 } else { r2 };
    let ca = Vec2::new(q.x - q.x.min(cap_r), q.y.abs() - half);
    let t = ((k1 - q).dot(k2) / k2.length_squared()).clamp(0.0, 1.0);
    let cb = q - k1 + k2 * t;
    let inside = cb.x < 0.0 && ca.y < 0.0;
    let d = ca.length_squared().min(cb.length_squared()).sqrt();
    if inside { -d } else { d }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_are_exact_on_the_axes() {
        let c = Primitive::Cylinder { radius: 1.0, top_radius: 1.0, height: 2.0 };
        assert!((c.distance(Vec3::new(3.0, 1.0, 0.0)) - 2.0).abs() < 1e-6);
        assert!((c.distance(Vec3::new(0.0, 3.0, 0.0)) - 1.0).abs() < 1e-6);
        assert!((c.distance(Vec3::new(0.0, 1.0, 0.0)) + 1.0).abs() < 1e-6);
        let cone = Primitive::Cylinder { radius: 1.0, top_radius: 0.0, height: 1.0 };
        // Outside the slanted side at mid-height, along its normal (1, 1)/√2.
        let foot = Vec3::new(0.5, 0.5, 0.0);
        let p = foot + Vec3::new(1.0, 1.0, 0.0).normalize() * 0.3;
        assert!((cone.distance(p) - 0.3).abs() < 1e-5);
        let t = Primitive::Torus { major: 2.0, minor: 0.5 };
        assert!((t.distance(Vec3::new(2.0, 1.5, 0.0)) - 1.0).abs() < 1e-6);
        assert!((t.distance(Vec3::ZERO) - 1.5).abs() < 1e-6);
        let cap = Primitive::Capsule { a: Vec3::ZERO, b: Vec3::Y * 2.0, radius: 0.5 };
        assert!((cap.distance(Vec3::new(0.0, 3.0, 0.0)) - 0.5).abs() < 1e-6);
        assert!((cap.distance(Vec3::new(1.5, 1.0, 0.0)) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn sphere_tracing_finds_the_closed_form_impact() {
        let cap = Primitive::Capsule { a: Vec3::new(0.0, 0.0, -5.0), b: Vec3::new(0.0, 0.0, 5.0), radius: 1.0 };
        // Straight down onto the capsule's top line, from y = 3 to y = −3: the surface at y = 1.
        let s = cap.first_hit(Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.0, -3.0, 0.0)).unwrap();
        assert!((s - 2.0 / 6.0).abs() < 1e-6, "{s}");
        // Passing beside it: no hit.
        assert!(cap.first_hit(Vec3::new(1.5, 3.0, 0.0), Vec3::new(1.5, -3.0, 0.0)).is_none());
        // Inside at the start: not an entry.
        assert!(cap.first_hit(Vec3::ZERO, Vec3::new(0.0, 5.0, 0.0)).is_none());
        let n = cap.normal(Vec3::new(0.0, 1.0, 0.0));
        assert!((n - Vec3::Y).length() < 1e-3, "{n}");
        // A cone of base radius 1 and height 1 (its side at 45°), hit horizontally at height
        // 0.25 from x = 3: the side is at x = 0.75.
        let cone = Primitive::Cylinder { radius: 1.0, top_radius: 0.0, height: 1.0 };
        let s = cone.first_hit(Vec3::new(3.0, 0.25, 0.0), Vec3::new(-3.0, 0.25, 0.0)).unwrap();
        assert!((s - 2.25 / 6.0).abs() < 1e-6, "{s}");
        let n = cone.normal(Vec3::new(0.75, 0.25, 0.0));
        assert!((n - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-3, "{n}");
        // Down onto the cylinder's cap, and along the torus's axis onto nothing (its hole).
        let cyl = Primitive::Cylinder { radius: 0.5, top_radius: 0.5, height: 2.0 };
        let s = cyl.first_hit(Vec3::new(0.1, 5.0, 0.0), Vec3::new(0.1, 0.0, 0.0)).unwrap();
        assert!((s - 0.6).abs() < 1e-6, "{s}");
        let torus = Primitive::Torus { major: 2.0, minor: 0.5 };
        assert!(torus.first_hit(Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.0, -3.0, 0.0)).is_none());
        // Straight down onto the tube's top at x = 2: y = 0.5.
        let s = torus.first_hit(Vec3::new(2.0, 3.0, 0.0), Vec3::new(2.0, -3.0, 0.0)).unwrap();
        assert!((s - 2.5 / 6.0).abs() < 1e-6, "{s}");
    }
}
