//! `attractor = { center, strength, softening, radius }`: softened inverse-square pull.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{ForceKind, PointAttractor};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// A point attractor (or repeller).
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct AttractorSpec {
    /// Centre, m. Default origin.
    #[serde(default)]
    pub center: V3,
    /// k = G·M, m³/s²; negative repels.
    pub strength: f32,
    /// Softening length ε, m. Default 0.01.
    pub softening: Option<Spanned<f32>>,
    /// Range, m; 0 is unlimited. Default 0.
    pub radius: Option<Spanned<f32>>,
}

impl ForceEntry for AttractorSpec {
    const TITLE: &'static str = "point attractor";
    const DOC: &'static str =
        "a = k·d/(|d|² + ε²)^{3/2} towards the centre (negative k repels), zero beyond the radius";
    const TEMPLATE: &'static str = "{ center = [0, 1, 0], strength = 5.0, softening = 0.2 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("center", k("m", -20.0, 20.0, false, "centre")),
        ("strength", k("m³/s²", -100.0, 100.0, false, "strength k = G·M (negative repels)")),
        ("softening", k("m", 0.0, 2.0, false, "softening length")),
        ("radius", k("m", 0.0, 20.0, false, "radius of influence (0: unlimited)")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let d = PointAttractor::default();
        Some(ForceKind::PointAttractor(PointAttractor {
            center: ck.vec(self.center, "center", at.clone()),
            strength: ck.finite(self.strength, "the attractor's strength", at),
            softening: self.softening.as_ref().map_or(d.softening, |s| ck.non_negative(s, "softening")),
            radius: self.radius.as_ref().map_or(d.radius, |r| ck.non_negative(r, "the attractor's radius")),
        }))
    }
}
