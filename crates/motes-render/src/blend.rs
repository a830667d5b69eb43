//! Blending a tile's primitives into the frame: the pixel loops of each kind of primitive
//! (round splats, capsules, sprites, ribbons, squares) for each blend mode, compiled once per
//! mode so that the loops do not branch on it. `render.rs` bins, sorts and calls them.

use crate::paint::{Paint, SplatFalloff, flip_sample, inv_soft, lit, shade, soft_fade};
use crate::render::{Blend, Kind, Prim, RenderSettings, TILE};
use glam::{Vec2, Vec4};

/// Coverage in [0, 1] of pixel centre `q` by capsule `p`.
#[inline]
fn coverage(p: &Prim, q: Vec2) -> f32 {
    if p.kind != Kind::Round {
        let d = (q - p.a).abs();
        return if d.x <= p.r && d.y <= p.r { 1.0 } else { 0.0 };
    }
    let ab = p.b - p.a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 { ((q - p.a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let d2 = (q - (p.a + ab * t)).length_squared();
    let r2 = p.r * p.r;
    if d2 >= r2 {
        return 0.0;
    }
    // Smooth falloff to the rim: (1 − (d/r)²)².
    let u = 1.0 - d2 / r2;
    u * u
}

pub(crate) fn blend_tile(
    band: &mut [Vec4],
    z: &[f32],
    tx: u32,
    ty: u32,
    list: &[Prim],
    s: &RenderSettings,
    light: Option<(glam::Vec3, f32)>,
) {
    if !s.layers.is_empty() {
        // Layers: each primitive with its own blend and texture, in the one depth order.
        for p in list {
            let one = std::slice::from_ref(p);
            let (falloff, soft) = s.edge_of(p.tex);
            let paint = Paint {
                tex: s.texture_of(p.tex),
                falloff,
                soft,
                flip: s.flipbook_of(p.tex),
                light,
                color_blend: s.color_blend_of(p.tex),
                keep: keep_of(s.transmit_of(p.tex)),
            };
            match p.mode {
                0 if paint.keep != Vec4::ONE => blend_tile_with::<3>(band, z, (tx, ty), one, s.width, &paint),
                0 => blend_tile_with::<0>(band, z, (tx, ty), one, s.width, &paint),
                1 => blend_tile_with::<1>(band, z, (tx, ty), one, s.width, &paint),
                _ => blend_tile_with::<2>(band, z, (tx, ty), one, s.width, &paint),
            }
        }
        return;
    }
    // One loop per blend mode, so the pixel loop does not branch on it.
    let paint = Paint {
        tex: s.texture.as_deref(),
        falloff: s.falloff,
        soft: s.soft,
        flip: s.flipbook,
        light,
        color_blend: s.color_blend,
        keep: keep_of(s.transmit),
    };
    match s.blend {
        Blend::Alpha if paint.keep != Vec4::ONE => blend_tile_with::<3>(band, z, (tx, ty), list, s.width, &paint),
        Blend::Alpha => blend_tile_with::<0>(band, z, (tx, ty), list, s.width, &paint),
        Blend::Additive => blend_tile_with::<1>(band, z, (tx, ty), list, s.width, &paint),
        Blend::Opaque => blend_tile_with::<2>(band, z, (tx, ty), list, s.width, &paint),
    }
}

/// The share of the light behind that alpha holds back, per channel, for a `transmit` colour.
fn keep_of(transmit: glam::Vec3) -> Vec4 {
    (glam::Vec3::ONE - transmit.clamp(glam::Vec3::ZERO, glam::Vec3::ONE)).extend(1.0)
}

/// Blends `color` (premultiplied) at coverage `cov` into `dst`: MODE 0 "over", 1 added light,
/// 2 opaque, 3 "over" with coloured transparency (`keep`: per channel, the share of the light
/// behind that the alpha holds back).
#[inline(always)]
pub(crate) fn blend_pixel<const MODE: u8>(dst: &mut Vec4, color: Vec4, cov: f32, keep: Vec4) {
    match MODE {
        0 => {
            let src = color * cov;
            *dst = src + *dst * (1.0 - src.w);
        }
        3 => {
            let src = color * cov;
            *dst = src + *dst * (Vec4::ONE - keep * src.w);
        }
        1 => {
            let add = color * cov;
            *dst = (dst.truncate() + add.truncate()).extend((dst.w + add.w).min(1.0));
        }
        _ => {
            if cov >= 0.25 && color.w > 1e-3 {
                *dst = (color.truncate() / color.w).extend(1.0);
            }
        }
    }
}

fn blend_tile_with<const MODE: u8>(
    band: &mut [Vec4],
    z: &[f32],
    (tx, ty): (u32, u32),
    list: &[Prim],
    w: u32,
    paint: &Paint<'_>,
) {
    let Paint { tex, falloff, soft, flip, light, color_blend, keep } = *paint;
    // Soft particles: the fraction of `soft` metres between the particle and the prop behind
    // it (1 where no prop is, or with `soft` 0: the plain depth test).
    let inv_soft = inv_soft(soft);
    let fade = |prop: f32, depth: f32| soft_fade(prop, depth, inv_soft);
    let plain = falloff == SplatFalloff::Quadratic && soft <= 0.0 && light.is_none();
    let x0 = tx * TILE;
    let x1 = (x0 + TILE).min(w);
    let rows = (band.len() as u32) / w;
    let y_base = ty * TILE;
    for p in list {
        let (lo, hi) = (p.a.min(p.b) - Vec2::splat(p.r), p.a.max(p.b) + Vec2::splat(p.r));
        let px0 = (lo.x.floor().max(x0 as f32) as u32).max(x0);
        let px1 = ((hi.x.ceil() as i64).clamp(x0 as i64, x1 as i64)) as u32;
        let py0 = ((lo.y.floor() - y_base as f32).max(0.0) as u32).min(rows);
        let py1 = ((hi.y.ceil() - y_base as f32).clamp(0.0, rows as f32)) as u32;
        if p.kind == Kind::Sprite {
            // The colour the texture is multiplied by: the particle's (premultiplied) colour, or
            // with a blend factor f below 1, f of it and 1 − f of white at the same alpha.
            let tint = if color_blend >= 1.0 {
                p.color
            } else {
                let f = color_blend.max(0.0);
                (p.color.truncate() * f + glam::Vec3::splat(p.color.w * (1.0 - f))).extend(p.color.w)
            };
            // A square of side 2r turned by the particle's rotation (its bounding box grows by √2).
            let (sn, cs) = p.rot.sin_cos();
            let inv_r = 1.0 / p.r;
            let (px0, px1) = (
                ((p.a.x - 1.42 * p.r).floor().max(x0 as f32)) as u32,
                ((p.a.x + 1.42 * p.r).ceil().clamp(x0 as f32, x1 as f32)) as u32,
            );
            let (py0, py1) = (
                ((p.a.y - 1.42 * p.r).floor() - y_base as f32).clamp(0.0, rows as f32) as u32,
                ((p.a.y + 1.42 * p.r).ceil() - y_base as f32).clamp(0.0, rows as f32) as u32,
            );
            for y in py0..py1 {
                let row = &mut band[(y * w) as usize..((y + 1) * w) as usize];
                let zrow = &z[(y * w) as usize..((y + 1) * w) as usize];
                let dy = (y + y_base) as f32 + 0.5 - p.a.y;
                for x in px0.max(x0)..px1 {
                    if zrow[x as usize] <= p.depth {
                        continue;
                    }
                    let dx = x as f32 + 0.5 - p.a.x;
                    // Screen offset into the sprite's frame: rotate by −rot, scale to [−1, 1].
                    let (u, v) = ((dx * cs + dy * sn) * inv_r, (-dx * sn + dy * cs) * inv_r);
                    if u.abs() > 1.0 || v.abs() > 1.0 {
                        continue;
                    }
                    let (su, sv) = (0.5 * (u + 1.0), 0.5 * (v + 1.0));
                    let texel = match (tex, flip) {
                        (Some(t), Some(f)) => flip_sample(t, &f, p.frame, su, sv),
                        (Some(t), None) => t.sample(su, sv),
                        (None, _) => Vec4::ONE,
                    };
                    let mut src = texel * tint;
                    if let Some(l) = light {
                        // Shaded as the sphere inscribed in the sprite's square.
                        let u2 = 1.0 - (dx * dx + dy * dy) * inv_r * inv_r;
                        src = lit(src, if u2 > 0.0 { shade(l, dx, dy, inv_r, u2) } else { l.1 });
                    }
                    if src.w > 0.0 || MODE == 1 {
                        blend_pixel::<MODE>(&mut row[x as usize], src, fade(zrow[x as usize], p.depth), keep);
                    }
                }
            }
        } else if p.kind == Kind::Ribbon {
            let area = crate::ribbon::Area { x0, x1, rows, y_base, w };
            crate::ribbon::blend::<MODE>(band, z, p, area, tex, &fade, keep);
        } else if p.kind == Kind::Round && p.a == p.b {
            let bounds = (px0, px1, py0, py1, y_base);
            if plain {
                blend_splat::<MODE, true>(band, z, p, bounds, w, paint);
            } else {
                blend_splat::<MODE, false>(band, z, p, bounds, w, paint);
            }
        } else if p.kind == Kind::Round {
            // Capsules (trails, streaks): the same coverage as `coverage`, with the divisions
            // hoisted out of the pixel loop.
            let ab = p.b - p.a;
            let inv_len2 = 1.0 / ab.length_squared();
            let inv_r2 = 1.0 / (p.r * p.r);
            for y in py0..py1 {
                let row = &mut band[(y * w) as usize..((y + 1) * w) as usize];
                let zrow = &z[(y * w) as usize..((y + 1) * w) as usize];
                let qy = (y + y_base) as f32 + 0.5 - p.a.y;
                for x in px0..px1 {
                    let q = Vec2::new(x as f32 + 0.5 - p.a.x, qy);
                    let t = (q.dot(ab) * inv_len2).clamp(0.0, 1.0);
                    let u = 1.0 - (q - ab * t).length_squared() * inv_r2;
                    let prop = zrow[x as usize];
                    if u > 0.0 && prop > p.depth {
                        blend_pixel::<MODE>(
                            &mut row[x as usize],
                            p.color,
                            falloff.fast_weight(u) * fade(prop, p.depth),
                            keep,
                        );
                    }
                }
            }
        } else {
            for y in py0..py1 {
                let row = &mut band[(y * w) as usize..((y + 1) * w) as usize];
                let zrow = &z[(y * w) as usize..((y + 1) * w) as usize];
                for x in px0..px1 {
                    let cov = coverage(p, Vec2::new(x as f32 + 0.5, (y + y_base) as f32 + 0.5));
                    if cov > 0.0 && zrow[x as usize] > p.depth {
                        blend_pixel::<MODE>(&mut row[x as usize], p.color, cov, keep);
                    }
                }
            }
        }
    }
}

/// Round splats (a disc of radius `p.r` at `p.a`): the falloff's weight times the soft fade,
/// lit when the paint has a light, hidden where a prop is nearer. `PLAIN` (the quadratic
/// falloff, no soft depth, no light: the common case) compiles to the bare loop, weight u².
#[inline(always)]
fn blend_splat<const MODE: u8, const PLAIN: bool>(
    band: &mut [Vec4],
    z: &[f32],
    p: &Prim,
    (px0, px1, py0, py1, y_base): (u32, u32, u32, u32, u32),
    w: u32,
    paint: &Paint<'_>,
) {
    let inv_r2 = 1.0 / (p.r * p.r);
    let inv_r = 1.0 / p.r;
    let inv_soft = inv_soft(paint.soft);
    for y in py0..py1 {
        let row = &mut band[(y * w) as usize..((y + 1) * w) as usize];
        let zrow = &z[(y * w) as usize..((y + 1) * w) as usize];
        let dy = (y + y_base) as f32 + 0.5 - p.a.y;
        let dy2 = dy * dy;
        for x in px0..px1 {
            let dx = x as f32 + 0.5 - p.a.x;
            let u = 1.0 - (dx * dx + dy2) * inv_r2;
            let prop = zrow[x as usize];
            if u <= 0.0 || prop <= p.depth {
                continue;
            }
            if PLAIN {
                blend_pixel::<MODE>(&mut row[x as usize], p.color, u * u, paint.keep);
            } else {
                let color = match paint.light {
                    Some(l) => lit(p.color, shade(l, dx, dy, inv_r, u)),
                    None => p.color,
                };
                let fade = soft_fade(prop, p.depth, inv_soft);
                blend_pixel::<MODE>(&mut row[x as usize], color, paint.falloff.fast_weight(u) * fade, paint.keep);
            }
        }
    }
}
