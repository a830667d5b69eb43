//! How a particle is painted beyond its shape: the falloff of a splat's alpha to its rim, soft
//! particles fading into the props behind them, flipbook frames of a sprite sheet, and a light
//! that shades particles as small spheres. `render.rs` draws with them.

use glam::Vec4;

/// How a round splat's alpha falls from its centre to its rim (d is the distance from the
/// centre, r the radius).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SplatFalloff {
    /// (1 − (d/r)²)²: smooth at the centre and the rim. Default.
    #[default]
    Quadratic,
    /// A Gaussian, e^(−4.5 (d/r)²) (the rim at three standard deviations), shifted and scaled
    /// to 1 at the centre and 0 at the rim: a soft puff.
    Gaussian,
    /// Smoothstep of 1 − d/r: flat in the middle, a soft edge.
    Smooth,
    /// 1 − d/r, the lecture's alpha falling linearly toward the rim.
    Linear,
    /// 1 inside the disc: a hard dot.
    Hard,
}

impl SplatFalloff {
    /// The weight at `u` = 1 − (d/r)², in (0, 1].
    #[inline(always)]
    #[must_use]
    pub fn weight(self, u: f32) -> f32 {
        match self {
            SplatFalloff::Quadratic => u * u,
            SplatFalloff::Gaussian => {
                const RIM: f32 = 0.011_108_996; // e^(−4.5)
                ((-4.5 * (1.0 - u)).exp() - RIM) / (1.0 - RIM)
            }
            SplatFalloff::Smooth => {
                let t = 1.0 - (1.0 - u).max(0.0).sqrt();
                t * t * (3.0 - 2.0 * t)
            }
            SplatFalloff::Linear => 1.0 - (1.0 - u).max(0.0).sqrt(),
            SplatFalloff::Hard => 1.0,
        }
    }

    /// [`SplatFalloff::weight`] for the pixel loops: the Gaussian by a degree-7 polynomial in u
    /// fitted by least squares (within 5e-5 of the exp, which costs as much as the rest of the
    /// blend), the others as they are.
    #[inline(always)]
    pub(crate) fn fast_weight(self, u: f32) -> f32 {
        match self {
            SplatFalloff::Gaussian => {
                const C: [f32; 8] = [
                    -3.477_182_5e-5,
                    0.052_984_62,
                    0.072_725_82,
                    0.457_069_37,
                    -0.812_729_05,
                    2.067_237_7,
                    -1.753_351_1,
                    0.916_052_1,
                ];
                // Estrin's scheme: the pairs in parallel, so the pixel loop is not held up by a
                // chain of seven dependent multiply-adds.
                let (u2, u4) = (u * u, u * u * u * u);
                let lo = (C[0] + C[1] * u) + (C[2] + C[3] * u) * u2;
                let hi = (C[4] + C[5] * u) + (C[6] + C[7] * u) * u2;
                (lo + hi * u4).clamp(0.0, 1.0)
            }
            other => other.weight(u),
        }
    }
}

/// A sprite texture that is a sheet of frames, `rows` × `cols`, read left to right and top to
/// bottom; which frame a particle shows is chosen by `by`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flipbook {
    /// Rows of frames. Default 1.
    pub rows: u32,
    /// Columns of frames. Default 1.
    pub cols: u32,
    /// How the frame is chosen. Default [`FlipBy::Age`].
    pub by: FlipBy,
    /// Cross-fade between successive frames (else each frame shows whole). Default true.
    pub blend: bool,
}

/// How a particle's flipbook frame is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlipBy {
    /// By its normalised age, age / lifetime: the first frame at birth, the last at death (an
    /// immortal particle shows the first).
    Age,
    /// At a rate, frames per second of the particle's age, looping.
    Rate(f32),
    /// One frame per particle, at random (by its id), held for its life.
    Random,
}

impl Flipbook {
    /// Frames on the sheet.
    #[must_use]
    pub fn frames(&self) -> u32 {
        (self.rows * self.cols).max(1)
    }

    /// The frame position of a particle `age` seconds old with `lifetime` and `id`: the frame
    /// index plus the fraction toward the next (0 without blending).
    #[must_use]
    pub fn position(&self, age: f32, lifetime: f32, id: u64) -> f32 {
        let n = self.frames() as f32;
        let x = match self.by {
            FlipBy::Age if lifetime.is_finite() && lifetime > 0.0 => (age / lifetime).clamp(0.0, 1.0) * (n - 1.0),
            FlipBy::Age => 0.0,
            FlipBy::Rate(fps) => (age.max(0.0) * fps).rem_euclid(n),
            FlipBy::Random => (id.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 40) as f32 % n,
        };
        if self.blend { x } else { x.floor() }
    }
}

/// A directional light that shades particles as small spheres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// The direction toward the light, world space (normalised when used).
    pub direction: glam::Vec3,
    /// Light that reaches the side turned away, a fraction of the full light, in [0, 1].
    pub ambient: f32,
}

/// What the primitives of one blend call are painted with: their texture, splat falloff,
/// soft-particle depth and flipbook (their layer's, or the settings').
#[derive(Clone, Copy)]
pub(crate) struct Paint<'a> {
    pub(crate) tex: Option<&'a crate::image::Texture>,
    pub(crate) falloff: SplatFalloff,
    pub(crate) soft: f32,
    pub(crate) flip: Option<Flipbook>,
    /// The light toward which a particle's disc normal is shaded, in view space, and the ambient.
    pub(crate) light: Option<(glam::Vec3, f32)>,
    /// How much the particle's colour tints a sprite's texture (see
    /// [`crate::RenderSettings::color_blend`]).
    pub(crate) color_blend: f32,
    /// Coloured transparency: per channel, the share of the light behind that the particle's
    /// alpha holds back, 1 − transmit (and 1 for alpha itself); ones for plain alpha.
    pub(crate) keep: glam::Vec4,
}

/// The shade of a sphere's point at screen offset (dx, dy) (y down) from its centre, radius r
/// pixels, where u = 1 − (d/r)² > 0: ambient + (1 − ambient)·max(0, n·l).
#[inline(always)]
pub(crate) fn shade((l, ambient): (glam::Vec3, f32), dx: f32, dy: f32, inv_r: f32, u: f32) -> f32 {
    let n = glam::Vec3::new(dx * inv_r, -dy * inv_r, u.max(0.0).sqrt());
    ambient + (1.0 - ambient) * n.dot(l).max(0.0)
}

/// A premultiplied colour with its light scaled by `k` (alpha unchanged).
#[inline(always)]
pub(crate) fn lit(c: Vec4, k: f32) -> Vec4 {
    Vec4::new(c.x * k, c.y * k, c.z * k, c.w)
}

/// 1 / the soft depth, infinite for none (so that [`soft_fade`] is 1 in front of any prop).
pub(crate) fn inv_soft(soft: f32) -> f32 {
    if soft > 0.0 { 1.0 / soft } else { f32::INFINITY }
}

/// Soft particles: the share of the soft depth between a particle at view depth `depth` and
/// the prop at `prop` behind it, in [0, 1] (`prop` > `depth`; infinite where no prop is).
#[inline(always)]
pub(crate) fn soft_fade(prop: f32, depth: f32, inv_soft: f32) -> f32 {
    ((prop - depth) * inv_soft).clamp(0.0, 1.0)
}

/// Texel (u, v) of flipbook frame position `frame` of sheet `t`: frame ⌊frame⌋ cross-faded to
/// the next by its fraction (the last frame holds for ages past it).
pub(crate) fn flip_sample(t: &crate::image::Texture, f: &Flipbook, frame: f32, u: f32, v: f32) -> Vec4 {
    let n = f.frames();
    let k0 = (frame.floor().max(0.0) as u32).min(n - 1);
    let frac = frame - frame.floor();
    let cell = |k: u32| {
        let (col, row) = ((k % f.cols.max(1)) as f32, (k / f.cols.max(1)) as f32);
        // Half a texel in from the cell's edges, so bilinear filtering stays in the frame.
        let (iu, iv) = (0.5 / t.width as f32 * f.cols as f32, 0.5 / t.height as f32 * f.rows as f32);
        let (uu, vv) = (u.clamp(iu, 1.0 - iu), v.clamp(iv, 1.0 - iv));
        t.sample((col + uu) / f.cols.max(1) as f32, (row + vv) / f.rows.max(1) as f32)
    };
    let a = cell(k0);
    if frac <= 0.0 {
        return a;
    }
    let k1 = match f.by {
        FlipBy::Age => (k0 + 1).min(n - 1),
        _ => (k0 + 1) % n,
    };
    a.lerp(cell(k1), frac)
}

#[cfg(test)]
mod falloff_tests {
    use super::*;

    #[test]
    fn the_fast_gaussian_matches_the_profile() {
        for k in 0..=4000 {
            let u = k as f32 / 4000.0;
            let (a, b) = (SplatFalloff::Gaussian.fast_weight(u), SplatFalloff::Gaussian.weight(u));
            assert!((a - b).abs() < 1e-4, "at {u}: {a} against {b}");
        }
        assert_eq!(SplatFalloff::Linear.fast_weight(0.75), SplatFalloff::Linear.weight(0.75));
    }
}
