//! Lamorlette and Foster's fire model (lecture 000), the parts that are not ordinary particles:
//! a flame's spine (its control points are particles) joined by a uniform cubic B-spline, a
//! generalised cylinder profile around it, and the fire particles that sample the space near the
//! profile with the density D(x) = 1/(1 + |x − x′|) by rejection, each with brightness
//! E = k·D/n. The spine particles themselves move by x ← x + w + b(T) + d(T) ([`advance_spine`]).

use crate::curve::Curve;
use crate::rng::Stream;
use glam::Vec3;

/// A point of the uniform cubic B-spline through control points `p` at parameter `s` in [0, 1]
/// (the end points are repeated so the curve starts and ends at them).
#[must_use]
pub fn bspline(p: &[Vec3], s: f32) -> Vec3 {
    match p.len() {
        0 => Vec3::ZERO,
        1 => p[0],
        n => {
            let segments = (n - 1) as f32;
            let x = s.clamp(0.0, 1.0) * segments;
            let i = (x.floor() as usize).min(n - 2);
            let t = x - i as f32;
            let at = |k: isize| p[(i as isize + k).clamp(0, n as isize - 1) as usize];
            let (p0, p1, p2, p3) = (at(-1), at(0), at(1), at(2));
            let (t2, t3) = (t * t, t * t * t);
            let b0 = (1.0 - t).powi(3) / 6.0;
            let b1 = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
            let b2 = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
            let b3 = t3 / 6.0;
            p0 * b0 + p1 * b1 + p2 * b2 + p3 * b3
        }
    }
}

/// The profile of a flame: a generalised cylinder of radius `radius(s)` around the spine.
#[derive(Clone, Debug, PartialEq)]
pub struct Flame {
    /// Spine control points, base first, metres.
    pub spine: Vec<Vec3>,
    /// Radius over the spine parameter s in [0, 1], metres. Default tapering 0.3 → 0.
    pub radius: Curve<f32>,
}

/// A fire particle: where, its density D and brightness E = k·D/n.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FireSample {
    /// Position, metres.
    pub position: Vec3,
    /// D(x) = 1/(1 + distance to the profile surface).
    pub density: f32,
    /// E = k·D/n.
    pub brightness: f32,
}

impl Flame {
    /// A flame around `spine` with the default tapering profile.
    #[must_use]
    pub fn new(spine: Vec<Vec3>) -> Self {
        Flame { spine, radius: Curve::keys([(0.0, 0.3), (0.3, 0.25), (1.0, 0.0)]) }
    }

    /// Distance from `x` to the profile surface (0 on or inside it), found against the spine
    /// sampled at `samples` points: |x − c(s*)| − r(s*) for the nearest spine point c(s*).
    #[must_use]
    pub fn distance_to_surface(&self, x: Vec3, samples: usize) -> f32 {
        let mut best = (f32::INFINITY, 0.0f32);
        for k in 0..=samples {
            let s = k as f32 / samples as f32;
            let d = (x - bspline(&self.spine, s)).length();
            if d < best.0 {
                best = (d, s);
            }
        }
        (best.0 - self.radius.eval(best.1)).max(0.0)
    }

    /// The density of lecture 000, D(x) = 1/(1 + |x − x′|).
    #[must_use]
    pub fn density(&self, x: Vec3) -> f32 {
        1.0 / (1.0 + self.distance_to_surface(x, 48))
    }

    /// Samples fire particles: `n` candidates uniform in the flame's bounding box grown by
    /// `margin` metres, each kept when D(x) > a uniform random number, with brightness k·D/n.
    pub fn sample(&self, n: usize, margin: f32, k: f32, rng: &mut Stream, out: &mut Vec<FireSample>) {
        let rmax = match &self.radius {
            Curve::Constant(r) => *r,
            Curve::Keys(keys) => keys.iter().map(|k| k.value).fold(0.0, f32::max),
        };
        let lo = self.spine.iter().copied().fold(Vec3::splat(f32::INFINITY), Vec3::min) - Vec3::splat(rmax + margin);
        let hi =
            self.spine.iter().copied().fold(Vec3::splat(f32::NEG_INFINITY), Vec3::max) + Vec3::splat(rmax + margin);
        for _ in 0..n {
            let x = lo + (hi - lo) * Vec3::new(rng.unit(), rng.unit(), rng.unit());
            let d = self.density(x);
            if d > rng.unit() {
                out.push(FireSample { position: x, density: d, brightness: k * d / n as f32 });
            }
        }
    }
}

/// How spine particles move: x ← x + w + b(T) + d(T), temperature T = age (lecture 000).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpineMotion {
    /// Wind displacement per step, metres.
    pub wind: Vec3,
    /// Buoyancy displacement per step at T = 0, metres; it falls off as e^(−T/cooling).
    pub buoyancy: f32,
    /// Seconds over which the buoyancy of a cooling particle falls by e.
    pub cooling: f32,
    /// Diffusion: a random displacement of this size per step at T = 0, growing as √(1 + T).
    pub diffusion: f32,
}

/// Moves spine particles one step: `pos[i] += w + b(T_i) + d(T_i)` with `T_i = ages[i]`.
pub fn advance_spine(m: &SpineMotion, pos: &mut [Vec3], ages: &[f32], rng: &mut Stream) {
    for (x, &t) in pos.iter_mut().zip(ages) {
        let b = Vec3::Y * (m.buoyancy * (-t / m.cooling.max(1e-6)).exp());
        let d = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * (m.diffusion * (1.0 + t).sqrt());
        *x += m.wind + b + d;
    }
}

/// The lifespan after the top of a flame breaks away above its height H: α³ seconds with α
/// uniform in [0, 1] (lecture 000).
pub fn breakaway_lifespan(rng: &mut Stream) -> f32 {
    let a = rng.unit();
    a * a * a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bspline_starts_and_ends_near_its_ends_and_stays_on_a_line() {
        let p: Vec<Vec3> = (0..6).map(|k| Vec3::new(0.0, k as f32, 0.0)).collect();
        for k in 0..=20 {
            let c = bspline(&p, k as f32 / 20.0);
            assert!(c.x.abs() < 1e-6 && c.z.abs() < 1e-6 && (0.0..=5.0).contains(&c.y));
        }
        assert!((bspline(&p, 0.0) - p[0]).length() < 0.2);
        assert!((bspline(&p, 1.0) - p[5]).length() < 0.2);
    }

    /// Sampled densities follow D: among candidates at distance d from the profile, the fraction
    /// kept is 1/(1 + d), within three standard errors, in every distance bin.
    #[test]
    fn sampled_densities_follow_d() {
        let spine: Vec<Vec3> = (0..6).map(|k| Vec3::new(0.1 * (k as f32).sin(), 0.3 * k as f32, 0.0)).collect();
        let flame = Flame::new(spine);
        let mut rng = Stream::new(3, 3);
        let bins = 6;
        let (mut tried, mut kept) = (vec![0usize; bins], vec![0usize; bins]);
        for _ in 0..40_000 {
            let x = Vec3::new(rng.signed() * 2.0, rng.unit() * 2.5 - 0.5, rng.signed() * 2.0);
            let dist = flame.distance_to_surface(x, 48);
            let b = ((dist / 0.25) as usize).min(bins - 1);
            if b == bins - 1 {
                continue;
            }
            tried[b] += 1;
            if 1.0 / (1.0 + dist) > rng.unit() {
                kept[b] += 1;
            }
        }
        for b in 1..bins - 1 {
            // The bin [b, b+1)·0.25 m: D from 1/(1 + 0.25 b) down to 1/(1 + 0.25 (b + 1)).
            let (d_hi, d_lo) = (1.0 / (1.0 + 0.25 * b as f64), 1.0 / (1.0 + 0.25 * (b + 1) as f64));
            let frac = kept[b] as f64 / tried[b] as f64;
            let se = (0.25 / tried[b] as f64).sqrt();
            assert!(
                frac <= d_hi + 3.0 * se && frac >= d_lo - 3.0 * se,
                "bin {b}: kept {frac:.3}, D in [{d_lo:.3}, {d_hi:.3}]"
            );
        }
        // And the sampler itself keeps candidates by the same rule, brightness k·D/n.
        let mut out = Vec::new();
        flame.sample(5000, 0.5, 100.0, &mut rng, &mut out);
        assert!(!out.is_empty());
        for s in &out {
            assert!((s.density - flame.density(s.position)).abs() < 1e-6);
            assert!((s.brightness - 100.0 * s.density / 5000.0).abs() < 1e-6);
        }
    }

    #[test]
    fn spine_rises_with_buoyancy_and_drifts_with_the_wind() {
        let m = SpineMotion { wind: Vec3::new(0.01, 0.0, 0.0), buoyancy: 0.05, cooling: 1.0, diffusion: 0.0 };
        let mut pos = vec![Vec3::ZERO; 2];
        let mut rng = Stream::new(1, 1);
        advance_spine(&m, &mut pos, &[0.0, 1.0], &mut rng);
        assert!((pos[0] - Vec3::new(0.01, 0.05, 0.0)).length() < 1e-6);
        assert!((pos[1].y - 0.05 * (-1.0f32).exp()).abs() < 1e-6, "a cooler particle rises slower");
        let l = breakaway_lifespan(&mut rng);
        assert!((0.0..=1.0).contains(&l));
    }
}
