//! `gravity = [gx, gy, gz]`: weight m·g.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::ForceKind;
use serde::Deserialize;
use std::ops::Range;

/// The acceleration of gravity, m/s².
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(transparent)]
pub struct Gravity(pub V3);

impl ForceEntry for Gravity {
    const TITLE: &'static str = "gravity";
    const DOC: &'static str = "weight m·g: every particle falls with acceleration g";
    const TEMPLATE: &'static str = "[0, -9.81, 0]";
    const KEYS: &'static [(&'static str, KeyInfo)] =
        &[("gravity", k("m/s²", -20.0, 20.0, false, "uniform gravity (an acceleration)"))];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::Gravity(ck.vec(self.0, "gravity", at)))
    }
}
