//! Emitter shapes: where in the emitter's local frame a particle is born, and the normal there.
//!
//! Local frames put the shape's axis on +Y. Shapes with no natural normal (a point, a line, a
//! box volume) return a uniformly random direction, so "emit along the normal" from them is
//! isotropic.

use crate::rng::Stream;
use glam::Vec3;
use std::f32::consts::{PI, TAU};

/// The geometric source of an emitter, in its local frame (metres, radians).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Shape {
    /// The origin.
    #[default]
    Point,
    /// The segment from `a` to `b`, uniformly.
    Line {
        /// One end, metres.
        a: Vec3,
        /// The other end, metres.
        b: Vec3,
    },
    /// The box `[-half, half]`; inside it, or on its faces (area-weighted, face normals).
    Box {
        /// Half extents in metres.
        half: Vec3,
        /// Emit on the faces instead of the volume.
        surface: bool,
    },
    /// The ball or sphere of `radius` about the origin; normals point outward.
    Sphere {
        /// Radius in metres.
        radius: f32,
        /// Emit on the surface instead of the volume.
        surface: bool,
    },
    /// The disk of `radius` in the XZ plane, uniformly by area; normal +Y.
    Disk {
        /// Radius in metres.
        radius: f32,
    },
    /// The circle of `radius` in the XZ plane; normal points outward in the plane.
    Circle {
        /// Radius in metres.
        radius: f32,
    },
    /// The origin, with normals uniform over the capped cone of half-angle `angle` about +Y.
    Cone {
        /// Half-angle in radians.
        angle: f32,
    },
    /// The Genesis source of lecture 000: a circle on a sphere of `radius`, centred on the point
    /// of impact at the top (+Y), whose arc radius grows at `growth` m/s of emitter time until it
    /// wraps the sphere. Normals are the sphere's.
    GenesisRing {
        /// Sphere radius in metres.
        radius: f32,
        /// Growth of the ring's arc radius (geodesic distance from the pole), m/s.
        growth: f32,
    },
    /// The nozzle of fountain.cpp (lecture 001): the origin, with normals on a lattice of
    /// `steps` rings × `rays` directions — ring k (from 1) leaves `k × step_angle` radians from
    /// the vertical, its rays evenly spaced around the axis.
    Fountain {
        /// Rings of rays.
        steps: u32,
        /// Rays per ring.
        rays: u32,
        /// Angle between successive rings, radians.
        step_angle: f32,
    },
    /// A triangle mesh or height field: uniformly by area on its surface (the triangle's normal
    /// the emission normal), or by volume inside a closed mesh.
    Mesh(std::sync::Arc<crate::mesh_source::MeshSource>),
}

impl Shape {
    /// One birth place and its normal at emitter time `t` (seconds), in the local frame.
    pub fn sample(&self, t: f32, rng: &mut Stream) -> (Vec3, Vec3) {
        match *self {
            Shape::Mesh(ref m) => m.sample(rng),
            Shape::Point => (Vec3::ZERO, rng.unit_vector()),
            Shape::Line { a, b } => (a.lerp(b, rng.unit()), rng.unit_vector()),
            Shape::Box { half, surface: false } => {
                let p = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * half;
                (p, rng.unit_vector())
            }
            Shape::Box { half, surface: true } => sample_box_surface(half, rng),
            Shape::Sphere { radius, surface } => {
                let n = rng.unit_vector();
                let r = if surface { radius } else { radius * rng.unit().cbrt() };
                (n * r, n)
            }
            Shape::Disk { radius } => {
                let r = radius * rng.unit().sqrt();
                let phi = TAU * rng.unit();
                (Vec3::new(r * phi.cos(), 0.0, r * phi.sin()), Vec3::Y)
            }
            Shape::Circle { radius } => {
                let phi = TAU * rng.unit();
                let n = Vec3::new(phi.cos(), 0.0, phi.sin());
                (n * radius, n)
            }
            Shape::Cone { angle } => (Vec3::ZERO, rng.cone(Vec3::Y, angle)),
            Shape::Fountain { steps, rays, step_angle } => {
                let k = 1 + (rng.unit() * steps.max(1) as f32) as u32 % steps.max(1);
                let j = (rng.unit() * rays.max(1) as f32) as u32 % rays.max(1);
                let (el, az) = (k as f32 * step_angle, TAU * j as f32 / rays.max(1) as f32);
                (Vec3::ZERO, Vec3::new(el.sin() * az.cos(), el.cos(), el.sin() * az.sin()))
            }
            Shape::GenesisRing { radius, growth } => {
                let theta = Self::genesis_polar_angle(radius, growth, t);
                let phi = TAU * rng.unit();
                let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                (n * radius, n)
            }
        }
    }

    /// [`Shape::sample`], with the birth place's colour when the shape has one (a mesh with
    /// vertex colours).
    pub fn sample_tinted(&self, t: f32, rng: &mut Stream) -> (Vec3, Vec3, Option<glam::Vec4>) {
        match self {
            Shape::Mesh(m) => m.sample_tinted(rng),
            _ => {
                let (p, n) = self.sample(t, rng);
                (p, n, None)
            }
        }
    }

    /// Polar angle (radians from +Y) of the Genesis ring at emitter time `t`.
    #[must_use]
    pub fn genesis_polar_angle(radius: f32, growth: f32, t: f32) -> f32 {
        if radius <= 0.0 {
            return 0.0;
        }
        (growth * t.max(0.0) / radius).min(PI)
    }
}

fn sample_box_surface(h: Vec3, rng: &mut Stream) -> (Vec3, Vec3) {
    // Face pairs normal to x, y, z have areas 4·hy·hz, 4·hx·hz, 4·hx·hy.
    let areas = [h.y * h.z, h.x * h.z, h.x * h.y];
    let total: f32 = areas.iter().sum();
    let pick = rng.unit() * total;
    let axis = if pick < areas[0] {
        0
    } else if pick < areas[0] + areas[1] {
        1
    } else {
        2
    };
    let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
    let mut p = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * h;
    p[axis] = sign * h[axis];
    let mut n = Vec3::ZERO;
    n[axis] = sign;
    (p, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_lie_on_their_shapes() {
        let mut rng = Stream::new(1, 1);
        for _ in 0..2000 {
            let (p, n) = Shape::Sphere { radius: 2.0, surface: true }.sample(0.0, &mut rng);
            assert!((p.length() - 2.0).abs() < 1e-5 && (n - p / 2.0).length() < 1e-5);
            let (p, _) = Shape::Sphere { radius: 2.0, surface: false }.sample(0.0, &mut rng);
            assert!(p.length() <= 2.0 + 1e-5);
            let (p, n) = Shape::Box { half: Vec3::new(1.0, 2.0, 3.0), surface: true }.sample(0.0, &mut rng);
            let on_face = (0..3).any(|a| (p[a].abs() - [1.0, 2.0, 3.0][a]).abs() < 1e-6 && n[a] == p[a].signum());
            assert!(on_face, "{p} {n}");
            let (p, n) = Shape::Disk { radius: 1.0 }.sample(0.0, &mut rng);
            assert!(p.y == 0.0 && p.length() <= 1.0 && n == Vec3::Y);
        }
    }

    /// Uniform by volume: the fraction inside half the radius is 1/8.
    #[test]
    fn ball_is_uniform_by_volume() {
        let mut rng = Stream::new(5, 0);
        let n = 100_000;
        let inner = (0..n)
            .filter(|_| Shape::Sphere { radius: 1.0, surface: false }.sample(0.0, &mut rng).0.length() < 0.5)
            .count();
        let p = 1.0 / 8.0;
        let se = (p * (1.0 - p) / n as f64).sqrt();
        assert!((inner as f64 / n as f64 - p).abs() < 3.0 * se);
    }

    #[test]
    fn genesis_ring_grows_at_its_speed() {
        let mut rng = Stream::new(2, 0);
        let shape = Shape::GenesisRing { radius: 10.0, growth: 2.0 };
        for t in [0.5f32, 1.0, 3.0] {
            let (p, _) = shape.sample(t, &mut rng);
            // Geodesic distance from the pole = R·θ = growth·t.
            let theta = (p.y / 10.0).clamp(-1.0, 1.0).acos();
            assert!((10.0 * theta - 2.0 * t).abs() < 1e-3, "t={t} arc={}", 10.0 * theta);
        }
    }
}
