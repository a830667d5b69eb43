//! Owned, seeded random streams.
//!
//! Every emitter owns one [`Stream`], derived from the scene seed and the emitter's index, so
//! results never depend on a global generator, on the wall clock or on the thread count.

use glam::Vec3;
use rand_distr::Distribution as _;
use rand_pcg::Pcg32;

/// One named pseudo-random stream (PCG32).
#[derive(Clone, Debug)]
pub struct Stream {
    pcg: Pcg32,
}

/// SplitMix64: spreads a seed and a stream index into well-mixed 64-bit words.
#[must_use]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A uniform number in `[0, 1)` from the bits of a hash, for per-particle randomness that is a
/// pure function of the particle id (no column needed).
#[must_use]
pub fn hash_unit(id: u64, salt: u64) -> f32 {
    (mix64(id ^ mix64(salt)) >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

impl Stream {
    /// The stream number `index` of the scene seeded with `seed`.
    #[must_use]
    pub fn new(seed: u64, index: u64) -> Self {
        let state = mix64(seed ^ mix64(index.wrapping_add(0x5EED)));
        Stream { pcg: Pcg32::new(state, mix64(index) | 1) }
    }

    /// The generator's state and stream, to save it (see [`Stream::from_parts`]).
    #[must_use]
    pub fn parts(&self) -> (u64, u64) {
        (self.pcg.state(), self.pcg.stream())
    }

    /// A stream restored from [`Stream::parts`]; it continues exactly where the saved one was.
    #[must_use]
    pub fn from_parts(state: u64, stream: u64) -> Self {
        Stream { pcg: Pcg32::from_state(state, stream) }
    }

    /// 32 random bits.
    pub fn next_u32(&mut self) -> u32 {
        rand_core::Rng::next_u32(&mut self.pcg)
    }

    /// Uniform in `[0, 1)`, with 24 random bits (every f32 of that form equally likely).
    pub fn unit(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// Uniform in `[0, 1)` in double precision, with 53 random bits.
    pub fn unit64(&mut self) -> f64 {
        let hi = u64::from(self.next_u32()) << 21;
        let lo = u64::from(self.next_u32() >> 11);
        (hi | lo) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[-1, 1)`.
    pub fn signed(&mut self) -> f32 {
        self.unit() * 2.0 - 1.0
    }

    /// Standard normal deviate (mean 0, deviation 1).
    pub fn normal(&mut self) -> f32 {
        rand_distr::StandardNormal.sample(&mut self.pcg)
    }

    /// A Poisson-distributed count with mean `lambda`: 0 for NaN or λ ≤ 0; beyond 1e15 the mean
    /// itself (saturating at `u64::MAX`, which +∞ gives).
    pub fn poisson(&mut self, lambda: f64) -> u64 {
        if lambda.is_nan() || lambda <= 0.0 {
            return 0;
        }
        // Beyond 1e15 the relative spread 1/√λ is below 3e-8: the count is its mean (and any
        // caller bounds it by its room long before it matters), saturating at u64::MAX.
        if lambda > 1e15 {
            return lambda.min(u64::MAX as f64) as u64;
        }
        match rand_distr::Poisson::new(lambda) {
            Ok(p) => p.sample(&mut self.pcg) as u64,
            Err(_) => 0,
        }
    }

    /// A direction uniformly distributed on the unit sphere.
    pub fn unit_vector(&mut self) -> Vec3 {
        let z = self.signed();
        let phi = std::f32::consts::TAU * self.unit();
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), z, r * phi.sin())
    }

    /// A direction uniformly distributed over the spherical cap of half-angle `spread`
    /// (radians) about the unit vector `axis`. `spread = π` gives the whole sphere.
    pub fn cone(&mut self, axis: Vec3, spread: f32) -> Vec3 {
        if spread <= 0.0 {
            return axis;
        }
        let cos_max = spread.min(std::f32::consts::PI).cos();
        let cos_t = 1.0 - self.unit() * (1.0 - cos_max);
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let phi = std::f32::consts::TAU * self.unit();
        let (a, b) = axis.any_orthonormal_pair();
        (a * (sin_t * phi.cos()) + b * (sin_t * phi.sin()) + axis * cos_t).normalize_or(axis)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let a: Vec<u32> = (0..4).map(|_| Stream::new(7, 0).next_u32()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]), "same seed, same stream");
        let mut s0 = Stream::new(7, 0);
        let mut s1 = Stream::new(7, 1);
        assert_ne!(s0.next_u32(), s1.next_u32());
    }

    #[test]
    fn cone_stays_inside_its_cap() {
        let mut s = Stream::new(1, 2);
        let axis = Vec3::new(0.0, 0.6, 0.8);
        let spread = 0.3f32;
        for _ in 0..10_000 {
            let d = s.cone(axis, spread);
            assert!((d.length() - 1.0).abs() < 1e-5);
            assert!(d.dot(axis) >= spread.cos() - 1e-5);
        }
    }
}
