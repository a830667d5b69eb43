//! Colliders: planes, spheres and boxes (solid or as containers), the signed-distance
//! primitives of [`crate::sdf`], height fields and triangle meshes, each static or moving.
//!
//! Detection is continuous. Each step a particle moves along the segment from where it was to
//! where the integrator put it; the collider finds where that segment first enters the solid,
//! the response of lecture 000 turns the velocity there, v' = (1 − μ)·v_T − ε·v_N, and the rest
//! of the segment is reflected the same way, so particles never tunnel and several bounces fit
//! in one step. Signed distances are positive in free space.
//!
//! A collider with a [`Motion`] is placed and moved by it: the shape is given in its local frame,
//! the particle's segment is carried into that frame (its start at the collider's pose when the
//! segment starts, its end at the pose when the step ends), and the response acts on the
//! velocity relative to the surface at the contact, v_rel = v − (v_c + ω × r), so a moving paddle
//! bats particles and a collider that moves onto a particle pushes it ahead.

use crate::height_field::HeightField;
use crate::sdf::Primitive;
use crate::transform::{AnimatedTransform, Pose};
use crate::tri_mesh::TriMesh;
use glam::{Quat, Vec3};
use std::sync::Arc;

/// The geometry of a collider (metres): in world space, or in its local frame when the collider
/// has a [`Motion`].
#[derive(Clone, Debug, PartialEq)]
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
    /// A solid capsule, tapered cylinder or torus, by sphere tracing its exact distance.
    Primitive(Primitive),
    /// A terrain: solid under its surface, within its footprint.
    HeightField(Arc<HeightField>),
    /// A triangle mesh, solid (closed) or two-sided.
    Mesh(Arc<TriMesh>),
    /// A signed-distance grid baked from a closed mesh, by sphere tracing.
    Sdf(Arc<crate::sdf_grid::SdfGrid>),
}

/// How a collider moves: a keyframed transform (translation, rotation, uniform scale over time)
/// and a steady spin on top of it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motion {
    /// The placement over time (seconds).
    pub transform: AnimatedTransform,
    /// Angular velocity in rad/s about a world axis through the collider's origin (its
    /// direction the axis, its length the rate), applied after the keyed rotation. Default 0.
    pub spin: Vec3,
    /// The frame the placement above is in, when it is not the world: an emitter's moving
    /// frame (a collider or prop riding with a local-space emitter). Default none.
    pub frame: Option<Arc<EmitterFrame>>,
}

/// An emitter's frame as a placement moves in it: the emitter's transform over its own time,
/// which starts at simulation time `start`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EmitterFrame {
    /// The emitter's transform.
    pub transform: AnimatedTransform,
    /// Simulation time (s) of the emitter's time 0.
    pub start: f32,
}

impl Motion {
    /// The pose at time `t` (seconds).
    #[must_use]
    pub fn pose(&self, t: f32) -> Pose {
        let mut p = self.transform.pose(t);
        if self.spin != Vec3::ZERO {
            p.rotation = (Quat::from_scaled_axis(self.spin * t) * p.rotation).normalize();
        }
        if let Some(f) = &self.frame {
            let q = f.transform.pose(t - f.start);
            p = Pose {
                translation: q.point(p.translation),
                rotation: (q.rotation * p.rotation).normalize(),
                scale: q.scale * p.scale,
                velocity: q.velocity + q.rotation * p.velocity,
            };
        }
        p
    }

    /// Whether the pose changes over time.
    #[must_use]
    pub fn is_moving(&self) -> bool {
        self.spin != Vec3::ZERO
            || !self.transform.is_still()
            || self.frame.as_ref().is_some_and(|f| !f.transform.is_still())
    }
}

/// A collider and its surface response.
#[derive(Clone, Debug, PartialEq)]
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
    /// Where the shape is and how it moves; `None`: the shape is in world space, still.
    pub motion: Option<Arc<Motion>>,
    /// Push particles away with a penalty force instead of bouncing them exactly. Default
    /// `None` (exact, continuous collisions).
    pub penalty: Option<Penalty>,
}

/// Collision by repulsion (lecture 001): within `reach` of the surface a particle feels
/// k·(reach − d)·n − c·(v_rel·n)·n, a spring pushing it out along the normal and a dashpot on
/// its normal speed relative to the surface. Soft contacts: particles sink in a little, by
/// about v·√(m/k) for an impact at speed v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Penalty {
    /// Spring constant k, N/m.
    pub stiffness: f32,
    /// Damping coefficient c, N·s/m. Default 0.
    pub damping: f32,
    /// Distance d₀ from the surface at which the push starts, metres. Default 0.
    pub reach: f32,
}

impl Collider {
    /// A still collider in world space with the default response.
    #[must_use]
    pub fn new(shape: ColliderShape) -> Self {
        Collider {
            shape,
            resilience: 0.5,
            friction: 0.0,
            kill: false,
            scope: crate::Scope::All,
            motion: None,
            penalty: None,
        }
    }

    /// The collider placed and moved by `motion`.
    #[must_use]
    pub fn with_motion(mut self, motion: Motion) -> Self {
        self.motion = Some(Arc::new(motion));
        self
    }

    /// Fills `out` with each collider's poses at `t0` and `t0 + h` (`None` for a collider with
    /// no motion), reusing its storage.
    pub(crate) fn poses_into(colliders: &[Collider], t0: f32, h: f32, out: &mut Vec<Option<(Pose, Pose)>>) {
        out.clear();
        out.extend(colliders.iter().map(|c| c.motion.as_ref().map(|m| (m.pose(t0), m.pose(t0 + h)))));
    }

    /// The pose at `t` (identity when the collider has no motion).
    #[must_use]
    pub fn pose(&self, t: f32) -> Pose {
        self.motion
            .as_ref()
            .map_or(Pose { translation: Vec3::ZERO, rotation: Quat::IDENTITY, scale: 1.0, velocity: Vec3::ZERO }, |m| {
                m.pose(t)
            })
    }

    /// Signed distance from the world point `p` at time `t`: positive in free space.
    #[must_use]
    pub fn signed_distance_at(&self, p: Vec3, t: f32) -> f32 {
        match &self.motion {
            None => self.shape.signed_distance(p),
            Some(m) => {
                let pose = m.pose(t);
                self.shape.signed_distance(pose.to_local(p)) * pose.scale
            }
        }
    }

    /// Adds the penalty force on each particle (positions `pos`, velocities `vel`) for which
    /// `acts(i)` holds into `force`, at time `t`: the collider's pose is found once for all.
    pub fn add_penalty_forces(
        &self,
        t: f32,
        pos: &[Vec3],
        vel: &[Vec3],
        acts: impl Fn(usize) -> bool,
        force: &mut [Vec3],
    ) {
        let Some(k) = self.penalty else { return };
        // The pose now and a millisecond on: the surface's velocity at a point is their
        // difference over that millisecond.
        let dt = 1e-3;
        let poses = self.motion.as_ref().map(|m| (m.pose(t), m.pose(t + dt)));
        for (i, ((p, v), f)) in pos.iter().zip(vel).zip(force.iter_mut()).enumerate() {
            if !acts(i) {
                continue;
            }
            let local = poses.map_or(*p, |(now, _)| now.to_local(*p));
            // A two-sided sheet pushes away from whichever side the particle is on.
            let (d_local, n_local) = match &self.shape {
                ColliderShape::Mesh(m) if !m.is_solid() => {
                    let (q, tri) = m.closest_point(local);
                    let gap = local - q;
                    (gap.length(), gap.try_normalize().unwrap_or(tri))
                }
                shape => (shape.signed_distance(local), shape.normal_at(local)),
            };
            let (d, n, vc) = match poses {
                None => (d_local, n_local, Vec3::ZERO),
                Some((now, next)) => (
                    d_local * now.scale,
                    now.direction(n_local).normalize_or(Vec3::Y),
                    (next.point(local) - now.point(local)) / dt,
                ),
            };
            if d < k.reach {
                let push = k.stiffness * (k.reach - d) - k.damping * (*v - vc).dot(n);
                *f += n * push.max(0.0);
            }
        }
    }

    /// The world box `(min, max)` the collider occupies at `t`, or `None` when it is unbounded
    /// (a plane, a container).
    #[must_use]
    pub fn world_bounds(&self, t: f32) -> Option<(Vec3, Vec3)> {
        let (lo, hi) = self.shape.bounds()?;
        let Some(m) = &self.motion else { return Some((lo, hi)) };
        Some(m.pose(t).bounds_of(lo, hi))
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
            ColliderShape::Primitive(ref s) => s.distance(p),
            ColliderShape::HeightField(ref f) => f.signed_distance(p),
            ColliderShape::Mesh(ref m) => m.signed_distance(p),
            ColliderShape::Sdf(ref g) => g.distance(p),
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
            ColliderShape::Primitive(ref s) => s.normal(p),
            ColliderShape::HeightField(ref f) => f.normal_at(p.x, p.z),
            ColliderShape::Mesh(ref m) => m.closest_point(p).1,
            ColliderShape::Sdf(ref g) => g.normal(p),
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
            ColliderShape::Primitive(ref shape) => {
                let s = shape.first_hit(p0, p1)?;
                Some(Hit { s, normal: shape.normal(p0 + (p1 - p0) * s) })
            }
            ColliderShape::HeightField(ref f) => f.first_hit(p0, p1).map(|(s, normal)| Hit { s, normal }),
            ColliderShape::Mesh(ref m) => m.first_hit(p0, p1).map(|(s, normal)| Hit { s, normal }),
            ColliderShape::Sdf(ref g) => {
                let s = g.first_hit(p0, p1)?;
                Some(Hit { s, normal: g.normal(p0 + (p1 - p0) * s) })
            }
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

impl ColliderShape {
    /// The shape's box `(min, max)`, or `None` for the unbounded ones (planes, containers).
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        match self {
            ColliderShape::Plane { .. }
            | ColliderShape::Sphere { container: true, .. }
            | ColliderShape::Box { container: true, .. } => None,
            ColliderShape::Sphere { center, radius, .. } => Some((*center - *radius, *center + *radius)),
            ColliderShape::Box { min, max, .. } => Some((*min, *max)),
            ColliderShape::Primitive(s) => Some(s.bounds()),
            ColliderShape::HeightField(f) => Some(f.bounds()),
            ColliderShape::Mesh(m) => Some(m.bounds()),
            ColliderShape::Sdf(g) => Some(g.bounds()),
        }
    }

    /// Whether impacts are found by a numerical walk (sphere tracing, a triangulation) whose
    /// impact point may round into the solid, so the response lifts it off by a hair.
    #[must_use]
    pub fn lifts_off(&self) -> bool {
        matches!(
            self,
            ColliderShape::Primitive(_)
                | ColliderShape::HeightField(_)
                | ColliderShape::Mesh(_)
                | ColliderShape::Sdf(_)
        )
    }

    /// Moves `p` out of the solid if it is in: the new point and the normal there. (For a
    /// mesh this casts a ray and finds the nearest triangle: the collision stage asks only when
    /// continuous detection may not have sufficed.)
    #[must_use]
    pub fn project_out(&self, p: Vec3) -> Option<(Vec3, Vec3)> {
        match self {
            ColliderShape::HeightField(f) => f.project_out(p),
            ColliderShape::Mesh(m) => m.project_out(p),
            _ => {
                let mut d = self.signed_distance(p);
                if d >= 0.0 {
                    return None;
                }
                let (mut q, mut n) = (p, Vec3::Y);
                let mut tries = 0;
                while d < 0.0 && tries < 5 {
                    n = self.normal_at(q);
                    let nudge = if tries == 0 {
                        0.0
                    } else {
                        f32::EPSILON * q.abs().max_element().max(1.0) * (1 << tries) as f32
                    };
                    q += n * (nudge - d);
                    d = self.signed_distance(q);
                    tries += 1;
                }
                Some((q, n))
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
