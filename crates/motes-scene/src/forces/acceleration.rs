//! `acceleration = [ax, ay, az]`: the same acceleration on every particle, whatever its mass.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::ForceKind;
use serde::Deserialize;
use std::ops::Range;

/// A uniform acceleration, m/s².
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(transparent)]
pub struct Acceleration(pub V3);

impl ForceEntry for Acceleration {
    const TITLE: &'static str = "uniform acceleration";
    const DOC: &'static str = "the same acceleration a on every particle, whatever its mass (F = m·a)";
    const TEMPLATE: &'static str = "[0, 2, 0]";
    const KEYS: &'static [(&'static str, KeyInfo)] =
        &[("acceleration", k("m/s²", -20.0, 20.0, false, "uniform acceleration"))];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::Acceleration(ck.vec(self.0, "acceleration", at)))
    }
}
