//! Glow: light above a threshold spread over a wide, smooth kernel and added back, in linear
//! HDR before tone mapping, so that additive sparks, fire and fireworks bloom as they do on film
//! and in the eye.
//!
//! The kernel is a pyramid (as in game engines since Kawase): the bright part is box-filtered
//! down to half resolution, halved again level by level, and the levels are summed on the way
//! back up with bilinear upsampling. Each level's filter keeps its sum, so the light added is
//! `intensity` times the bright part's, spread over about `radius` of the image height.

use crate::image::Image;
use glam::{Vec3A, Vec4};
use rayon::prelude::*;

/// Bloom settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bloom {
    /// Linear luminance above which light blooms (1 is the brightest a display shows before
    /// tone mapping). Default 1.
    pub threshold: f32,
    /// Share of the bright light added back as glow. Default 0.6.
    pub intensity: f32,
    /// Reach of the glow as a fraction of the image height. Default 0.04.
    pub radius: f32,
}

impl Default for Bloom {
    fn default() -> Self {
        Bloom { threshold: 1.0, intensity: 0.6, radius: 0.04 }
    }
}

/// Reused buffers of the pyramid.
#[derive(Clone, Debug, Default)]
pub struct BloomScratch {
    levels: Vec<Level>,
}

#[derive(Clone, Debug, Default)]
struct Level {
    w: usize,
    h: usize,
    /// Light per pixel, in SIMD lanes.
    px: Vec<Vec3A>,
}

impl Level {
    fn at(&self, x: isize, y: isize) -> Vec3A {
        let (x, y) = (x.clamp(0, self.w as isize - 1) as usize, y.clamp(0, self.h as isize - 1) as usize);
        self.px[y * self.w + x]
    }

    /// Bilinear sample at continuous coordinates (pixel centres at k + ½).
    fn sample(&self, x: f32, y: f32) -> Vec3A {
        let (fx, fy) = (x - 0.5, y - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as isize, y0 as isize);
        let top = self.at(x0, y0).lerp(self.at(x0 + 1, y0), tx);
        let bottom = self.at(x0, y0 + 1).lerp(self.at(x0 + 1, y0 + 1), tx);
        top.lerp(bottom, ty)
    }
}

/// Rec. 709 luminance of linear RGB.
fn luminance(c: Vec3A) -> f32 {
    c.dot(Vec3A::new(0.2126, 0.7152, 0.0722))
}

/// Adds the glow of `image`'s bright light to it (premultiplied linear RGBA, alpha untouched
/// where the image is opaque; the glow's luminance is added to alpha elsewhere, clamped to 1).
pub fn apply(image: &mut Image, b: &Bloom, scratch: &mut BloomScratch) {
    apply_with(image, b, scratch, true);
}

/// [`apply`], the even-size fast path of the last pass allowed or not (for its test).
fn apply_with(image: &mut Image, b: &Bloom, scratch: &mut BloomScratch, fast: bool) {
    let (w, h) = (image.width as usize, image.height as usize);
    if w < 2 || h < 2 || b.intensity <= 0.0 || b.radius <= 0.0 {
        return;
    }
    // Levels: half resolution, then halved until the reach is covered (2^levels ≈ radius·h px).
    let reach = (b.radius * h as f32).max(2.0);
    let count = (reach.log2().ceil() as usize).clamp(1, 10);
    scratch.levels.resize_with(count, Level::default);
    // Level 0: the bright part (the excess of each pixel's luminance over the threshold, its
    // colour kept), summed into half-resolution blocks.
    let (w0, h0) = (w.div_ceil(2), h.div_ceil(2));
    let threshold = b.threshold.max(0.0);
    let src = &image.pixels;
    let bright = |p: Vec4| {
        // Luminance is at most the largest channel: most pixels are ruled out by one compare.
        let c = Vec3A::from_vec4(p);
        if c.max_element() <= threshold {
            return Vec3A::ZERO;
        }
        let l = luminance(c);
        if l > threshold && l.is_finite() { c * ((l - threshold) / l) } else { Vec3A::ZERO }
    };
    {
        let l0 = &mut scratch.levels[0];
        l0.w = w0;
        l0.h = h0;
        l0.px.resize(w0 * h0, Vec3A::ZERO);
        l0.px.par_chunks_mut(w0).enumerate().for_each(|(y, row)| {
            // Each pixel's light above the threshold (per pixel, so a one-pixel spark is not
            // averaged away), summed over the block: the total is kept.
            let (top, bottom) = (&src[2 * y * w..(2 * y + 1) * w], src.get((2 * y + 1) * w..(2 * y + 2) * w));
            for (x, out) in row.iter_mut().enumerate() {
                let (a, b) = (2 * x, (2 * x + 1).min(w - 1));
                let mut sum = bright(top[a]);
                if b != a {
                    sum += bright(top[b]);
                }
                if let Some(bottom) = bottom {
                    sum += bright(bottom[a]);
                    if b != a {
                        sum += bright(bottom[b]);
                    }
                }
                *out = sum;
            }
        });
    }
    for k in 1..count {
        let (lower, upper) = scratch.levels.split_at_mut(k);
        let prev = &lower[k - 1];
        let next = &mut upper[0];
        next.w = prev.w.div_ceil(2);
        next.h = prev.h.div_ceil(2);
        next.px.resize(next.w * next.h, Vec3A::ZERO);
        let nw = next.w;
        next.px.par_chunks_mut(nw).enumerate().for_each(|(y, row)| {
            for (x, out) in row.iter_mut().enumerate() {
                let (x, y) = (2 * x as isize, 2 * y as isize);
                // Sums, not means: each level holds the same total light.
                *out = prev.at(x, y) + prev.at(x + 1, y) + prev.at(x, y + 1) + prev.at(x + 1, y + 1);
            }
        });
    }
    // Back up: each level's light spread over its parent by bilinear sampling (the sum kept by
    // dividing by the area ratio, 4), added to the parent's own; the levels are averaged so
    // that the total added is `intensity` × the bright light.
    for k in (1..count).rev() {
        let (lower, upper) = scratch.levels.split_at_mut(k);
        let (parent, child) = (&mut lower[k - 1], &upper[0]);
        let pw = parent.w;
        if fast && pw == 2 * child.w && parent.h == 2 * child.h {
            upsample_2x(child, &mut parent.px, pw, 0.25, |p, c| *p += c);
            continue;
        }
        let (sx, sy) = (child.w as f32 / parent.w as f32, child.h as f32 / parent.h as f32);
        parent.px.par_chunks_mut(pw).enumerate().for_each(|(y, row)| {
            for (x, p) in row.iter_mut().enumerate() {
                let c = child.sample((x as f32 + 0.5) * sx, (y as f32 + 0.5) * sy);
                *p += c * (sx * sy);
            }
        });
    }
    let l0 = &scratch.levels[0];
    // Each level carried the whole bright light once: `count` times in all.
    let gain = b.intensity / count as f32;
    let (sx, sy) = (l0.w as f32 / w as f32, l0.h as f32 / h as f32);
    let add = |p: &mut Vec4, glow: Vec3A| {
        if p.w >= 1.0 {
            // Opaque (the usual frame): alpha stays 1, the glow adds in all lanes at once.
            *p += Vec4::from((glow, 0.0));
            return;
        }
        let a = (p.w + luminance(glow)).min(1.0).max(p.w);
        *p = Vec4::from((glow, 0.0)) + *p;
        p.w = a;
    };
    if fast && w == 2 * l0.w && h == 2 * l0.h {
        upsample_2x(l0, &mut image.pixels, w, 0.25 * gain, add);
        return;
    }
    image.pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for (x, p) in row.iter_mut().enumerate() {
            add(p, l0.sample((x as f32 + 0.5) * sx, (y as f32 + 0.5) * sy) * (sx * sy * gain));
        }
    });
}

/// Adds `child` upsampled 2× times `scale` into `out` (rows of `w` = 2 × `child.w`) through
/// `add`. The bilinear weights of a 2× upsample are fixed (¾ and ¼ by parity), so each output
/// row interpolates one child row vertically, then each pixel once across: the values of
/// [`Level::sample`], without its per-pixel index maths.
fn upsample_2x<T: Send>(child: &Level, out: &mut [T], w: usize, scale: f32, add: impl Fn(&mut T, Vec3A) + Sync) {
    out.par_chunks_mut(w).enumerate().for_each_init(Vec::new, |vrow: &mut Vec<Vec3A>, (y, row)| {
        let (iy, ty) = if y % 2 == 0 { (y as isize / 2 - 1, 0.75) } else { (y as isize / 2, 0.25) };
        vrow.clear();
        vrow.extend((0..child.w as isize).map(|i| child.at(i, iy).lerp(child.at(i, iy + 1), ty) * scale));
        let last = child.w - 1;
        for (x, p) in row.iter_mut().enumerate() {
            let i = x / 2;
            let c = if x % 2 == 0 {
                vrow[i.saturating_sub(1)].lerp(vrow[i], 0.75)
            } else {
                vrow[i].lerp(vrow[(i + 1).min(last)], 0.25)
            };
            add(p, c);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn black(w: u32, h: u32) -> Image {
        Image { width: w, height: h, pixels: vec![Vec4::new(0.0, 0.0, 0.0, 1.0); (w * h) as usize] }
    }

    fn light(img: &Image) -> f64 {
        img.pixels.iter().map(|p| luminance(Vec3A::from_vec4(*p)) as f64).sum()
    }

    /// The even-size fast path of the last pass gives the general path's values, to rounding.
    #[test]
    fn the_even_size_fast_path_matches_the_general_path() {
        let mut img = black(96, 64);
        for y in 20..24 {
            for x in 30..34 {
                img.pixels[y * 96 + x] = Vec4::new(6.0, 4.0, 2.0, 1.0);
            }
        }
        let (mut fast, mut general) = (img.clone(), img);
        let b = Bloom { threshold: 1.0, intensity: 0.5, radius: 0.1 };
        apply_with(&mut fast, &b, &mut BloomScratch::default(), true);
        apply_with(&mut general, &b, &mut BloomScratch::default(), false);
        for (i, (a, g)) in fast.pixels.iter().zip(&general.pixels).enumerate() {
            assert!((*a - *g).abs().max_element() <= 1e-5 * g.abs().max_element().max(1.0), "pixel {i}: {a} vs {g}");
        }
    }

    /// Light below the threshold does not bloom: the image is unchanged, bit for bit.
    #[test]
    fn light_below_the_threshold_is_left_alone() {
        let mut img = black(40, 30);
        for (i, p) in img.pixels.iter_mut().enumerate() {
            let v = (i % 7) as f32 / 7.0;
            *p = Vec4::new(v, v * 0.5, v * 0.25, 1.0);
        }
        let before = img.clone();
        apply(&mut img, &Bloom::default(), &mut BloomScratch::default());
        assert_eq!(img, before);
    }

    /// A bright 4×4 block (centred on a boundary of every level of the pyramid, so that the
    /// kernel is symmetric about it): the glow adds `intensity` × the light above the threshold
    /// (to 1 %), symmetric about the block and falling with distance.
    #[test]
    fn the_glow_keeps_the_bright_light_and_falls_off_symmetrically() {
        let (w, h) = (128u32, 128u32);
        let mut img = black(w, h);
        for y in 62..66 {
            for x in 62..66 {
                img.pixels[y * w as usize + x] = Vec4::new(10.0, 10.0, 10.0, 1.0);
            }
        }
        let before = light(&img);
        let b = Bloom { threshold: 1.0, intensity: 0.5, radius: 0.1 };
        apply(&mut img, &b, &mut BloomScratch::default());
        let added = light(&img) - before;
        let expected = 0.5 * 16.0 * (10.0 - 1.0);
        assert!((added / expected - 1.0).abs() < 0.01, "added {added}, expected {expected}");
        let at = |x: usize, y: usize| luminance(Vec3A::from_vec4(img.pixels[y * w as usize + x])) as f64;
        for d in [4, 8, 16] {
            let (right, left) = (at(64 + d, 64), at(63 - d, 64));
            let (down, up) = (at(64, 64 + d), at(64, 63 - d));
            assert!((right - left).abs() <= 1e-4 * right.max(1e-9), "{d}: {right} vs {left}");
            assert!((down - up).abs() <= 1e-4 * down.max(1e-9), "{d}: {down} vs {up}");
            assert!((right - down).abs() <= 1e-4 * right.max(1e-9), "{d}: {right} vs {down}");
        }
        assert!(at(68, 64) > at(72, 64) && at(72, 64) > at(80, 64) && at(80, 64) > 0.0);
    }
}
