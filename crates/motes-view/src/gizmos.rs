//! Lines and meshes that show what is not a particle: colliders and kill regions as
//! wireframes, emitter shapes as gizmos, velocity vectors, and the scene's props as shaded
//! triangles.

use glam::{Quat, Vec3, Vec4};
use motes::{ColliderShape, KillWhen, ParticleSystem, Region, Shape};
use motes_scene::{PropConfig, PropShape};
use std::f32::consts::TAU;

/// Line vertices (x, y, z, r, g, b, a), two per segment.
#[derive(Default)]
pub struct Lines(pub Vec<f32>);

impl Lines {
    /// One segment.
    pub fn segment(&mut self, a: Vec3, b: Vec3, c: Vec4) {
        self.0.extend_from_slice(&[a.x, a.y, a.z, c.x, c.y, c.z, c.w, b.x, b.y, b.z, c.x, c.y, c.z, c.w]);
    }

    /// A circle about `axis`.
    pub fn circle(&mut self, center: Vec3, axis: Vec3, radius: f32, c: Vec4) {
        let q = Quat::from_rotation_arc(Vec3::Y, axis.normalize_or(Vec3::Y));
        let at = |k: u32| {
            center + q * (Vec3::new((TAU * k as f32 / 48.0).cos(), 0.0, (TAU * k as f32 / 48.0).sin()) * radius)
        };
        for k in 0..48 {
            self.segment(at(k), at(k + 1), c);
        }
    }

    /// The twelve edges of a box.
    pub fn aabb(&mut self, min: Vec3, max: Vec3, c: Vec4) {
        let corner = |i: u32| {
            Vec3::new(
                if i & 1 == 0 { min.x } else { max.x },
                if i & 2 == 0 { min.y } else { max.y },
                if i & 4 == 0 { min.z } else { max.z },
            )
        };
        for i in 0..8u32 {
            for bit in [1, 2, 4] {
                if i & bit == 0 {
                    self.segment(corner(i), corner(i | bit), c);
                }
            }
        }
    }

    /// Three great circles.
    pub fn sphere(&mut self, center: Vec3, radius: f32, c: Vec4) {
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            self.circle(center, axis, radius, c);
        }
    }
}

const COLLIDER: Vec4 = Vec4::new(0.55, 0.6, 0.7, 0.8);
const KILL: Vec4 = Vec4::new(0.9, 0.3, 0.3, 0.6);
const EMITTER: Vec4 = Vec4::new(1.0, 0.85, 0.2, 0.9);
/// The launch direction and its ± spread (Xcode's emission angle and range).
const LAUNCH: Vec4 = Vec4::new(0.45, 0.95, 1.0, 0.9);
/// A fixed culling box.
const BOUNDS: Vec4 = Vec4::new(0.7, 0.5, 1.0, 0.5);
const VELOCITY: Vec4 = Vec4::new(0.3, 0.9, 1.0, 0.7);

/// Colliders, kill regions and emitter gizmos of the system at time `t`; `extent` sizes the
/// drawing of unbounded things (planes), metres.
pub fn scene_lines(out: &mut Lines, sys: &ParticleSystem, t: f32, extent: f32) {
    for c in &sys.colliders {
        // Meshes and height fields as wireframes where they are at `t`; primitives, distance
        // grids and placed or moving analytic shapes as their box.
        let pose = c.pose(t);
        match &c.shape {
            ColliderShape::Mesh(m) if m.triangles().len() <= 20_000 => {
                let v = m.vertices();
                for tri in m.triangles() {
                    for k in 0..3 {
                        let (a, b) = (tri[k] as usize, tri[(k + 1) % 3] as usize);
                        out.segment(pose.point(v[a]), pose.point(v[b]), COLLIDER);
                    }
                }
                continue;
            }
            ColliderShape::HeightField(f) => {
                // About 32 grid lines each way, following the surface.
                let cell = f.cell();
                let step_i = (f.nx / 32).max(1);
                let step_j = (f.nz / 32).max(1);
                let at = |i: usize, j: usize| {
                    pose.point(
                        f.origin + motes::Vec3::new(i as f32 * cell.x, f.heights[j * f.nx + i], j as f32 * cell.y),
                    )
                };
                for j in (0..f.nz).step_by(step_j) {
                    for i in 0..f.nx - 1 {
                        out.segment(at(i, j), at(i + 1, j), COLLIDER);
                    }
                }
                for i in (0..f.nx).step_by(step_i) {
                    for j in 0..f.nz - 1 {
                        out.segment(at(i, j), at(i, j + 1), COLLIDER);
                    }
                }
                continue;
            }
            _ => {}
        }
        if c.motion.is_some() || c.shape.lifts_off() {
            if let Some((lo, hi)) = c.world_bounds(t) {
                out.aabb(lo, hi, COLLIDER);
            }
            continue;
        }
        match c.shape {
            ColliderShape::Plane { point, normal } => {
                let q = Quat::from_rotation_arc(Vec3::Y, normal.normalize_or(Vec3::Y));
                let n = 10;
                for k in 0..=n {
                    let s = extent * (2.0 * k as f32 / n as f32 - 1.0);
                    out.segment(
                        point + q * Vec3::new(s, 0.0, -extent),
                        point + q * Vec3::new(s, 0.0, extent),
                        COLLIDER,
                    );
                    out.segment(
                        point + q * Vec3::new(-extent, 0.0, s),
                        point + q * Vec3::new(extent, 0.0, s),
                        COLLIDER,
                    );
                }
            }
            ColliderShape::Sphere { center, radius, .. } => out.sphere(center, radius, COLLIDER),
            ColliderShape::Box { min, max, .. } => out.aabb(min, max, COLLIDER),
            ColliderShape::Primitive(_)
            | ColliderShape::HeightField(_)
            | ColliderShape::Mesh(_)
            | ColliderShape::Sdf(_) => {}
        }
    }
    for k in &sys.kill_rules {
        match &k.when {
            KillWhen::Enter(r) | KillWhen::Leave(r) => match *r {
                Region::Box { min, max } => {
                    out.aabb(min.max(Vec3::splat(-extent * 4.0)), max.min(Vec3::splat(extent * 4.0)), KILL)
                }
                Region::Sphere { center, radius } => out.sphere(center, radius.min(extent * 4.0), KILL),
            },
            _ => {}
        }
    }
    for e in &sys.emitters {
        if e.attach.is_some() {
            continue;
        }
        let pose = e.transform.pose(t);
        let p = |v: Vec3| pose.point(v);
        let axis = pose.direction(Vec3::Y);
        match e.shape {
            Shape::Point | Shape::Fountain { .. } | Shape::Mesh(_) => {
                let s = 0.05 * extent;
                for d in [Vec3::X, Vec3::Y, Vec3::Z] {
                    out.segment(p(-d * s), p(d * s), EMITTER);
                }
            }
            Shape::Line { a, b } => out.segment(p(a), p(b), EMITTER),
            Shape::Box { half, .. } => {
                let corner = |i: u32| {
                    p(Vec3::new(
                        if i & 1 == 0 { -half.x } else { half.x },
                        if i & 2 == 0 { -half.y } else { half.y },
                        if i & 4 == 0 { -half.z } else { half.z },
                    ))
                };
                for i in 0..8u32 {
                    for bit in [1, 2, 4] {
                        if i & bit == 0 {
                            out.segment(corner(i), corner(i | bit), EMITTER);
                        }
                    }
                }
            }
            Shape::Sphere { radius, .. } | Shape::GenesisRing { radius, .. } => {
                out.sphere(p(Vec3::ZERO), radius * pose.scale, EMITTER);
            }
            Shape::Disk { radius } | Shape::Circle { radius } => {
                out.circle(p(Vec3::ZERO), axis, radius * pose.scale, EMITTER)
            }
            Shape::Cone { angle } => {
                let len = 0.15 * extent;
                let r = len * angle.tan().min(4.0);
                let tip = p(Vec3::ZERO);
                out.circle(tip + axis * len, axis, r, EMITTER);
                let q = Quat::from_rotation_arc(Vec3::Y, axis);
                for k in 0..4 {
                    let a = TAU * k as f32 / 4.0;
                    out.segment(tip, tip + axis * len + q * Vec3::new(a.cos() * r, 0.0, a.sin() * r), EMITTER);
                }
            }
        }
        launch_lines(out, e, &pose, 0.2 * extent);
        if let motes::Bounds::Fixed { min, max } = e.bounds {
            let (lo, hi) = pose.bounds_of(min, max);
            out.aabb(lo, hi, BOUNDS);
        }
    }
}

/// The emission angle ± range: an arrow along an emitter's launch axis, `len` metres long, and
/// the cone of directions its spread allows (its rim and four generators). Emitters launching
/// along their shape's normal have no one axis to show.
fn launch_lines(out: &mut Lines, e: &motes::Emitter, pose: &motes::transform::Pose, len: f32) {
    let motes::Direction::Axis(a) = e.direction else { return };
    let dir = pose.direction(a.normalize_or(Vec3::Y)).normalize_or(Vec3::Y);
    let origin = pose.point(Vec3::ZERO);
    let tip = origin + dir * len;
    out.segment(origin, tip, LAUNCH);
    // The arrow's head.
    let q = Quat::from_rotation_arc(Vec3::Y, dir);
    for k in 0..3 {
        let a = TAU * k as f32 / 3.0;
        out.segment(tip, tip - dir * 0.12 * len + q * Vec3::new(a.cos(), 0.0, a.sin()) * 0.05 * len, LAUNCH);
    }
    let spread = e.spread.clamp(0.0, std::f32::consts::PI);
    if spread <= 1e-4 {
        return;
    }
    // The rim where directions at the spread from the axis reach, on the sphere of radius len.
    let (rim, along) = (len * spread.sin(), len * spread.cos());
    out.circle(origin + dir * along, dir, rim, LAUNCH);
    for k in 0..4 {
        let a = TAU * k as f32 / 4.0;
        out.segment(origin, origin + dir * along + q * Vec3::new(a.cos() * rim, 0.0, a.sin() * rim), LAUNCH);
    }
}

/// A velocity vector per particle (every `stride`-th), `seconds` of motion long.
pub fn velocity_lines(out: &mut Lines, frame: &crate::worker::Frame, seconds: f32, most: usize) {
    let n = frame.positions.len();
    let stride = n.div_ceil(most.max(1)).max(1);
    for i in (0..n).step_by(stride) {
        let p = frame.positions[i];
        out.segment(p, p + frame.velocities[i] * seconds, VELOCITY);
    }
}

/// A prop's shape as a mesh about its own origin: what the viewer draws and `motes render`
/// renders (one function, so the two cannot differ).
#[must_use]
pub fn prop_mesh(shape: &PropShape) -> motes_render::Mesh {
    match *shape {
        PropShape::Mesh(ref m) => motes_render::Mesh::faceted(m.vertices(), m.triangles()),
        PropShape::HeightField(ref f) => motes_render::Mesh::height_field(f),
        PropShape::Surface(ref m) => (**m).clone(),
        PropShape::Sphere { radius, slices, stacks } => motes_render::Mesh::sphere(radius, slices, stacks),
        PropShape::Cylinder { radius, height, taper, slices } => {
            motes_render::Mesh::tapered_cylinder(radius, height, taper, slices)
        }
        PropShape::Torus { major, minor, slices, stacks } => motes_render::Mesh::torus(major, minor, slices, stacks),
    }
}

/// The grown networks (a venation's veins or branches, with its leaves) as shaded triangles
/// (x, y, z, nx, ny, nz, r, g, b per vertex), each drawn by the look for its interaction.
pub fn network_triangles(
    looks: &[motes_scene::NetworkLook],
    nets: &[(usize, std::sync::Arc<motes::Network>)],
) -> Vec<f32> {
    let mut out = Vec::new();
    for look in looks {
        let Some((_, net)) = nets.iter().find(|(k, _)| *k == look.interaction) else { continue };
        for (mesh, c) in look.meshes_of(net) {
            for tri in &mesh.triangles {
                for &v in tri {
                    let (p, n) = (mesh.positions[v as usize], mesh.normals[v as usize]);
                    out.extend_from_slice(&[p.x, p.y, p.z, n.x, n.y, n.z, c.x, c.y, c.z]);
                }
            }
        }
    }
    out
}

/// The props as shaded triangles (x, y, z, nx, ny, nz, r, g, b per vertex), posed at time `t`.
pub fn prop_triangles(props: &[PropConfig], t: f32) -> Vec<f32> {
    let mut out = Vec::new();
    for prop in props {
        let mesh = prop_mesh(&prop.shape);
        let c = prop.color;
        let pose = prop.pose(t);
        for tri in &mesh.triangles {
            for &v in tri {
                let p = pose.point(mesh.positions[v as usize]);
                let n = pose.direction(mesh.normals[v as usize]);
                out.extend_from_slice(&[p.x, p.y, p.z, n.x, n.y, n.z, c.x, c.y, c.z]);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// The segments' end points, from the 7 floats per vertex (x, y, z, r, g, b, a).
    fn points(l: &Lines) -> Vec<Vec3> {
        l.0.chunks(7).map(|v| Vec3::new(v[0], v[1], v[2])).collect()
    }

    #[test]
    fn meshes_and_height_fields_are_drawn_where_they_are() {
        let (v, t) = motes::tri_mesh::box_mesh(Vec3::splat(-1.0), Vec3::splat(1.0));
        let cube = motes::TriMesh::new(v, t, true).unwrap();
        let mut sys = ParticleSystem::new(Default::default());
        let at = motes::AnimatedTransform::at(Vec3::new(5.0, 0.0, 0.0));
        sys.colliders.push(
            motes::Collider::new(ColliderShape::Mesh(Arc::new(cube)))
                .with_motion(motes::Motion { transform: at, ..Default::default() }),
        );
        let mut lines = Lines::default();
        scene_lines(&mut lines, &sys, 0.0, 10.0);
        let p = points(&lines);
        assert_eq!(p.len(), 12 * 3 * 2, "every triangle's edges");
        assert!(p.iter().all(|q| (q.x - 5.0).abs() <= 1.0 + 1e-5 && q.y.abs() <= 1.0 + 1e-5), "around x = 5");

        let f = motes::HeightField::from_fn(Vec3::new(-1.0, 0.0, -1.0), motes::Vec2::new(2.0, 2.0), 5, 5, |x, _| x);
        let mut sys = ParticleSystem::new(Default::default());
        sys.colliders.push(motes::Collider::new(ColliderShape::HeightField(Arc::new(f))));
        let mut lines = Lines::default();
        scene_lines(&mut lines, &sys, 0.0, 10.0);
        let p = points(&lines);
        assert!(!p.is_empty() && p.iter().all(|q| (q.y - q.x).abs() < 1e-5), "on the surface y = x");
    }

    /// Xcode's emission angle ± range as a gizmo (issue 18): an arrow along the launch axis
    /// and the rim of the cone of directions the spread allows.
    #[test]
    fn issue_18_the_launch_direction_and_its_spread_are_drawn_as_a_cone() {
        let mut sys = ParticleSystem::new(Default::default());
        sys.emitters.push(motes::Emitter {
            direction: motes::Direction::Axis(Vec3::X),
            spread: 30f32.to_radians(),
            ..Default::default()
        });
        let mut lines = Lines::default();
        scene_lines(&mut lines, &sys, 0.0, 10.0);
        let p = points(&lines);
        let len = 2.0; // 0.2 × the extent
        // The arrow: from the origin to len along +x.
        assert!(p.chunks(2).any(|s| s[0] == Vec3::ZERO && (s[1] - Vec3::new(len, 0.0, 0.0)).length() < 1e-5));
        // The rim: points at len·cos 30° along x, len·sin 30° from the axis.
        let rim: Vec<&Vec3> = p.iter().filter(|q| (q.x - len * 30f32.to_radians().cos()).abs() < 1e-4).collect();
        assert!(rim.len() > 8);
        assert!(rim.iter().all(|q| ((q.y * q.y + q.z * q.z).sqrt() - len * 0.5).abs() < 1e-4));
    }
}
