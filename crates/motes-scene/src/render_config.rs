//! The scene's `[render]` table and `[[prop]]` meshes, checked into plain configuration for
//! the renderer (this crate does not depend on it).

use crate::checker::{Checker, span_of};
use crate::spec::*;
use motes::prelude::*;
use toml::Spanned;

/// The shape of a prop's mesh (metres; the mesh's axis is +Y).
#[derive(Clone, Debug, PartialEq)]
pub enum PropShape {
    /// The generic sphere of slices × stacks.
    Sphere {
        /// Radius.
        radius: f32,
        /// Slices around the axis. Default 24.
        slices: u32,
        /// Stacks pole to pole. Default 16.
        stacks: u32,
    },
    /// The tapered cylinder (taper 1 a cylinder, 0 a cone) standing on its base.
    Cylinder {
        /// Base radius.
        radius: f32,
        /// Height.
        height: f32,
        /// Top radius over base radius. Default 1.
        taper: f32,
        /// Slices around the axis. Default 24.
        slices: u32,
    },
    /// A torus about +Y.
    Torus {
        /// Radius of the centre circle.
        major: f32,
        /// Radius of the tube.
        minor: f32,
        /// Slices around the axis. Default 32.
        slices: u32,
        /// Stacks around the tube. Default 12.
        stacks: u32,
    },
    /// A triangle mesh from a file or built in (`builtin:house`), as loaded.
    Mesh(std::sync::Arc<motes::TriMesh>),
    /// A height field: the footprint centred on the prop's origin.
    HeightField(std::sync::Arc<motes::HeightField>),
    /// One of lecture 001's procedural surfaces (revolution, tube, ruled, Coons, Platonic).
    Surface(std::sync::Arc<motes::Surface>),
}

/// A prop of `[[prop]]`, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct PropConfig {
    /// The mesh's shape.
    pub shape: PropShape,
    /// Where its origin sits and how it moves (position, rotation and scale over time, spin).
    pub motion: motes::Motion,
    /// Base colour, linear RGBA. Default light grey.
    pub color: Vec4,
    /// Texture file (resolved against the scene's folder), sampled at the mesh's (u, v).
    pub texture: Option<std::path::PathBuf>,
}

/// How particles are drawn, as the scene's `[render]` table says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RenderStyle {
    /// Squares of a fixed pixel size.
    Points {
        /// Side in pixels.
        pixels: f32,
    },
    /// Round splats.
    Splats,
    /// Splats stretched along velocity over `seconds` of motion.
    Stretched {
        /// Seconds of motion the streak spans.
        seconds: f32,
    },
    /// Splats with trails through the position history.
    Trails,
    /// Camera-facing strips through the position history, tapering to `taper` of the width.
    Ribbons {
        /// The width at the tail over the width at the head.
        taper: f32,
    },
    /// Metaballs: the shaded implicit surface at `threshold`.
    MetaballSurface {
        /// Iso-value in (0, 1).
        threshold: f32,
    },
    /// Metaballs: the field accumulated along each ray as opacity.
    MetaballDensity {
        /// Opacity per metre of unit field.
        density: f32,
    },
    /// Textured sprites (`texture`), turned by each particle's rotation.
    Sprites,
    /// Part of a medium ray marched with absorption and emission (`volume`).
    Volume,
}

/// The blend of `[render]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RenderBlend {
    /// Alpha blending, sorted back to front.
    Alpha,
    /// Additive light.
    Additive,
    /// Opaque.
    Opaque,
}

/// The scene's `[render]` table, checked. Units: pixels, metres, degrees, seconds.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderConfig {
    /// The sprite texture (a PNG file, resolved against the scene's folder), for `sprites`.
    pub texture: Option<std::path::PathBuf>,
    /// How much the particles' colours tint the sprite texture, in [0, 1] (Xcode's colour blend
    /// factor). Default 1.
    pub color_blend: f32,
    /// Image width in pixels. Default 640.
    pub width: u32,
    /// Image height in pixels. Default 360.
    pub height: u32,
    /// Background, linear RGBA. Default near-black.
    pub background: Vec4,
    /// Particle style. Default splats.
    pub style: RenderStyle,
    /// Blend. Default alpha.
    pub blend: RenderBlend,
    /// Multiplier on particle sizes. Default 1.
    pub size_scale: f32,
    /// Exposure of the exponential tone map (0: clamp). Default 0, or 1 for additive.
    pub exposure: f32,
    /// The tone map. Default [`Tone::Exponential`] when `exposure` > 0, else [`Tone::Clamp`].
    pub tone: Tone,
    /// Glow of the light above a threshold, before the tone map. Default none.
    pub bloom: Option<BloomConfig>,
    /// Camera eye, metres. Default (0, 2, 8).
    pub eye: Vec3,
    /// Camera target. Default (0, 1, 0).
    pub target: Vec3,
    /// Camera up. Default +Y.
    pub up: Vec3,
    /// Vertical field of view in degrees; `None` with `ortho_height` set. Default 45.
    pub fov_deg: f32,
    /// Orthographic view height in metres, instead of perspective.
    pub ortho_height: Option<f32>,
    /// Seconds per camera orbit about the target (0: fixed). Default 0.
    pub orbit_period: f32,
    /// Keyframed eye positions over simulation time, each key easing to the next. Default none.
    pub eye_path: Option<motes::Curve<Vec3>>,
    /// Keyframed targets (keys of the path that give one). Default none: `target`.
    pub target_path: Option<motes::Curve<Vec3>>,
    /// `[[layer]]` tables: some emitters' particles drawn their own way, merged with the rest
    /// into one back-to-front order. Default none.
    pub layers: Vec<LayerConfig>,
    /// The simulation time a still (`motes render out.png`) shows, seconds. Default none: the
    /// frame with the most light.
    pub still: Option<f32>,
    /// How round splats fall off to their rim. Default [`SplatFalloff::Quadratic`].
    pub falloff: SplatFalloff,
    /// Soft particles: metres of view depth over which a particle fades into a prop behind it
    /// (0: a hard depth test). Default 0.
    pub soft: f32,
    /// The sprite texture as a sheet of frames (`flipbook`). Default none (a built-in sheet
    /// texture brings its own layout).
    pub flipbook: Option<FlipbookConfig>,
    /// Motion blur: seconds of motion (the shutter) a round splat is smeared over. Default 0.
    pub motion_blur: f32,
    /// Lit particles (`light`): splats and sprites shaded as spheres. Default none.
    pub light: Option<LightConfig>,
    /// The medium the `volume` style's particles make (`volume`). Default colour light.
    pub volume: crate::volume_config::VolumeConfig,
    /// Coloured transparency of alpha-blended particles (`transmit`): per channel, linear, the
    /// share of the light behind that passes an opaque particle. Default black (plain alpha).
    pub transmit: Vec3,
}

/// `light`, checked: a directional light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightConfig {
    /// Toward the light, world space, unit. Default (0.4, 1, 0.3) normalised: from above.
    pub direction: Vec3,
    /// The share of light on the side turned away, 0 to 1. Default 0.35.
    pub ambient: f32,
}

/// `flipbook`, checked: a sheet of `rows` × `cols` frames, one chosen per particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlipbookConfig {
    /// Rows of frames. Default 1.
    pub rows: u32,
    /// Columns of frames. Default 1.
    pub cols: u32,
    /// How the frame is chosen. Default by age.
    pub by: FlipByConfig,
    /// Cross-fade between frames. Default true.
    pub blend: bool,
}

/// How a flipbook frame is chosen (`by`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlipByConfig {
    /// Normalised age: the first frame at birth, the last at death.
    Age,
    /// `fps` frames per second of age, looping.
    Rate(f32),
    /// One random frame per particle.
    Random,
}

/// The words `flipbook.by` takes.
pub const FLIP_BY: [&str; 3] = ["age", "rate", "random"];

fn flipbook(f: &Spanned<crate::spec::FlipbookSpec>, ck: &mut Checker) -> Option<FlipbookConfig> {
    let spec = f.get_ref();
    let mut count = |v: &Option<Spanned<u32>>, what: &str| -> u32 {
        match v {
            Some(n) if (1..=64).contains(n.get_ref()) => *n.get_ref(),
            Some(n) => {
                ck.error(format!("a flipbook has 1 to 64 {what}, not {}", n.get_ref()), span_of(n), None);
                1
            }
            None => 1,
        }
    };
    let (rows, cols) = (count(&spec.rows, "rows"), count(&spec.cols, "columns"));
    let by = match spec.by.as_ref().map(|b| (b, b.get_ref().as_str())) {
        None | Some((_, "age")) => FlipByConfig::Age,
        Some((_, "random")) => FlipByConfig::Random,
        Some((b, "rate")) => match &spec.fps {
            Some(fps) => {
                FlipByConfig::Rate(ck.positive(fps, "the flipbook fps", "frames per second of the particle's age"))
            }
            None => {
                ck.error(
                    "a flipbook by rate needs its fps",
                    span_of(b),
                    Some("give fps = frames per second of the particle's age"),
                );
                FlipByConfig::Age
            }
        },
        Some((b, other)) => {
            ck.error(
                format!("unknown flipbook order \"{other}\""),
                span_of(b),
                Some(&format!("a flipbook's frame is chosen by {}", FLIP_BY.join(", "))),
            );
            FlipByConfig::Age
        }
    };
    if spec.fps.is_some() && !matches!(by, FlipByConfig::Rate(_)) {
        ck.error(
            "fps is for a flipbook by rate",
            spec.fps.as_ref().and_then(span_of),
            Some("add by = \"rate\", or leave fps out"),
        );
    }
    Some(FlipbookConfig { rows, cols, by, blend: spec.blend.unwrap_or(true) })
}

/// How a round splat's alpha falls from its centre to its rim (`falloff`; the renderer's
/// profiles of the same names).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SplatFalloff {
    /// (1 − (d/r)²)². Default.
    #[default]
    Quadratic,
    /// A Gaussian, zero at the rim.
    Gaussian,
    /// Smoothstep of 1 − d/r.
    Smooth,
    /// 1 − d/r (the lecture's).
    Linear,
    /// A hard dot.
    Hard,
}

/// The words `falloff` takes, in the order of [`SplatFalloff`].
pub const FALLOFFS: [&str; 5] = ["quadratic", "gaussian", "smooth", "linear", "hard"];

fn falloff(f: &Spanned<String>, ck: &mut Checker) -> SplatFalloff {
    match f.get_ref().as_str() {
        "quadratic" => SplatFalloff::Quadratic,
        "gaussian" => SplatFalloff::Gaussian,
        "smooth" => SplatFalloff::Smooth,
        "linear" => SplatFalloff::Linear,
        "hard" => SplatFalloff::Hard,
        other => {
            let hint = crate::diagnostic::did_you_mean(other, FALLOFFS)
                .map_or(String::new(), |m| format!("did you mean \"{m}\"? "));
            ck.error(
                format!("unknown falloff \"{other}\""),
                span_of(f),
                Some(&format!("{hint}the falloffs are {}", FALLOFFS.join(", "))),
            );
            SplatFalloff::Quadratic
        }
    }
}

/// A `[[layer]]` table, checked: the look of the particles of some emitters.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerConfig {
    /// The emitters' particles.
    pub scope: Scope,
    /// Their style (not metaballs). Default splats.
    pub style: RenderStyle,
    /// Their blend (alpha or additive). Default alpha.
    pub blend: RenderBlend,
    /// Multiplier on their sizes. Default 1.
    pub size_scale: f32,
    /// Their sprites' texture file, resolved against the scene's folder. Default `[render]`'s.
    pub texture: Option<std::path::PathBuf>,
    /// How much the particles' colours tint their sprites' texture, in [0, 1]: 0 the texture as
    /// it is, 1 multiplied by the colour (Xcode's colour blend factor). Default `[render]`'s.
    pub color_blend: f32,
    /// Their splats' falloff. Default `[render]`'s.
    pub falloff: SplatFalloff,
    /// Their soft-particle depth, metres. Default `[render]`'s.
    pub soft: f32,
    /// Their sprite texture's flipbook. Default `[render]`'s.
    pub flipbook: Option<FlipbookConfig>,
    /// Their coloured transparency. Default `[render]`'s.
    pub transmit: Vec3,
}

impl Default for RenderConfig {
    fn default() -> Self {
        RenderConfig {
            texture: None,
            color_blend: 1.0,
            width: 640,
            height: 360,
            background: Vec4::new(0.01, 0.012, 0.02, 1.0),
            style: RenderStyle::Splats,
            blend: RenderBlend::Alpha,
            size_scale: 1.0,
            exposure: 0.0,
            tone: Tone::Clamp,
            bloom: None,
            still: None,
            falloff: SplatFalloff::Quadratic,
            soft: 0.0,
            flipbook: None,
            motion_blur: 0.0,
            light: None,
            volume: crate::volume_config::VolumeConfig::default(),
            transmit: Vec3::ZERO,
            eye: Vec3::new(0.0, 2.0, 8.0),
            target: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            fov_deg: 45.0,
            ortho_height: None,
            orbit_period: 0.0,
            eye_path: None,
            target_path: None,
            layers: Vec::new(),
        }
    }
}

/// A style's name with its settings.
fn style(
    s: &Spanned<String>,
    point_pixels: Option<f32>,
    stretch: Option<f32>,
    threshold: Option<f32>,
    density: Option<f32>,
    taper: Option<f32>,
    ck: &mut Checker,
) -> RenderStyle {
    match s.get_ref().as_str() {
        "points" => RenderStyle::Points { pixels: point_pixels.unwrap_or(1.0).max(1.0) },
        "splats" => RenderStyle::Splats,
        "stretched" => RenderStyle::Stretched { seconds: stretch.unwrap_or(0.05) },
        "trails" => RenderStyle::Trails,
        "ribbons" => RenderStyle::Ribbons {
            taper: match taper {
                Some(t) if !(t.is_finite() && (0.0..=4.0).contains(&t)) => {
                    ck.error(
                        format!("taper must be from 0 to 4 (the tail's width over the head's), found {t}"),
                        span_of(s),
                        None,
                    );
                    0.25
                }
                t => t.unwrap_or(0.25),
            },
        },
        "metaballs" => RenderStyle::MetaballSurface { threshold: threshold.unwrap_or(0.3).clamp(1e-3, 0.999) },
        "metaballs-density" => RenderStyle::MetaballDensity { density: density.unwrap_or(4.0).max(0.0) },
        "sprites" => RenderStyle::Sprites,
        "volume" => RenderStyle::Volume,
        other => {
            let hint = crate::diagnostic::did_you_mean(other, RENDER_STYLES)
                .map_or(String::new(), |m| format!("did you mean \"{m}\"? "));
            ck.error(
                format!("unknown style \"{other}\""),
                span_of(s),
                Some(&format!("{hint}the styles are {}", RENDER_STYLES.join(", "))),
            );
            RenderStyle::Splats
        }
    }
}

/// How the frame's linear HDR light becomes display values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tone {
    /// Clamped at 1.
    Clamp,
    /// 1 − e^(−exposure·c).
    Exponential,
    /// A filmic (ACES-like) curve of exposure·c.
    Filmic,
}

/// The tone maps `tone` takes.
pub const TONES: [&str; 3] = ["clamp", "exponential", "filmic"];

/// `bloom`: light above `threshold` (linear luminance) spread over `radius` (a fraction of
/// the image height) and `intensity` of it added back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BloomConfig {
    /// Default 1.
    pub threshold: f32,
    /// Default 0.6.
    pub intensity: f32,
    /// Default 0.04.
    pub radius: f32,
}

/// The styles `[render] style` takes; a `[[layer]]` takes those before the metaballs
/// ([`LAYER_STYLES`]). The schema's choices and the errors' hints both read these.
pub const RENDER_STYLES: [&str; 9] =
    ["points", "sprites", "splats", "stretched", "trails", "ribbons", "volume", "metaballs", "metaballs-density"];
/// The styles of a `[[layer]]`: metaballs are a whole scene's.
pub const LAYER_STYLES: [&str; 7] = ["points", "sprites", "splats", "stretched", "trails", "ribbons", "volume"];
/// The blends of `[render]`; a layer takes the first two.
pub const BLENDS: [&str; 3] = ["alpha", "additive", "opaque"];

/// A blend's name.
fn blend(b: &Spanned<String>, ck: &mut Checker) -> RenderBlend {
    match b.get_ref().as_str() {
        "alpha" => RenderBlend::Alpha,
        "additive" => RenderBlend::Additive,
        "opaque" => RenderBlend::Opaque,
        other => {
            ck.error(
                format!("unknown blend \"{other}\""),
                span_of(b),
                Some(&format!("the blends are {}", BLENDS.join(", "))),
            );
            RenderBlend::Alpha
        }
    }
}

/// A `[[layer]]` table: the look of some emitters' particles (`render` gives the falloff and
/// soft depth it does not set).
pub(crate) fn layer(l: &LayerSpec, sys: &ParticleSystem, render: &RenderConfig, ck: &mut Checker) -> LayerConfig {
    let scope = crate::convert::scope_of(sys, &Some(l.emitters.clone()), ck);
    let style =
        l.style.as_ref().map_or(RenderStyle::Splats, |s| style(s, l.point_pixels, l.stretch, None, None, l.taper, ck));
    if matches!(style, RenderStyle::MetaballSurface { .. } | RenderStyle::MetaballDensity { .. }) {
        ck.error(
            "a layer cannot be drawn as metaballs",
            l.style.as_ref().and_then(span_of),
            Some("metaballs are a whole scene's style: set it in [render]"),
        );
    }
    let blend = l.blend.as_ref().map_or(RenderBlend::Alpha, |b| blend(b, ck));
    if blend == RenderBlend::Opaque {
        ck.error(
            "a layer is alpha or additive",
            l.blend.as_ref().and_then(span_of),
            Some("opaque drawing is a whole scene's blend: set it in [render]"),
        );
    }
    LayerConfig {
        scope,
        style,
        blend,
        size_scale: l
            .size_scale
            .as_ref()
            .map_or(1.0, |s| ck.positive(s, "size_scale", "a multiple of the particle size")),
        texture: l.texture.as_ref().map(|t| ck.existing_file(t, "texture")),
        color_blend: l
            .color_blend
            .as_ref()
            .map_or(render.color_blend, |c| ck.unit_interval(&Some(c.clone()), "color_blend", 1.0)),
        falloff: l.falloff.as_ref().map_or(render.falloff, |f| falloff(f, ck)),
        soft: l.soft.as_ref().map_or(render.soft, |s| ck.non_negative(s, "soft")),
        flipbook: l.flipbook.as_ref().map_or(render.flipbook, |f| flipbook(f, ck)),
        transmit: l.transmit.as_ref().map_or(render.transmit, |t| crate::volume_config::transmit(t, ck)),
    }
}

pub(crate) fn render_config(r: &RenderSpec, ck: &mut Checker) -> RenderConfig {
    let mut c = RenderConfig::default();
    let size = |ck: &mut Checker, s: &Spanned<u32>, what: &str| {
        let v = *s.get_ref();
        if !(1..=16384).contains(&v) {
            ck.error(format!("{what} must be between 1 and 16384 pixels, found {v}"), span_of(s), None);
            return 64;
        }
        v
    };
    if let Some(w) = &r.width {
        c.width = size(ck, w, "width");
    }
    if let Some(h) = &r.height {
        c.height = size(ck, h, "height");
    }
    if let Some(b) = &r.background {
        c.background = ck.color(b.get_ref(), span_of(b));
    }
    if let Some(s) = &r.style {
        c.style = style(s, r.point_pixels, r.stretch, r.threshold, r.density, r.taper, ck);
    }
    if let Some(b) = &r.blend {
        c.blend = blend(b, ck);
        if c.blend == RenderBlend::Additive {
            c.exposure = 1.0;
        }
    }
    if let Some(t) = &r.texture {
        c.texture = Some(ck.existing_file(t, "texture"));
    }
    if r.color_blend.is_some() {
        c.color_blend = ck.unit_interval(&r.color_blend, "color_blend", 1.0);
    }
    if let Some(s) = &r.size_scale {
        c.size_scale = ck.positive(s, "size_scale", "a multiple of the particle size");
    }
    if let Some(e) = &r.exposure {
        c.exposure = ck.non_negative(e, "exposure");
    }
    if let Some(t) = &r.still {
        c.still = Some(ck.non_negative(t, "still"));
    }
    if let Some(f) = &r.falloff {
        c.falloff = falloff(f, ck);
    }
    if let Some(s) = &r.soft {
        c.soft = ck.non_negative(s, "soft");
    }
    if let Some(f) = &r.flipbook {
        c.flipbook = flipbook(f, ck);
    }
    if let Some(m) = &r.motion_blur {
        c.motion_blur = ck.non_negative(m, "motion_blur");
    }
    if let Some(v) = &r.volume {
        c.volume = crate::volume_config::volume(v, ck);
    }
    if let Some(t) = &r.transmit {
        c.transmit = crate::volume_config::transmit(t, ck);
    }
    if let Some(l) = &r.light {
        let spec = l.get_ref();
        let direction = spec.direction.map_or(Vec3::new(0.4, 1.0, 0.3), |d| ck.vec(d, "the light direction", None));
        if direction.length_squared() == 0.0 {
            ck.error(
                "the light direction is zero",
                span_of(l),
                Some("give the direction toward the light, like [0.4, 1, 0.3]"),
            );
        }
        let ambient = spec.ambient.as_ref().map_or(0.35, |a| ck.non_negative(a, "the light's ambient"));
        if ambient > 1.0 {
            ck.error(
                format!("the ambient is a share of the light, at most 1; found {ambient}"),
                spec.ambient.as_ref().and_then(span_of),
                None,
            );
        }
        c.light = Some(LightConfig { direction: direction.normalize_or(Vec3::Y), ambient: ambient.min(1.0) });
    }
    c.tone = if c.exposure > 0.0 { Tone::Exponential } else { Tone::Clamp };
    if let Some(t) = &r.tone {
        c.tone = match t.get_ref().as_str() {
            "clamp" => Tone::Clamp,
            "exponential" => Tone::Exponential,
            "filmic" => Tone::Filmic,
            other => {
                let hint = crate::diagnostic::did_you_mean(other, TONES)
                    .map_or(String::new(), |m| format!("did you mean \"{m}\"? "));
                ck.error(
                    format!("unknown tone map \"{other}\""),
                    span_of(t),
                    Some(&format!("{hint}the tone maps are {}", TONES.join(", "))),
                );
                Tone::Clamp
            }
        };
        // A tone map that scales needs an exposure: 1 unless given.
        if c.tone != Tone::Clamp && r.exposure.is_none() {
            c.exposure = 1.0;
        }
    }
    if let Some(b) = &r.bloom {
        let spec = b.get_ref();
        let mut v = |s: &Option<Spanned<f32>>, what: &str, default: f32| {
            s.as_ref().map_or(default, |s| ck.non_negative(s, what))
        };
        let bloom = BloomConfig {
            threshold: v(&spec.threshold, "the bloom threshold", 1.0),
            intensity: v(&spec.intensity, "the bloom intensity", 0.6),
            radius: v(&spec.radius, "the bloom radius", 0.04),
        };
        if bloom.radius > 1.0 {
            ck.error(
                format!("the bloom radius is a fraction of the image height, at most 1; found {}", bloom.radius),
                span_of(b),
                Some("0.02 to 0.1 is a glow; 0.3 a haze"),
            );
        }
        c.bloom = Some(bloom);
    }
    if let Some(cam) = &r.camera {
        if let Some(e) = cam.eye {
            c.eye = ck.vec(e, "camera eye", None);
        }
        if let Some(t) = cam.target {
            c.target = ck.vec(t, "camera target", None);
        }
        if let Some(u) = &cam.up {
            c.up = ck.direction(u, "the camera's up");
        }
        if let Some(f) = &cam.fov_deg {
            let v = ck.positive(f, "fov_deg", "degrees");
            if v >= 180.0 {
                ck.error(format!("fov_deg must be below 180, found {v}"), span_of(f), None);
            }
            c.fov_deg = v.min(179.0);
        }
        if let Some(h) = &cam.ortho_height {
            c.ortho_height = Some(ck.positive(h, "ortho_height", "metres"));
        }
        c.orbit_period = cam.orbit_period.unwrap_or(0.0).max(0.0);
        if let Some(path) = &cam.path {
            if path.get_ref().is_empty() {
                ck.error("the camera path has no keys", span_of(path), Some("give [{ t = 0, eye = [x, y, z] }, ...]"));
            }
            let keys = path.get_ref();
            if !keys.is_empty() && ck.key_times(keys.iter().map(|k| k.t), "the camera path", span_of(path)) {
                let key = |ck: &mut Checker, t: f32, v: Vec3, e: Option<&str>| motes::Key {
                    t,
                    value: v,
                    ease: crate::animation_config::ease(ck, e, span_of(path)),
                };
                let eyes: Vec<_> = keys
                    .iter()
                    .map(|k| {
                        let v = ck.vec(k.eye, "path eye", span_of(path));
                        key(ck, k.t, v, k.ease.as_deref())
                    })
                    .collect();
                c.eye_path = Some(motes::Curve::Keys(eyes));
                let targets: Vec<_> = keys
                    .iter()
                    .filter_map(|k| k.target.map(|v| (k, v)))
                    .map(|(k, v)| {
                        let v = ck.vec(v, "path target", span_of(path));
                        key(ck, k.t, v, k.ease.as_deref())
                    })
                    .collect();
                match targets.len() {
                    0 => {}
                    n if n == keys.len() => c.target_path = Some(motes::Curve::Keys(targets)),
                    _ => ck.error(
                        "some keys of the camera path have a target and some do not",
                        span_of(path),
                        Some("give every key a target (a walk looking where it goes), or none (the fixed target)"),
                    ),
                }
            }
        }
        if (c.eye - c.target).length() < 1e-6 {
            ck.error("the camera's eye and target are the same point", None, Some("move the eye away from the target"));
        }
    }
    c
}

pub(crate) fn prop(
    p: &Spanned<PropSpec>,
    sys: &mut ParticleSystem,
    chains: &crate::chain_config::Chains,
    ck: &mut Checker,
) -> Option<PropConfig> {
    let at = span_of(p);
    let p = p.get_ref();
    let mut motion =
        crate::collider_config::motion(&p.position, &p.rotation, &p.scale, &p.spin, ck).unwrap_or_default();
    motion.transform.on = chains.link(&p.chain, &p.link, ck);
    if let (Some(_), Some(f)) = (&motion.transform.on, &p.frame) {
        ck.error(
            "a prop rides on a chain or in an emitter's frame, not both",
            span_of(f),
            Some("keep one of chain and frame"),
        );
    }
    let motion = motes::Motion { frame: crate::convert::frame_of(sys, &p.frame, ck), ..motion };
    let shape = match &p.mesh {
        MeshSpec::Sphere { radius, slices, stacks } => PropShape::Sphere {
            radius: ck.positive(radius, "the prop radius", "metres"),
            slices: slices.unwrap_or(24).max(3),
            stacks: stacks.unwrap_or(16).max(2),
        },
        MeshSpec::Cylinder { radius, height, taper, slices } => PropShape::Cylinder {
            radius: ck.positive(radius, "the prop radius", "metres"),
            height: ck.positive(height, "the prop height", "metres"),
            taper: taper.unwrap_or(1.0).max(0.0),
            slices: slices.unwrap_or(24).max(3),
        },
        MeshSpec::Torus { major, minor, slices, stacks } => PropShape::Torus {
            major: ck.positive(major, "the torus major radius", "metres"),
            minor: ck.positive(minor, "the torus minor radius", "metres"),
            slices: slices.unwrap_or(32).max(3),
            stacks: stacks.unwrap_or(12).max(3),
        },
        MeshSpec::File(file) => PropShape::Mesh(crate::collider_config::mesh_file(file, p.solid.unwrap_or(true), ck)?),
        MeshSpec::Revolution { .. }
        | MeshSpec::Tube { .. }
        | MeshSpec::RibbonCandy { .. }
        | MeshSpec::DoubleHelix { .. }
        | MeshSpec::Mobius { .. }
        | MeshSpec::VaultedRoof { .. }
        | MeshSpec::Coons { .. }
        | MeshSpec::Platonic { .. }
        | MeshSpec::Cuboid { .. } => {
            PropShape::Surface(std::sync::Arc::new(crate::collider_config::procedural(&p.mesh, at.clone(), ck)?))
        }
        MeshSpec::HeightField(h) => {
            let spanned = Spanned::new(at.clone().unwrap_or(0..0), (**h).clone());
            PropShape::HeightField(crate::collider_config::height_field(&spanned, ck)?)
        }
    };
    let color = p.color.as_ref().map_or(Vec4::new(0.6, 0.6, 0.62, 1.0), |c| ck.color(c.get_ref(), span_of(c)));
    let texture = p.texture.as_ref().map(|t| ck.existing_file(t, "texture"));
    let response = match (&p.collider, p.collide) {
        (Some(c), _) => Some(c.clone()),
        (None, true) => {
            Some(PropColliderSpec { emitters: None, penalty: None, resilience: None, friction: None, kill: false })
        }
        (None, false) => None,
    };
    if let Some(c) = response {
        let collider_shape = match &shape {
            PropShape::Sphere { radius, .. } => {
                ColliderShape::Sphere { center: Vec3::ZERO, radius: *radius, container: false }
            }
            PropShape::Cylinder { radius, height, taper, .. } => ColliderShape::Primitive(motes::Primitive::Cylinder {
                radius: *radius,
                top_radius: radius * taper,
                height: *height,
            }),
            PropShape::Torus { major, minor, .. } => {
                ColliderShape::Primitive(motes::Primitive::Torus { major: *major, minor: *minor })
            }
            PropShape::Mesh(m) => ColliderShape::Mesh(m.clone()),
            PropShape::HeightField(f) => ColliderShape::HeightField(f.clone()),
            PropShape::Surface(m) => match m.to_tri_mesh() {
                Ok(t) => ColliderShape::Mesh(std::sync::Arc::new(t)),
                Err(e) => {
                    ck.error(format!("this surface cannot be a collider: {e}"), at.clone(), Some("check its numbers"));
                    return None;
                }
            },
        };
        let mut collider = crate::convert::response(ck, &c.resilience, &c.friction, c.kill, collider_shape);
        collider.scope = crate::convert::scope_of(sys, &c.emitters, ck);
        collider.penalty = c.penalty.as_ref().map(|p| crate::collider_config::penalty(p, ck));
        crate::collider_config::check_penalty_on_sheet(&collider, at.clone(), ck);
        let collider = crate::collider_config::place(collider, Some(motion.clone()));
        sys.colliders.push(collider);
    }
    Some(PropConfig { shape, motion, color, texture })
}

impl PropConfig {
    /// The prop's pose at time `t` (seconds).
    #[must_use]
    pub fn pose(&self, t: f32) -> motes::Pose {
        self.motion.pose(t)
    }
}
