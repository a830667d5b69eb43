//! `lorentz = { charge, e, b }`: F = q(E + v×B).

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{ForceKind, Lorentz};
use serde::Deserialize;
use std::ops::Range;

/// A charge in uniform electric and magnetic fields.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct LorentzSpec {
    /// Charge of every particle, coulombs.
    pub charge: f32,
    /// Electric field, V/m. Default zero.
    #[serde(default)]
    pub e: V3,
    /// Magnetic field, tesla. Default zero.
    #[serde(default)]
    pub b: V3,
}

impl ForceEntry for LorentzSpec {
    const TITLE: &'static str = "Lorentz force";
    const DOC: &'static str = "F = q(E + v×B): charged particles in uniform fields gyrate about B";
    const TEMPLATE: &'static str = "{ charge = 1.0, b = [0, 1, 0] }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("charge", k("C", -10.0, 10.0, false, "particle charge")),
        ("e", k("V/m", -10.0, 10.0, false, "electric field")),
        ("b", k("T", -10.0, 10.0, false, "magnetic field")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::Lorentz(Lorentz {
            charge: ck.finite(self.charge, "the charge", at.clone()),
            e: ck.vec(self.e, "e", at.clone()),
            b: ck.vec(self.b, "b", at),
        }))
    }
}
