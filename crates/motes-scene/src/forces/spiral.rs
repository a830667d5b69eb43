//! `spiral = { axis, rate, rate_variation, axis_variation_deg }`: lecture 000's spiral.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use glam::Vec3;
use motes::{ForceKind, Spiral};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// Velocities turned about a per-particle axis.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct SpiralSpec {
    /// Mean axis. Default +Y.
    pub axis: Option<Spanned<V3>>,
    /// Turn rate σ, rad/s.
    pub rate: f32,
    /// Relative spread of the rate between particles. Default the core's.
    pub rate_variation: Option<Spanned<f32>>,
    /// Spread of the axes, degrees. Default the core's.
    pub axis_variation_deg: Option<f32>,
}

impl ForceEntry for SpiralSpec {
    const TITLE: &'static str = "spiral";
    const DOC: &'static str = "each velocity turned by σ·Δt per step about its particle's own axis: corkscrew paths";
    const TEMPLATE: &'static str = "{ axis = [0, 1, 0], rate = 4.0 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("axis", k("", -1.0, 1.0, false, "axis")),
        ("rate", k("rad/s", -20.0, 20.0, false, "spiral rate")),
        ("rate_variation", k("", 0.0, 1.0, false, "spiral rate variation")),
        ("axis_variation_deg", k("°", 0.0, 90.0, false, "spiral axis variation")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let d = Spiral::default();
        Some(ForceKind::Spiral(Spiral {
            axis: self.axis.as_ref().map_or(Vec3::Y, |a| ck.direction(a, "the spiral axis")),
            rate: ck.finite(self.rate, "the spiral rate", at.clone()),
            rate_variation: self
                .rate_variation
                .as_ref()
                .map_or(d.rate_variation, |r| ck.non_negative(r, "the rate variation")),
            axis_variation: self
                .axis_variation_deg
                .map_or(d.axis_variation, |a| ck.finite(a, "the axis variation", at).to_radians()),
        }))
    }
}
