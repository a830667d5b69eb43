//! `flow = { uniform | rotation | source, strength }`: first-order motion x' = g(x, t).

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{Field, FlowField, ForceKind};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// A flow field that sets velocities.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct FlowSpec {
    /// A uniform flow, m/s.
    pub uniform: Option<V3>,
    /// A rigid rotation.
    pub rotation: Option<FlowRotationSpec>,
    /// A point source (or sink).
    pub source: Option<FlowSourceSpec>,
    /// How fast particles take the flow's velocity, in [0, 1] per step. Default 1.
    pub strength: Option<Spanned<f32>>,
}

/// `rotation = { center, axis, angular_speed }`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct FlowRotationSpec {
    /// A point on the axis, m.
    #[serde(default)]
    pub center: V3,
    /// The axis.
    pub axis: Spanned<V3>,
    /// rad/s.
    pub angular_speed: f32,
}

/// `source = { center, rate }`.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct FlowSourceSpec {
    /// m.
    #[serde(default)]
    pub center: V3,
    /// Volume flow, m³/s (negative: a sink).
    pub rate: f32,
}

impl ForceEntry for FlowSpec {
    const TITLE: &'static str = "flow field";
    const DOC: &'static str =
        "velocity taken from a field g(x, t) (uniform, rigid rotation or point source): first-order motion";
    const TEMPLATE: &'static str = "{ rotation = { axis = [0, 1, 0], angular_speed = 1.0 }, strength = 1.0 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("uniform", k("m/s", -20.0, 20.0, false, "uniform flow")),
        ("strength", k("", 0.0, 1.0, false, "share of the flow's velocity taken per step")),
        ("center", k("m", -20.0, 20.0, false, "centre")),
        ("axis", k("", -1.0, 1.0, false, "axis of the rotation")),
        ("angular_speed", k("rad/s", -20.0, 20.0, false, "rotation of the flow")),
        ("source.rate", k("m³/s", -20.0, 20.0, false, "source flow rate")),
    ];
    const TABLES: &'static [&'static str] = &["rotation", "source"];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let mut fields = vec![];
        if let Some(u) = self.uniform {
            fields.push(Field::Uniform { velocity: ck.vec(u, "uniform", at.clone()) });
        }
        if let Some(r) = &self.rotation {
            fields.push(Field::Rotation {
                center: ck.vec(r.center, "center", at.clone()),
                axis: ck.direction(&r.axis, "the rotation axis"),
                angular_speed: ck.finite(r.angular_speed, "the angular speed", at.clone()),
            });
        }
        if let Some(s) = &self.source {
            fields.push(Field::Source {
                center: ck.vec(s.center, "center", at.clone()),
                rate: ck.finite(s.rate, "the source's rate", at.clone()),
            });
        }
        if fields.len() != 1 {
            ck.error("a flow needs exactly one field: uniform, rotation or source", at, None);
        }
        let field = *fields.first()?;
        Some(ForceKind::Flow(FlowField { field, strength: ck.unit_interval(&self.strength, "flow strength", 1.0) }))
    }
}
