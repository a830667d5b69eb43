//! Drawing particles: projection, the back-to-front sort, binning into screen tiles, and the
//! blend of each tile in parallel.
//!
//! Every particle becomes a capsule on screen — a segment with a radius (a round splat is a
//! capsule of zero length; a spark is stretched along its screen velocity; a trail is a chain of
//! capsules through its position history). Capsules are sorted by view depth across the whole
//! scene, far first, then blended in that order, tile by tile, in linear light.

use crate::camera::{Camera, View};
use crate::image::{Image, ToneMap};
use glam::{Vec2, Vec4};
use motes::Particles;
use rayon::prelude::*;

/// How each particle is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// A square of `pixels` pixels, fully covered.
    Point {
        /// Side in pixels. Default 1.
        pixels: f32,
    },
    /// A round splat whose alpha falls off towards the rim (the particle's size is its diameter).
    Splat,
    /// A splat stretched along its velocity: the streak covers `factor` seconds of motion.
    Stretched {
        /// Seconds of motion the streak spans. Default 0.05.
        factor: f32,
    },
    /// A splat with a trail through the particle's position history, fading with age.
    Trail,
}

/// How a particle's colour meets what is behind it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Blend {
    /// Premultiplied "over", sorted back to front.
    Alpha,
    /// Added light (fire, sparks); order does not matter, no sort.
    Additive,
    /// Opaque: the nearest covering particle wins (drawn back to front).
    Opaque,
}

/// What to draw and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Width in pixels. Default 640.
    pub width: u32,
    /// Height in pixels. Default 360.
    pub height: u32,
    /// Background colour, linear RGBA. Default near-black.
    pub background: Vec4,
    /// Particle style. Default [`Style::Splat`].
    pub style: Style,
    /// Blend mode. Default [`Blend::Alpha`].
    pub blend: Blend,
    /// Multiplier on every particle's size. Default 1.
    pub size_scale: f32,
    /// Smallest splat radius in pixels, so far particles stay visible. Default 0.7.
    pub min_radius_px: f32,
    /// Sort transparent particles back to front (turn off only to see why it matters).
    /// Default true.
    pub sort: bool,
    /// Tone mapping on output. Default [`ToneMap::Clamp`].
    pub tone: ToneMap,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            width: 640,
            height: 360,
            background: Vec4::new(0.01, 0.012, 0.02, 1.0),
            style: Style::Splat,
            blend: Blend::Alpha,
            size_scale: 1.0,
            min_radius_px: 0.7,
            sort: true,
            tone: ToneMap::Clamp,
        }
    }
}

/// One thing to draw: a capsule from `a` to `b` with radius `r` (pixels) and a premultiplied
/// colour, at view depth `depth`.
#[derive(Clone, Copy, Debug)]
struct Prim {
    a: Vec2,
    b: Vec2,
    r: f32,
    color: Vec4,
    depth: f32,
    square: bool,
}

const EMPTY: Prim = Prim { a: Vec2::ZERO, b: Vec2::ZERO, r: 0.0, color: Vec4::ZERO, depth: 0.0, square: false };

/// Screen tiles are this many pixels square.
const TILE: u32 = 32;

/// Timings of one frame, seconds.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// Projecting particles to screen primitives.
    pub project: f64,
    /// Sorting by depth.
    pub sort: f64,
    /// Binning primitives into tiles.
    pub bin: f64,
    /// Blending, all tiles.
    pub blend: f64,
}

/// Draws `particles` seen by `camera` at time `t`.
#[must_use]
pub fn render(particles: &Particles, camera: &Camera, t: f32, s: &RenderSettings) -> Image {
    render_timed(particles, camera, t, s).0
}

/// [`render`], with the time each phase took.
#[must_use]
pub fn render_timed(particles: &Particles, camera: &Camera, t: f32, s: &RenderSettings) -> (Image, Timings) {
    let mut tm = Timings::default();
    let clock = std::time::Instant::now();
    let view = camera.view(t, s.width, s.height);
    let prims = project(particles, &view, s);
    tm.project = clock.elapsed().as_secs_f64();

    let clock = std::time::Instant::now();
    // Draw order: far first. Keys are (depth, index) packed in a u64, so the unstable parallel
    // sort is still deterministic (no two keys are equal) and equal depths keep store order.
    let mut order: Vec<u64> = (0..prims.len() as u64)
        .into_par_iter()
        .map(|k| {
            let key = if s.sort && s.blend != Blend::Additive { far_first_key(prims[k as usize].depth) } else { 0 };
            ((key as u64) << 32) | k
        })
        .collect();
    let prims: Vec<Prim> = if s.sort && s.blend != Blend::Additive {
        order.par_sort_unstable();
        // Gather once into draw order, so binning and blending read memory in sequence.
        order.par_iter().map(|&o| prims[(o & 0xFFFF_FFFF) as usize]).collect()
    } else {
        prims
    };
    tm.sort = clock.elapsed().as_secs_f64();

    let clock = std::time::Instant::now();
    let tiles_x = s.width.div_ceil(TILE);
    let tiles_y = s.height.div_ceil(TILE);
    // A counting sort by tile that keeps draw order inside each tile: every tile's copies lie
    // together, so blending reads memory in sequence.
    let ntiles = (tiles_x * tiles_y) as usize;
    let tile_range = |p: &Prim| -> Option<(u32, u32, u32, u32)> {
        let (lo, hi) = (p.a.min(p.b) - Vec2::splat(p.r), p.a.max(p.b) + Vec2::splat(p.r));
        if hi.x < 0.0 || hi.y < 0.0 || lo.x >= s.width as f32 || lo.y >= s.height as f32 {
            return None;
        }
        let tx0 = (lo.x.max(0.0) as u32) / TILE;
        let ty0 = (lo.y.max(0.0) as u32) / TILE;
        let tx1 = ((hi.x as u32) / TILE).min(tiles_x - 1);
        let ty1 = ((hi.y as u32) / TILE).min(tiles_y - 1);
        Some((tx0, ty0, tx1, ty1))
    };
    let mut start = vec![0usize; ntiles + 1];
    for p in &prims {
        if let Some((tx0, ty0, tx1, ty1)) = tile_range(p) {
            for ty in ty0..=ty1 {
                for tx in tx0..=tx1 {
                    start[(ty * tiles_x + tx) as usize + 1] += 1;
                }
            }
        }
    }
    for t in 0..ntiles {
        start[t + 1] += start[t];
    }
    let mut next = start.clone();
    let mut binned = vec![EMPTY; start[ntiles]];
    for p in &prims {
        if let Some((tx0, ty0, tx1, ty1)) = tile_range(p) {
            for ty in ty0..=ty1 {
                for tx in tx0..=tx1 {
                    let t = (ty * tiles_x + tx) as usize;
                    binned[next[t]] = *p;
                    next[t] += 1;
                }
            }
        }
    }
    drop(prims);
    tm.bin = clock.elapsed().as_secs_f64();

    let clock = std::time::Instant::now();
    let mut img = Image::filled(s.width, s.height, s.background);
    let rows: Vec<&mut [Vec4]> = img.pixels.chunks_mut((s.width * TILE) as usize).collect();
    rows.into_par_iter().enumerate().for_each(|(ty, band)| {
        for tx in 0..tiles_x {
            let t = (ty as u32 * tiles_x + tx) as usize;
            blend_tile(band, tx, ty as u32, &binned[start[t]..start[t + 1]], s);
        }
    });
    tm.blend = clock.elapsed().as_secs_f64();
    (img, tm)
}

/// A key that sorts far depths first as unsigned integers.
fn far_first_key(depth: f32) -> u32 {
    // Positive floats order like their bits; flip so that larger depths come first.
    !depth.max(0.0).to_bits()
}

fn project(p: &Particles, view: &View, s: &RenderSettings) -> Vec<Prim> {
    let history = p.history_len().unwrap_or(0);
    if s.style == Style::Trail {
        // Several primitives per particle.
        return (0..p.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let mut out = Vec::new();
                prims_of(p, i, view, s, history, &mut out);
                out
            })
            .collect();
    }
    // One primitive per particle: built in chunks, no allocation per particle.
    let chunks: Vec<Vec<Prim>> = (0..p.len())
        .into_par_iter()
        .chunks(8192)
        .map(|idx| {
            let mut out = Vec::with_capacity(idx.len());
            for i in idx {
                prims_of(p, i, view, s, history, &mut out);
            }
            out
        })
        .collect();
    chunks.concat()
}

fn prims_of(p: &Particles, i: usize, view: &View, s: &RenderSettings, history: usize, out: &mut Vec<Prim>) {
    let Some(c) = view.project(p.positions()[i]) else { return };
    let col = p.colors()[i];
    let color = Vec4::new(col.x * col.w, col.y * col.w, col.z * col.w, col.w);
    let r = (0.5 * p.sizes()[i] * s.size_scale * c.px_per_m).max(s.min_radius_px);
    let here = Vec2::new(c.x, c.y);
    match s.style {
        Style::Point { pixels } => {
            out.push(Prim { a: here, b: here, r: 0.5 * pixels.max(1.0), color, depth: c.depth, square: true })
        }
        Style::Splat => out.push(Prim { a: here, b: here, r, color, depth: c.depth, square: false }),
        Style::Stretched { factor } => {
            let tail = p.positions()[i] - p.velocities()[i] * factor;
            let b = view.project(tail).map_or(here, |t| Vec2::new(t.x, t.y));
            out.push(Prim { a: here, b, r, color, depth: c.depth, square: false });
        }
        Style::Trail => {
            out.push(Prim { a: here, b: here, r, color, depth: c.depth, square: false });
            let mut prev = (here, c.depth);
            for (j, h) in p.history(i).enumerate().skip(1) {
                let Some(q) = view.project(h) else { break };
                let fade = 1.0 - j as f32 / history as f32;
                let pt = Vec2::new(q.x, q.y);
                out.push(Prim {
                    a: prev.0,
                    b: pt,
                    r: r * (0.4 + 0.6 * fade),
                    color: color * (0.6 * fade),
                    depth: 0.5 * (prev.1 + q.depth),
                    square: false,
                });
                prev = (pt, q.depth);
            }
        }
    }
}

/// Coverage in [0, 1] of pixel centre `q` by capsule `p`.
#[inline]
fn coverage(p: &Prim, q: Vec2) -> f32 {
    if p.square {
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

fn blend_tile(band: &mut [Vec4], tx: u32, ty: u32, list: &[Prim], s: &RenderSettings) {
    let w = s.width;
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
        let round = !p.square && p.a == p.b;
        let inv_r2 = 1.0 / (p.r * p.r);
        for y in py0..py1 {
            let row = &mut band[(y * w) as usize..((y + 1) * w) as usize];
            let dy = (y + y_base) as f32 + 0.5 - p.a.y;
            for x in px0..px1 {
                let cov = if round {
                    // The common case, inline: (1 − (d/r)²)² inside the disc.
                    let dx = x as f32 + 0.5 - p.a.x;
                    let u = 1.0 - (dx * dx + dy * dy) * inv_r2;
                    if u > 0.0 { u * u } else { 0.0 }
                } else {
                    coverage(p, Vec2::new(x as f32 + 0.5, (y + y_base) as f32 + 0.5))
                };
                if cov <= 0.0 {
                    continue;
                }
                let dst = &mut row[x as usize];
                match s.blend {
                    Blend::Alpha => {
                        let src = p.color * cov;
                        *dst = src + *dst * (1.0 - src.w);
                    }
                    Blend::Additive => {
                        let add = p.color.truncate() * cov;
                        *dst += add.extend(0.0);
                    }
                    Blend::Opaque => {
                        if cov >= 0.25 {
                            let a = p.color.w.max(1e-6);
                            *dst = (p.color.truncate() / a).extend(1.0);
                        }
                    }
                }
            }
        }
    }
}

/// A convenience for tests and tools: the pixel at `(x, y)`.
#[must_use]
pub fn pixel(img: &Image, x: u32, y: u32) -> Vec4 {
    img.pixels[(y * img.width + x) as usize]
}

/// Mean absolute difference per channel between two equally sized 8-bit images, and the
/// largest single difference.
#[must_use]
pub fn difference(a: &[u8], b: &[u8]) -> (f64, u8) {
    let mut sum = 0u64;
    let mut worst = 0u8;
    for (x, y) in a.iter().zip(b) {
        let d = x.abs_diff(*y);
        sum += d as u64;
        worst = worst.max(d);
    }
    (sum as f64 / a.len().max(1) as f64, worst)
}
