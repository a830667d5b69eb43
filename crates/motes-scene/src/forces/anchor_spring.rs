//! `anchor_spring = { anchor, stiffness, damping }`: F = −k(x − anchor) − c·v.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{AnchorSpring, ForceKind};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// A damped spring from every particle to one point.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct AnchorSpec {
    /// Anchor point, m. Default origin.
    #[serde(default)]
    pub anchor: V3,
    /// k, N/m.
    pub stiffness: Spanned<f32>,
    /// c, kg/s. Default 0.
    pub damping: Option<Spanned<f32>>,
}

impl ForceEntry for AnchorSpec {
    const TITLE: &'static str = "anchor spring";
    const DOC: &'static str = "F = −k(x − anchor) − c·v: a damped Hooke spring from every particle to a fixed point";
    const TEMPLATE: &'static str = "{ anchor = [0, 1, 0], stiffness = 10.0, damping = 0.5 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("anchor", k("m", -20.0, 20.0, false, "anchor point")),
        ("stiffness", k("N/m", 0.01, 1000.0, true, "spring stiffness")),
        ("damping", k("kg/s", 0.0, 50.0, false, "spring damping")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::AnchorSpring(AnchorSpring {
            anchor: ck.vec(self.anchor, "anchor", at),
            stiffness: ck.non_negative(&self.stiffness, "stiffness"),
            damping: self.damping.as_ref().map_or(0.0, |c| ck.non_negative(c, "the spring's damping")),
        }))
    }
}
