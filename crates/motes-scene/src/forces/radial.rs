//! `radial = { center, axis, radial, tangential }`: radial and tangential acceleration.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{ForceKind, RadialAcceleration};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// Godot's and bevy_hanabi's radial and tangential acceleration.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RadialSpec {
    /// Centre, m. Default origin.
    #[serde(default)]
    pub center: V3,
    /// Axis of the swirl. Default +Y.
    pub axis: Option<Spanned<V3>>,
    /// Outward acceleration, m/s². Default 1.
    pub radial: Option<f32>,
    /// Acceleration around the axis, m/s². Default 0.
    pub tangential: Option<f32>,
}

impl ForceEntry for RadialSpec {
    const TITLE: &'static str = "radial and tangential acceleration";
    const DOC: &'static str =
        "a = a_r·r̂ + a_t·(axis × r)^: pushed from the centre and swung around the axis, whatever the mass";
    const TEMPLATE: &'static str = "{ center = [0, 1, 0], axis = [0, 1, 0], radial = 2.0, tangential = 3.0 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("center", k("m", -20.0, 20.0, false, "centre")),
        ("axis", k("", -1.0, 1.0, false, "axis of the swirl")),
        ("radial", k("m/s²", -20.0, 20.0, false, "outward acceleration from the centre")),
        ("tangential", k("m/s²", -20.0, 20.0, false, "acceleration around the axis")),
    ];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let d = RadialAcceleration::default();
        Some(ForceKind::Radial(RadialAcceleration {
            center: ck.vec(self.center, "center", at.clone()),
            axis: self.axis.as_ref().map_or(d.axis, |a| ck.direction(a, "the radial acceleration's axis")),
            radial: ck.finite(self.radial.unwrap_or(d.radial), "the radial acceleration", at.clone()),
            tangential: ck.finite(self.tangential.unwrap_or(d.tangential), "the tangential acceleration", at),
        }))
    }
}
