//! Drawing particles: projection, then the frame's stages — binning into screen tiles and each
//! tile's back-to-front sort (`bins.rs`), the volume's march (`volume.rs`), the blend of each
//! tile in parallel (`blend.rs`) and the post-process (`bloom.rs`).
//!
//! Every particle becomes a capsule on screen — a segment with a radius (a round splat is a
//! capsule of zero length; a spark is stretched along its screen velocity; a trail is a chain of
//! capsules through its position history). In each tile the capsules are sorted by view depth,
//! far first, across every layer of the scene, then blended in that order in linear light.

use crate::blend::blend_tile;
use crate::camera::{Camera, View};
use crate::image::{Image, ToneMap};
use crate::paint::{Flipbook, Light, SplatFalloff};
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
    /// A ribbon: a strip through the particle's position history facing the camera, as wide as
    /// the particle at its head and `taper` of that at its tail, its alpha falling to 0 there;
    /// with a texture, u runs along it (0 at the head, 1 at the tail) and v across it.
    Ribbon {
        /// The width at the tail over the width at the head. Default 0.25.
        taper: f32,
    },
    /// Blobby objects: every particle a metaball of radius `size`, ray cast (lecture 000).
    Metaballs(crate::metaballs::BlobMode),
    /// The settings' texture on a square of the particle's size, turned by its rotation and
    /// tinted by its colour (a spark, a leaf, a smiley face).
    Sprite,
    /// Part of a medium: the particle splatted into a grid of density with its colour or
    /// temperature, ray marched with absorption and emission ([`crate::Volume`]).
    Volume,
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
#[derive(Clone, Debug, PartialEq)]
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
    /// The texture of [`Style::Sprite`]; without one, sprites are plain squares. Default none.
    pub texture: Option<std::sync::Arc<crate::image::Texture>>,
    /// How much a particle's colour tints its sprite's texture, in [0, 1]: 0 the texture's own
    /// colours (the particle's alpha still fades it), 1 the texture times the colour (Xcode's
    /// colour blend factor). Default 1.
    pub color_blend: f32,
    /// Layers with looks of their own: a particle is drawn as the first layer whose scope holds
    /// its tag says, else as the settings above. All layers merge into one back-to-front order.
    /// Default none.
    pub layers: Vec<Layer>,
    /// Glow added to the linear HDR frame before tone mapping ([`crate::Bloom`]). Default none.
    pub bloom: Option<crate::bloom::Bloom>,
    /// How round splats fall off to their rim. Default [`SplatFalloff::Quadratic`].
    pub falloff: SplatFalloff,
    /// Soft particles: within this many metres of view depth in front of a prop, a particle's
    /// alpha fades to 0 where it meets the prop, so smoke does not cut a hard line into the
    /// ground. 0 (the default) is a hard depth test.
    pub soft: f32,
    /// The sprite texture as a sheet of frames. Default none.
    pub flipbook: Option<Flipbook>,
    /// Motion blur: round splats are smeared over the last `motion_blur` seconds of their
    /// motion (the shutter), their light spread along the streak. 0 (the default) is none.
    pub motion_blur: f32,
    /// Lit particles: round splats and sprites shaded as spheres (the normal from the disc) by
    /// a directional light. Default none (unlit, their colour as it is).
    pub light: Option<Light>,
    /// Coloured transparency of alpha-blended particles, linear RGB in [0, 1]: per channel,
    /// the share of the light behind an opaque particle that still passes it. Black (the
    /// default) is plain alpha; (1, 0.5, 0) over white shows through an opaque black disc as
    /// orange, as tinted glass would.
    pub transmit: glam::Vec3,
    /// How the particles drawn as [`Style::Volume`] become a medium. Default
    /// [`crate::Volume::default`].
    pub volume: crate::volume::Volume,
}

/// How one layer's particles (a set of emitters) are drawn: its own style, blend, size and
/// texture. Layers take [`Blend::Alpha`] or [`Blend::Additive`]; a metaball style is the
/// settings' alone.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// The particles of the layer.
    pub scope: motes::Scope,
    /// Their style.
    pub style: Style,
    /// Their blend.
    pub blend: Blend,
    /// Multiplier on their sizes.
    pub size_scale: f32,
    /// Their sprites' texture; default the settings'.
    pub texture: Option<std::sync::Arc<crate::image::Texture>>,
    /// How much their colours tint their sprites (see [`RenderSettings::color_blend`]).
    pub color_blend: f32,
    /// How their splats fall off to the rim.
    pub falloff: SplatFalloff,
    /// Their soft-particle depth, metres (see [`RenderSettings::soft`]).
    pub soft: f32,
    /// Their sprite texture as a sheet of frames; default the settings'.
    pub flipbook: Option<Flipbook>,
    /// Their coloured transparency (see [`RenderSettings::transmit`]).
    pub transmit: glam::Vec3,
}

/// What a particle is drawn with: its layer's, or the settings'.
#[derive(Clone, Copy)]
struct Look {
    style: Style,
    size_scale: f32,
    /// 0 alpha, 1 additive, 2 opaque (the settings' own blend: layers are alpha or additive).
    mode: u8,
    /// 0: the settings' texture; k: layer k − 1's.
    tex: u8,
}

impl RenderSettings {
    /// The look of a particle of tag `tag`.
    fn look(&self, tag: u32) -> Look {
        let mode = |b: Blend| match b {
            Blend::Alpha => 0,
            Blend::Additive => 1,
            Blend::Opaque => 2,
        };
        match self.layers.iter().position(|l| l.scope.contains(tag)) {
            Some(k) => {
                let l = &self.layers[k];
                Look { style: l.style, size_scale: l.size_scale, mode: mode(l.blend), tex: (k + 1).min(255) as u8 }
            }
            None => Look { style: self.style, size_scale: self.size_scale, mode: mode(self.blend), tex: 0 },
        }
    }

    /// The texture of primitives that name `tex` (see [`Look::tex`]).
    pub(crate) fn texture_of(&self, tex: u8) -> Option<&crate::image::Texture> {
        match tex {
            0 => self.texture.as_deref(),
            k => self.layers.get(k as usize - 1).and_then(|l| l.texture.as_deref()).or(self.texture.as_deref()),
        }
    }

    /// The colour blend factor of primitives that name `tex` (see [`Look::tex`]).
    pub(crate) fn color_blend_of(&self, tex: u8) -> f32 {
        match tex {
            0 => self.color_blend,
            k => self.layers.get(k as usize - 1).map_or(self.color_blend, |l| l.color_blend),
        }
    }

    /// The flipbook of primitives that name `tex` (see [`Look::tex`]).
    pub(crate) fn flipbook_of(&self, tex: u8) -> Option<Flipbook> {
        match tex {
            0 => self.flipbook,
            k => self.layers.get(k as usize - 1).and_then(|l| l.flipbook).or(self.flipbook),
        }
    }

    /// The coloured transparency of primitives that name `tex` (see [`Look::tex`]).
    pub(crate) fn transmit_of(&self, tex: u8) -> glam::Vec3 {
        match tex {
            0 => self.transmit,
            k => self.layers.get(k as usize - 1).map_or(self.transmit, |l| l.transmit),
        }
    }

    /// The falloff and soft depth of primitives that name `tex` (see [`Look::tex`]).
    pub(crate) fn edge_of(&self, tex: u8) -> (SplatFalloff, f32) {
        match tex {
            0 => (self.falloff, self.soft),
            k => self.layers.get(k as usize - 1).map_or((self.falloff, self.soft), |l| (l.falloff, l.soft)),
        }
    }

    /// Whether every particle is drawn with added light (no sort needed).
    fn all_additive(&self) -> bool {
        self.blend == Blend::Additive && self.layers.iter().all(|l| l.blend == Blend::Additive)
    }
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
            texture: None,
            color_blend: 1.0,
            layers: Vec::new(),
            bloom: None,
            falloff: SplatFalloff::Quadratic,
            soft: 0.0,
            flipbook: None,
            motion_blur: 0.0,
            light: None,
            transmit: glam::Vec3::ZERO,
            volume: crate::volume::Volume::default(),
        }
    }
}

/// One thing to draw: a capsule from `a` to `b` with radius `r` (pixels) and a premultiplied
/// colour, at view depth `depth`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prim {
    pub(crate) a: Vec2,
    pub(crate) b: Vec2,
    pub(crate) r: f32,
    pub(crate) color: Vec4,
    pub(crate) depth: f32,
    /// Rotation of a sprite, radians.
    pub(crate) rot: f32,
    /// A sprite's flipbook frame position (index + fraction toward the next).
    pub(crate) frame: f32,
    pub(crate) kind: Kind,
    /// Its layer's blend (0 alpha, 1 additive, 2 opaque) and texture (see [`Look`]), where
    /// layers are.
    pub(crate) mode: u8,
    pub(crate) tex: u8,
    /// A ribbon segment's half-width at `b`, pixels (else unused).
    pub(crate) r1: f32,
    /// A ribbon segment's cuts at `a` and `b`: the directions (angles, radians) whose normal
    /// lines bound it there (its own direction for a square cut, the bisector at a mitre).
    pub(crate) cut_a: f32,
    pub(crate) cut_b: f32,
}

impl Prim {
    /// A round capsule from `a` to `b` (a disc when they are equal) of radius `r` pixels:
    /// every other field zero.
    pub(crate) fn capsule(a: Vec2, b: Vec2, r: f32, color: Vec4, depth: f32, mode: u8, tex: u8) -> Prim {
        Prim { a, b, r, color, depth, mode, tex, ..HIDDEN }
    }
}

/// What a primitive's footprint is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A disc or capsule with a soft rim.
    Round,
    /// A hard square (points).
    Square,
    /// A textured square, rotated.
    Sprite,
    /// A ribbon segment from `a` (half-width `r`, texture u `rot`) to `b` (half-width `r1`,
    /// texture u `frame`), cut square at both ends so that segments abut.
    Ribbon,
}

/// A primitive that draws nothing (behind the camera).
pub(crate) const HIDDEN: Prim = Prim {
    a: Vec2::ZERO,
    b: Vec2::ZERO,
    r: -1.0,
    color: Vec4::ZERO,
    depth: 0.0,
    rot: 0.0,
    frame: 0.0,
    kind: Kind::Round,
    mode: 0,
    tex: 0,
    r1: 0.0,
    cut_a: 0.0,
    cut_b: 0.0,
};

/// Screen tiles are this many pixels square.
pub(crate) const TILE: u32 = 32;

/// Timings of one frame, seconds.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timings {
    /// Projecting particles to screen primitives.
    pub project: f64,
    /// Binning primitives into tiles.
    pub bin: f64,
    /// Blending, all tiles, each first sorted by depth when alpha blending needs it.
    pub blend: f64,
    /// Splatting the volume particles into their grid and marching it.
    pub volume: f64,
    /// Post-processing (bloom).
    pub post: f64,
}

/// Draws `particles` seen by `camera` at time `t`.
#[must_use]
pub fn render(particles: &Particles, camera: &Camera, t: f32, s: &RenderSettings) -> Image {
    render_timed(particles, camera, t, s).0
}

/// [`render`], with the time each phase took.
#[must_use]
pub fn render_timed(particles: &Particles, camera: &Camera, t: f32, s: &RenderSettings) -> (Image, Timings) {
    let mut r = Renderer::default();
    let tm = r.draw(particles, camera, t, s);
    (r.image, tm)
}

/// A renderer that keeps its buffers from frame to frame (no allocation, no fresh pages, once
/// warm). [`render`] is the one-shot form.
#[derive(Default, Debug)]
pub struct Renderer {
    prims: Vec<Prim>,
    bins: crate::bins::Bins,
    /// Per band of tiles: its tile lists in depth order.
    tile_scratch: Vec<crate::bins::TileScratch>,
    zbuf: Vec<f32>,
    /// Per-chunk primitives of trails (several per particle).
    chunks: Vec<Vec<Prim>>,
    /// The last frame drawn.
    pub image: Image,
    bloom: crate::bloom::BloomScratch,
    volume: crate::volume::VolumeScratch,
    /// Tags (emitters) not to draw, culled by the caller (their bounds are out of view): their
    /// particles are skipped before projection, so they cost one look-up each. Default none.
    pub culled: Vec<bool>,
}

impl Renderer {
    /// Culls every emitter of `system` whose bounds are outside what `camera` sees at time `t`
    /// on an image `width`×`height`, for the next draws; `bounds` is reused storage. Returns how
    /// many emitters are culled.
    pub fn cull(
        &mut self,
        system: &motes::ParticleSystem,
        camera: &Camera,
        t: f32,
        (width, height): (u32, u32),
        bounds: &mut Vec<motes::Aabb>,
    ) -> usize {
        let seen = camera.view(t, width, height).frustum();
        system.emitter_bounds(bounds);
        self.culled.clear();
        self.culled.extend(bounds.iter().map(|b| !seen.intersects(b)));
        self.culled.iter().filter(|c| **c).count()
    }
}

impl Renderer {
    /// Draws a frame into [`Renderer::image`]; returns how long each phase took.
    pub fn draw(&mut self, particles: &Particles, camera: &Camera, t: f32, s: &RenderSettings) -> Timings {
        self.draw_with_props(particles, &[], camera, t, s)
    }

    /// [`Renderer::draw`] with opaque props drawn first into a depth buffer that hides the
    /// particles behind them.
    pub fn draw_with_props(
        &mut self,
        particles: &Particles,
        props: &[crate::raster::Prop],
        camera: &Camera,
        t: f32,
        s: &RenderSettings,
    ) -> Timings {
        let mut tm = Timings::default();
        let clock = std::time::Instant::now();
        let view = camera.view(t, s.width, s.height);
        if s.width == 0 || s.height == 0 {
            self.image.fill(s.width, s.height, s.background);
            return tm;
        }
        if let Style::Metaballs(mode) = s.style {
            self.image.fill(s.width, s.height, s.background);
            self.zbuf.clear();
            self.zbuf.resize((s.width * s.height) as usize, f32::INFINITY);
            crate::raster::draw_props(props, &view, &mut self.image, &mut self.zbuf);
            crate::metaballs::render_blobs(particles, &view, s.size_scale, mode, &mut self.image, &self.zbuf);
            tm.blend = clock.elapsed().as_secs_f64();
            self.post(s, &mut tm);
            return tm;
        }
        project(particles, &view, t, s, &self.culled, &mut self.prims, &mut self.chunks);
        let prims = &self.prims;
        tm.project = clock.elapsed().as_secs_f64();

        // Binning: a parallel counting sort by tile, in store order within each tile. The depth
        // order of alpha blending is each tile's own, sorted as the tile is blended (so the
        // sort's time is in `blend`); additive light needs none.
        let clock = std::time::Instant::now();
        let tiles_x = s.width.div_ceil(TILE);
        let sorted = s.sort && !s.all_additive();
        self.bins.build(prims, s.width, s.height);
        tm.bin = clock.elapsed().as_secs_f64();

        let clock = std::time::Instant::now();
        let img = &mut self.image;
        img.fill(s.width, s.height, s.background);
        self.zbuf.clear();
        self.zbuf.resize((s.width * s.height) as usize, f32::INFINITY);
        crate::raster::draw_props(props, &view, img, &mut self.zbuf);
        let bins = &self.bins;
        // The light in the view's frame, once per frame.
        let light = s.light.map(|l| {
            (
                view.direction_in_view(l.direction).normalize_or(glam::Vec3::Z),
                if l.ambient.is_nan() { 0.0 } else { l.ambient.clamp(0.0, 1.0) },
            )
        });
        // A volume is marched first (its rays end at the props), then composited into each
        // tile at its depth: after the particles behind it, before those in front.
        let volume_clock = std::time::Instant::now();
        let width = s.width as usize;
        let layer = if s.style == Style::Volume || s.layers.iter().any(|l| l.style == Style::Volume) {
            volume_items(particles, t, s, &self.culled, &mut self.volume.items);
            let toward = s.light.map(|l| (l.direction, l.ambient));
            crate::volume::prepare(&mut self.volume, &s.volume, toward, &view, &self.zbuf, width)
                .then_some(&self.volume.layer[..])
        } else {
            None
        };
        tm.volume = volume_clock.elapsed().as_secs_f64();
        let band_len = (s.width * TILE) as usize;
        let rows: Vec<(&mut [Vec4], &[f32])> =
            img.pixels.chunks_mut(band_len).zip(self.zbuf.chunks(band_len)).collect();
        self.tile_scratch.resize_with(rows.len(), Default::default);
        rows.into_par_iter().zip(self.tile_scratch.par_iter_mut()).enumerate().for_each(
            |(ty, ((band, zband), scratch))| {
                let band_rows = band.len() / width;
                let y0 = ty * TILE as usize;
                for tx in 0..tiles_x {
                    let t = (ty as u32 * tiles_x + tx) as usize;
                    bins.tile(t, sorted, scratch);
                    let Some(layer) = layer else {
                        blend_tile(band, zband, tx, ty as u32, &scratch.ordered, s, light);
                        continue;
                    };
                    // In front of the medium: nearer than its depth at the primitive's centre
                    // (the tile's nearest pixel to it).
                    let (x0, x1) = (tx as usize * TILE as usize, ((tx + 1) as usize * TILE as usize).min(width));
                    scratch.split_front(|p| {
                        let x = (p.a.x.max(0.0) as usize).clamp(x0, x1 - 1);
                        let y = (p.a.y.max(0.0) as usize).clamp(y0, y0 + band_rows - 1);
                        p.depth < layer[y * width + x].depth
                    });
                    blend_tile(band, zband, tx, ty as u32, &scratch.ordered, s, light);
                    for y in 0..band_rows {
                        let (row, marched) = (&mut band[y * width..(y + 1) * width], &layer[(y0 + y) * width..]);
                        for x in x0..x1 {
                            marched[x].over(&mut row[x]);
                        }
                    }
                    blend_tile(band, zband, tx, ty as u32, &scratch.front, s, light);
                }
            },
        );
        tm.blend = clock.elapsed().as_secs_f64() - tm.volume;
        self.post(s, &mut tm);
        tm
    }

    /// Stage: the frame's post-processing in linear HDR (bloom), before any tone map.
    fn post(&mut self, s: &RenderSettings, tm: &mut Timings) {
        let clock = std::time::Instant::now();
        if let Some(b) = &s.bloom {
            crate::bloom::apply(&mut self.image, b, &mut self.bloom);
        }
        tm.post = clock.elapsed().as_secs_f64();
    }
}

fn project(
    p: &Particles,
    view: &View,
    t: f32,
    s: &RenderSettings,
    culled: &[bool],
    out: &mut Vec<Prim>,
    chunks: &mut Vec<Vec<Prim>>,
) {
    let history = p.history_len().unwrap_or(0);
    let shown = |i: usize| culled.is_empty() || !culled.get(p.tags()[i] as usize).copied().unwrap_or(false);
    let many = |st: Style| matches!(st, Style::Trail | Style::Ribbon { .. });
    let trails = many(s.style) || s.layers.iter().any(|l| many(l.style));
    if trails || culled.iter().any(|c| *c) {
        // Several primitives per particle, or none for the culled: only what is drawn is
        // written (in store order, so the sort breaks ties as it would without culling).
        out.clear();
        // Per-chunk buffers kept from frame to frame (fresh pages every frame cost more than
        // the projection), then concatenated in chunk order.
        chunks.resize_with(p.len().div_ceil(8192), Vec::new);
        chunks.par_iter_mut().enumerate().for_each(|(c, v)| {
            v.clear();
            for i in (c * 8192..((c + 1) * 8192).min(p.len())).filter(|&i| shown(i)) {
                prims_of(p, i, view, t, s, history, v);
            }
        });
        out.reserve(chunks.iter().map(Vec::len).sum());
        for v in chunks.iter() {
            out.extend_from_slice(v);
        }
        return;
    }
    // One primitive per particle, written in place; particles behind the camera get a negative
    // radius and touch no tile.
    out.clear();
    out.resize(p.len(), HIDDEN);
    out.par_chunks_mut(8192).enumerate().for_each(|(c, chunk)| {
        let mut one = Vec::with_capacity(1);
        for (j, slot) in chunk.iter_mut().enumerate() {
            one.clear();
            if !shown(c * 8192 + j) {
                *slot = HIDDEN;
                continue;
            }
            prims_of(p, c * 8192 + j, view, t, s, history, &mut one);
            *slot = one.first().copied().unwrap_or(HIDDEN);
        }
    });
}

fn prims_of(p: &Particles, i: usize, view: &View, t: f32, s: &RenderSettings, history: usize, out: &mut Vec<Prim>) {
    let Some(c) = view.project(p.positions()[i]) else { return };
    let look = if s.layers.is_empty() {
        Look { style: s.style, size_scale: s.size_scale, mode: 0, tex: 0 }
    } else {
        s.look(p.tags()[i])
    };
    let col = p.colors()[i];
    let a = col.w.clamp(0.0, 1.0);
    let color = Vec4::new(col.x * a, col.y * a, col.z * a, a);
    let r = (0.5 * p.sizes()[i] * look.size_scale * c.px_per_m).max(s.min_radius_px);
    let here = Vec2::new(c.x, c.y);
    let (mode, tex) = (look.mode, look.tex);
    match look.style {
        Style::Point { pixels } => out.push(Prim {
            kind: Kind::Square,
            ..Prim::capsule(here, here, 0.5 * pixels.max(1.0), color, c.depth, mode, tex)
        }),
        Style::Splat if s.motion_blur > 0.0 => {
            // Motion blur: the splat smeared over the path of the shutter's interval, its light
            // spread along it (the quadratic profile's integral: πr²/3 for the disc, 16r/15 per
            // unit of length), so a fast particle is a faint streak, not a brighter one.
            let tail = p.positions()[i] - p.velocities()[i] * s.motion_blur;
            let b = view.project(tail).map_or(here, |t| Vec2::new(t.x, t.y));
            let len = (b - here).length();
            let disc = std::f32::consts::PI * r * r / 3.0;
            let color = color * (disc / (disc + 16.0 * r * len / 15.0));
            out.push(Prim::capsule(here, b, r, color, c.depth, mode, tex));
        }
        Style::Splat => out.push(Prim::capsule(here, here, r, color, c.depth, mode, tex)),
        Style::Stretched { factor } => {
            let tail = p.positions()[i] - p.velocities()[i] * factor;
            let b = view.project(tail).map_or(here, |t| Vec2::new(t.x, t.y));
            out.push(Prim::capsule(here, b, r, color, c.depth, mode, tex));
        }
        Style::Metaballs(_) | Style::Volume => {}
        Style::Sprite => out.push(Prim {
            rot: p.rotations()[i],
            frame: s.flipbook_of(tex).map_or(0.0, |f| f.position(t - p.births()[i], p.lifetimes()[i], p.ids()[i])),
            kind: Kind::Sprite,
            ..Prim::capsule(here, here, r, color, c.depth, mode, tex)
        }),
        Style::Ribbon { taper } => {
            let ends = crate::ribbon::Head { at: here, depth: c.depth, r, color, mode, tex };
            let world = 0.5 * p.sizes()[i] * look.size_scale;
            crate::ribbon::prims(p.history(i).skip(1), view, ends, world, taper, history, s.min_radius_px, out);
        }
        Style::Trail => {
            // Segments shorter than a pixel or so are merged into one capsule with the same
            // light: each segment's colour weighted by its footprint (πr² + 2rL), over the
            // merged footprint. The head's disc joins the first capsule when that is short;
            // long trails are drawn head and segment by segment.
            let head = Prim::capsule(here, here, r, color, c.depth, mode, tex);
            let mut head_pending = true;
            let mut run = TrailRun { start: (here, c.depth), end: (here, c.depth), ..TrailRun::default() };
            let flush = |run: &TrailRun, out: &mut Vec<Prim>, head_pending: &mut bool| {
                if std::mem::take(head_pending) {
                    if run.len <= 2.0 * MERGE_PX {
                        let mut merged = run.clone();
                        merged.light += color * footprint(r, 0.0);
                        merged.rsum += r;
                        merged.n += 1;
                        out.extend(merged.prim(mode, tex));
                        return;
                    }
                    out.push(head);
                }
                out.extend(run.prim(mode, tex));
            };
            for (j, h) in p.history(i).enumerate().skip(1) {
                let Some(q) = view.project(h) else { break };
                let fade = 1.0 - j as f32 / history as f32;
                let pt = Vec2::new(q.x, q.y);
                let (rj, lj) = (r * (0.4 + 0.6 * fade), (pt - run.end.0).length());
                run.light += color * (0.6 * fade) * footprint(rj, lj);
                run.len += lj;
                run.rsum += rj;
                run.n += 1;
                run.end = (pt, q.depth);
                if run.len >= MERGE_PX {
                    flush(&run, out, &mut head_pending);
                    run = TrailRun { start: run.end, end: run.end, ..TrailRun::default() };
                }
            }
            if run.n > 0 || head_pending {
                flush(&run, out, &mut head_pending);
            }
        }
    }
}

/// The particles drawn as [`Style::Volume`] (not culled), as the volume sees them: centre,
/// radius, alpha and the value they carry, in store order.
fn volume_items(p: &Particles, t: f32, s: &RenderSettings, culled: &[bool], out: &mut Vec<crate::volume::Item>) {
    let blackbody = match s.volume.light {
        crate::volume::VolumeLight::Blackbody { hot, cold, .. } => Some((hot, cold)),
        crate::volume::VolumeLight::Color => None,
    };
    out.clear();
    out.par_extend((0..p.len()).into_par_iter().filter_map(|i| {
        let tag = p.tags()[i];
        if culled.get(tag as usize).copied().unwrap_or(false) {
            return None;
        }
        let look = if s.layers.is_empty() {
            Look { style: s.style, size_scale: s.size_scale, mode: 0, tex: 0 }
        } else {
            s.look(tag)
        };
        if look.style != Style::Volume {
            return None;
        }
        let col = p.colors()[i];
        let value = match blackbody {
            Some((hot, cold)) => {
                let life = p.lifetimes()[i];
                let age =
                    if life.is_finite() && life > 0.0 { ((t - p.births()[i]) / life).clamp(0.0, 1.0) } else { 0.0 };
                glam::Vec4::new(hot + (cold - hot) * age, 0.0, 0.0, 1.0)
            }
            None => col.truncate().extend(1.0),
        };
        let item = crate::volume::Item {
            value,
            c: p.positions()[i],
            r: 0.5 * p.sizes()[i] * look.size_scale,
            a: col.w.clamp(0.0, 1.0),
        };
        // A NaN colour or birth would spread into every voxel it touches: such a particle is not drawn.
        (item.c.is_finite() && item.r.is_finite() && item.r > 0.0 && item.a > 0.0 && value.is_finite()).then_some(item)
    }));
}

/// Area of a capsule of radius `r` and length `len`, pixels².
fn footprint(r: f32, len: f32) -> f32 {
    std::f32::consts::PI * r * r + 2.0 * r * len
}

/// Consecutive trail segments being merged into one capsule.
#[derive(Clone, Default)]
struct TrailRun {
    start: (Vec2, f32),
    end: (Vec2, f32),
    /// Σ colour × footprint of the merged segments.
    light: Vec4,
    len: f32,
    rsum: f32,
    n: u32,
}

impl TrailRun {
    /// The merged capsule, with its layer's blend and texture.
    fn prim(&self, mode: u8, tex: u8) -> Option<Prim> {
        if self.n == 0 {
            return None;
        }
        let r = self.rsum / self.n as f32;
        Some(Prim::capsule(
            self.start.0,
            self.end.0,
            r,
            self.light / footprint(r, self.len).max(1e-12),
            0.5 * (self.start.1 + self.end.1),
            mode,
            tex,
        ))
    }
}

/// Trail segments are merged until they are at least this long, pixels.
pub(crate) const MERGE_PX: f32 = 1.5;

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
