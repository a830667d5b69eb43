//! `curl_noise = { amplitude, frequency, scroll, seed }`: divergence-free turbulence.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{CurlNoise, ForceKind};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// Curl-noise turbulence.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct CurlSpec {
    /// Acceleration scale, m/s².
    pub amplitude: f32,
    /// Spatial frequency, 1/m. Default 1.
    pub frequency: Option<Spanned<f32>>,
    /// Scroll velocity of the noise, m/s. Default still.
    #[serde(default)]
    pub scroll: V3,
    /// Noise seed. Default 0.
    #[serde(default)]
    pub seed: u32,
}

impl ForceEntry for CurlSpec {
    const TITLE: &'static str = "curl noise";
    const DOC: &'static str = "a = amplitude · ∇×ψ(frequency·x − scroll·t): turbulence without sources or sinks";
    const TEMPLATE: &'static str = "{ amplitude = 3.0, frequency = 0.8 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("amplitude", k("m/s²", 0.0, 50.0, false, "curl-noise amplitude")),
        ("frequency", k("1/m", 0.01, 10.0, true, "curl-noise spatial frequency")),
        ("scroll", k("m/s", -5.0, 5.0, false, "curl-noise scroll velocity")),
        ("seed", k("", 0.0, 1000.0, false, "noise seed")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::CurlNoise(CurlNoise {
            amplitude: ck.finite(self.amplitude, "the noise amplitude", at.clone()),
            frequency: self.frequency.as_ref().map_or(1.0, |s| ck.positive(s, "frequency", "1/m")),
            scroll: ck.vec(self.scroll, "scroll", at),
            seed: self.seed,
            travel: None,
        }))
    }
}
