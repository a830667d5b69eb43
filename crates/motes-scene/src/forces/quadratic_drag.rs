//! `quadratic_drag = { c, density, wind }`: F = −½cρA|u|u.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{ForceKind, QuadraticDrag};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// High-speed drag.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct QuadraticSpec {
    /// Drag coefficient. Default 0.47 (a sphere).
    pub c: Option<Spanned<f32>>,
    /// Fluid density, kg/m³. Default 1.2 (air).
    pub density: Option<Spanned<f32>>,
    /// Fluid velocity, m/s. Default still.
    #[serde(default)]
    pub wind: V3,
}

impl ForceEntry for QuadraticSpec {
    const TITLE: &'static str = "quadratic drag";
    const DOC: &'static str = "F = −½·c·ρ·A·|u|·u with u = v − wind and A = π(size/2)²: drag at speed";
    const TEMPLATE: &'static str = "{ c = 0.47, density = 1.2 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("c", k("", 0.0, 2.0, false, "drag coefficient")),
        ("density", k("kg/m³", 0.0, 1000.0, false, "fluid density")),
        ("wind", k("m/s", -20.0, 20.0, false, "fluid velocity")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let d = QuadraticDrag::default();
        Some(ForceKind::QuadraticDrag(QuadraticDrag {
            c: self.c.as_ref().map_or(d.c, |c| ck.non_negative(c, "the drag coefficient c")),
            density: self.density.as_ref().map_or(d.density, |r| ck.non_negative(r, "the fluid density")),
            fluid_velocity: ck.vec(self.wind, "wind", at),
        }))
    }
}
