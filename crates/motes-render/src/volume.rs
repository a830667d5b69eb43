//! Volumes (lecture 000: "render these particles volumetrically"): the particles of a volume
//! layer splatted into a grid as density with a colour or a temperature, then every pixel's
//! ray marched through the grid front to back with Beer–Lambert absorption and emission, so a
//! fire's samples become flames and its smoke a medium that thickens as it cools.
//!
//! A particle of alpha a and radius r adds a·(15/16r)·(1 − (d/r)²)² of density (per metre) at
//! distance d from its centre: the optical depth through the centre of a lone particle is
//! `absorption`·a and, in colour light, the light through it `emission`·a·colour, as a splat of
//! the same alpha would show. The medium is one for the whole frame, its rays ending at the
//! props' depth; the blend composites it at its depth among the other particles (each pixel's
//! medium has the depth its effect is centred at: particles nearer than that are drawn over
//! it, the others under it).

use crate::camera::View;
#[cfg(test)]
use crate::image::Image;
use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// Where a volume's light comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeLight {
    /// Each particle's colour (linear, may exceed 1) is the light it emits per unit of density:
    /// glowing gas, or, with absorption, smoke lit evenly (thick smoke takes the particles'
    /// colour times emission over absorption).
    Color,
    /// A black body (fire): a particle's temperature falls from `hot` at birth to `cold` at the
    /// end of its life (its normalised age; a particle without a lifetime is hot). The medium
    /// emits the black body's colour at its mean temperature T with radiance (T/hot)⁴ (the
    /// Stefan–Boltzmann law), times `emission`; the part of it that has cooled, 1 − (T − cold) /
    /// (hot − cold), absorbs as smoke of colour `smoke`. The change from flame to smoke follows
    /// the temperature, with no line at a height.
    Blackbody {
        /// Temperature at birth, kelvin. Default 2000.
        hot: f32,
        /// Temperature at the end of life, kelvin. Default 700.
        cold: f32,
        /// The colour thick smoke takes (the light it scatters), linear RGB. Default dark grey.
        smoke: Vec3,
    },
}

/// How particles drawn as [`crate::Style::Volume`] become a medium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume {
    /// Voxels along the longest side of the volume particles' bounds. Default 128.
    pub resolution: u32,
    /// Optical depth through a lone particle's centre per unit of its alpha (the smoke's
    /// darkness). Default 1.
    pub absorption: f32,
    /// Multiplier on the light the medium emits. Default 1.
    pub emission: f32,
    /// Where the light comes from. Default [`VolumeLight::Color`].
    pub light: VolumeLight,
    /// The march's step, voxels. Default 0.75.
    pub step: f32,
    /// Coloured transparency: how much of each channel's optical depth the medium does not
    /// have, linear RGB in [0, 1]. Black (the default) absorbs every channel alike; (1, 0.5, 0)
    /// lets red through untouched, absorbs green with half the depth and blue with all of it,
    /// so the light behind turns orange, as through tinted glass.
    pub transmit: Vec3,
}

impl Default for Volume {
    fn default() -> Self {
        Volume {
            resolution: 128,
            absorption: 1.0,
            emission: 1.0,
            light: VolumeLight::Color,
            step: 0.75,
            transmit: Vec3::ZERO,
        }
    }
}

impl VolumeLight {
    /// The black-body light with its defaults.
    #[must_use]
    pub fn blackbody() -> Self {
        VolumeLight::Blackbody { hot: 2000.0, cold: 700.0, smoke: Vec3::splat(0.05) }
    }
}

/// One particle as the volume sees it: centre, radius (metres), alpha, and the value it
/// carries (colour and 1, or temperature, 0, 0 and 1).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Item {
    pub(crate) c: Vec3,
    pub(crate) r: f32,
    pub(crate) a: f32,
    pub(crate) value: Vec4,
}

/// Buffers kept from frame to frame.
#[derive(Default, Debug)]
pub(crate) struct VolumeScratch {
    pub(crate) items: Vec<Item>,
    /// Per voxel: the density-weighted value, then the medium (emitted light, extinction).
    medium: Vec<Vec4>,
    bricks: Vec<bool>,
    /// The items of each z slab, in store order: slab k's are `slab_items[slab_start[k]..
    /// slab_start[k + 1]]`.
    slab_start: Vec<usize>,
    slab_items: Vec<u32>,
    /// The light reaching every second voxel (self-shadowing).
    shadow: Vec<f32>,
    /// The marched medium, per pixel.
    pub(crate) layer: Vec<Marched>,
}

/// The most voxel updates one frame's splatting makes (about a tenth of a second).
const SPLAT_BUDGET: f64 = 6.4e7;

/// The most voxels a grid has (16 bytes each: 256 MiB).
const MAX_VOXELS: f64 = 16_777_216.0;

/// The most steps one ray takes (a grid of 512 voxels across, marched at its finest step).
const MAX_STEPS: usize = 16_384;

/// Voxel layers per slab of the parallel splat.
const SLAB: usize = 4;

/// Voxels per side of a brick, the unit of empty-space skipping.
const BRICK: usize = 8;

/// The grid built from the items: where it is and how fine.
#[derive(Clone, Copy, Debug)]
struct Grid {
    lo: Vec3,
    /// Voxel side, metres.
    h: f32,
    n: [usize; 3],
    nb: [usize; 3],
}

impl Grid {
    fn index(&self, x: usize, y: usize, z: usize) -> usize {
        (z * self.n[1] + y) * self.n[0] + x
    }

    fn hi(&self) -> Vec3 {
        self.lo + Vec3::new(self.n[0] as f32, self.n[1] as f32, self.n[2] as f32) * self.h
    }
}

/// A particle's kernel radius on a grid of voxel side `h`: at least 1.5 voxels, so that the
/// kernel's sum over voxels is its integral.
fn reach(r: f32, h: f32) -> f32 {
    r.max(1.5 * h)
}

/// Splats the items into a grid, turns it into a medium (light emitted per metre, extinction
/// per metre) and marches every pixel's ray through it, stopping at the depths in `zbuf`.
/// With a `light` (toward it, world space; the ambient share) and colour light, the medium is
/// lit by it through its own shadow.
///
/// The marched medium is left in [`VolumeScratch::layer`], one [`Marched`] per pixel of an image
/// `width` wide, for the blend to composite at its depth among the other particles; `false`
/// when there is no medium.
pub(crate) fn prepare(
    scratch: &mut VolumeScratch,
    v: &Volume,
    light: Option<(Vec3, f32)>,
    view: &View,
    zbuf: &[f32],
    width: usize,
) -> bool {
    let Some(grid) = splat(scratch, v) else {
        scratch.layer.clear();
        return false;
    };
    if let (Some((toward, ambient)), VolumeLight::Color) = (light, v.light) {
        shade(&grid, &mut scratch.medium, &mut scratch.shadow, toward, ambient);
    }
    march_layer(&grid, &scratch.medium, &scratch.bricks, v, view, zbuf, width, &mut scratch.layer);
    true
}

/// Stage: self-shadowing. The light reaching each voxel, e^(−τ) with τ the optical depth from it
/// toward the light (marched in steps of two voxels, on a grid of every second voxel, so a
/// sixteenth of the work of a full one), scales the light it emits: ambient + (1 − ambient)·e^(−τ).
/// Smoke lit from one side is bright there and dark on the other.
fn shade(g: &Grid, medium: &mut [Vec4], shadow: &mut Vec<f32>, toward: Vec3, ambient: f32) {
    let dir = toward.normalize_or(Vec3::Y);
    let ambient = if ambient.is_nan() { 0.0 } else { ambient.clamp(0.0, 1.0) };
    let c = g.n.map(|k| k.div_ceil(2));
    shadow.clear();
    shadow.par_extend((0..c[0] * c[1] * c[2]).into_par_iter().map(|i| {
        let (x, y, z) = (2 * (i % c[0]), 2 * ((i / c[0]) % c[1]), 2 * (i / (c[0] * c[1])));
        // A point is read by the voxels one either side of it: it is skipped only when all of
        // them are empty (else an empty point at a cloud's edge would light its dark side).
        let near = |v: usize, n: usize| v.saturating_sub(1)..(v + 2).min(n);
        let empty = near(z, g.n[2])
            .all(|z| near(y, g.n[1]).all(|y| near(x, g.n[0]).all(|x| medium[g.index(x, y, z)] == Vec4::ZERO)));
        if empty {
            return 1.0;
        }
        let start = Vec3::new(x as f32, y as f32, z as f32);
        let top = Vec3::new((g.n[0] - 1) as f32, (g.n[1] - 1) as f32, (g.n[2] - 1) as f32);
        let mut tau = 0.0f32;
        for k in 0.. {
            let q = start + dir * (2.0 * k as f32 + 1.0);
            if q.cmplt(Vec3::ZERO).any() || q.cmpgt(top).any() {
                break;
            }
            tau += trilinear(g, medium, q).w * 2.0 * g.h;
            if tau > 9.0 {
                break;
            }
        }
        (-tau).exp()
    }));
    let shadow = &*shadow;
    let plane = g.n[0] * g.n[1];
    medium.par_chunks_mut(plane).enumerate().for_each(|(z, layer)| {
        for (j, m) in layer.iter_mut().enumerate() {
            if m.w > 0.0 || m.truncate() != Vec3::ZERO {
                let (x, y) = (j % g.n[0], j / g.n[0]);
                let lit = coarse_lookup(shadow, c, Vec3::new(x as f32, y as f32, z as f32) * 0.5);
                *m = (m.truncate() * (ambient + (1.0 - ambient) * lit)).extend(m.w);
            }
        }
    });
}

/// Stage: the grid's bounds from the items, the items splatted into it (z slabs in parallel,
/// each summing its own items in store order: the same bits whatever the thread count), the
/// sums turned into the medium, and the bricks that hold any of it marked.
fn splat(scratch: &mut VolumeScratch, v: &Volume) -> Option<Grid> {
    let items = &scratch.items;
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for it in items {
        let (a, b) = (it.c - Vec3::splat(it.r), it.c + Vec3::splat(it.r));
        // An item whose bounds overflow is left out, not the whole volume.
        if a.is_finite() && b.is_finite() {
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let extent = hi - lo;
    let res = v.resolution.clamp(4, 512) as f32;
    // Voxels touched, Σ (2r/h)³, kept under a budget: many large particles (smoke puffs metres
    // across) coarsen the grid rather than hang the frame. And the grid itself at most
    // MAX_VOXELS, whatever the resolution and the bounds' shape.
    let cubes: f64 = items.iter().map(|it| f64::from(2.0 * it.r).powi(3)).filter(|c| c.is_finite()).sum();
    let h = capped(extent, (extent.max_element() / res).max((cubes / SPLAT_BUDGET).cbrt() as f32).max(1e-6));
    if !h.is_finite() {
        return None;
    }
    // Room for the widened kernels and a voxel for the trilinear lookups.
    let pad = Vec3::splat(2.5 * h);
    let (lo, hi) = (lo - pad, hi + pad);
    let n = ((hi - lo) / h).ceil();
    let n = [n.x as usize, n.y as usize, n.z as usize].map(|k| k.max(3));
    let nb = n.map(|k| k.div_ceil(BRICK));
    let grid = Grid { lo, h, n, nb };
    let total = n[0] * n[1] * n[2];
    // Each item into the z slabs its kernel reaches, in store order (a counting sort).
    let slabs = n[2].div_ceil(SLAB);
    let reach_of = |it: &Item| {
        let c = (it.c.z - lo.z) / h - 0.5;
        let r = reach(it.r, h) / h;
        let a = ((c - r).ceil().max(0.0) as usize).min(n[2] - 1) / SLAB;
        let b = ((c + r).floor().max(0.0) as usize).min(n[2] - 1) / SLAB;
        a..=b
    };
    scratch.slab_start.clear();
    scratch.slab_start.resize(slabs + 1, 0);
    for it in items.iter().filter(|it| it.c.is_finite()) {
        for k in reach_of(it) {
            scratch.slab_start[k + 1] += 1;
        }
    }
    for k in 0..slabs {
        scratch.slab_start[k + 1] += scratch.slab_start[k];
    }
    scratch.slab_items.clear();
    scratch.slab_items.resize(scratch.slab_start[slabs], 0);
    let mut next = scratch.slab_start.clone();
    for (i, it) in items.iter().enumerate().filter(|(_, it)| it.c.is_finite()) {
        for k in reach_of(it) {
            scratch.slab_items[next[k]] = i as u32;
            next[k] += 1;
        }
    }
    scratch.medium.clear();
    scratch.medium.resize(total, Vec4::ZERO);
    let (starts, order) = (&scratch.slab_start, &scratch.slab_items);
    scratch.medium.par_chunks_mut(n[0] * n[1] * SLAB).enumerate().for_each(|(k, slab)| {
        let (z0, z1) = (SLAB * k, (SLAB * k + SLAB).min(n[2]));
        for &i in &order[starts[k]..starts[k + 1]] {
            splat_one(&grid, &items[i as usize], z0, z1, slab);
        }
    });
    let emission = v.emission;
    let absorption = v.absorption;
    scratch.medium.par_iter_mut().for_each(|m| *m = medium_of(*m, v.light, emission, absorption));
    // A brick is marked when a lookup from a sample in it can read a voxel with medium: the
    // samples of brick b read voxels b·B to (b + 1)·B in each axis (the last is the next
    // brick's first). Bricks in parallel, each scanning its voxels.
    let medium = &scratch.medium;
    scratch.bricks.clear();
    scratch.bricks.par_extend((0..nb[0] * nb[1] * nb[2]).into_par_iter().map(|b| {
        let (bx, by, bz) = (b % nb[0], (b / nb[0]) % nb[1], b / (nb[0] * nb[1]));
        let span = |b: usize, n: usize| b * BRICK..((b + 1) * BRICK + 1).min(n);
        span(bz, n[2])
            .any(|z| span(by, n[1]).any(|y| span(bx, n[0]).any(|x| medium[grid.index(x, y, z)] != Vec4::ZERO)))
    }));
    Some(grid)
}

/// The voxel side `h`, or, when a grid over `extent` (plus its padding) would hold more than
/// [`MAX_VOXELS`] at that side, the smallest side that keeps it within them.
fn capped(extent: Vec3, h: f32) -> f32 {
    let count = |h: f32| {
        let k = extent / h + Vec3::splat(6.0);
        f64::from(k.x) * f64::from(k.y) * f64::from(k.z)
    };
    if count(h) <= MAX_VOXELS {
        return h;
    }
    // count falls as h grows: bisect between h (too many) and a side with few.
    let (mut a, mut b) = (h, extent.max_element().max(h) / 4.0);
    while count(b) > MAX_VOXELS {
        b *= 2.0;
    }
    for _ in 0..40 {
        let m = 0.5 * (a + b);
        if count(m) > MAX_VOXELS { a = m } else { b = m }
    }
    b
}

/// Adds one item's kernel to the voxels of z in `z0..z1` (the slab `out`).
fn splat_one(g: &Grid, it: &Item, z0: usize, z1: usize, out: &mut [Vec4]) {
    let r = reach(it.r, g.h);
    // Mass kept when the kernel is widened: amplitude a·(15/16)·r²/reach³.
    let amp = it.a * (15.0 / 16.0) * it.r * it.r / (r * r * r);
    if amp <= 0.0 || !amp.is_finite() {
        return;
    }
    // Voxel centres are at lo + (i + ½)h.
    let c = (it.c - g.lo) / g.h - Vec3::splat(0.5);
    let rv = r / g.h;
    let range = |c: f32, n: usize, lo: usize, hi: usize| {
        let a = ((c - rv).ceil().max(0.0) as usize).max(lo);
        let b = ((c + rv).floor().max(-1.0) + 1.0).min(n as f32) as usize;
        (a, b.min(hi))
    };
    let (za, zb) = range(c.z, g.n[2], z0, z1);
    let (ya, yb) = range(c.y, g.n[1], 0, g.n[1]);
    let (xa, xb) = range(c.x, g.n[0], 0, g.n[0]);
    let inv = 1.0 / (rv * rv);
    for z in za..zb {
        let dz = z as f32 - c.z;
        for y in ya..yb {
            let dy = y as f32 - c.y;
            let dyz = dy * dy + dz * dz;
            let row = ((z - z0) * g.n[1] + y) * g.n[0];
            for x in xa..xb {
                let dx = x as f32 - c.x;
                let u = 1.0 - (dx * dx + dyz) * inv;
                if u > 0.0 {
                    out[row + x] += it.value * (amp * u * u);
                }
            }
        }
    }
}

/// A voxel's medium from its sums (value × density, density): emitted light per metre in xyz,
/// extinction per metre in w.
fn medium_of(acc: Vec4, light: VolumeLight, emission: f32, absorption: f32) -> Vec4 {
    let rho = acc.w;
    if rho <= 0.0 {
        return Vec4::ZERO;
    }
    match light {
        VolumeLight::Color => (acc.truncate() * emission).extend(absorption * rho),
        VolumeLight::Blackbody { hot, cold, smoke } => {
            let t = acc.x / rho;
            let span = (hot - cold).abs().max(1e-3);
            let flame = ((t - cold.min(hot)) / span).clamp(0.0, 1.0);
            let power = (t / hot.max(1.0)).powi(4);
            let sigma = absorption * rho * (1.0 - flame);
            let glow = crate::blackbody::chromaticity_fast(t) * (emission * rho * power);
            (glow + smoke * sigma).extend(sigma)
        }
    }
}

/// The interval of the ray `o + t·d` inside the box `lo..hi`, clipped to t ≥ 0.
fn slab(o: Vec3, d: Vec3, lo: Vec3, hi: Vec3) -> (f32, f32) {
    let inv = Vec3::select(d.abs().cmplt(Vec3::splat(1e-12)), Vec3::splat(1e12) * d.signum(), d.recip());
    let (a, b) = ((lo - o) * inv, (hi - o) * inv);
    let (near, far) = (a.min(b), a.max(b));
    (near.max_element().max(0.0), far.min_element())
}

/// Stage: every pixel's ray marched front to back through the medium, its light and
/// transmittance composited over what is drawn. Rows in parallel; each pixel alone.
/// The march composited straight over `img` (for the tests).
#[cfg(test)]
fn march(g: &Grid, medium: &[Vec4], bricks: &[bool], v: &Volume, view: &View, img: &mut Image, zbuf: &[f32]) {
    let mut layer = Vec::new();
    march_layer(g, medium, bricks, v, view, zbuf, img.width as usize, &mut layer);
    for (px, m) in img.pixels.iter_mut().zip(&layer) {
        m.over(px);
    }
}

/// Stage: every pixel's ray marched front to back through the medium, into `out`: the light
/// it gathers, the share of what is behind that passes, and where along the ray that happens.
/// Rows in parallel; each pixel alone.
#[allow(clippy::too_many_arguments)]
fn march_layer(
    g: &Grid,
    medium: &[Vec4],
    bricks: &[bool],
    v: &Volume,
    view: &View,
    zbuf: &[f32],
    width: usize,
    out: &mut Vec<Marched>,
) {
    out.clear();
    out.resize(zbuf.len(), Marched::CLEAR);
    let (lo, hi) = (g.lo, g.hi());
    let dt = v.step.clamp(0.05, 4.0) * g.h;
    let forward = view.forward();
    // Per channel, the share of the optical depth that counts (1 without a tint).
    let absorb = (Vec3::ONE - v.transmit).clamp(Vec3::ZERO, Vec3::ONE);
    let tinted = absorb != Vec3::ONE;
    out.par_chunks_mut(width).zip(zbuf.par_chunks(width)).enumerate().for_each(|(y, (row, zrow))| {
        for (x, px) in row.iter_mut().enumerate() {
            let (o, d) = view.ray(x as f32 + 0.5, y as f32 + 0.5);
            let (ta, mut tb) = slab(o, d, lo, hi);
            let prop = zrow[x];
            if prop.is_finite() {
                tb = tb.min((prop - view.depth(o)) / d.dot(forward).max(1e-6));
            }
            if tb.partial_cmp(&ta) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            // Interleaved gradient noise (Jimenez 2014) shifts each pixel's samples within a
            // step, so slices of the grid show as fine noise rather than bands.
            let jitter = (52.982_918 * (0.067_110_56 * x as f32 + 0.005_837_15 * y as f32).fract()).fract();
            // Steps counted from the entry point, in whole numbers: a march whose step is tiny
            // beside its distance from the camera still ends.
            let entry = o + d * ta;
            let length = tb - ta;
            // The last step, k = steps − 1, reaches (k + jitter)·dt ≥ length.
            let steps = (((length / dt - jitter).ceil().max(0.0) as usize) + 1).min(MAX_STEPS);
            let (mut light, mut tr) = (Vec3::ZERO, Vec3::ONE);
            // The depth the medium's effect is centred at: each step's share of it (light
            // gathered, light behind taken away) weighting the step's view depth.
            let (depth0, cos) = (view.depth(entry), d.dot(forward));
            let (mut weight, mut weighted_depth) = (0.0f32, 0.0f32);
            let mut k = 0usize;
            while k < steps {
                // Step k covers [(k − 1 + jitter)·dt, (k + jitter)·dt] of the ray past the entry,
                // clipped to the grid.
                let (s0, s1) = (((k as f32 - 1.0 + jitter) * dt).max(0.0), ((k as f32 + jitter) * dt).min(length));
                k += 1;
                let seg = s1 - s0;
                if seg <= 0.0 {
                    continue;
                }
                let q = (entry + d * (0.5 * (s0 + s1)) - lo) / g.h - Vec3::splat(0.5);
                let cell = q.floor().max(Vec3::ZERO);
                let (bx, by, bz) = (cell.x as usize / BRICK, cell.y as usize / BRICK, cell.z as usize / BRICK);
                let b = (bz.min(g.nb[2] - 1) * g.nb[1] + by.min(g.nb[1] - 1)) * g.nb[0] + bx.min(g.nb[0] - 1);
                if !bricks[b] {
                    // Skip to the first step whose sample (its middle) is past where the ray
                    // leaves this brick's samples (a little before, against rounding).
                    let blo = lo + (Vec3::new(bx as f32, by as f32, bz as f32) * BRICK as f32 + Vec3::splat(0.5)) * g.h;
                    let exit = slab(entry, d, blo, blo + Vec3::splat(BRICK as f32 * g.h)).1 - 1e-3 * dt;
                    let first = ((exit / dt - jitter + 0.5).ceil()).max(0.0);
                    if first.is_finite() && first as usize > k {
                        k = (first as usize).min(steps);
                    }
                    continue;
                }
                let m = trilinear(g, medium, q);
                let sigma = m.w;
                let tau = sigma * seg;
                if tau > 1e-5 {
                    // The light emitted within the step and the share of what is behind that
                    // passes it, exact for a medium constant over the step: S·(1 − e^(−τ))/σ
                    // and e^(−τ), per channel when tinted (a channel that is not absorbed
                    // passes whole and gathers S·Δ).
                    let (pass, gain) = if tinted {
                        // 1 − e^(−τₖ) as −expm1(−τₖ), exact for the faintest absorption; a
                        // channel whose depth is negligible gathers S·Δ.
                        let t = absorb * tau;
                        let lost = Vec3::new(-(-t.x).exp_m1(), -(-t.y).exp_m1(), -(-t.z).exp_m1());
                        let absorbed = t.cmpgt(Vec3::splat(1e-7));
                        (Vec3::ONE - lost, Vec3::select(absorbed, lost / (absorb * sigma), Vec3::splat(seg)))
                    } else {
                        let lost = -(-tau).exp_m1();
                        (Vec3::splat(1.0 - lost), Vec3::splat(lost / sigma))
                    };
                    let added = m.truncate() * tr * gain;
                    let w = added.max_element() + (tr - tr * pass).max_element();
                    light += added;
                    tr *= pass;
                    weight += w;
                    weighted_depth += w * (depth0 + 0.5 * (s0 + s1) * cos);
                    if tr.max_element() < 1e-3 {
                        break;
                    }
                } else {
                    let added = m.truncate() * tr * seg;
                    let w = added.max_element();
                    light += added;
                    weight += w;
                    weighted_depth += w * (depth0 + 0.5 * (s0 + s1) * cos);
                }
            }
            if tr != Vec3::ONE || light != Vec3::ZERO {
                let depth = if weight > 0.0 { weighted_depth / weight } else { f32::INFINITY };
                *px = Marched { light, tr, depth };
            }
        }
    });
}

/// One pixel's marched medium: the light it adds, the share of what is behind it that passes
/// (per channel), and the view depth its effect is centred at (∞ where there is none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Marched {
    pub(crate) light: Vec3,
    pub(crate) tr: Vec3,
    pub(crate) depth: f32,
}

impl Marched {
    /// No medium.
    pub(crate) const CLEAR: Marched = Marched { light: Vec3::ZERO, tr: Vec3::ONE, depth: f32::INFINITY };

    /// Composites the medium over `px` (premultiplied linear RGBA).
    #[inline]
    pub(crate) fn over(&self, px: &mut Vec4) {
        if self.tr == Vec3::ONE && self.light == Vec3::ZERO {
            return;
        }
        let mean = (self.tr.x + self.tr.y + self.tr.z) / 3.0;
        let alpha = (1.0 - mean * (1.0 - px.w) + self.light.max_element()).min(1.0);
        *px = (self.light + px.truncate() * self.tr).extend(alpha);
    }
}

/// A coarse grid of `c` cells (the light reaching every second voxel) at cell coordinate `q`,
/// trilinear.
fn coarse_lookup(v: &[f32], c: [usize; 3], q: Vec3) -> f32 {
    let at = |x: usize, y: usize, z: usize| v[(z.min(c[2] - 1) * c[1] + y.min(c[1] - 1)) * c[0] + x.min(c[0] - 1)];
    let (x, y, z) = (q.x as usize, q.y as usize, q.z as usize);
    let f = q - Vec3::new(x as f32, y as f32, z as f32);
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let plane =
        |z: usize| lerp(lerp(at(x, y, z), at(x + 1, y, z), f.x), lerp(at(x, y + 1, z), at(x + 1, y + 1, z), f.x), f.y);
    lerp(plane(z), plane(z + 1), f.z)
}

/// The medium at grid coordinate `q` (voxel centres at integers), trilinear.
#[inline]
fn trilinear(g: &Grid, medium: &[Vec4], q: Vec3) -> Vec4 {
    let max = Vec3::new((g.n[0] - 1) as f32, (g.n[1] - 1) as f32, (g.n[2] - 1) as f32);
    let q = q.clamp(Vec3::ZERO, max);
    let (x, y, z) = ((q.x as usize).min(g.n[0] - 2), (q.y as usize).min(g.n[1] - 2), (q.z as usize).min(g.n[2] - 2));
    let f = q - Vec3::new(x as f32, y as f32, z as f32);
    let (sx, sy) = (1, g.n[0]);
    let sz = g.n[0] * g.n[1];
    let i = g.index(x, y, z);
    let lerp = |a: Vec4, b: Vec4, t: f32| a + (b - a) * t;
    let c00 = lerp(medium[i], medium[i + sx], f.x);
    let c10 = lerp(medium[i + sy], medium[i + sy + sx], f.x);
    let c01 = lerp(medium[i + sz], medium[i + sz + sx], f.x);
    let c11 = lerp(medium[i + sz + sy], medium[i + sz + sy + sx], f.x);
    lerp(lerp(c00, c10, f.y), lerp(c01, c11, f.y), f.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(c: Vec3, r: f32, a: f32) -> Item {
        Item { c, r, a, value: Vec4::new(1.0, 1.0, 1.0, 1.0) }
    }

    /// The kernel is widened on coarse grids without changing its mass: the summed density
    /// times the voxel volume is a·(2π/7)·r² at every resolution.
    #[test]
    fn splatting_keeps_the_mass_at_every_resolution() {
        for (r, res) in [(0.2, 16), (0.2, 64), (0.2, 200), (0.01, 16), (0.01, 64)] {
            let mut s = VolumeScratch {
                items: vec![one(Vec3::new(0.1, 0.2, 0.3), r, 0.5), one(Vec3::new(1.1, 0.2, 0.3), 0.2, 0.5)],
                ..VolumeScratch::default()
            };
            let v = Volume { resolution: res, ..Volume::default() };
            let g = splat(&mut s, &v).unwrap();
            let mass: f64 = s.medium.iter().map(|m| f64::from(m.w)).sum::<f64>() * f64::from(g.h).powi(3);
            let want = 0.5 * (2.0 * std::f64::consts::PI / 7.0) * (f64::from(r).powi(2) + 0.04);
            assert!((mass - want).abs() < 0.03 * want, "r {r}, resolution {res}: {mass} against {want}");
        }
    }

    /// Through a lone particle's centre the optical depth is absorption × alpha.
    #[test]
    fn the_optical_depth_through_a_lone_particle_is_its_alpha() {
        let mut s = VolumeScratch { items: vec![one(Vec3::ZERO, 0.5, 0.8)], ..VolumeScratch::default() };
        let v = Volume { resolution: 160, absorption: 2.0, ..Volume::default() };
        let g = splat(&mut s, &v).unwrap();
        let n = 4000;
        let tau: f32 = (0..n)
            .map(|k| {
                let x = -0.6 + 1.2 * (k as f32 + 0.5) / n as f32;
                trilinear(&g, &s.medium, (Vec3::new(x, 0.0, 0.0) - g.lo) / g.h - Vec3::splat(0.5)).w * 1.2 / n as f32
            })
            .sum();
        assert!((tau - 1.6).abs() < 0.02, "{tau}");
    }

    fn uniform_grid(m: Vec4) -> (Grid, Vec<Vec4>, Vec<bool>) {
        let g = Grid { lo: Vec3::splat(-1.0), h: 0.1, n: [20, 20, 20], nb: [3, 3, 3] };
        (g, vec![m; 8000], vec![true; 27])
    }

    fn march_centre(g: &Grid, medium: &[Vec4], bricks: &[bool], v: &Volume, behind: Vec4) -> Vec4 {
        let cam = crate::Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            projection: crate::Projection::Orthographic { height: 0.5 },
            ..crate::Camera::default()
        };
        let view = cam.view(0.0, 4, 4);
        let mut img = Image::default();
        img.fill(4, 4, behind);
        march(g, medium, bricks, v, &view, &mut img, &[f32::INFINITY; 16]);
        img.pixels[5]
    }

    /// Beer–Lambert: a uniform medium of extinction σ over a path of length L lets e^(−σL) of
    /// the light behind through and adds S(1 − e^(−σL))/σ of its own; without extinction, S·L.
    #[test]
    fn a_uniform_medium_follows_beer_lambert() {
        let v = Volume::default();
        for sigma in [0.0, 0.5, 2.0, 8.0] {
            let (g, m, b) = uniform_grid(Vec4::new(0.3, 0.2, 0.1, sigma));
            let got = march_centre(&g, &m, &b, &v, Vec4::new(1.0, 1.0, 1.0, 1.0));
            // The march covers the whole box (2 m); the clamped lookups hold the edge values.
            let path = 2.0f32;
            let tr = (-sigma * path).exp();
            let own = if sigma > 0.0 { 0.3 * (1.0 - tr) / sigma } else { 0.3 * path };
            assert!((got.x - (own + tr)).abs() < 2e-3, "σ {sigma}: {} against {}", got.x, own + tr);
        }
    }

    /// Ten thousand particles each as large as the whole cloud: the grid coarsens so that the
    /// voxels their kernels reach stay near the budget, and the mass is kept.
    #[test]
    fn many_large_particles_coarsen_the_grid_instead_of_hanging() {
        let mut rng = motes::rng::Stream::new(1, 2);
        let items = (0..10_000).map(|_| one(Vec3::new(rng.unit(), rng.unit(), rng.unit()) * 3.0, 3.0, 0.1)).collect();
        let mut s = VolumeScratch { items, ..VolumeScratch::default() };
        let v = Volume { resolution: 512, ..Volume::default() };
        let g = splat(&mut s, &v).unwrap();
        assert!(g.h > 9.0 / 512.0 * 4.0, "the grid coarsened: h = {}", g.h);
        // The voxels within each kernel's reach, counted on the grid it got.
        let touched: f64 = s
            .items
            .iter()
            .map(|it| {
                let rv = f64::from(reach(it.r, g.h) / g.h);
                4.0 / 3.0 * std::f64::consts::PI * rv.powi(3)
            })
            .sum();
        assert!(touched < 1.5 * SPLAT_BUDGET, "{touched} voxel updates");
        let mass: f64 = s.medium.iter().map(|m| f64::from(m.w)).sum::<f64>() * f64::from(g.h).powi(3);
        let want = 10_000.0 * 0.1 * (2.0 * std::f64::consts::PI / 7.0) * 9.0;
        assert!((mass - want).abs() < 0.03 * want, "{mass} against {want}");
    }

    /// However long and thin the bounds, the grid holds at most MAX_VOXELS.
    #[test]
    fn the_grid_never_exceeds_its_voxel_cap() {
        let items = vec![one(Vec3::ZERO, 0.5, 0.5), one(Vec3::new(40.0, 40.0, 40.0), 0.5, 0.5)];
        let mut s = VolumeScratch { items, ..VolumeScratch::default() };
        let g = splat(&mut s, &Volume { resolution: 512, ..Volume::default() }).unwrap();
        assert!(s.medium.len() as f64 <= MAX_VOXELS && g.n.iter().all(|&k| k >= 3), "{:?}", g.n);
    }

    /// A ray from 100 m through a tenth-of-a-millimetre cloud (its step below the float spacing
    /// of distances there: counting in distance it never ends) ends, and sees the cloud.
    #[test]
    fn a_tiny_cloud_far_away_is_marched_in_finite_time() {
        let items = vec![one(Vec3::ZERO, 1e-4, 0.9)];
        let mut s = VolumeScratch { items, ..VolumeScratch::default() };
        let v = Volume { absorption: 4.0, ..Volume::default() };
        let g = splat(&mut s, &v).unwrap();
        let cam = crate::Camera {
            eye: Vec3::new(0.0, 0.0, 100.0),
            target: Vec3::ZERO,
            projection: crate::Projection::Orthographic { height: 1e-3 },
            ..crate::Camera::default()
        };
        let view = cam.view(0.0, 8, 8);
        let mut img = Image::default();
        img.fill(8, 8, Vec4::ONE);
        march(&g, &s.medium, &s.bricks, &v, &view, &mut img, &[f32::INFINITY; 64]);
        assert!(img.pixels.iter().any(|p| p.x < 0.95), "{:?}", img.pixels[27]);
    }

    /// Self-shadowing in a uniform medium lit along +x: the light reaching a voxel is
    /// e^(−σ·d), d its distance to the medium's lit face, within a step of the march.
    #[test]
    fn the_light_through_a_uniform_medium_falls_exponentially() {
        let sigma = 0.8;
        let (g, mut m, _) = uniform_grid(Vec4::new(1.0, 1.0, 1.0, sigma));
        let mut shadow = Vec::new();
        shade(&g, &mut m, &mut shadow, Vec3::X, 0.0);
        for x in [0usize, 4, 10, 16] {
            let got = m[g.index(x, 8, 8)].x;
            // From voxel x the march samples voxels x + 1, x + 3, ... up to the last, 19.
            let d = (19 - x) as f32 * g.h;
            let want = (-sigma * d).exp();
            assert!((got - want).abs() < (sigma * 2.0 * g.h) * want + 1e-3, "x {x}: {got} against {want}");
        }
        assert!(m[g.index(16, 8, 8)].x > 2.0 * m[g.index(0, 8, 8)].x);
    }

    /// Empty bricks are skipped without changing what the ray sees.
    #[test]
    fn skipping_empty_bricks_changes_nothing() {
        let mut s = VolumeScratch {
            items: vec![one(Vec3::new(-1.0, 0.0, 0.0), 0.2, 0.9), one(Vec3::new(1.0, 0.05, 0.0), 0.2, 0.9)],
            ..VolumeScratch::default()
        };
        let v = Volume { resolution: 96, ..Volume::default() };
        let g = splat(&mut s, &v).unwrap();
        assert!(s.bricks.iter().any(|b| !b), "some bricks are empty");
        let cam = crate::Camera { eye: Vec3::new(0.0, 3.0, 0.5), target: Vec3::ZERO, ..crate::Camera::default() };
        let view = cam.view(0.0, 48, 32);
        let mut a = Image::default();
        a.fill(48, 32, Vec4::new(0.2, 0.2, 0.2, 1.0));
        let mut b = a.clone();
        let z = vec![f32::INFINITY; 48 * 32];
        march(&g, &s.medium, &s.bricks, &v, &view, &mut a, &z);
        let all = vec![true; s.bricks.len()];
        march(&g, &s.medium, &all, &v, &view, &mut b, &z);
        for (p, q) in a.pixels.iter().zip(&b.pixels) {
            assert!((*p - *q).abs().max_element() < 1e-5, "{p} {q}");
        }
        assert!(a.pixels.iter().any(|p| p.x > 0.25), "the particles are seen");
    }

    /// Black-body light: hot glows yellow-white and does not absorb, cool absorbs as smoke and
    /// glows faintly red.
    #[test]
    fn hot_glows_and_cool_is_smoke() {
        let light = VolumeLight::blackbody();
        let hot = medium_of(Vec4::new(2000.0, 0.0, 0.0, 1.0), light, 1.0, 1.0);
        let cool = medium_of(Vec4::new(800.0, 0.0, 0.0, 1.0), light, 1.0, 1.0);
        assert_eq!(hot.w, 0.0);
        // 2000 K in linear sRGB is (1, 0.25, 0.006) normalised: orange, yellow once exposed.
        assert!(hot.x > hot.y && hot.y > 20.0 * hot.z && hot.y > 0.2 * hot.x, "{hot}");
        assert!(cool.w > 0.9 && cool.x < 0.2 && cool.x > 2.0 * cool.y, "{cool}");
    }
}
