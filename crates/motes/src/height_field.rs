//! Height fields: terrain y = f(x, z) sampled on a regular grid, as a collider and as the
//! source of props and emission.
//!
//! The surface is the grid's triangulation (each cell split along its (0, 0)–(1, 1) diagonal),
//! so it is continuous, its normals are exact for what is drawn, and a particle's segment meets
//! it where a linear function changes sign: the segment is walked cell by cell (and across each
//! cell's diagonal), and the first place it passes from above the surface to below is the
//! impact. No speed tunnels through it. The solid is everything under the surface within the
//! grid's footprint; its sides are walls.

use glam::{Vec2, Vec3};

/// A grid of heights over a rectangle of the XZ plane (metres).
#[derive(Clone, Debug, PartialEq)]
pub struct HeightField {
    /// The footprint's corner with the least x and z; heights are added to its y.
    pub origin: Vec3,
    /// Size of the footprint along x and z.
    pub size: Vec2,
    /// Vertices along x (at least 2).
    pub nx: usize,
    /// Vertices along z (at least 2).
    pub nz: usize,
    /// Heights above `origin.y`, row-major: `heights[j * nx + i]` is at x = i·dx, z = j·dz.
    pub heights: Vec<f32>,
    /// The largest height in each block of 8 × 8 cells, and the whole grid's.
    block_max: Vec<f32>,
    max_height: f32,
}

/// Cells per side of the blocks whose maximum height the broad phase keeps.
const BLOCK: usize = 8;

impl HeightField {
    /// A field from its heights (`nx × nz` values, row-major in z, then x).
    ///
    /// # Panics
    /// If `nx` or `nz` is below 2, the heights are not `nx × nz`, any height is not finite, or
    /// the size is not positive. Scene loaders check these first.
    #[must_use]
    pub fn new(origin: Vec3, size: Vec2, nx: usize, nz: usize, heights: Vec<f32>) -> Self {
        assert!(nx >= 2 && nz >= 2, "a height field needs at least 2 × 2 samples");
        assert_eq!(heights.len(), nx * nz, "a height field needs nx × nz heights");
        assert!(heights.iter().all(|h| h.is_finite()), "heights must be finite");
        assert!(size.x > 0.0 && size.y > 0.0, "a height field needs a positive size");
        let (bx, bz) = ((nx - 1).div_ceil(BLOCK), (nz - 1).div_ceil(BLOCK));
        let mut block_max = vec![f32::NEG_INFINITY; bx * bz];
        for j in 0..nz {
            for i in 0..nx {
                let h = heights[j * nx + i];
                // A vertex belongs to every block whose cells touch it.
                for bj in [j.saturating_sub(1) / BLOCK, j.min(nz - 2) / BLOCK] {
                    for bi in [i.saturating_sub(1) / BLOCK, i.min(nx - 2) / BLOCK] {
                        let m = &mut block_max[bj * bx + bi];
                        *m = m.max(h);
                    }
                }
            }
        }
        let max_height = heights.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        HeightField { origin, size, nx, nz, heights, block_max, max_height }
    }

    /// A field sampled from `f(x, z)` (world x and z, returning the height above `origin.y`).
    #[must_use]
    pub fn from_fn(origin: Vec3, size: Vec2, nx: usize, nz: usize, f: impl Fn(f32, f32) -> f32) -> Self {
        HeightField::new(origin, size, nx, nz, Self::sample_grid(origin, size, nx, nz, f))
    }

    /// `f(x, z)` at the `nx × nz` nodes over the footprint at `origin` of `size`, row-major as
    /// [`HeightField::heights`] (the values are not checked: a loader checks them first).
    #[must_use]
    pub fn sample_grid(origin: Vec3, size: Vec2, nx: usize, nz: usize, f: impl Fn(f32, f32) -> f32) -> Vec<f32> {
        let (dx, dz) = (size.x / (nx - 1) as f32, size.y / (nz - 1) as f32);
        let mut heights = Vec::with_capacity(nx * nz);
        for j in 0..nz {
            for i in 0..nx {
                heights.push(f(origin.x + i as f32 * dx, origin.z + j as f32 * dz));
            }
        }
        heights
    }

    /// Fractal Brownian motion of seeded gradient noise: `octaves` layers of Perlin noise, each
    /// at twice the frequency (`lacunarity` 2) and `gain` times the amplitude of the one before,
    /// scaled so the heights span about `amplitude` metres. `frequency` is in cycles per metre.
    #[must_use]
    pub fn fbm(x: f32, z: f32, frequency: f32, octaves: u32, gain: f32, seed: u64) -> f32 {
        let (mut sum, mut amp, mut norm, mut f) = (0.0, 1.0, 0.0, frequency);
        for o in 0..octaves.max(1) {
            let (n, _) =
                crate::curl_noise::perlin_with_gradient(Vec3::new(x * f, 0.37 * o as f32, z * f), seed + o as u64);
            sum += n * amp;
            norm += amp;
            amp *= gain;
            f *= 2.0;
        }
        sum / norm
    }

    /// Cell size along x and z.
    #[must_use]
    pub fn cell(&self) -> Vec2 {
        Vec2::new(self.size.x / (self.nx - 1) as f32, self.size.y / (self.nz - 1) as f32)
    }

    /// The highest point of the surface, world y.
    #[must_use]
    pub fn top(&self) -> f32 {
        self.origin.y + self.max_height
    }

    /// The local bounding box (world, since a field is placed by its origin): `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let lo = self.heights.iter().copied().fold(f32::INFINITY, f32::min);
        (
            Vec3::new(self.origin.x, self.origin.y + lo.min(0.0) - 1.0, self.origin.z),
            Vec3::new(self.origin.x + self.size.x, self.top(), self.origin.z + self.size.y),
        )
    }

    fn h(&self, i: usize, j: usize) -> f32 {
        self.heights[j * self.nx + i]
    }

    /// The cell holding the grid coordinates `(gx, gz)` (clamped to the grid) and the fractions
    /// within it.
    fn locate(&self, gx: f32, gz: f32) -> (usize, usize, f32, f32) {
        let i = (gx.floor().max(0.0) as usize).min(self.nx - 2);
        let j = (gz.floor().max(0.0) as usize).min(self.nz - 2);
        (i, j, gx - i as f32, gz - j as f32)
    }

    /// The plane of one triangle, as (height at the cell's corner, slope per cell along x,
    /// slope per cell along z): `upper` is the triangle with u < w.
    fn plane(&self, i: usize, j: usize, upper: bool) -> (f32, f32, f32) {
        let (h00, h10, h01, h11) = (self.h(i, j), self.h(i + 1, j), self.h(i, j + 1), self.h(i + 1, j + 1));
        if upper { (h00, h11 - h01, h01 - h00) } else { (h00, h10 - h00, h11 - h10) }
    }

    fn grid(&self, p: Vec3) -> (f32, f32) {
        let c = self.cell();
        ((p.x - self.origin.x) / c.x, (p.z - self.origin.z) / c.y)
    }

    /// Whether `(x, z)` lies over the footprint.
    #[must_use]
    pub fn covers(&self, x: f32, z: f32) -> bool {
        let (u, w) = (x - self.origin.x, z - self.origin.z);
        (0.0..=self.size.x).contains(&u) && (0.0..=self.size.y).contains(&w)
    }

    /// The surface's world height at `(x, z)` (clamped to the footprint).
    #[must_use]
    pub fn height_at(&self, x: f32, z: f32) -> f32 {
        let (gx, gz) = self.grid(Vec3::new(x, 0.0, z));
        let (i, j, u, w) = self.locate(gx, gz);
        let (u, w) = (u.clamp(0.0, 1.0), w.clamp(0.0, 1.0));
        let (h0, sx, sz) = self.plane(i, j, u < w);
        self.origin.y + h0 + sx * u + sz * w
    }

    /// The surface's unit normal (up) at `(x, z)`: exact for the triangle there.
    #[must_use]
    pub fn normal_at(&self, x: f32, z: f32) -> Vec3 {
        let (gx, gz) = self.grid(Vec3::new(x, 0.0, z));
        let (i, j, u, w) = self.locate(gx, gz);
        let (_, sx, sz) = self.plane(i, j, u < w);
        let c = self.cell();
        Vec3::new(-sx / c.x, 1.0, -sz / c.y).normalize()
    }

    /// Height above the surface (negative below it) over the footprint; outside it, the
    /// horizontal distance to the footprint (positive: free space).
    #[must_use]
    pub fn signed_distance(&self, p: Vec3) -> f32 {
        let (u, w) = (p.x - self.origin.x, p.z - self.origin.z);
        let out = Vec2::new((-u).max(u - self.size.x), (-w).max(w - self.size.y));
        if out.x > 0.0 || out.y > 0.0 {
            return out.max(Vec2::ZERO).length();
        }
        p.y - self.height_at(p.x, p.z)
    }

    /// Whether the segment from `p0` to `p1` may reach the solid: its box overlaps the footprint
    /// and goes below the highest surface of the blocks under it.
    #[must_use]
    pub fn may_hit(&self, p0: Vec3, p1: Vec3) -> bool {
        let lo = p0.min(p1);
        let hi = p0.max(p1);
        if hi.x < self.origin.x
            || hi.z < self.origin.z
            || lo.x > self.origin.x + self.size.x
            || lo.z > self.origin.z + self.size.y
        {
            return false;
        }
        let floor = lo.y - self.origin.y;
        if floor > self.max_height {
            return false;
        }
        let (ga, gb) = (self.grid(lo), self.grid(hi));
        let (i0, j0, ..) = self.locate(ga.0, ga.1);
        let (i1, j1, ..) = self.locate(gb.0, gb.1);
        let bx = (self.nx - 1).div_ceil(BLOCK);
        let (b0, b1) = ((i0 / BLOCK, j0 / BLOCK), (i1 / BLOCK, j1 / BLOCK));
        if b0 == b1 {
            return floor <= self.block_max[b0.1 * bx + b0.0];
        }
        true
    }

    /// Where the segment `p0 → p1` first passes from above the surface (or outside the
    /// footprint) into the solid: the fraction of the segment and the unit normal there.
    #[must_use]
    pub fn first_hit(&self, p0: Vec3, p1: Vec3) -> Option<(f32, Vec3)> {
        if self.signed_distance(p0) < 0.0 {
            return None;
        }
        let d = p1 - p0;
        // Clip the segment's projection to the footprint (slabs in x and z).
        let (mut s_in, mut s_out) = (0.0f32, 1.0f32);
        let mut side = Vec3::ZERO;
        for (a, lo, hi) in
            [(0, self.origin.x, self.origin.x + self.size.x), (2, self.origin.z, self.origin.z + self.size.y)]
        {
            if d[a] == 0.0 {
                if p0[a] < lo || p0[a] > hi {
                    return None;
                }
                continue;
            }
            let (t0, t1) = ((lo - p0[a]) / d[a], (hi - p0[a]) / d[a]);
            let (near, far) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
            if near > s_in {
                s_in = near;
                side = Vec3::ZERO;
                side[a] = -d[a].signum();
            }
            s_out = s_out.min(far);
        }
        if s_in > s_out {
            return None;
        }
        // Entering the footprint below the surface: through a side wall.
        if s_in > 0.0 {
            let q = p0 + d * s_in;
            if q.y < self.height_at(q.x, q.z) {
                return Some((s_in, side));
            }
        }
        let c = self.cell();
        let (gx0, gz0) = self.grid(p0);
        let (gdx, gdz) = (d.x / c.x, d.z / c.y);
        let y = |s: f32| p0.y - self.origin.y + d.y * s;
        let mut s = s_in;
        // Walk the cells in order along the segment, by integer cell steps (a 2D DDA): the
        // next cell is the neighbour across the border the segment leaves by, so rounding can
        // neither stall the walk nor skip a cell.
        let (gx, gz) = (gx0 + gdx * s_in, gz0 + gdz * s_in);
        let nudge = |g: f32, dg: f32| if dg < 0.0 && g == g.floor() { g - 1.0 } else { g };
        let (i0, j0, ..) = self.locate(nudge(gx, gdx), nudge(gz, gdz));
        let (mut i, mut j) = (i0 as isize, j0 as isize);
        // Where the segment leaves cell k along an axis.
        let exit = |g0: f32, dg: f32, k: isize| -> f32 {
            if dg > 0.0 {
                ((k + 1) as f32 - g0) / dg
            } else if dg < 0.0 {
                (k as f32 - g0) / dg
            } else {
                f32::INFINITY
            }
        };
        let (last_i, last_j) = ((self.nx - 2) as isize, (self.nz - 2) as isize);
        while (0..=last_i).contains(&i) && (0..=last_j).contains(&j) {
            let (ex, ez) = (exit(gx0, gdx, i), exit(gz0, gdz, j));
            let s_next = ex.min(ez).min(s_out).max(s);
            let (ci, cj) = (i as usize, j as usize);
            // The cell's diagonal u = w splits [s, s_next] into at most two pieces.
            let (du, dw) = (gdx, gdz);
            let (u0, w0) = (gx0 - ci as f32, gz0 - cj as f32);
            let mut cuts = [s, s_next, s_next];
            if du != dw {
                let sd = (w0 - u0) / (du - dw);
                if sd > s && sd < s_next {
                    cuts = [s, sd, s_next];
                }
            }
            for k in 0..2 {
                let (a, b) = (cuts[k], cuts[k + 1]);
                if b <= a {
                    continue;
                }
                let m = 0.5 * (a + b);
                let upper = u0 + du * m < w0 + dw * m;
                let (h0, sx, sz) = self.plane(ci, cj, upper);
                let f = |t: f32| y(t) - (h0 + sx * (u0 + du * t) + sz * (w0 + dw * t));
                let (fa, fb) = (f(a), f(b));
                let n = || Vec3::new(-sx / c.x, 1.0, -sz / c.y).normalize();
                if fa >= 0.0 && fb < 0.0 {
                    let t = (a + (b - a) * fa / (fa - fb)).clamp(a, b);
                    return Some((t, n()));
                }
                if fa < 0.0 && a == s && s > s_in {
                    // Rounding at a cell border put the start of this cell below: the entry
                    // was at the border.
                    return Some((a, n()));
                }
            }
            if s_next >= s_out {
                break;
            }
            if ex <= ez {
                i += if gdx > 0.0 { 1 } else { -1 };
            }
            if ez <= ex {
                j += if gdz > 0.0 { 1 } else { -1 };
            }
            s = s_next;
        }
        None
    }

    /// Moves `p` from under the surface straight up onto it (plus a hair), returning the normal
    /// there; `None` if `p` is not in the solid.
    #[must_use]
    pub fn project_out(&self, p: Vec3) -> Option<(Vec3, Vec3)> {
        if self.signed_distance(p) >= 0.0 {
            return None;
        }
        let top = self.height_at(p.x, p.z);
        let lift = top + f32::EPSILON * 4.0 * top.abs().max(1.0);
        Some((Vec3::new(p.x, lift, p.z), self.normal_at(p.x, p.z)))
    }
}

/// The formulas y = f(x, z) of lecture 001's height-function surfaces, by name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeightFormula {
    /// A Gaussian hill: a·e^(−(x² + z²)/(2σ²)) with σ = `width`.
    Hill,
    /// Ripples: a·cos(k·√(x² + z²)), k = 2π / `width`.
    Ripples,
    /// A saddle: a·(x² − z²) / width².
    Saddle,
    /// Waves: a·sin(k·x)·cos(k·z), k = 2π / `width`.
    Waves,
}

impl HeightFormula {
    /// The height at `(x, z)` (relative to the field's centre) for amplitude `a` and length
    /// scale `width`.
    #[must_use]
    pub fn eval(self, x: f32, z: f32, a: f32, width: f32) -> f32 {
        let r2 = x * x + z * z;
        let k = std::f32::consts::TAU / width;
        match self {
            HeightFormula::Hill => a * (-r2 / (2.0 * width * width)).exp(),
            HeightFormula::Ripples => a * (k * r2.sqrt()).cos(),
            HeightFormula::Saddle => a * (x * x - z * z) / (width * width),
            HeightFormula::Waves => a * (k * x).sin() * (k * z).cos(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slope() -> HeightField {
        // y = 0.5·x over [0, 4] × [0, 4]: a plane the grid represents exactly.
        HeightField::from_fn(Vec3::ZERO, Vec2::new(4.0, 4.0), 9, 5, |x, _| 0.5 * x)
    }

    #[test]
    fn a_sampled_plane_is_exact() {
        let f = slope();
        assert!((f.height_at(1.3, 2.7) - 0.65).abs() < 1e-6);
        let n = f.normal_at(3.1, 0.2);
        assert!((n - Vec3::new(-0.5, 1.0, 0.0).normalize()).length() < 1e-6);
    }

    #[test]
    fn a_vertical_drop_hits_at_the_surface() {
        let f = slope();
        let (s, n) = f.first_hit(Vec3::new(2.0, 5.0, 1.0), Vec3::new(2.0, -5.0, 1.0)).unwrap();
        // Surface at y = 1: s = (5 − 1) / 10.
        assert!((s - 0.4).abs() < 1e-6, "{s}");
        assert!(n.y > 0.8);
    }

    #[test]
    fn a_fast_slanted_segment_across_many_cells_hits_where_the_plane_is() {
        let f = slope();
        // From (0.1, 3, 2) to (3.9, −1, 2.3): y(s) = 3 − 4s, surface 0.5·x(s) = 0.05 + 1.9 s.
        let (s, _) = f.first_hit(Vec3::new(0.1, 3.0, 2.0), Vec3::new(3.9, -1.0, 2.3)).unwrap();
        assert!((s - 2.95 / 5.9).abs() < 1e-5, "{s}");
    }

    #[test]
    fn a_segment_entering_through_the_side_hits_the_wall() {
        let f = slope();
        let (s, n) = f.first_hit(Vec3::new(5.0, 0.5, 2.0), Vec3::new(3.0, 0.5, 2.0)).unwrap();
        assert!((s - 0.5).abs() < 1e-6 && n == Vec3::X, "{s} {n}");
    }

    /// Brute force against the walk: random segments, fast and slow, against a rough field;
    /// the first sign change of height above the surface, found by dense sampling, is where the
    /// walk says (or the walk finds an earlier one, between samples).
    #[test]
    fn the_cell_walk_finds_the_first_crossing_dense_sampling_finds() {
        let f = HeightField::from_fn(Vec3::new(-3.0, 0.0, -2.0), Vec2::new(6.0, 4.0), 49, 33, |x, z| {
            0.5 + 0.4 * (2.3 * x).sin() * (1.7 * z).cos() + 0.1 * (9.0 * x + 4.0 * z).sin()
        });
        let mut rng = crate::rng::Stream::new(9, 0);
        let (mut hits, mut agree) = (0, 0);
        for k in 0..3000 {
            let p0 = Vec3::new(rng.signed() * 3.5, 1.2 + rng.unit() * 0.5, rng.signed() * 2.5);
            // Short and long segments, some crossing dozens of cells in one step.
            let reach = if k % 2 == 0 { 0.2 } else { 6.0 };
            let p1 = p0 + Vec3::new(rng.signed(), -rng.unit() * 0.5, rng.signed()) * reach;
            let d0 = f.signed_distance(p0);
            if d0 < 0.0 {
                continue;
            }
            let n = 8000;
            let brute = (1..=n).map(|m| m as f32 / n as f32).find(|&t| f.signed_distance(p0 + (p1 - p0) * t) < 0.0);
            let walk = f.first_hit(p0, p1).map(|h| h.0);
            match (brute, walk) {
                (Some(b), Some(w)) => {
                    hits += 1;
                    assert!(w <= b + 1e-4, "segment {k}: the walk hits at {w}, after the sampled crossing at {b}");
                    agree += ((b - w).abs() < 2.0 / n as f32) as usize;
                }
                (Some(b), None) => panic!("segment {k} from {p0} to {p1}: the walk missed the crossing at {b}"),
                (None, Some(_)) | (None, None) => {}
            }
        }
        assert!(hits > 400, "{hits} hits");
        assert!(agree * 100 > hits * 95, "{agree} of {hits} agree");
    }

    #[test]
    fn a_segment_above_misses() {
        let f = slope();
        assert!(f.first_hit(Vec3::new(0.0, 3.0, 1.0), Vec3::new(4.0, 2.5, 1.0)).is_none());
    }
}
