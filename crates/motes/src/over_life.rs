//! Over-life modifiers: colour, alpha and size as functions of normalised age (age / lifetime).

use crate::curve::Curve;
use crate::particles::OverLifeColumns;
use glam::{Vec4, Vec4Swizzles};

/// What changes over a particle's life. Every part is optional; none means nothing is touched.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OverLife {
    /// Colour ramp over normalised age in [0, 1], multiplied with the birth colour (a white
    /// birth colour shows the ramp as it is). Linear RGBA.
    pub color: Option<Curve<Vec4>>,
    /// Alpha multiplier over normalised age.
    pub alpha: Option<Curve<f32>>,
    /// Size multiplier over normalised age (times the birth size).
    pub size: Option<Curve<f32>>,
}

impl OverLife {
    /// True if any modifier is set.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.color.is_some() || self.alpha.is_some() || self.size.is_some()
    }

    /// Rewrites current colours and sizes from birth values at simulation time `now`, each
    /// particle with the modifiers `of(tag)` returns for its tag.
    pub fn apply_by_tag<'a>(now: f32, cols: OverLifeColumns<'_>, of: impl Fn(u32) -> &'a OverLife) {
        let OverLifeColumns { birth, lifetime, tag, color, size, base_color, base_size } = cols;
        for i in 0..birth.len() {
            let ol = of(tag[i]);
            let life = lifetime[i];
            let u = if life.is_finite() && life > 0.0 { ((now - birth[i]) / life).clamp(0.0, 1.0) } else { 0.0 };
            let mut c = base_color[i];
            if let Some(ramp) = &ol.color {
                c *= ramp.eval(u);
            }
            if let Some(alpha) = &ol.alpha {
                c = c.xyz().extend(c.w * alpha.eval(u));
            }
            color[i] = c;
            size[i] = match &ol.size {
                Some(s) => base_size[i] * s.eval(u),
                None => base_size[i],
            };
        }
    }
}
