//! Colliders: planes, spheres and axis-aligned boxes, solid or as containers.
//!
//! Detection is continuous. Each step a particle moves along the segment from where it was to
//! where the integrator put it; the collider finds where that segment first enters the solid,
//! the response of lecture 000 turns the velocity there, v' = (1 − μ)·v_T − ε·v_N, and the rest
//! of the segment is reflected the same way, so particles never tunnel and several bounces fit
//! in one step. Signed distances are positive in free space.

use glam::Vec3;

/// The geometry of a collider, in world space (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ColliderShape {
    /// The half-space behind the plane through `point` with unit `normal` is solid.
    Plane {
        /// A point on the plane.
        point: Vec3,
        /// Unit normal pointing into free space.
        normal: Vec3,
    },
    /// A sphere: solid (particles bounce off the outside) or a container (they stay inside).
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
        /// Keep particles inside instead of outside.
        container: bool,
    },
    /// An axis-aligned box: solid, or a container as in particles.c of lecture 001.
    Box {
        /// Minimum corner.
        min: Vec3,
        /// Maximum corner.
        max: Vec3,
        /// Keep particles inside instead of outside.
        container: bool,
    },
}

/// A collider and its surface response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collider {
    /// The geometry.
    pub shape: ColliderShape,
    /// Resilience ε in [0, 1]: the fraction of normal speed kept after a bounce. Default 0.5.
    pub resilience: f32,
    /// Coulomb's friction coefficient μ ≥ 0: at each contact the tangential impulse is at most
    /// μ times the normal impulse (a bounce's (1 + ε)·m·|v_N|, or resting contact's m·|g_N|·Δt
    /// each step), so a particle sliding on a floor stops after v₀²/(2μg) whatever the step.
    /// Default 0.
    pub friction: f32,
    /// Kill particles that touch it. Default false.
    pub kill: bool,
    /// The particles it stops (a layer: the emitters named in the scene); the others pass
    /// through. Default all.
    pub scope: crate::Scope,
}

impl Collider {
    /// A collider with the default response.
    #[must_use]
    pub fn new(shape: ColliderShape) -> Self {
        Collider { shape, resilience: 0.5, friction: 0.0, kill: false, scope: crate::Scope::All }
    }
}

/// Where a segment first enters a collider's solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Fraction of the segment at the impact, in [0, 1].
    pub s: f32,
    /// Unit surface normal at the impact, pointing into free space.
    pub normal: Vec3,
}

impl ColliderShape {
    /// Signed distance from `p` to the surface: positive in free space, negative in the solid.
    /// (For boxes it is exact outside and inside.)
    #[must_use]
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        match *self {
            ColliderShape::Plane { point, normal } => (p - point).dot(normal),
            ColliderShape::Sphere { center, radius, container } => {
                let d = (p - center).length() - radius;
                if container { -d } else { d }
            }
            ColliderShape::Box { min, max, container } => {
                let c = (min + max) * 0.5;
                let h = (max - min) * 0.5;
                let q = (p - c).abs() - h;
                let outside = q.max(Vec3::ZERO).length() + q.max_element().min(0.0);
                if container { -outside } else { outside }
            }
        }
    }

    /// The unit normal of the nearest surface point, pointing into free space.
    #[must_use]
    pub fn normal_at(&self, p: Vec3) -> Vec3 {
        match *self {
            ColliderShape::Plane { normal, .. } => normal,
            ColliderShape::Sphere { center, container, .. } => {
                let n = (p - center).normalize_or(Vec3::Y);
                if container { -n } else { n }
            }
            ColliderShape::Box { min, max, container } => {
                let c = (min + max) * 0.5;
                let h = (max - min) * 0.5;
                let d = p - c;
                if container {
                    // The face the point is nearest to (or beyond), normal pointing inward.
                    let gap = h - d.abs();
                    let a = if gap.x <= gap.y && gap.x <= gap.z {
                        0
                    } else if gap.y <= gap.z {
                        1
                    } else {
                        2
                    };
                    let mut n = Vec3::ZERO;
                    n[a] = -d[a].signum();
                    n
                } else {
                    let q = d.abs() - h;
                    if q.max_element() > 0.0 {
                        (q.max(Vec3::ZERO) * d.signum()).normalize_or(Vec3::Y)
                    } else {
                        let a = if q.x >= q.y && q.x >= q.z {
                            0
                        } else if q.y >= q.z {
                            1
                        } else {
                            2
                        };
                        let mut n = Vec3::ZERO;
                        n[a] = d[a].signum();
                        n
                    }
                }
            }
        }
    }

    /// The first point where the segment `p0 → p1` passes from free space into the solid.
    #[must_use]
    pub fn first_hit(&self, p0: Vec3, p1: Vec3) -> Option<Hit> {
        match *self {
            ColliderShape::Plane { point, normal } => {
                let d0 = (p0 - point).dot(normal);
                let d1 = (p1 - point).dot(normal);
                (d0 >= 0.0 && d1 < 0.0).then(|| Hit { s: (d0 / (d0 - d1)).clamp(0.0, 1.0), normal })
            }
            ColliderShape::Sphere { center, radius, container } => sphere_hit(p0, p1, center, radius, container),
            ColliderShape::Box { min, max, container: true } => {
                let d = p1 - p0;
                let mut best: Option<Hit> = None;
                for a in 0..3 {
                    let (s, n) = if p1[a] > max[a] && p0[a] <= max[a] {
                        ((max[a] - p0[a]) / d[a], -1.0)
                    } else if p1[a] < min[a] && p0[a] >= min[a] {
                        ((min[a] - p0[a]) / d[a], 1.0)
                    } else {
                        continue;
                    };
                    if best.is_none_or(|b| s < b.s) {
                        let mut normal = Vec3::ZERO;
                        normal[a] = n;
                        best = Some(Hit { s: s.clamp(0.0, 1.0), normal });
                    }
                }
                best
            }
            ColliderShape::Box { min, max, container: false } => {
                if self.signed_distance(p0) < 0.0 {
                    return None;
                }
                let d = p1 - p0;
                let (mut enter, mut exit, mut axis) = (f32::NEG_INFINITY, f32::INFINITY, usize::MAX);
                for a in 0..3 {
                    if d[a] == 0.0 {
                        // Moving parallel to this slab: outside it, or sliding along one of its
                        // faces, the segment never enters.
                        if p0[a] <= min[a] || p0[a] >= max[a] {
                            return None;
                        }
                        continue;
                    }
                    let inv = 1.0 / d[a];
                    let (t0, t1) = ((min[a] - p0[a]) * inv, (max[a] - p0[a]) * inv);
                    let (near, far) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
                    if near > enter {
                        enter = near;
                        axis = a;
                    }
                    exit = exit.min(far);
                }
                // A negative entry means the start is already on or in the box: not an entry.
                if axis == usize::MAX || enter > exit || enter > 1.0 || exit <= 0.0 || enter < 0.0 {
                    return None;
                }
                let enter = enter.max(0.0);
                let mut normal = Vec3::ZERO;
                normal[axis] = -d[axis].signum();
                Some(Hit { s: enter, normal })
            }
        }
    }
}

fn sphere_hit(p0: Vec3, p1: Vec3, center: Vec3, radius: f32, container: bool) -> Option<Hit> {
    let o = p0 - center;
    let d = p1 - p0;
    let a = d.length_squared();
    if a == 0.0 {
        return None;
    }
    let b = o.dot(d);
    let c = o.length_squared() - radius * radius;
    let end = (p1 - center).length_squared() - radius * radius;
    let disc = b * b - a * c;
    if container {
        // Inside at the start, outside at the end: the exit root.
        if c > 0.0 || end <= 0.0 {
            return None;
        }
        let s = ((-b + disc.max(0.0).sqrt()) / a).clamp(0.0, 1.0);
        let n = -(o + d * s).normalize_or(-d.normalize());
        Some(Hit { s, normal: n })
    } else {
        // Outside at the start, moving in, reaching the surface within the segment.
        if c < 0.0 || b >= 0.0 || disc < 0.0 {
            return None;
        }
        // The smaller root, in the cancellation-free form c / q.
        let q = -b + disc.sqrt();
        let s = c / q;
        if !(0.0..=1.0).contains(&s) {
            return None;
        }
        let n = (o + d * s).normalize_or(-d.normalize());
        Some(Hit { s, normal: n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_hit_fraction() {
        let p = ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y };
        let h = p.first_hit(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -3.0, 0.0)).unwrap();
        assert_eq!(h.s, 0.25);
        assert!(p.first_hit(Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, -3.0, 0.0)).is_none());
    }

    #[test]
    fn box_solid_and_container() {
        let solid = ColliderShape::Box { min: Vec3::splat(-1.0), max: Vec3::splat(1.0), container: false };
        let h = solid.first_hit(Vec3::new(-3.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)).unwrap();
        assert_eq!((h.s, h.normal), (0.5, -Vec3::X));
        assert!(solid.first_hit(Vec3::new(-3.0, 2.0, 0.0), Vec3::new(1.0, 2.0, 0.0)).is_none());
        let cont = ColliderShape::Box { min: Vec3::splat(-1.0), max: Vec3::splat(1.0), container: true };
        let h = cont.first_hit(Vec3::ZERO, Vec3::new(0.0, 0.0, 4.0)).unwrap();
        assert_eq!((h.s, h.normal), (0.25, -Vec3::Z));
        assert!(cont.signed_distance(Vec3::ZERO) > 0.0 && solid.signed_distance(Vec3::ZERO) < 0.0);
    }

    #[test]
    fn sphere_container_exit() {
        let s = ColliderShape::Sphere { center: Vec3::ZERO, radius: 2.0, container: true };
        let h = s.first_hit(Vec3::ZERO, Vec3::new(4.0, 0.0, 0.0)).unwrap();
        assert!((h.s - 0.5).abs() < 1e-6 && (h.normal + Vec3::X).length() < 1e-6);
    }
}
