//! Lecture 000's lighting conditions for trees grown from particles: the tree inside a 3D grid,
//! its (not yet existing) foliage approximated by an ellipsoidal shell, the light reaching each
//! grid node found by casting rays outward to a sky (attenuated through the shell by
//! Beer–Lambert, blocked by walls), and particles created with a probability that follows the
//! irradiance, trilinearly interpolated between the nodes.

use glam::DVec3;

/// The foliage as a shell: the ellipsoid `centre ± radii`, hollow inside the same ellipsoid
/// scaled by `1 − thickness`, absorbing with `density` per metre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shell {
    /// Centre, metres.
    pub centre: DVec3,
    /// Semi-axes, metres.
    pub radii: DVec3,
    /// Thickness as a fraction of the radii, in (0, 1]. Default 0.3.
    pub thickness: f64,
    /// Extinction coefficient σ of the foliage, 1/m: a ray through L metres of it keeps
    /// e^(−σL). Default 2.
    pub density: f64,
}

/// An axis-aligned box that blocks light (a wall, a house).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Occluder {
    /// Lower corner, metres.
    pub min: DVec3,
    /// Upper corner, metres.
    pub max: DVec3,
}

impl Occluder {
    /// True if the ray from `o` along `d` meets the box at some distance > 0.
    #[must_use]
    pub fn blocks(&self, o: DVec3, d: DVec3) -> bool {
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for a in 0..3 {
            let (o, d, lo, hi) = (o[a], d[a], self.min[a], self.max[a]);
            if d.abs() < 1e-300 {
                if o < lo || o > hi {
                    return false;
                }
                continue;
            }
            let (mut a0, mut a1) = ((lo - o) / d, (hi - o) / d);
            if a0 > a1 {
                std::mem::swap(&mut a0, &mut a1);
            }
            t0 = t0.max(a0);
            t1 = t1.min(a1);
            if t0 > t1 {
                return false;
            }
        }
        t1 > 0.0
    }
}

/// The part of the ray o + s·d, s ≥ 0 (d a unit vector), inside the ellipsoid `centre ± radii`,
/// metres.
fn chord(o: DVec3, d: DVec3, centre: DVec3, radii: DVec3) -> f64 {
    // In the ellipsoid's unit-sphere space the ray is o′ + s·d′ with the same parameter s.
    let (o, d) = ((o - centre) / radii, d / radii);
    let (a, b, c) = (d.length_squared(), o.dot(d), o.length_squared() - 1.0);
    let disc = b * b - a * c;
    if disc <= 0.0 || a <= 0.0 {
        return 0.0;
    }
    let q = disc.sqrt();
    let (s0, s1) = ((-b - q) / a, (-b + q) / a);
    (s1.max(0.0) - s0.max(0.0)).max(0.0)
}

impl Shell {
    /// The fraction of light along the ray from `o` in direction `d` (unit) that the shell
    /// lets through: e^(−σ·L), L the ray's length inside the shell.
    #[must_use]
    pub fn transmittance(&self, o: DVec3, d: DVec3) -> f64 {
        let inner = self.radii * (1.0 - self.thickness.clamp(0.0, 1.0));
        let l = chord(o, d, self.centre, self.radii) - chord(o, d, self.centre, inner);
        (-self.density * l.max(0.0)).exp()
    }
}

/// `n` directions spread evenly over the upper hemisphere (a Fibonacci spiral), equally
/// weighted, the weights summing to 1: a uniform sky as foliage that faces every way sees it
/// (the light arriving at a point from all directions, not only on a level surface).
#[must_use]
pub fn sky(n: usize) -> Vec<(DVec3, f64)> {
    let n = n.max(1);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let dirs: Vec<DVec3> = (0..n)
        .map(|k| {
            let y = 1.0 - (k as f64 + 0.5) / n as f64; // uniform in solid angle over y ∈ (0, 1)
            let r = (1.0 - y * y).sqrt();
            let phi = golden * k as f64;
            DVec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect();
    let w = 1.0 / dirs.len() as f64;
    dirs.into_iter().map(|d| (d, w)).collect()
}

/// Irradiance at the nodes of a regular grid, trilinearly interpolated in between.
#[derive(Clone, Debug, PartialEq)]
pub struct LightGrid {
    /// Lower corner, metres.
    pub min: DVec3,
    /// Upper corner, metres.
    pub max: DVec3,
    /// Nodes along each axis (at least 2).
    pub dims: [usize; 3],
    /// Irradiance at each node, x fastest: 1 under the open sky, 0 in full shade.
    pub values: Vec<f64>,
}

impl LightGrid {
    /// The light at `dims` nodes over `[min, max]`: for each node, the sky's rays
    /// ([`sky`]) each let through by the shell and stopped by any occluder, summed by weight.
    #[must_use]
    pub fn compute(
        min: DVec3,
        max: DVec3,
        dims: [usize; 3],
        shell: &Shell,
        occluders: &[Occluder],
        sky: &[(DVec3, f64)],
    ) -> Self {
        use rayon::prelude::*;
        let dims = dims.map(|d| d.max(2));
        let node = |i: usize| {
            let (x, y, z) = (i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1]));
            let f = DVec3::new(x as f64, y as f64, z as f64)
                / DVec3::new(dims[0] as f64 - 1.0, dims[1] as f64 - 1.0, dims[2] as f64 - 1.0);
            min + (max - min) * f
        };
        let values = (0..dims[0] * dims[1] * dims[2])
            .into_par_iter()
            .map(|i| {
                let o = node(i);
                sky.iter()
                    .filter(|(d, _)| !occluders.iter().any(|b| b.blocks(o, *d)))
                    .map(|&(d, w)| w * shell.transmittance(o, d))
                    .sum()
            })
            .collect();
        LightGrid { min, max, dims, values }
    }

    /// The irradiance at `x`, trilinear between the nodes (clamped to the grid's box).
    #[must_use]
    pub fn at(&self, x: DVec3) -> f64 {
        let span = (self.max - self.min).max(DVec3::splat(1e-300));
        let g = ((x - self.min) / span).clamp(DVec3::ZERO, DVec3::ONE)
            * DVec3::new(self.dims[0] as f64 - 1.0, self.dims[1] as f64 - 1.0, self.dims[2] as f64 - 1.0);
        let i = [g.x, g.y, g.z].map(|v| v.floor() as usize);
        let i = [0, 1, 2].map(|a| i[a].min(self.dims[a] - 2));
        let f = g - DVec3::new(i[0] as f64, i[1] as f64, i[2] as f64);
        let v = |dx: usize, dy: usize, dz: usize| {
            self.values[((i[2] + dz) * self.dims[1] + i[1] + dy) * self.dims[0] + i[0] + dx]
        };
        let lerp = |a: f64, b: f64, t: f64| a + (b - a) * t;
        let x00 = lerp(v(0, 0, 0), v(1, 0, 0), f.x);
        let x10 = lerp(v(0, 1, 0), v(1, 1, 0), f.x);
        let x01 = lerp(v(0, 0, 1), v(1, 0, 1), f.x);
        let x11 = lerp(v(0, 1, 1), v(1, 1, 1), f.x);
        lerp(lerp(x00, x10, f.y), lerp(x01, x11, f.y), f.z)
    }

    /// The largest node value.
    #[must_use]
    pub fn max_value(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }
}

/// `count` points in the ellipsoid `centre ± radii`, each candidate (uniform in the volume)
/// kept with probability E(x) / E_max when a light grid is given; from the stream `seed`.
/// `None` if no light reaches the grid, or if it is so dim in the crown that 1000 candidates
/// per point (and at most 2·10⁸ in all) find too few.
#[must_use]
pub fn crown_points(
    centre: DVec3,
    radii: DVec3,
    count: usize,
    light: Option<&LightGrid>,
    seed: u64,
) -> Option<Vec<DVec3>> {
    let mut rng = motes::rng::Stream::new(seed, 0x7EE5);
    let e_max = light.map_or(1.0, LightGrid::max_value);
    if light.is_some() && e_max <= 0.0 {
        return None;
    }
    let mut out = Vec::with_capacity(count);
    let mut tries = 0u64;
    let limit = (count as u64).saturating_mul(1000).saturating_add(1_000_000).min(200_000_000);
    while out.len() < count {
        tries += 1;
        if tries > limit {
            return None;
        }
        let u = DVec3::new(rng.unit64(), rng.unit64(), rng.unit64()) * 2.0 - DVec3::ONE;
        if u.length_squared() > 1.0 {
            continue;
        }
        let x = centre + u * radii;
        if let Some(l) = light
            && rng.unit64() * e_max >= l.at(x)
        {
            continue;
        }
        out.push(x);
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shell() -> Shell {
        Shell { centre: DVec3::new(0.0, 3.0, 0.0), radii: DVec3::splat(2.0), thickness: 0.25, density: 1.5 }
    }

    #[test]
    fn a_ray_from_the_centre_crosses_the_shell_once_by_its_thickness() {
        let s = shell();
        // From the centre outward: 0.5 m of shell, whatever the direction.
        for d in [DVec3::Y, DVec3::X, DVec3::new(1.0, 1.0, -1.0).normalize()] {
            assert!((s.transmittance(s.centre, d) - (-1.5f64 * 0.5).exp()).abs() < 1e-12);
        }
        // From outside, looking away: nothing in the way.
        assert_eq!(s.transmittance(DVec3::new(0.0, 6.0, 0.0), DVec3::Y), 1.0);
        // From outside through the whole shell: two crossings of 0.5 m along the axis.
        let t = s.transmittance(DVec3::new(-5.0, 3.0, 0.0), DVec3::X);
        assert!((t - (-1.5f64).exp()).abs() < 1e-12, "{t}");
    }

    #[test]
    fn sky_weights_sum_to_one_and_stay_above_the_horizon() {
        let s = sky(64);
        assert!((s.iter().map(|w| w.1).sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(s.iter().all(|(d, w)| d.y > 0.0 && *w > 0.0 && (d.length() - 1.0).abs() < 1e-12));
        // Uniform over the hemisphere: the mean direction is (0, ½, 0).
        let mean: DVec3 = s.iter().map(|(d, w)| *d * *w).sum();
        assert!(mean.x.abs() < 0.02 && mean.z.abs() < 0.02 && (mean.y - 0.5).abs() < 1e-3, "{mean}");
    }

    #[test]
    fn a_wall_shades_its_side_and_the_grid_interpolates_linearly() {
        let s = shell();
        let wall = Occluder { min: DVec3::new(2.4, 0.0, -10.0), max: DVec3::new(2.6, 10.0, 10.0) };
        let g = LightGrid::compute(
            DVec3::new(-2.0, 1.0, -2.0),
            DVec3::new(2.0, 5.0, 2.0),
            [9, 9, 9],
            &s,
            &[wall],
            &sky(128),
        );
        let open =
            LightGrid::compute(DVec3::new(-2.0, 1.0, -2.0), DVec3::new(2.0, 5.0, 2.0), [9, 9, 9], &s, &[], &sky(128));
        let (east, west) = (DVec3::new(1.5, 3.0, 0.0), DVec3::new(-1.5, 3.0, 0.0));
        assert!(g.at(east) < 0.85 * g.at(west), "east {} west {}", g.at(east), g.at(west));
        assert!((open.at(east) - open.at(west)).abs() < 0.05 * open.at(west));
        // A field linear in x is reproduced exactly between nodes.
        let mut lin = open.clone();
        for (i, v) in lin.values.iter_mut().enumerate() {
            *v = (i % 9) as f64;
        }
        assert!((lin.at(DVec3::new(0.25, 2.0, 1.0)) - 4.5).abs() < 1e-12);
    }

    #[test]
    fn crown_points_follow_the_light() {
        let s = shell();
        let wall = Occluder { min: DVec3::new(2.4, 0.0, -10.0), max: DVec3::new(2.6, 10.0, 10.0) };
        let g = LightGrid::compute(
            DVec3::new(-2.0, 1.0, -2.0),
            DVec3::new(2.0, 5.0, 2.0),
            [9, 9, 9],
            &s,
            &[wall],
            &sky(64),
        );
        let pts = crown_points(s.centre, s.radii, 4000, Some(&g), 3).unwrap();
        assert!(pts.iter().all(|p| ((*p - s.centre) / s.radii).length() <= 1.0));
        let east = pts.iter().filter(|p| p.x > 0.0).count() as f64;
        let west = pts.len() as f64 - east;
        assert!(east < west, "east {east} west {west}");
        assert!(crown_points(s.centre, s.radii, 10, None, 3).unwrap().len() == 10);
    }
}
