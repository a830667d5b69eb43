//! Random initial attributes: the stochastic processes of an emitter (Reeves 1983).
//!
//! A [`Distribution`] draws one number per particle. Its mean and its spread are [`Curve`]s
//! over the emitter's time, so "average and variance functions over time" (lecture 000) are
//! the general case and a constant is the simple one.

use crate::curve::Curve;
use crate::rng::Stream;
use glam::Vec4;

/// How one scalar attribute of a newborn particle is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Always the same value.
    Constant(f32),
    /// Uniform on `[mean - range, mean + range]` (the Xcode editor's "start" and "range").
    Uniform {
        /// Centre of the interval, over emitter time.
        mean: Curve<f32>,
        /// Half-width of the interval, over emitter time.
        range: Curve<f32>,
    },
    /// Normal with the given mean and standard deviation.
    Normal {
        /// Mean, over emitter time.
        mean: Curve<f32>,
        /// Standard deviation, over emitter time.
        deviation: Curve<f32>,
    },
}

impl Default for Distribution {
    fn default() -> Self {
        Distribution::Constant(0.0)
    }
}

impl From<f32> for Distribution {
    fn from(v: f32) -> Self {
        Distribution::Constant(v)
    }
}

impl Distribution {
    /// Uniform on `mean ± range` with constant parameters.
    #[must_use]
    pub fn uniform(mean: f32, range: f32) -> Self {
        Distribution::Uniform { mean: mean.into(), range: range.into() }
    }

    /// Normal with constant mean and deviation.
    #[must_use]
    pub fn normal(mean: f32, deviation: f32) -> Self {
        Distribution::Normal { mean: mean.into(), deviation: deviation.into() }
    }

    /// One draw at emitter time `t` (seconds).
    pub fn sample(&self, t: f32, rng: &mut Stream) -> f32 {
        match self {
            Distribution::Constant(v) => *v,
            Distribution::Uniform { mean, range } => mean.eval(t) + range.eval(t) * rng.signed(),
            Distribution::Normal { mean, deviation } => mean.eval(t) + deviation.eval(t) * rng.normal(),
        }
    }

    /// The mean at emitter time `t`.
    #[must_use]
    pub fn mean(&self, t: f32) -> f32 {
        match self {
            Distribution::Constant(v) => *v,
            Distribution::Uniform { mean, .. } | Distribution::Normal { mean, .. } => mean.eval(t),
        }
    }

    /// The largest value a draw at time `t` can take (mean + 4 deviations for a normal).
    #[must_use]
    pub fn upper_bound(&self, t: f32) -> f32 {
        match self {
            Distribution::Constant(v) => *v,
            Distribution::Uniform { mean, range } => mean.eval(t) + range.eval(t).abs(),
            Distribution::Normal { mean, deviation } => mean.eval(t) + 4.0 * deviation.eval(t).abs(),
        }
    }
}

/// How the colour of a newborn particle is drawn: each channel uniform on `mean ± range`,
/// clamped to `[0, 1]`. Colours are linear RGBA, alpha not premultiplied.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorDistribution {
    /// Mean colour over emitter time. Default opaque white.
    pub mean: Curve<Vec4>,
    /// Half-width per channel. Default zero.
    pub range: Vec4,
}

impl Default for ColorDistribution {
    fn default() -> Self {
        ColorDistribution { mean: Curve::Constant(Vec4::ONE), range: Vec4::ZERO }
    }
}

impl ColorDistribution {
    /// One draw at emitter time `t`. Colour channels stay at or above 0 and at or below 1,
    /// unless the mean itself is above 1 (an emissive HDR colour, for glow): then up to the
    /// mean. Alpha stays in [0, 1].
    pub fn sample(&self, t: f32, rng: &mut Stream) -> Vec4 {
        let m = self.mean.eval(t);
        let hi = Vec4::new(m.x.max(1.0), m.y.max(1.0), m.z.max(1.0), 1.0);
        if self.range == Vec4::ZERO {
            return m.clamp(Vec4::ZERO, hi);
        }
        let jitter = Vec4::new(rng.signed(), rng.signed(), rng.signed(), rng.signed());
        (m + self.range * jitter).clamp(Vec4::ZERO, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sample mean and variance of many draws match the distribution's (3 standard errors).
    #[test]
    fn moments_match() {
        let mut rng = Stream::new(3, 4);
        let n = 200_000;
        for (d, mean, var) in
            [(Distribution::uniform(2.0, 0.5), 2.0, 0.25 / 3.0), (Distribution::normal(-1.0, 0.3), -1.0, 0.09)]
        {
            let xs: Vec<f64> = (0..n).map(|_| d.sample(0.0, &mut rng) as f64).collect();
            let m = xs.iter().sum::<f64>() / n as f64;
            let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1) as f64;
            let se = (var / n as f64).sqrt();
            assert!((m - mean).abs() < 3.0 * se, "mean {m} vs {mean}");
            assert!((v - var).abs() / var < 0.02, "variance {v} vs {var}");
        }
    }

    #[test]
    fn mean_follows_its_curve() {
        let d = Distribution::Uniform { mean: Curve::keys([(0.0, 0.0), (10.0, 10.0)]), range: 0.0.into() };
        let mut rng = Stream::new(0, 0);
        assert_eq!(d.sample(2.5, &mut rng), 2.5);
    }
}
