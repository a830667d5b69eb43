//! Primitives binned into screen tiles, and each tile's depth order.
//!
//! Binning is a counting sort done chunk by chunk in parallel: every chunk of primitives (a
//! fixed size, so the result does not depend on the thread count) sorts its own by tile, and a
//! tile's list is its slices from every chunk in chunk order, which is store order. Alpha
//! blending then sorts each tile's list by depth, far first, on its own (a few hundred
//! primitives, in cache) instead of the whole frame's at once; ties keep store order.

use crate::render::{Kind, Prim, TILE};
use glam::Vec2;
use rayon::prelude::*;

/// Primitives per binning chunk (at most 2¹⁴, the place field of a tile's sort keys).
const CHUNK: usize = 16_384;
const _: () = assert!(CHUNK <= 1 << 14);

/// The frame's primitives binned by tile.
#[derive(Default, Debug)]
pub(crate) struct Bins {
    chunks: Vec<ChunkBins>,
    ntiles: usize,
}

/// One chunk's primitives in tile order: tile t's are `prims[at[t]..at[t + 1]]`.
#[derive(Default, Debug)]
struct ChunkBins {
    prims: Vec<Prim>,
    at: Vec<u32>,
    next: Vec<u32>,
}

/// A tile's list, gathered in depth order (reused from tile to tile).
#[derive(Default, Debug)]
pub(crate) struct TileScratch {
    keys: Vec<u64>,
    pub(crate) ordered: Vec<Prim>,
    /// With a volume: the primitives in front of it, moved out of `ordered` (which keeps
    /// those behind), both in depth order.
    pub(crate) front: Vec<Prim>,
}

impl TileScratch {
    /// Moves the primitives `in_front` says are in front of the medium from `ordered` to
    /// `front`, keeping the order of both.
    pub(crate) fn split_front(&mut self, in_front: impl Fn(&Prim) -> bool) {
        self.front.clear();
        let front = &mut self.front;
        self.ordered.retain(|p| {
            let f = in_front(p);
            if f {
                front.push(*p);
            }
            !f
        });
    }
}

impl Bins {
    /// Bins `prims` into the tiles of a `w`×`h` image.
    pub(crate) fn build(&mut self, prims: &[Prim], w: u32, h: u32) {
        let (tiles_x, tiles_y) = (w.div_ceil(TILE), h.div_ceil(TILE));
        self.ntiles = (tiles_x * tiles_y) as usize;
        let ntiles = self.ntiles;
        self.chunks.resize_with(prims.len().div_ceil(CHUNK), ChunkBins::default);
        prims.par_chunks(CHUNK).zip(self.chunks.par_iter_mut()).for_each(|(src, c)| {
            c.at.clear();
            c.at.resize(ntiles + 1, 0);
            for p in src {
                for t in tiles_of(p, w, h, tiles_x, tiles_y) {
                    c.at[t as usize + 1] += 1;
                }
            }
            for t in 0..ntiles {
                c.at[t + 1] += c.at[t];
            }
            c.next.clear();
            c.next.extend_from_slice(&c.at[..ntiles]);
            c.prims.clear();
            c.prims.resize(c.at[ntiles] as usize, crate::render::HIDDEN);
            for p in src {
                for t in tiles_of(p, w, h, tiles_x, tiles_y) {
                    let slot = &mut c.next[t as usize];
                    c.prims[*slot as usize] = *p;
                    *slot += 1;
                }
            }
        });
    }

    /// Gathers tile `t`'s primitives into `s.ordered`: in store order, or with `sorted` far
    /// first (ties in store order).
    pub(crate) fn tile(&self, t: usize, sorted: bool, s: &mut TileScratch) {
        s.ordered.clear();
        if t >= self.ntiles {
            return;
        }
        let slice = |c: &ChunkBins| (c.at[t] as usize, c.at[t + 1] as usize);
        if !sorted {
            for c in &self.chunks {
                let (a, b) = slice(c);
                s.ordered.extend_from_slice(&c.prims[a..b]);
            }
            return;
        }
        // Keys: depth far first, then chunk and place in it (store order), so the primitives
        // are copied once, straight into depth order. A chunk holds a primitive at most once
        // per tile: a place fits in 14 bits.
        s.keys.clear();
        for (k, c) in self.chunks.iter().enumerate() {
            let (a, b) = slice(c);
            s.keys.extend(
                c.prims[a..b]
                    .iter()
                    .enumerate()
                    .map(|(j, p)| (u64::from(far_first_key(p.depth)) << 32) | ((k as u64) << 14) | j as u64),
            );
        }
        s.keys.sort_unstable();
        s.ordered.extend(s.keys.iter().map(|&key| {
            let c = &self.chunks[((key & 0xffff_ffff) >> 14) as usize];
            c.prims[c.at[t] as usize + (key & 0x3fff) as usize]
        }));
    }
}

/// The tiles a primitive's bounding box touches, row by row.
pub(crate) fn tiles_of(p: &Prim, w: u32, h: u32, tiles_x: u32, tiles_y: u32) -> impl Iterator<Item = u32> {
    // A turned sprite reaches √2 of its half-side from the centre.
    let reach = match p.kind {
        Kind::Sprite => p.r * 1.4143,
        // A mitre reaches up to twice the half-width past the ends; the soft edge a pixel.
        Kind::Ribbon => 2.0 * p.r.max(p.r1) + 1.0,
        _ => p.r,
    };
    let (lo, hi) = (p.a.min(p.b) - Vec2::splat(reach), p.a.max(p.b) + Vec2::splat(reach));
    let visible = p.r >= 0.0 && !(hi.x < 0.0 || hi.y < 0.0 || lo.x >= w as f32 || lo.y >= h as f32);
    let (tx0, ty0) = ((lo.x.max(0.0) as u32) / TILE, (lo.y.max(0.0) as u32) / TILE);
    let (tx1, ty1) =
        (((hi.x.max(0.0) as u32) / TILE).min(tiles_x - 1), ((hi.y.max(0.0) as u32) / TILE).min(tiles_y - 1));
    let (ty0, ty1) = if visible { (ty0, ty1 + 1) } else { (0, 0) };
    (ty0..ty1).flat_map(move |ty| (tx0..=tx1).map(move |tx| ty * tiles_x + tx))
}

/// A key that sorts far depths first as unsigned integers.
pub(crate) fn far_first_key(depth: f32) -> u32 {
    // Positive floats order like their bits; flip so that larger depths come first. (Not
    // `max(0.0)`, which may keep −0.0, whose bits sort it farthest of all.)
    !(if depth > 0.0 { depth } else { 0.0 }).to_bits()
}
