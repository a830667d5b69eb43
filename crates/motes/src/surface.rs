//! Surfaces for scene props, built procedurally as lecture 001 describes — the generic sphere from
//! slices and stacks, the tapered cylinder (s = 1 a cylinder, s = 0 a cone) with cap and base, the
//! torus, surfaces of revolution from a profile, tubes along a 3D curve with Frenet frames — each
//! with analytic normals and (u, v) texture coordinates.

use glam::{Mat4, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// An indexed triangle mesh with per-vertex normals and texture coordinates: what the renderer
/// draws of a prop, and (as a [`crate::TriMesh`]) what particles collide with.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Surface {
    /// Vertex positions, metres.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals.
    pub normals: Vec<Vec3>,
    /// Texture coordinates in [0, 1]².
    pub uvs: Vec<Vec2>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl Surface {
    /// A grid of `(cols + 1) × (rows + 1)` vertices from `f(u, v) -> (position, normal)`, `u`
    /// and `v` in [0, 1], joined into quads (two triangles each).
    fn grid(cols: u32, rows: u32, f: impl Fn(f32, f32) -> (Vec3, Vec3)) -> Surface {
        let mut m = Surface::default();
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
    pub fn sphere(radius: f32, slices: u32, stacks: u32) -> Surface {
        Surface::grid(slices.max(3), stacks.max(2), |u, v| {
            let (theta, phi) = (TAU * u, PI * v);
            let n = Vec3::new(phi.sin() * theta.cos(), phi.cos(), -phi.sin() * theta.sin());
            (n * radius, n)
        })
    }

    /// The tapered cylinder of lecture 001 along +Y from 0 to `height`: radius `radius` at the
    /// base and `s × radius` at the top (s = 1 a cylinder, s = 0 a cone), with its base disc and,
    /// when s > 0, its cap. Side normals are (cos θ, (1 − s)·r/h, sin θ) normalised.
    #[must_use]
    pub fn tapered_cylinder(radius: f32, height: f32, s: f32, slices: u32) -> Surface {
        let slope = (1.0 - s) * radius / height.max(1e-9);
        // v runs from the top (0) down to the base (1), the grid's outward winding.
        let mut m = Surface::grid(slices.max(3), 1, |u, v| {
            let theta = TAU * u;
            let up = 1.0 - v;
            let r = radius * (1.0 + (s - 1.0) * up);
            let (c, sn) = (theta.cos(), -theta.sin());
            (Vec3::new(r * c, height * up, r * sn), Vec3::new(c, slope, sn))
        });
        m.append(&Surface::disc(radius, slices, Vec3::ZERO, -Vec3::Y));
        if s > 0.0 {
            m.append(&Surface::disc(s * radius, slices, Vec3::new(0.0, height, 0.0), Vec3::Y));
        }
        m
    }

    /// A faceted mesh from positions and counter-clockwise triangles (a file's mesh): each
    /// triangle gets its own corners and its face normal, so edges stay sharp.
    #[must_use]
    pub fn faceted(positions: &[Vec3], triangles: &[[u32; 3]]) -> Surface {
        let mut m = Surface::default();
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
    pub fn height_field(f: &crate::HeightField) -> Surface {
        let (nx, nz) = (f.nx, f.nz);
        let cell = f.cell();
        let h = |i: usize, j: usize| f.heights[j.min(nz - 1) * nx + i.min(nx - 1)];
        let mut m = Surface::default();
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
    fn disc(radius: f32, slices: u32, center: Vec3, normal: Vec3) -> Surface {
        let mut m = Surface::default();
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
    pub fn torus(major: f32, minor: f32, slices: u32, stacks: u32) -> Surface {
        Surface::grid(slices.max(3), stacks.max(3), |u, v| {
            let (theta, phi) = (TAU * u, TAU * v);
            let ring = Vec3::new(theta.cos(), 0.0, -theta.sin());
            let n = ring * phi.cos() - Vec3::Y * phi.sin();
            (ring * major + n * minor, n)
        })
    }

    /// A surface of revolution about +Y from a profile of `(radius, height)` points, with normals
    /// perpendicular to the profile's tangent.
    #[must_use]
    pub fn revolution(profile: &[(f32, f32)], slices: u32) -> Surface {
        let k = profile.len().max(2) - 1;
        let at = |v: f32| {
            let x = v * k as f32;
            let i = (x.floor() as usize).min(k.saturating_sub(1));
            let f = x - i as f32;
            let (a, b) = (profile[i.min(profile.len() - 1)], profile[(i + 1).min(profile.len() - 1)]);
            (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f, b.0 - a.0, b.1 - a.1)
        };
        Surface::grid(slices.max(3), k.max(1) as u32, |u, v| {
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
    pub fn tube(curve: impl Fn(f32) -> Vec3, radius: f32, segments: u32, sides: u32) -> Surface {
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
        Surface::grid(sides.max(3), segments.max(1), |u, v| {
            let (c, n, b) = frame(v);
            let phi = TAU * u;
            let dir = n * phi.cos() + b * phi.sin();
            (c + dir * radius, dir)
        })
    }

    /// Lecture 001's ruled surface P(u, v) = (1 − v)·P₀(u) + v·P₁(u), u and v in [0, 1]: the
    /// straight line from P₀(u) to P₁(u) for each u, `segments` strips along u. Normals are
    /// ∂P/∂u × ∂P/∂v (open surfaces are drawn and collided with on both sides).
    #[must_use]
    pub fn ruled(p0: impl Fn(f32) -> Vec3, p1: impl Fn(f32) -> Vec3, segments: u32) -> Surface {
        let h = 1e-3;
        Surface::grid(segments.max(1), 1, |u, v| {
            let at = |u: f32| p0(u).lerp(p1(u), v);
            let du = (at(u + h) - at(u - h)) / (2.0 * h);
            (at(u), du.cross(p1(u) - p0(u)))
        })
    }

    /// The "ribbon candy cylinder": a cylinder (P₁ = P₀ + d, d = `height` along +Y) over a
    /// closed curve that undulates in and out, radius R + A·sin(n·θ).
    #[must_use]
    pub fn ribbon_candy(radius: f32, height: f32, amplitude: f32, waves: u32, segments: u32) -> Surface {
        let base = move |u: f32| {
            let theta = TAU * u;
            let r = radius + amplitude * (waves as f32 * theta).sin();
            Vec3::new(r * theta.cos(), 0.0, -r * theta.sin())
        };
        Surface::ruled(base, move |u| base(u) + Vec3::Y * height, segments)
    }

    /// The double helix: the ruled strip between two helices of `radius` winding around each
    /// other (half a turn apart), `turns` turns over `height`.
    #[must_use]
    pub fn double_helix(radius: f32, height: f32, turns: f32, segments: u32) -> Surface {
        let helix = move |u: f32, phase: f32| {
            let theta = TAU * turns * u + phase;
            Vec3::new(radius * theta.cos(), height * u, -radius * theta.sin())
        };
        Surface::ruled(move |u| helix(u, 0.0), move |u| helix(u, PI), segments)
    }

    /// The Möbius strip: a band of `width` around a circle of `radius`, its rulings turning half
    /// a turn on the way round (so it has one side and one edge).
    #[must_use]
    pub fn mobius(radius: f32, width: f32, segments: u32) -> Surface {
        let ruling = move |u: f32| {
            let theta = TAU * u;
            let radial = Vec3::new(theta.cos(), 0.0, -theta.sin());
            (radial * radius, (radial * (0.5 * theta).cos() + Vec3::Y * (0.5 * theta).sin()) * (0.5 * width))
        };
        Surface::ruled(
            move |u| {
                let (c, d) = ruling(u);
                c - d
            },
            move |u| {
                let (c, d) = ruling(u);
                c + d
            },
            segments,
        )
    }

    /// A vaulted roof made of four ruled surfaces: the groin vault of two semicircular barrel
    /// vaults crossing over the square [−half, half]², `height` at the crown above y = 0. Each
    /// web is the part of one barrel between the diagonals, ruled parallel to that barrel's axis.
    #[must_use]
    pub fn vaulted_roof(half: f32, height: f32, segments: u32) -> Surface {
        let mut m = Surface::default();
        for k in 0..4 {
            // Web k faces side k; `out` is from the centre toward that side, `along` the barrel axis.
            let (out, along) = match k {
                0 => (Vec3::Z, Vec3::X),
                1 => (Vec3::X, -Vec3::Z),
                2 => (-Vec3::Z, -Vec3::X),
                _ => (-Vec3::X, Vec3::Z),
            };
            // u from the crown (0) to the wall (1): the arch's height over the distance out.
            let arch = move |u: f32| {
                let w = half * u;
                (w, height * (1.0 - u * u).max(0.0).sqrt())
            };
            let p0 = move |u: f32| {
                let (w, y) = arch(u);
                out * w - along * w + Vec3::Y * y
            };
            let p1 = move |u: f32| {
                let (w, y) = arch(u);
                out * w + along * w + Vec3::Y * y
            };
            m.append(&Surface::ruled(p0, p1, segments));
        }
        m
    }

    /// Lecture 001's bilinearly blended Coons patch through four boundary curves: `bottom(u)`
    /// (v = 0), `top(u)` (v = 1), `left(v)` (u = 0) and `right(v)` (u = 1), which must meet at
    /// the corners. P(u, v) = (1 − v)·bottom(u) + v·top(u) + (1 − u)·left(v) + u·right(v) minus
    /// the bilinear blend of the corners.
    #[must_use]
    pub fn coons(
        bottom: impl Fn(f32) -> Vec3,
        top: impl Fn(f32) -> Vec3,
        left: impl Fn(f32) -> Vec3,
        right: impl Fn(f32) -> Vec3,
        segments: u32,
    ) -> Surface {
        let (c00, c10, c01, c11) = (bottom(0.0), bottom(1.0), top(0.0), top(1.0));
        let at = |u: f32, v: f32| {
            bottom(u) * (1.0 - v) + top(u) * v + left(v) * (1.0 - u) + right(v) * u
                - (c00 * ((1.0 - u) * (1.0 - v)) + c10 * (u * (1.0 - v)) + c01 * ((1.0 - u) * v) + c11 * (u * v))
        };
        let h = 1e-3;
        Surface::grid(segments.max(1), segments.max(1), |u, v| {
            let du = at(u + h, v) - at(u - h, v);
            let dv = at(u, v + h) - at(u, v - h);
            (at(u, v), dv.cross(du))
        })
    }

    /// A Platonic solid of circumradius `radius` about the origin, faceted (a normal per face):
    /// `"tetrahedron"`, `"cube"`, `"octahedron"`, `"dodecahedron"` or `"icosahedron"`.
    #[must_use]
    pub fn platonic(solid: &str, radius: f32) -> Option<Surface> {
        let phi = (1.0 + 5f32.sqrt()) / 2.0;
        let (verts, faces): (Vec<Vec3>, Vec<Vec<usize>>) = match solid {
            "tetrahedron" => {
                let v = vec![
                    Vec3::new(1.0, 1.0, 1.0),
                    Vec3::new(1.0, -1.0, -1.0),
                    Vec3::new(-1.0, 1.0, -1.0),
                    Vec3::new(-1.0, -1.0, 1.0),
                ];
                let f = triangles_of_edge(&v);
                (v, f)
            }
            "cube" => {
                let v: Vec<Vec3> = (0..8)
                    .map(|i| {
                        Vec3::new(
                            if i & 1 == 0 { -1.0 } else { 1.0 },
                            if i & 2 == 0 { -1.0 } else { 1.0 },
                            if i & 4 == 0 { -1.0 } else { 1.0 },
                        )
                    })
                    .collect();
                let f = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
                    .map(|f| f.to_vec())
                    .to_vec();
                (v, f)
            }
            "octahedron" => {
                let v = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
                let f = triangles_of_edge(&v);
                (v, f)
            }
            "icosahedron" | "dodecahedron" => {
                let mut v = Vec::new();
                for (a, b) in [(1.0, phi), (1.0, -phi), (-1.0, phi), (-1.0, -phi)] {
                    v.push(Vec3::new(0.0, a, b));
                    v.push(Vec3::new(a, b, 0.0));
                    v.push(Vec3::new(b, 0.0, a));
                }
                let tris = triangles_of_edge(&v);
                if solid == "icosahedron" {
                    (v, tris)
                } else {
                    // The dual: a vertex at each triangle's centre, a pentagon around each
                    // icosahedron vertex (its five triangles in order around it).
                    let centres: Vec<Vec3> = tris.iter().map(|t| (v[t[0]] + v[t[1]] + v[t[2]]) / 3.0).collect();
                    let faces = (0..v.len())
                        .map(|i| {
                            let axis = v[i].normalize();
                            let around: Vec<usize> = (0..tris.len()).filter(|&t| tris[t].contains(&i)).collect();
                            let e1 = (centres[around[0]] - axis * centres[around[0]].dot(axis)).normalize();
                            let e2 = axis.cross(e1);
                            let mut ring = around;
                            ring.sort_by(|&a, &b| {
                                let ang = |t: usize| centres[t].dot(e2).atan2(centres[t].dot(e1));
                                ang(a).total_cmp(&ang(b))
                            });
                            ring
                        })
                        .collect();
                    (centres, faces)
                }
            }
            _ => return None,
        };
        let scale = radius / verts[0].length();
        let mut m = Surface::default();
        for f in faces {
            let p: Vec<Vec3> = f.iter().map(|&i| verts[i] * scale).collect();
            let mut n = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or(Vec3::Y);
            let centre = p.iter().sum::<Vec3>() / p.len() as f32;
            let flip = n.dot(centre) < 0.0;
            if flip {
                n = -n;
            }
            let base = m.positions.len() as u32;
            for q in &p {
                m.positions.push(*q);
                m.normals.push(n);
                m.uvs.push(Vec2::ZERO);
            }
            for k in 1..p.len() as u32 - 1 {
                m.triangles.push(if flip { [base, base + k + 1, base + k] } else { [base, base + k, base + k + 1] });
            }
        }
        Some(m)
    }

    /// The triangles as a collider's mesh: solid when they close up (vertices welded by
    /// position), a two-sided sheet otherwise.
    ///
    /// # Errors
    /// No triangles, or a vertex not finite.
    pub fn to_tri_mesh(&self) -> Result<crate::TriMesh, crate::MeshError> {
        crate::TriMesh::new(self.positions.clone(), self.triangles.clone(), true)
            .or_else(|_| crate::TriMesh::new(self.positions.clone(), self.triangles.clone(), false))
    }

    /// Appends another mesh.
    pub fn append(&mut self, other: &Surface) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.uvs.extend_from_slice(&other.uvs);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// The mesh moved by `m` (normals by its inverse transpose).
    #[must_use]
    pub fn transformed(&self, m: Mat4) -> Surface {
        let nm = m.inverse().transpose();
        Surface {
            positions: self.positions.iter().map(|p| m.transform_point3(*p)).collect(),
            normals: self.normals.iter().map(|n| nm.transform_vector3(*n).normalize_or(*n)).collect(),
            uvs: self.uvs.clone(),
            triangles: self.triangles.clone(),
        }
    }
}

/// The triangles among `v` whose three edges all have the shortest length between any two of
/// them (the faces of a Platonic solid with triangular faces).
fn triangles_of_edge(v: &[Vec3]) -> Vec<Vec<usize>> {
    let mut edge = f32::INFINITY;
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            edge = edge.min((v[i] - v[j]).length());
        }
    }
    let near = |a: usize, b: usize| ((v[a] - v[b]).length() - edge).abs() < 1e-3 * edge;
    let mut out = Vec::new();
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            for k in j + 1..v.len() {
                if near(i, j) && near(j, k) && near(i, k) {
                    out.push(vec![i, j, k]);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn platonic_solids_have_their_faces_and_close_up() {
        for (name, faces, triangles) in [
            ("tetrahedron", 4, 4),
            ("cube", 6, 12),
            ("octahedron", 8, 8),
            ("dodecahedron", 12, 36),
            ("icosahedron", 20, 20),
        ] {
            let m = Surface::platonic(name, 1.5).unwrap();
            assert_eq!(m.triangles.len(), triangles, "{name}");
            let normals: std::collections::HashSet<[i32; 3]> =
                m.normals.iter().map(|n| (*n * 1000.0).round().as_ivec3().to_array()).collect();
            assert_eq!(normals.len(), faces, "{name}: one normal per face");
            for p in &m.positions {
                assert!((p.length() - 1.5).abs() < 1e-4, "{name}: a vertex off the circumsphere");
            }
            let t = m.to_tri_mesh().unwrap();
            assert!(t.is_solid() && t.contains(Vec3::ZERO), "{name} closes up around its centre");
        }
        assert!(Surface::platonic("teapot", 1.0).is_none());
    }

    #[test]
    fn ruled_surfaces_are_lines_between_their_curves() {
        let m = Surface::double_helix(1.0, 2.0, 1.5, 48);
        // Every ruling passes through the axis (the two helices are opposite): the grid's first
        // row is P₀, its second P₁.
        for i in 0..49 {
            let mid = (m.positions[i] + m.positions[49 + i]) * 0.5;
            assert!(mid.x.abs() < 1e-5 && mid.z.abs() < 1e-5, "ruling {i} misses the axis at {mid}");
        }
        let t = m.to_tri_mesh().unwrap();
        assert!(!t.is_solid(), "an open strip is a sheet");
        let mob = Surface::mobius(1.0, 0.4, 64);
        assert!(!mob.to_tri_mesh().unwrap().is_solid());
        // The Coons patch through four straight edges of the unit square is the square.
        let c = Surface::coons(
            |u| Vec3::new(u, 0.0, 0.0),
            |u| Vec3::new(u, 0.0, 1.0),
            |v| Vec3::new(0.0, 0.0, v),
            |v| Vec3::new(1.0, 0.0, v),
            8,
        );
        assert!(c.positions.iter().all(|p| p.y.abs() < 1e-6));
        // A bulging edge pulls the inside up, and the corners stay put.
        let c = Surface::coons(
            |u| Vec3::new(u, 4.0 * u * (1.0 - u), 0.0),
            |u| Vec3::new(u, 0.0, 1.0),
            |v| Vec3::new(0.0, 0.0, v),
            |v| Vec3::new(1.0, 0.0, v),
            8,
        );
        assert!(c.positions.iter().any(|p| p.y > 0.4));
        let roof = Surface::vaulted_roof(2.0, 1.5, 16);
        assert_eq!(roof.triangles.len(), 4 * 16 * 2);
        assert!(roof.positions.iter().all(|p| p.y <= 1.5 + 1e-5 && p.x.abs() <= 2.0 + 1e-5));
    }

    #[test]
    fn generic_sphere_has_the_notes_vertex_and_face_counts_and_radial_normals() {
        let m = Surface::sphere(2.0, 10, 8);
        assert_eq!(m.positions.len(), 11 * 9);
        assert_eq!(m.triangles.len(), 10 * 8 * 2);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!((p.length() - 2.0).abs() < 1e-5 && (*n - *p / 2.0).length() < 1e-5);
        }
    }

    #[test]
    fn normals_point_outward_and_faces_wind_outward() {
        for m in
            [Surface::sphere(1.0, 12, 8), Surface::torus(1.0, 0.3, 16, 8), Surface::tapered_cylinder(1.0, 2.0, 0.5, 12)]
        {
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
        let m = Surface::tapered_cylinder(1.0, 2.0, 0.0, 8); // a cone
        let n = m.normals[9]; // the base ring at θ = 0
        // Side normal ∝ (cos θ, (1 − s)·r/h, sin θ) = (1, 0.5, 0) at θ = 0.
        assert!((n - Vec3::new(1.0, 0.5, 0.0).normalize()).length() < 1e-5);
    }

    #[test]
    fn tube_follows_its_curve_at_its_radius() {
        let curve = |t: f32| Vec3::new((TAU * t).cos() * 2.0, t, (TAU * t).sin() * 2.0);
        let m = Surface::tube(curve, 0.1, 40, 8);
        for (k, p) in m.positions.iter().enumerate() {
            let t = (k / 9) as f32 / 40.0;
            assert!(((*p - curve(t)).length() - 0.1).abs() < 1e-3);
        }
    }
}
