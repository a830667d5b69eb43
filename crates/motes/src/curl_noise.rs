//! Curl-noise turbulence (Bridson et al. 2007): the curl of a smooth noise potential, so the
//! field is divergence-free and swirls without sources or sinks.
//!
//! The potential's three components are Perlin gradient noise with a quintic fade (C², so the
//! curl is smooth), with analytic gradients.

use crate::animate::{Domain, Param, ParamMut};
use crate::rng::mix64;
use glam::Vec3;

/// Turbulence as an acceleration field a = amplitude · ∇×ψ(frequency·x + scroll·t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurlNoise {
    /// Typical acceleration in m/s². Default 1.
    pub amplitude: f32,
    /// Spatial frequency in 1/m (features about 1/frequency metres across). Default 1.
    pub frequency: f32,
    /// Drift of the pattern through noise space per second (1/s), animating it. Default zero.
    pub scroll: Vec3,
    /// Pattern seed. Default 0.
    pub seed: u32,
    /// With `scroll` on a curve (`animate.scroll`): how far the pattern has travelled by the
    /// time it gives, the curve's integral, set at each step's start; the travel at a later
    /// time t adds scroll·(t − that time). `None` (default): the travel is scroll·t.
    pub travel: Option<(Vec3, f32)>,
}

impl Default for CurlNoise {
    fn default() -> Self {
        CurlNoise { amplitude: 1.0, frequency: 1.0, scroll: Vec3::ZERO, seed: 0, travel: None }
    }
}

const GRADIENTS: [Vec3; 12] = [
    Vec3::new(1.0, 1.0, 0.0),
    Vec3::new(-1.0, 1.0, 0.0),
    Vec3::new(1.0, -1.0, 0.0),
    Vec3::new(-1.0, -1.0, 0.0),
    Vec3::new(1.0, 0.0, 1.0),
    Vec3::new(-1.0, 0.0, 1.0),
    Vec3::new(1.0, 0.0, -1.0),
    Vec3::new(-1.0, 0.0, -1.0),
    Vec3::new(0.0, 1.0, 1.0),
    Vec3::new(0.0, -1.0, 1.0),
    Vec3::new(0.0, 1.0, -1.0),
    Vec3::new(0.0, -1.0, -1.0),
];

fn corner_gradient(ix: i32, iy: i32, iz: i32, seed: u64) -> Vec3 {
    let h = mix64(seed ^ mix64((ix as u32 as u64) | ((iy as u32 as u64) << 32)) ^ mix64(iz as u32 as u64 ^ 0xC0FFEE));
    GRADIENTS[(h % 12) as usize]
}

/// Perlin gradient noise at `p` and its gradient.
#[must_use]
pub fn perlin_with_gradient(p: Vec3, seed: u64) -> (f32, Vec3) {
    let i = p.floor();
    let f = p - i;
    let (ix, iy, iz) = (i.x as i32, i.y as i32, i.z as i32);
    let u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    let du = f * f * (f * (f - 2.0) + 1.0) * 30.0;
    // Wrapping: far away (a coordinate past i32::MAX saturates) the lattice repeats.
    let g = |dx: i32, dy: i32, dz: i32| {
        corner_gradient(ix.wrapping_add(dx), iy.wrapping_add(dy), iz.wrapping_add(dz), seed)
    };
    let (ga, gb, gc, gd) = (g(0, 0, 0), g(1, 0, 0), g(0, 1, 0), g(1, 1, 0));
    let (ge, gf, gg, gh) = (g(0, 0, 1), g(1, 0, 1), g(0, 1, 1), g(1, 1, 1));
    let va = ga.dot(f);
    let vb = gb.dot(f - Vec3::new(1.0, 0.0, 0.0));
    let vc = gc.dot(f - Vec3::new(0.0, 1.0, 0.0));
    let vd = gd.dot(f - Vec3::new(1.0, 1.0, 0.0));
    let ve = ge.dot(f - Vec3::new(0.0, 0.0, 1.0));
    let vf = gf.dot(f - Vec3::new(1.0, 0.0, 1.0));
    let vg = gg.dot(f - Vec3::new(0.0, 1.0, 1.0));
    let vh = gh.dot(f - Vec3::new(1.0, 1.0, 1.0));
    let k1 = vb - va;
    let k2 = vc - va;
    let k3 = ve - va;
    let k4 = va - vb - vc + vd;
    let k5 = va - vc - ve + vg;
    let k6 = va - vb - ve + vf;
    let k7 = -va + vb + vc - vd + ve - vf - vg + vh;
    let value =
        va + u.x * k1 + u.y * k2 + u.z * k3 + u.x * u.y * k4 + u.y * u.z * k5 + u.z * u.x * k6 + u.x * u.y * u.z * k7;
    let grad_g = ga
        + (gb - ga) * u.x
        + (gc - ga) * u.y
        + (ge - ga) * u.z
        + (ga - gb - gc + gd) * (u.x * u.y)
        + (ga - gc - ge + gg) * (u.y * u.z)
        + (ga - gb - ge + gf) * (u.z * u.x)
        + (-ga + gb + gc - gd + ge - gf - gg + gh) * (u.x * u.y * u.z);
    let grad_u = du
        * Vec3::new(
            k1 + u.y * k4 + u.z * k6 + u.y * u.z * k7,
            k2 + u.z * k5 + u.x * k4 + u.z * u.x * k7,
            k3 + u.x * k6 + u.y * k5 + u.x * u.y * k7,
        );
    (value, grad_g + grad_u)
}

impl CurlNoise {
    /// The acceleration at `x` (metres) and time `t` (seconds), m/s².
    #[must_use]
    pub fn acceleration_at(&self, x: Vec3, t: f32) -> Vec3 {
        // The pattern's travel: scroll·t, or, with an animated scroll, its integral to the
        // step's start and the present rate since.
        let shift = match self.travel {
            Some((at, t0)) => at + self.scroll * (t - t0),
            None => self.scroll * t,
        };
        let p = x * self.frequency + shift;
        let s = self.seed as u64;
        let (_, g1) = perlin_with_gradient(p, mix64(s));
        let (_, g2) = perlin_with_gradient(p, mix64(s + 1));
        let (_, g3) = perlin_with_gradient(p, mix64(s + 2));
        Vec3::new(g3.y - g2.z, g1.z - g3.x, g2.x - g1.y) * self.amplitude
    }

    /// Adds m·a into `force`.
    pub fn apply(&self, t: f32, pos: &[Vec3], mass: &[f32], force: &mut [Vec3]) {
        for ((f, x), m) in force.iter_mut().zip(pos).zip(mass) {
            *f += self.acceleration_at(*x, t) * *m;
        }
    }
}

impl crate::force::ForceLaw for CurlNoise {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::number("amplitude", Domain::NonNegative),
            Param::number("frequency", Domain::Positive),
            Param::vector("scroll"),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "amplitude" => ParamMut::Number(&mut self.amplitude),
            "frequency" => ParamMut::Number(&mut self.frequency),
            "scroll" => ParamMut::Rate { value: &mut self.scroll, travel: &mut self.travel },
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Accumulating
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn accumulate(&self, t: f32, cols: &crate::force::ForceInputs<'_>, force: &mut [Vec3]) {
        self.apply(t, cols.pos, cols.mass, force);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Stream;

    /// Far from the origin (a coordinate past i32::MAX, where the lattice index saturates) the
    /// noise is still finite and does not overflow (issue 15: the fuzzer's debug-build panic).
    #[test]
    fn noise_far_from_the_origin_is_finite() {
        for p in [Vec3::splat(1e30), Vec3::new(-1e30, 3e9, f32::MAX), Vec3::splat(2_147_483_647.5)] {
            let (v, g) = perlin_with_gradient(p, 3);
            assert!(v.is_finite() && g.is_finite(), "{p}: {v} {g}");
        }
    }

    #[test]
    fn analytic_gradient_matches_finite_differences() {
        let mut rng = Stream::new(9, 9);
        let h = 1e-2f64;
        for _ in 0..200 {
            let p = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * 4.0;
            let (_, g) = perlin_with_gradient(p, 3);
            for a in 0..3 {
                let mut e = Vec3::ZERO;
                e[a] = h as f32;
                let fd = (perlin_with_gradient(p + e, 3).0 - perlin_with_gradient(p - e, 3).0) as f64 / (2.0 * h);
                assert!((fd - g[a] as f64).abs() < 5e-3, "axis {a}: fd {fd} vs {}", g[a]);
            }
        }
    }

    /// The field is divergence-free: the central-difference divergence is tiny compared with the
    /// field's own derivatives.
    #[test]
    fn curl_noise_is_divergence_free() {
        let n = CurlNoise { amplitude: 1.0, frequency: 1.3, scroll: Vec3::ZERO, seed: 4, travel: None };
        let mut rng = Stream::new(1, 7);
        let h = 1e-2f32;
        let (mut div_sum, mut grad_sum) = (0.0f64, 0.0f64);
        for _ in 0..500 {
            let x = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * 3.0;
            let mut div = 0.0f64;
            for a in 0..3 {
                let mut e = Vec3::ZERO;
                e[a] = h;
                let d = (n.acceleration_at(x + e, 0.0) - n.acceleration_at(x - e, 0.0)) / (2.0 * h);
                div += d[a] as f64;
                grad_sum += d.length() as f64;
            }
            div_sum += div.abs();
        }
        assert!(div_sum < 1e-2 * grad_sum, "divergence {div_sum} vs gradient scale {grad_sum}");
    }
}
