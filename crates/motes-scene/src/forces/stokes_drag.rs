//! `stokes_drag = { viscosity, wind }`: F = −6πηr(v − w).

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{ForceKind, StokesDrag};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// Stokes drag in a moving fluid.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct StokesSpec {
    /// Dynamic viscosity η, Pa·s.
    pub viscosity: Spanned<f32>,
    /// Fluid velocity w, m/s. Default still.
    #[serde(default)]
    pub wind: V3,
}

impl ForceEntry for StokesSpec {
    const TITLE: &'static str = "wind (Stokes drag)";
    const DOC: &'static str = "F = −6πηr(v − w): slow drag on a sphere of radius r = size/2 in a fluid moving at w";
    const TEMPLATE: &'static str = "{ viscosity = 0.01, wind = [2, 0, 0] }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("viscosity", k("Pa·s", 0.0, 0.1, false, "Stokes drag 6πηr(w − v)")),
        ("wind", k("m/s", -20.0, 20.0, false, "fluid velocity")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::StokesDrag(StokesDrag {
            viscosity: ck.non_negative(&self.viscosity, "viscosity"),
            fluid_velocity: ck.vec(self.wind, "wind", at),
        }))
    }
}
