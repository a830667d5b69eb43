//! Emission from meshes: birth places drawn uniformly by area on a triangle mesh's surface
//! (with the triangle's normal as the emission normal), uniformly by volume inside a closed
//! mesh, or on a height field's surface.

use crate::height_field::HeightField;
use crate::rng::Stream;
use crate::tri_mesh::TriMesh;
use glam::{Vec3, Vec4};
use std::sync::Arc;

/// Triangles to draw from, with their cumulative areas.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSource {
    corners: Vec<[Vec3; 3]>,
    normals: Vec<Vec3>,
    /// Cumulative area fraction after each triangle (the last is 1).
    cdf: Vec<f32>,
    /// For volume emission: the closed mesh to draw inside.
    volume: Option<Arc<TriMesh>>,
    /// Linear RGBA at each triangle's corners, when the mesh has vertex colours.
    colors: Option<Vec<[Vec4; 3]>>,
}

impl MeshSource {
    /// Uniform by area over the surface of `mesh`.
    #[must_use]
    pub fn surface(mesh: &TriMesh) -> Self {
        let (corners, normals) = (0..mesh.triangles().len()).map(|t| mesh.triangle(t)).unzip();
        Self::from_triangles(corners, normals, None)
    }

    /// Uniform by volume inside the closed `mesh` (normals uniformly random).
    ///
    /// # Panics
    /// If the mesh is not solid; loaders check this.
    #[must_use]
    pub fn volume(mesh: Arc<TriMesh>) -> Self {
        assert!(mesh.is_solid(), "volume emission needs a closed mesh");
        let mut s = Self::surface(&mesh);
        s.volume = Some(mesh);
        s
    }

    /// Uniform by area over a height field's surface (its triangulation), normals up.
    #[must_use]
    pub fn height_field(f: &HeightField) -> Self {
        // The triangulation the renderer draws and the collider walks.
        let s = crate::surface::Surface::height_field(f);
        let corners: Vec<[Vec3; 3]> = s.triangles.iter().map(|t| t.map(|i| s.positions[i as usize])).collect();
        let normals = corners.iter().map(|[a, b, c]| (*b - *a).cross(*c - *a).normalize_or(Vec3::Y)).collect();
        Self::from_triangles(corners, normals, None)
    }

    fn from_triangles(corners: Vec<[Vec3; 3]>, normals: Vec<Vec3>, volume: Option<Arc<TriMesh>>) -> Self {
        let mut total = 0.0f64;
        let mut cdf: Vec<f64> = corners
            .iter()
            .map(|[a, b, c]| {
                total += 0.5 * ((*b - *a).cross(*c - *a).length() as f64);
                total
            })
            .collect();
        for x in &mut cdf {
            *x /= total.max(f64::MIN_POSITIVE);
        }
        let cdf = cdf.into_iter().map(|x| x as f32).collect();
        MeshSource { corners, normals, cdf, volume, colors: None }
    }

    /// The same source with `mesh`'s vertex colours (one per vertex, linear RGBA), which births
    /// take, interpolated at their place (surface emission; inside a volume, the nearest
    /// surface point's triangle is not looked for, so volume births get the mean colour).
    ///
    /// # Panics
    /// If `colors` is not one per vertex of `mesh`, or the source is not `mesh`'s.
    #[must_use]
    pub fn with_vertex_colors(mut self, mesh: &TriMesh, colors: &[Vec4]) -> Self {
        assert_eq!(colors.len(), mesh.vertices().len(), "one colour per vertex");
        assert_eq!(self.corners.len(), mesh.triangles().len(), "the source of this mesh");
        self.colors = Some(mesh.triangles().iter().map(|t| t.map(|i| colors[i as usize])).collect());
        self
    }

    /// How many triangles it draws from.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.corners.len()
    }

    /// Whether it draws inside a closed mesh rather than on a surface.
    #[must_use]
    pub fn is_volume(&self) -> bool {
        self.volume.is_some()
    }

    /// The index of the triangle a uniform number `u` in [0, 1) picks, by area.
    #[must_use]
    pub fn pick(&self, u: f32) -> usize {
        self.cdf.partition_point(|&c| c <= u).min(self.cdf.len() - 1)
    }

    /// One birth place, its normal and its colour (if the source has vertex colours).
    pub fn sample_tinted(&self, rng: &mut Stream) -> (Vec3, Vec3, Option<Vec4>) {
        let Some(colors) = &self.colors else {
            let (p, n) = self.sample(rng);
            return (p, n, None);
        };
        if self.volume.is_some() {
            let (p, n) = self.sample(rng);
            let mean = colors.iter().flatten().copied().sum::<Vec4>() / (3 * colors.len()) as f32;
            return (p, n, Some(mean));
        }
        let (t, w) = self.surface_point(rng);
        let [a, b, c] = self.corners[t];
        let [ca, cb, cc] = colors[t];
        (a * w[0] + b * w[1] + c * w[2], self.normals[t], Some(ca * w[0] + cb * w[1] + cc * w[2]))
    }

    /// A triangle picked by area and the barycentric weights of a point uniform on it.
    fn surface_point(&self, rng: &mut Stream) -> (usize, [f32; 3]) {
        let t = self.pick(rng.unit());
        let (r1, r2) = (rng.unit().sqrt(), rng.unit());
        (t, [1.0 - r1, r1 * (1.0 - r2), r1 * r2])
    }

    /// One birth place and its normal.
    pub fn sample(&self, rng: &mut Stream) -> (Vec3, Vec3) {
        if let Some(m) = &self.volume {
            let (lo, hi) = m.bounds();
            for _ in 0..256 {
                let p = lo + (hi - lo) * Vec3::new(rng.unit(), rng.unit(), rng.unit());
                if m.contains(p) {
                    return (p, rng.unit_vector());
                }
            }
            // A mesh that fills almost none of its box: fall back to its surface.
        }
        let (t, w) = self.surface_point(rng);
        let [a, b, c] = self.corners[t];
        (a * w[0] + b * w[1] + c * w[2], self.normals[t])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangles_are_picked_in_proportion_to_their_areas() {
        // Two triangles, areas 1 and 3 (a chi-squared test of the pick over 40,000 draws).
        let v = vec![Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1.0), Vec3::new(0.0, 0.0, -3.0)];
        let m = TriMesh::new(v, vec![[0, 2, 1], [0, 1, 3]], false).unwrap();
        let s = MeshSource::surface(&m);
        let mut rng = Stream::new(3, 0);
        let n = 40_000;
        let first = (0..n).filter(|_| s.pick(rng.unit()) == 0).count() as f64;
        let expected = [n as f64 * 0.25, n as f64 * 0.75];
        let chi2 = (first - expected[0]).powi(2) / expected[0] + (n as f64 - first - expected[1]).powi(2) / expected[1];
        assert!(chi2 < 10.8, "χ² = {chi2} (1 degree of freedom, p = 0.001)");
    }
}
