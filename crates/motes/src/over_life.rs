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
        apply_serial(now, cols, &of);
    }

    /// [`OverLife::apply_by_tag`] in chunks on rayon's pool when `parallel` (and the `parallel`
    /// feature is on). Every particle is independent, so the result is the same either way.
    pub fn apply_by_tag_parallel<'a>(
        now: f32,
        cols: OverLifeColumns<'_>,
        of: &(impl Fn(u32) -> &'a OverLife + Sync),
        parallel: bool,
    ) {
        #[cfg(feature = "parallel")]
        if parallel && cols.birth.len() > CHUNK {
            let mid = cols.birth.len() / 2;
            let (a, b) = cols.split_at(mid);
            rayon::join(
                || Self::apply_by_tag_parallel(now, a, of, true),
                || Self::apply_by_tag_parallel(now, b, of, true),
            );
            return;
        }
        let _ = parallel;
        apply_serial(now, cols, of);
    }
}

/// Particles per piece of the parallel over-life pass.
#[cfg(feature = "parallel")]
const CHUNK: usize = 1 << 14;

impl<'c> OverLifeColumns<'c> {
    /// The first `mid` particles and the rest.
    #[cfg(feature = "parallel")]
    fn split_at(self, mid: usize) -> (OverLifeColumns<'c>, OverLifeColumns<'c>) {
        let (birth, birth2) = self.birth.split_at(mid);
        let (lifetime, lifetime2) = self.lifetime.split_at(mid);
        let (tag, tag2) = self.tag.split_at(mid);
        let (color, color2) = self.color.split_at_mut(mid);
        let (size, size2) = self.size.split_at_mut(mid);
        let (base_color, base_color2) = self.base_color.split_at(mid);
        let (base_size, base_size2) = self.base_size.split_at(mid);
        (
            OverLifeColumns { birth, lifetime, tag, color, size, base_color, base_size },
            OverLifeColumns {
                birth: birth2,
                lifetime: lifetime2,
                tag: tag2,
                color: color2,
                size: size2,
                base_color: base_color2,
                base_size: base_size2,
            },
        )
    }
}

fn apply_serial<'a>(now: f32, cols: OverLifeColumns<'_>, of: &impl Fn(u32) -> &'a OverLife) {
    let OverLifeColumns { birth, lifetime, tag, color, size, base_color, base_size } = cols;
    for i in 0..birth.len() {
        let ol = of(tag[i]);
        let u = normalised_age(now, birth[i], lifetime[i]);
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

/// age / lifetime at time `now`, clamped to [0, 1]; 0 for an endless or zero lifetime. The
/// over-life ramps and the formulas' `life` both read it, so they agree to the bit.
#[inline(always)]
pub(crate) fn normalised_age(now: f32, birth: f32, lifetime: f32) -> f32 {
    if lifetime.is_finite() && lifetime > 0.0 { ((now - birth) / lifetime).clamp(0.0, 1.0) } else { 0.0 }
}
