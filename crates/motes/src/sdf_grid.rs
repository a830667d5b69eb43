//! Signed-distance grids baked from closed meshes: for shapes too complex for the exact tests,
//! the distance sampled on a regular grid, trilinear between nodes, its gradient the normal,
//! and sphere tracing along a particle's step for the time of impact.

use crate::tri_mesh::TriMesh;
use glam::Vec3;

/// A signed distance sampled at the nodes of a regular grid of cubic cells (metres).
#[derive(Clone, Debug, PartialEq)]
pub struct SdfGrid {
    /// The grid's corner with the least coordinates.
    origin: Vec3,
    /// Edge of a cell.
    cell: f32,
    /// Nodes along x, y and z.
    n: [usize; 3],
    /// Distances at the nodes, x fastest, then y, then z.
    d: Vec<f32>,
}

/// The trilinear interpolant of an exact distance changes by at most √3 per metre, so a
/// step of the distance over this never crosses the surface.
const LIPSCHITZ: f32 = 1.75;

impl SdfGrid {
    /// Bakes the closed `mesh`'s signed distance on a grid with `resolution` cells along its
    /// longest side, and two cells of margin all round.
    ///
    /// # Panics
    /// If the mesh is not solid (it has no inside), or `resolution` is below 2.
    #[must_use]
    pub fn bake(mesh: &TriMesh, resolution: usize) -> Self {
        assert!(mesh.is_solid(), "a distance grid needs a closed mesh");
        assert!(resolution >= 2, "a distance grid needs at least 2 cells");
        let (lo, hi) = mesh.bounds();
        let cell = (hi - lo).max_element().max(1e-6) / resolution as f32;
        let origin = lo - Vec3::splat(2.0 * cell);
        let span = (hi - lo) / cell;
        let n = [0, 1, 2].map(|a| span[a].ceil() as usize + 5);
        let mut d = Vec::with_capacity(n[0] * n[1] * n[2]);
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let p = origin + Vec3::new(i as f32, j as f32, k as f32) * cell;
                    let (q, _) = mesh.closest_point(p);
                    let dist = (p - q).length();
                    d.push(if mesh.contains(p) { -dist } else { dist });
                }
            }
        }
        SdfGrid { origin, cell, n, d }
    }

    /// The grid's box `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let size = Vec3::new((self.n[0] - 1) as f32, (self.n[1] - 1) as f32, (self.n[2] - 1) as f32) * self.cell;
        (self.origin, self.origin + size)
    }

    /// Edge of a cell, metres.
    #[must_use]
    pub fn cell(&self) -> f32 {
        self.cell
    }

    fn at(&self, i: usize, j: usize, k: usize) -> f32 {
        self.d[(k * self.n[1] + j) * self.n[0] + i]
    }

    /// The signed distance at `p`: trilinear inside the grid; outside it, the distance to the
    /// grid's box plus the nearest boundary value (positive: the margin is free space).
    #[must_use]
    pub fn distance(&self, p: Vec3) -> f32 {
        let (lo, hi) = self.bounds();
        let q = p.clamp(lo, hi);
        let outside = (p - q).length();
        let g = (q - self.origin) / self.cell;
        let i = (g.x.floor() as usize).min(self.n[0] - 2);
        let j = (g.y.floor() as usize).min(self.n[1] - 2);
        let k = (g.z.floor() as usize).min(self.n[2] - 2);
        let f = g - Vec3::new(i as f32, j as f32, k as f32);
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let x00 = lerp(self.at(i, j, k), self.at(i + 1, j, k), f.x);
        let x10 = lerp(self.at(i, j + 1, k), self.at(i + 1, j + 1, k), f.x);
        let x01 = lerp(self.at(i, j, k + 1), self.at(i + 1, j, k + 1), f.x);
        let x11 = lerp(self.at(i, j + 1, k + 1), self.at(i + 1, j + 1, k + 1), f.x);
        lerp(lerp(x00, x10, f.y), lerp(x01, x11, f.y), f.z) + outside
    }

    /// The unit outward normal at `p`: the distance's gradient, by central differences over a
    /// quarter cell.
    #[must_use]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        let e = 0.25 * self.cell;
        Vec3::new(
            self.distance(p + Vec3::X * e) - self.distance(p - Vec3::X * e),
            self.distance(p + Vec3::Y * e) - self.distance(p - Vec3::Y * e),
            self.distance(p + Vec3::Z * e) - self.distance(p - Vec3::Z * e),
        )
        .normalize_or(Vec3::Y)
    }

    /// Where the segment `p0 → p1` first reaches the zero level from outside, as a fraction of
    /// the segment: sphere tracing with steps of the distance over the interpolant's Lipschitz
    /// bound (so no step crosses the surface), then bisection to 10⁻⁴ of a cell.
    #[must_use]
    pub fn first_hit(&self, p0: Vec3, p1: Vec3) -> Option<f32> {
        let d = p1 - p0;
        let len = d.length();
        let mut dist = self.distance(p0);
        if dist < 0.0 || len == 0.0 {
            return None;
        }
        let tol = 1e-4 * self.cell;
        let mut s = 0.0f32;
        // On the surface and leaving it: not an entry; march on.
        if dist <= tol && d.dot(self.normal(p0)) >= 0.0 {
            dist = tol * 1.0001;
        }
        for _ in 0..256 {
            if dist <= tol {
                return Some(s);
            }
            let next = (s + (dist / LIPSCHITZ).max(tol) / len).min(1.0);
            let dn = self.distance(p0 + d * next);
            if dn < 0.0 {
                // Crossed within this step (only possible by the tolerance): bisect.
                let (mut a, mut b) = (s, next);
                for _ in 0..30 {
                    let m = 0.5 * (a + b);
                    if self.distance(p0 + d * m) >= 0.0 { a = m } else { b = m }
                }
                return Some(a);
            }
            if next >= 1.0 {
                return None;
            }
            (s, dist) = (next, dn);
        }
        // Grazing for a long way.
        crate::sdf::settle_grazing(|t| self.distance(p0 + d * t), s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_baked_cube_has_its_distances_and_a_hit_on_its_face() {
        let (v, t) = crate::tri_mesh::box_mesh(Vec3::splat(-1.0), Vec3::splat(1.0));
        let m = TriMesh::new(v, t, true).unwrap();
        let g = SdfGrid::bake(&m, 16);
        assert!((g.distance(Vec3::ZERO) + 1.0).abs() < 1e-5);
        assert!((g.distance(Vec3::new(1.5, 0.0, 0.0)) - 0.5).abs() < 1e-5);
        let s = g.first_hit(Vec3::new(-3.0, 0.1, 0.2), Vec3::new(1.0, 0.1, 0.2)).unwrap();
        assert!((s - 0.5).abs() < 1e-4, "{s}");
        assert!((g.normal(Vec3::new(-1.0, 0.1, 0.2)) + Vec3::X).length() < 1e-3);
        assert!(g.first_hit(Vec3::new(-3.0, 1.5, 0.0), Vec3::new(3.0, 1.5, 0.0)).is_none());
    }
}
