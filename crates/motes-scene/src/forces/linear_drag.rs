//! `linear_drag = b`: F = −b·v.

use super::ForceEntry;
use crate::checker::Checker;
use crate::schema::{KeyInfo, k};
use motes::{ForceKind, LinearDrag};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// The drag coefficient b, kg/s.
#[derive(Deserialize, Debug)]
#[serde(transparent)]
pub struct LinearDragSpec(pub Spanned<f32>);

impl ForceEntry for LinearDragSpec {
    const TITLE: &'static str = "linear drag";
    const DOC: &'static str = "F = −b·v: drag in a still fluid";
    const TEMPLATE: &'static str = "0.1";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[("linear_drag", k("kg/s", 0.0, 5.0, false, "f = −b·v"))];

    fn build(&self, _at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        Some(ForceKind::LinearDrag(LinearDrag { b: ck.non_negative(&self.0, "the drag coefficient b") }))
    }
}
