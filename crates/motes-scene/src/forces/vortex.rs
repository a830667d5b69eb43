//! `vortex = { center, axis, strength, radius, falloff }`: lecture 000's vortex (kinematic).

use super::ForceEntry;
use crate::checker::{Checker, span_of};
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use glam::Vec3;
use motes::{Falloff, ForceKind, Vortex};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// A vortex about an axis.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct VortexSpec {
    /// A point on the axis, m. Default origin.
    #[serde(default)]
    pub center: V3,
    /// The axis. Default +Y.
    pub axis: Option<Spanned<V3>>,
    /// Angular speed at the falloff's unit, rad/s.
    pub strength: f32,
    /// Radius of the falloff, m. Default 1.
    pub radius: Option<Spanned<f32>>,
    /// `"polynomial"` (default) or `"power"`.
    pub falloff: Option<Spanned<String>>,
    /// α of the power falloff. Default 1.
    pub alpha: Option<f32>,
    /// d of the polynomial falloff. Default 0.
    pub d: Option<f32>,
}

impl ForceEntry for VortexSpec {
    const TITLE: &'static str = "vortex";
    const DOC: &'static str =
        "rotation about an axis at strength·f(r) rad/s, f the falloff with distance (moves positions directly)";
    const TEMPLATE: &'static str = "{ center = [0, 0, 0], axis = [0, 1, 0], strength = 3.0, radius = 2.0 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("center", k("m", -20.0, 20.0, false, "a point on the axis")),
        ("axis", k("", -1.0, 1.0, false, "axis")),
        ("strength", k("rad/s", -100.0, 100.0, false, "angular speed")),
        ("radius", k("m", 0.01, 20.0, true, "radius of the falloff")),
        ("alpha", k("", 0.0, 3.0, false, "power falloff exponent")),
        ("d", k("", 0.0, 3.0, false, "polynomial falloff exponent")),
    ];
    const WORDS: &'static [(&'static str, &'static [&'static str])] = &[("falloff", &["polynomial", "power"])];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let falloff = match self.falloff.as_ref().map(|s| (s.get_ref().as_str(), s)) {
            None | Some(("polynomial", _)) => {
                Falloff::Polynomial { d: ck.finite(self.d.unwrap_or(0.0), "d", at.clone()) }
            }
            Some(("power", _)) => Falloff::Power { alpha: ck.finite(self.alpha.unwrap_or(1.0), "alpha", at.clone()) },
            Some((other, s)) => {
                ck.error(format!("unknown falloff \"{other}\""), span_of(s), Some("write \"polynomial\" or \"power\""));
                Falloff::Polynomial { d: 0.0 }
            }
        };
        Some(ForceKind::Vortex(Vortex {
            center: ck.vec(self.center, "center", at.clone()),
            axis: self.axis.as_ref().map_or(Vec3::Y, |a| ck.direction(a, "the vortex axis")),
            strength: ck.finite(self.strength, "the vortex strength", at),
            radius: self.radius.as_ref().map_or(1.0, |r| ck.positive(r, "the vortex radius", "metres")),
            falloff,
        }))
    }
}
