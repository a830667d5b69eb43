//! `speed_limit = { max, rate }`: Unity's Limit Velocity.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use motes::{ForceKind, SpeedLimit};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// A speed limit whose excess decays.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct SpeedLimitSpec {
    /// The limit, m/s.
    pub max: Spanned<f32>,
    /// Decay rate of the excess, 1/s. Default infinite (clamped at once).
    pub rate: Option<Spanned<f32>>,
}

impl ForceEntry for SpeedLimitSpec {
    const TITLE: &'static str = "speed limit";
    const DOC: &'static str = "the speed above max decays at the rate (1/s), or is cut at once without one";
    const TEMPLATE: &'static str = "{ max = 4.0, rate = 5.0 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("max", k("m/s", 0.0, 50.0, false, "speed limit")),
        ("rate", k("1/s", 0.0, 50.0, false, "how fast the excess over the limit decays")),
    ];

    fn build(&self, _at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::SpeedLimit(SpeedLimit {
            max: ck.non_negative(&self.max, "the speed limit (m/s)"),
            rate: self.rate.as_ref().map_or(f32::INFINITY, |r| ck.positive(r, "the speed limit's rate", "1/s")),
        }))
    }
}
