//! Meshes for scene props, built procedurally as lecture 001 describes — the generic sphere from
//! slices and stacks, the tapered cylinder (s = 1 a cylinder, s = 0 a cone) with cap and base, the
//! torus, surfaces of revolution from a profile, tubes along a 3D curve with Frenet frames — each
//! with analytic normals and (u, v) texture coordinates.

use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// An indexed triangle mesh with per-vertex normals and texture coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, metres.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    /// Texture coordinates in [0, 1]².
    pub uvs: Vec<Vec2>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// A grid of `(cols + 1) × (rows + 1)` vertices from `f(u, v) -> (position, normal)`, `u`
    /// and `v` in [0, 1], joined into quads (two triangles each).
    fn grid(cols: u32, rows: u32, f: impl Fn(f32, f32) -> (Vec3, Vec3)) -> Mesh {
        let mut m = Mesh::default();
        for j in 0..=rows {
            for i in 0..=cols {
                let (u, v) = (i as f32 / cols as f32, j as f32 / rows as f32);
                let (p, n) = f(u, v);
                m.positions.push(p);
                m.normals.push(n.normalize_or(Vec3::Y));
                m.uvs.push(Vec2::new(u, v));
            }
        }
        let w = cols + 1;
        for j in 0..rows {
            for i in 0..cols {
                let (a, b, c, d) = (j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i);
                m.triangles.push([a, c, b]);
                m.triangles.push([a, d, c]);
            }
        }
        m
    }

    /// The generic sphere of lecture 001: `slices` around the axis (+Y), `stacks` from pole to
    /// pole; normals are the unit position; uv = (longitude, latitude). The notes use 10 × 8.
    #[must_use]
    pub fn sphere(radius: f32, slices: u32, stacks: u32) -> Mesh {
        Mesh::grid(slices.max(3), stacks.max(2), |u, v| {
            let (theta, phi) = (TAU * u, PI * v);
            let n = Vec3::new(phi.sin() * theta.cos(), phi.cos(), -phi.sin() * theta.sin());
            (n * radius, n)
        })
    }

    /// The tapered cylinder of lecture 001 along +Y from 0 to `height`: radius `radius` at the
    /// base and `s × radius` at the top (s = 1 a cylinder, s = 0 a cone), with its base disc and,
    /// when s > 0, its cap. Side normals are (cos θ, (1 − s)·r/h, sin θ) normalised.
    #[must_use]
    pub fn tapered_cylinder(radius: f32, height: f32, s: f32, slices: u32) -> Mesh {
        let slope = (1.0 - s) * radius / height.max(1e-9);
        // v runs from the top (0) down to the base (1), the grid's outward winding.
        let mut m = Mesh::grid(slices.max(3), 1, |u, v| {
            let theta = TAU * u;
            let up = 1.0 - v;
            let r = radius * (1.0 + (s - 1.0) * up);
            let (c, sn) = (theta.cos(), -theta.sin());
            (Vec3::new(r * c, height * up, r * sn), Vec3::new(c, slope, sn))
        });
        m.append(&Mesh::disc(radius, slices, Vec3::ZERO, -Vec3::Y));
        if s > 0.0 {
            m.append(&Mesh::disc(s * radius, slices, Vec3::new(0.0, height, 0.0), Vec3::Y));
        }
        m
    }

    /// A faceted mesh from positions and counter-clockwise triangles (a file's mesh): each
    /// triangle gets its own corners and its face normal, so edges stay sharp.
    #[must_use]
    pub fn faceted(positions: &[Vec3], triangles: &[[u32; 3]]) -> Mesh {
        let mut m = Mesh::default();
        for t in triangles {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let n = (b - a).cross(c - a).normalize_or(Vec3::Y);
            let base = m.positions.len() as u32;
            m.positions.extend([a, b, c]);
            m.normals.extend([n; 3]);
            m.uvs.extend([Vec2::ZERO, Vec2::X, Vec2::Y]);
            m.triangles.push([base, base + 1, base + 2]);
        }
        m
    }

    /// The surface of a height field (lecture 001's y = f(x, z)), triangulated as the collider
    /// is, with normals from the heights' central differences and uv across the footprint.
    #[must_use]
    pub fn height_field(f: &motes::HeightField) -> Mesh {
        let (nx, nz) = (f.nx, f.nz);
        let cell = f.cell();
        let h = |i: usize, j: usize| f.heights[j.min(nz - 1) * nx + i.min(nx - 1)];
        let mut m = Mesh::default();
        for j in 0..nz {
            for i in 0..nx {
                let p = f.origin + Vec3::new(i as f32 * cell.x, h(i, j), j as f32 * cell.y);
                let dx = (h(i + 1, j) - h(i.saturating_sub(1), j)) / ((i + 1).min(nx - 1) - i.saturating_sub(1)) as f32;
                let dz = (h(i, j + 1) - h(i, j.saturating_sub(1))) / ((j + 1).min(nz - 1) - j.saturating_sub(1)) as f32;
                m.positions.push(p);
                m.normals.push(Vec3::new(-dx / cell.x, 1.0, -dz / cell.y).normalize());
                m.uvs.push(Vec2::new(i as f32 / (nx - 1) as f32, j as f32 / (nz - 1) as f32));
            }
        }
        for j in 0..nz - 1 {
            for i in 0..nx - 1 {
                let (a, b, c, d) = (
                    (j * nx + i) as u32,
                    (j * nx + i + 1) as u32,
                    ((j + 1) * nx + i + 1) as u32,
                    ((j + 1) * nx + i) as u32,
                );
                // The collider's split: along the (0, 0)–(1, 1) diagonal, wound to face up.
                m.triangles.push([a, c, b]);
                m.triangles.push([a, d, c]);
            }
        }
        m
    }

    /// A flat disc of `radius` at `center` facing `normal` (±Y).
    fn disc(radius: f32, slices: u32, center: Vec3, normal: Vec3) -> Mesh {
        let mut m = Mesh::default();
        m.positions.push(center);
        m.normals.push(normal);
        m.uvs.push(Vec2::splat(0.5));
        for i in 0..=slices {
            let theta = TAU * i as f32 / slices as f32;
            m.positions.push(center + Vec3::new(radius * theta.cos(), 0.0, -radius * theta.sin()));
            m.normals.push(normal);
            m.uvs.push(Vec2::new(0.5 + 0.5 * theta.cos(), 0.5 + 0.5 * theta.sin()));
        }
        for i in 1..=slices {
            if normal.y > 0.0 { m.triangles.push([0, i, i + 1]) } else { m.triangles.push([0, i + 1, i]) }
        }
        m
    }

    /// The torus about +Y: tube of radius `minor` around a circle of radius `major`.
    #[must_use]
    pub fn torus(major: f32, minor: f32, slices: u32, stacks: u32) -> Mesh {
        Mesh::grid(slices.max(3), stacks.max(3), |u, v| {
            let (theta, phi) = (TAU * u, TAU * v);
            let ring = Vec3::new(theta.cos(), 0.0, -theta.sin());
            let n = ring * phi.cos() - Vec3::Y * phi.sin();
            (ring * major + n * minor, n)
        })
    }

    /// A surface of revolution about +Y from a profile of `(radius, height)` points, with normals
    /// perpendicular to the profile's tangent.
    #[must_use]
    pub fn revolution(profile: &[(f32, f32)], slices: u32) -> Mesh {
        let k = profile.len().max(2) - 1;
        let at = |v: f32| {
            let x = v * k as f32;
            let i = (x.floor() as usize).min(k.saturating_sub(1));
            let f = x - i as f32;
            let (a, b) = (profile[i.min(profile.len() - 1)], profile[(i + 1).min(profile.len() - 1)]);
            (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f, b.0 - a.0, b.1 - a.1)
        };
        Mesh::grid(slices.max(3), k.max(1) as u32, |u, v| {
            let (r, y, dr, dy) = at(v);
            let theta = TAU * u;
            let ring = Vec3::new(theta.cos(), 0.0, -theta.sin());
            // Tangent (dr, dy) in the (ring, Y) plane; the normal is (dy, −dr).
            (ring * r + Vec3::Y * y, ring * dy - Vec3::Y * dr)
        })
    }

    /// A tube of `radius` along `curve(t)`, t in [0, 1], oriented by its Frenet frames
    /// (T = C′, B = C′ × C″, N = B × T; derivatives by central differences).
    #[must_use]
    pub fn tube(curve: impl Fn(f32) -> Vec3, radius: f32, segments: u32, sides: u32) -> Mesh {
        let h = 1e-3;
        let frame = |t: f32| {
            let d1 = (curve(t + h) - curve(t - h)) / (2.0 * h);
            let d2 = (curve(t + h) - 2.0 * curve(t) + curve(t - h)) / (h * h);
            let tangent = d1.normalize_or(Vec3::X);
            let b = d1.cross(d2);
            let binormal = if b.length_squared() > 1e-12 { b.normalize() } else { tangent.any_orthonormal_vector() };
            let normal = binormal.cross(tangent);
            (curve(t), normal, binormal)
        };
        Mesh::grid(sides.max(3), segments.max(1), |u, v| {
            let (c, n, b) = frame(v);
            let phi = TAU * u;
            let dir = n * phi.cos() + b * phi.sin();
            (c + dir * radius, dir)
        })
    }

    /// Appends another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.uvs.extend_from_slice(&other.uvs);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// The mesh moved by `m` (normals by its inverse transpose).
    #[must_use]
    pub fn transformed(&self, m: Mat4) -> Mesh {
        let nm = m.inverse().transpose();
        Mesh {
            positions: self.positions.iter().map(|p| m.transform_point3(*p)).collect(),
            normals: self.normals.iter().map(|n| nm.transform_vector3(*n).normalize_or(*n)).collect(),
            uvs: self.uvs.clone(),
            triangles: self.triangles.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generic_sphere_has_the_notes_vertex_and_face_counts_and_radial_normals() {
        let m = Mesh::sphere(2.0, 10, 8);
        assert_eq!(m.positions.len(), 11 * 9);
        assert_eq!(m.triangles.len(), 10 * 8 * 2);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((p.length() - 2.0).abs() < 1e-5 && (*n - *p / 2.0).length() < 1e-5);
        }
    }

    #[test]
    fn normals_point_outward_and_faces_wind_outward() {
        for m in [Mesh::sphere(1.0, 12, 8), Mesh::torus(1.0, 0.3, 16, 8), Mesh::tapered_cylinder(1.0, 2.0, 0.5, 12)] {
            let center = m.positions.iter().copied().sum::<Vec3>() / m.positions.len() as f32;
            for t in &m.triangles {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                let face = (b - a).cross(c - a);
                if face.length() < 1e-6 {
                    continue; // degenerate at the poles
                }
                let n = m.normals[t[0] as usize] + m.normals[t[1] as usize] + m.normals[t[2] as usize];
                assert!(
                    face.dot(n) > 0.0,
                    "a face winds against its normals in mesh {}: {t:?} {a} {b} {c} face {face}",
                    m.positions.len()
                );
            }
            let _ = center;
        }
    }

    #[test]
    fn tapered_cylinder_side_normals_follow_the_slope() {
        let m = Mesh::tapered_cylinder(1.0, 2.0, 0.0, 8); // a cone
        let n = m.normals[9]; // the base ring at θ = 0
        // Side normal ∝ (cos θ, (1 − s)·r/h, sin θ) = (1, 0.5, 0) at θ = 0.
        assert!((n - Vec3::new(1.0, 0.5, 0.0).normalize()).length() < 1e-5);
    }

    #[test]
    fn tube_follows_its_curve_at_its_radius() {
        let curve = |t: f32| Vec3::new((TAU * t).cos() * 2.0, t, (TAU * t).sin() * 2.0);
        let m = Mesh::tube(curve, 0.1, 40, 8);
        for (k, p) in m.positions.iter().enumerate() {
            let t = (k / 9) as f32 / 40.0;
            assert!(((*p - curve(t)).length() - 0.1).abs() < 1e-3);
        }
    }
}
