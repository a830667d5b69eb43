//! Ribbons ([`crate::Style::Ribbon`]): a strip through a particle's position history that
//! faces the camera (extruded in screen space), as wide as the particle at its head and `taper`
//! of that at its tail, its alpha falling to 0 along it, u running along it for a texture and v
//! across. Segments run between history points at least [`MERGE_PX`] apart; where two meet, both
//! are cut along the bisector of their directions (a mitre), so the strip has no notch outside a
//! bend and no pixel blended twice inside it. Bends sharper than about 127° are cut square (the
//! mitre would reach too far).

use crate::blend::blend_pixel;
use crate::camera::View;
use crate::image::Texture;
use crate::render::{Kind, MERGE_PX, Prim};
use glam::{Vec2, Vec3, Vec4};

/// The particle at the ribbon's head, as projected.
pub(crate) struct Head {
    /// On screen, pixels.
    pub at: Vec2,
    /// View depth, metres.
    pub depth: f32,
    /// Half-width, pixels.
    pub r: f32,
    /// Premultiplied colour.
    pub color: Vec4,
    /// Its layer's blend and texture.
    pub mode: u8,
    pub tex: u8,
}

/// Appends the ribbon's segments through `history` (the positions after the head, newest first,
/// of a history `len` long) to `out`: a particle of half-size `world` metres, the tail `taper`
/// of the head's width, no narrower than `min_px` pixels. With nothing to draw through (a
/// newborn, or a particle at rest), its head alone, as a disc.
#[allow(clippy::too_many_arguments)]
pub(crate) fn prims(
    history: impl Iterator<Item = Vec3>,
    view: &View,
    head: Head,
    world: f32,
    taper: f32,
    len: usize,
    min_px: f32,
    out: &mut Vec<Prim>,
) {
    let Head { at, depth, r, color, mode, tex } = head;
    let n = len.saturating_sub(1).max(1) as f32;
    // Half-width in pixels at a point `px_per_m` deep and `s` along (0 head, 1 tail).
    let width = |s: f32, px_per_m: f32| (world * px_per_m).max(min_px) * (1.0 + (taper - 1.0) * s);
    // Each end: (on screen, depth, half-width or pixels per metre, s along).
    let mut from = (at, depth, r, 0.0f32);
    let mut pending: Option<(Vec2, f32, f32, f32)> = None;
    let first = out.len();
    let push = |from: (Vec2, f32, f32, f32), to: (Vec2, f32, f32, f32), out: &mut Vec<Prim>| {
        // Its alpha: the mean of its ends'.
        let fade = 1.0 - 0.5 * (from.3 + to.2);
        let dir = (to.0 - from.0).normalize_or(Vec2::X);
        let cut = dir.y.atan2(dir.x);
        // Mitre the joint with the segment before, if any.
        let mut cut_a = cut;
        if out.len() > first
            && let Some(prev) = out.last_mut()
        {
            let d0 = (prev.b - prev.a).normalize_or(dir);
            if d0.dot(dir) > -0.6 {
                let m = (d0 + dir).normalize_or(dir);
                cut_a = m.y.atan2(m.x);
                prev.cut_b = cut_a;
            }
        }
        out.push(Prim {
            rot: from.3,
            frame: to.2,
            kind: Kind::Ribbon,
            r1: width(to.2, to.3),
            cut_a,
            cut_b: cut,
            ..Prim::capsule(from.0, to.0, from.2, color * fade, 0.5 * (from.1 + to.1), mode, tex)
        });
    };
    for (j, h) in history.enumerate() {
        let Some(q) = view.project(h) else { break };
        let (pt, sj) = (Vec2::new(q.x, q.y), (j + 1) as f32 / n);
        if (pt - from.0).length() < MERGE_PX {
            pending = Some((pt, q.depth, sj, q.px_per_m));
            continue;
        }
        push(from, (pt, q.depth, sj, q.px_per_m), out);
        from = (pt, q.depth, width(sj, q.px_per_m), sj);
        pending = None;
    }
    if let Some(to) = pending
        && (to.0 - from.0).length() > 0.25
    {
        push(from, to, out);
    }
    if out.len() == first {
        out.push(Prim::capsule(at, at, r, color, depth, mode, tex));
    }
}

/// The part of a tile a primitive is blended into: columns `x0..x1`, `rows` rows from image
/// row `y_base`, of an image `w` pixels wide.
pub(crate) struct Area {
    pub x0: u32,
    pub x1: u32,
    pub rows: u32,
    pub y_base: u32,
    pub w: u32,
}

/// Blends ribbon segment `p` into the tile `band` (depths `z`): a pixel belongs to it between
/// its two cut lines (the one at `a` included, the one at `b` not, so abutting segments share
/// no pixel), within the half-width there of the segment's line, with a one-pixel soft edge;
/// `fade(prop depth, depth)` is the soft-particle fade.
pub(crate) fn blend<const MODE: u8>(
    band: &mut [Vec4],
    z: &[f32],
    p: &Prim,
    area: Area,
    tex: Option<&Texture>,
    fade: &impl Fn(f32, f32) -> f32,
    keep: glam::Vec4,
) {
    let Area { x0, x1, rows, y_base, w } = area;
    let ab = p.b - p.a;
    let len2 = ab.length_squared();
    if len2 <= 0.0 {
        return;
    }
    let (inv_len2, inv_len) = (1.0 / len2, 1.0 / len2.sqrt());
    let (sa, ca) = p.cut_a.sin_cos();
    let (sb, cb) = p.cut_b.sin_cos();
    let (ma, mb) = (Vec2::new(ca, sa), Vec2::new(cb, sb));
    // A mitre reaches up to twice the half-width past the ends; the soft edge a pixel.
    let reach = 2.0 * p.r.max(p.r1) + 1.0;
    let (lo, hi) = (p.a.min(p.b) - Vec2::splat(reach), p.a.max(p.b) + Vec2::splat(reach));
    let px0 = (lo.x.floor().max(x0 as f32) as u32).max(x0);
    let px1 = ((hi.x.ceil() as i64).clamp(i64::from(x0), i64::from(x1))) as u32;
    let py0 = ((lo.y.floor() - y_base as f32).max(0.0) as u32).min(rows);
    let py1 = ((hi.y.ceil() - y_base as f32).clamp(0.0, rows as f32)) as u32;
    for y in py0..py1 {
        let row = &mut band[(y * w) as usize..((y + 1) * w) as usize];
        let zrow = &z[(y * w) as usize..((y + 1) * w) as usize];
        let qy = (y + y_base) as f32 + 0.5 - p.a.y;
        for x in px0..px1 {
            let q = Vec2::new(x as f32 + 0.5 - p.a.x, qy);
            if q.dot(ma) < 0.0 || (q - ab).dot(mb) >= 0.0 {
                continue;
            }
            let t = (q.dot(ab) * inv_len2).clamp(0.0, 1.0);
            let d = ab.perp_dot(q).abs() * inv_len;
            let half = p.r + (p.r1 - p.r) * t;
            // Narrower than a pixel: fainter, not wider.
            let cov = (half - d + 0.5).clamp(0.0, 1.0) * (2.0 * half).min(1.0);
            let prop = zrow[x as usize];
            if cov <= 0.0 || prop <= p.depth {
                continue;
            }
            let src = match tex {
                Some(tx) => {
                    let side = if ab.perp_dot(q) >= 0.0 { 1.0 } else { -1.0 };
                    let v = (0.5 + 0.5 * side * d / half.max(1e-6)).clamp(0.0, 1.0);
                    tx.sample((p.rot + (p.frame - p.rot) * t).clamp(0.0, 1.0), v) * p.color
                }
                None => p.color,
            };
            blend_pixel::<MODE>(&mut row[x as usize], src, cov * fade(prop, p.depth), keep);
        }
    }
}
