//! `motes render`: a still, a numbered sequence, a GIF or an MP4 (through ffmpeg).

use crate::cli::RenderArgs;
use crate::error::CliError;
use crate::frames;
use crate::profile_report::RenderTotals;
use motes_io::write_atomic;
use motes_render::{Blend, Camera, Prop, RenderSettings, Renderer, Style, ToneMap};
use motes_scene::{RenderBlend, RenderConfig, RenderStyle, Scene, Tone};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

enum Output {
    Still(PathBuf),
    Sequence(String),
    Gif(PathBuf),
    Mp4(PathBuf),
}

fn output_kind(out: &Path) -> Result<Output, CliError> {
    let s = out.to_string_lossy().to_string();
    if s.contains('%') {
        if !s.ends_with(".png") {
            return Err(CliError::Usage(format!(
                "a numbered sequence must be PNG files, like frames/%04d.png; got {s}"
            )));
        }
        return Ok(Output::Sequence(s));
    }
    match out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("png") => Ok(Output::Still(out.to_path_buf())),
        Some("gif") => Ok(Output::Gif(out.to_path_buf())),
        Some("mp4") => Ok(Output::Mp4(out.to_path_buf())),
        _ => Err(CliError::Usage(format!(
            "cannot tell the output format of {s}: use .png, frames/%04d.png, .gif or .mp4"
        ))),
    }
}

/// `%04d` or `%d` in `pattern` replaced by `n`.
fn numbered(pattern: &str, n: usize) -> String {
    if let Some(i) = pattern.find('%') {
        let rest = &pattern[i + 1..];
        if let Some(d) = rest.find('d') {
            let width: usize = rest[..d].trim_start_matches('0').parse().unwrap_or(0);
            return format!("{}{n:0width$}{}", &pattern[..i], &rest[d + 1..]);
        }
    }
    pattern.to_string()
}

fn settings(c: &RenderConfig, a: &RenderArgs) -> Result<(Camera, RenderSettings), CliError> {
    settings_with(c, a.size.as_deref(), a.background.as_deref())
}

/// The camera and the renderer's settings for a scene's `[render]`, with a `WIDTHxHEIGHT` size
/// and a background colour from the command line, if given.
pub(crate) fn settings_with(
    c: &RenderConfig,
    size: Option<&str>,
    background_arg: Option<&str>,
) -> Result<(Camera, RenderSettings), CliError> {
    let (mut width, mut height) = (c.width, c.height);
    if let Some(size) = size {
        let parsed =
            size.split_once(['x', 'X']).and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
        match parsed {
            Some((w, h)) if (1..=16384).contains(&w) && (1..=16384).contains(&h) => (width, height) = (w, h),
            _ => return Err(CliError::Usage(format!("--size takes WIDTHxHEIGHT in pixels, like 640x360; got {size}"))),
        }
    }
    let mut background = c.background;
    if let Some(b) = background_arg {
        // `#` optional on the command line; an opaque colour.
        let text = if b.starts_with('#') { b.to_string() } else { format!("#{b}") };
        match motes::color::parse_hex(&text) {
            Some([r, g, bl, _]) if text.len() == 7 => background = motes::color::srgb8_to_linear([r, g, bl, 255]),
            _ => return Err(CliError::Usage(format!("--background takes a colour like #102030; got {b}"))),
        }
    }
    let camera = motes_view::scene_view::camera_of(c);
    let layers = c
        .layers
        .iter()
        .map(|l| {
            Ok(motes_render::Layer {
                scope: l.scope,
                style: style(l.style),
                blend: blend(l.blend),
                size_scale: l.size_scale,
                texture: texture(l.texture.as_deref())?,
                color_blend: l.color_blend,
                falloff: falloff(l.falloff),
                soft: l.soft,
                flipbook: flipbook(l.flipbook, l.texture.as_deref().or(c.texture.as_deref())),
                transmit: l.transmit,
            })
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let s = RenderSettings {
        width,
        height,
        background,
        style: style(c.style),
        blend: blend(c.blend),
        size_scale: c.size_scale,
        tone: match c.tone {
            Tone::Clamp => ToneMap::Clamp,
            Tone::Exponential => ToneMap::Exponential { exposure: c.exposure },
            Tone::Filmic => ToneMap::Filmic { exposure: c.exposure },
        },
        bloom: c.bloom.map(|b| motes_render::Bloom {
            threshold: b.threshold,
            intensity: b.intensity,
            radius: b.radius,
        }),
        texture: texture(c.texture.as_deref())?,
        color_blend: c.color_blend,
        layers,
        falloff: falloff(c.falloff),
        soft: c.soft,
        flipbook: flipbook(c.flipbook, c.texture.as_deref()),
        motion_blur: c.motion_blur,
        light: c.light.map(|l| motes_render::Light { direction: l.direction, ambient: l.ambient }),
        transmit: c.transmit,
        volume: motes_render::Volume {
            resolution: c.volume.resolution,
            absorption: c.volume.absorption,
            emission: c.volume.emission,
            light: c.volume.blackbody.map_or(motes_render::VolumeLight::Color, |(hot, cold, smoke)| {
                motes_render::VolumeLight::Blackbody { hot, cold, smoke }
            }),
            step: c.volume.step,
            transmit: c.volume.transmit,
        },
        ..Default::default()
    };
    Ok((camera, s))
}

/// The renderer's style for a scene's.
fn style(s: RenderStyle) -> Style {
    match s {
        RenderStyle::Points { pixels } => Style::Point { pixels },
        RenderStyle::Splats => Style::Splat,
        RenderStyle::Stretched { seconds } => Style::Stretched { factor: seconds },
        RenderStyle::Trails => Style::Trail,
        RenderStyle::Ribbons { taper } => Style::Ribbon { taper },
        RenderStyle::MetaballSurface { threshold } => Style::Metaballs(motes_render::BlobMode::Surface { threshold }),
        RenderStyle::MetaballDensity { density } => Style::Metaballs(motes_render::BlobMode::Density { density }),
        RenderStyle::Sprites => Style::Sprite,
        RenderStyle::Volume => Style::Volume,
    }
}

/// The renderer's flipbook for a scene's; a built-in sheet (`builtin:smoke-sheet`) brings its
/// own layout when the scene gives none.
fn flipbook(f: Option<motes_scene::FlipbookConfig>, texture: Option<&Path>) -> Option<motes_render::Flipbook> {
    match f {
        Some(f) => Some(motes_render::Flipbook {
            rows: f.rows,
            cols: f.cols,
            by: match f.by {
                motes_scene::FlipByConfig::Age => motes_render::FlipBy::Age,
                motes_scene::FlipByConfig::Rate(fps) => motes_render::FlipBy::Rate(fps),
                motes_scene::FlipByConfig::Random => motes_render::FlipBy::Random,
            },
            blend: f.blend,
        }),
        None => {
            let name = texture?.to_str()?.strip_prefix("builtin:")?;
            let (rows, cols) = motes_render::Texture::builtin_sheet(name)?;
            Some(motes_render::Flipbook { rows, cols, by: motes_render::FlipBy::Age, blend: true })
        }
    }
}

/// The renderer's falloff for a scene's.
fn falloff(f: motes_scene::SplatFalloff) -> motes_render::SplatFalloff {
    match f {
        motes_scene::SplatFalloff::Quadratic => motes_render::SplatFalloff::Quadratic,
        motes_scene::SplatFalloff::Gaussian => motes_render::SplatFalloff::Gaussian,
        motes_scene::SplatFalloff::Smooth => motes_render::SplatFalloff::Smooth,
        motes_scene::SplatFalloff::Linear => motes_render::SplatFalloff::Linear,
        motes_scene::SplatFalloff::Hard => motes_render::SplatFalloff::Hard,
    }
}

/// The renderer's blend for a scene's.
fn blend(b: RenderBlend) -> Blend {
    match b {
        RenderBlend::Alpha => Blend::Alpha,
        RenderBlend::Additive => Blend::Additive,
        RenderBlend::Opaque => Blend::Opaque,
    }
}

/// A texture file, read and decoded.
fn texture(path: Option<&std::path::Path>) -> Result<Option<std::sync::Arc<motes_render::Texture>>, CliError> {
    let Some(path) = path else { return Ok(None) };
    if let Some(name) = path.to_str().and_then(|p| p.strip_prefix("builtin:")) {
        let tex = motes_render::Texture::builtin(name)
            .ok_or_else(|| CliError::Usage(format!("there is no built-in texture \"{name}\"")))?;
        return Ok(Some(std::sync::Arc::new(tex)));
    }
    let bytes =
        std::fs::read(path).map_err(|e| CliError::Usage(format!("cannot read the texture {}: {e}", path.display())))?;
    let tex =
        motes_render::Texture::from_png(&bytes).map_err(|e| CliError::Usage(format!("{}: {e}", path.display())))?;
    Ok(Some(std::sync::Arc::new(tex)))
}

/// Draws the scene's frame as sRGB bytes, adding the frame's phases to `totals` (the encoding
/// is the caller's).
pub(crate) fn frame_timed(
    r: &mut Renderer,
    scene: &Scene,
    props: &[Prop],
    camera: &Camera,
    s: &RenderSettings,
    totals: &mut RenderTotals,
) -> Vec<u8> {
    let t = scene.system.time() as f32;
    let clock = std::time::Instant::now();
    // Emitters whose bounds are out of view are not drawn.
    let mut bounds = Vec::new();
    r.cull(&scene.system, camera, t, (s.width, s.height), &mut bounds);
    // The networks the interactions grow (veins, branches) change every frame.
    let grown: Vec<Prop>;
    let props = if scene.networks.is_empty() {
        props
    } else {
        grown = props
            .iter()
            .cloned()
            .chain(scene.networks.iter().flat_map(|n| n.meshes(&scene.system)).map(|(m, c)| Prop::new(m, c)))
            .collect();
        &grown
    };
    totals.cull += clock.elapsed().as_secs_f64();
    let phases = r.draw_with_props(scene.system.particles(), props, camera, t, s);
    totals.add(&phases);
    totals.frames += 1;
    totals.particles += scene.system.particles().len() as u64;
    r.image.to_srgb8(s.tone)
}

/// The scene's props: meshes in their own frames, posed at each frame's time (once, when none
/// moves).
pub(crate) struct Props {
    local: Vec<Prop>,
    motions: Vec<motes::Motion>,
    posed: Vec<Prop>,
    moving: bool,
}

impl Props {
    /// The props in world space at time `t`.
    pub(crate) fn at(&mut self, t: f32) -> &[Prop] {
        if self.moving || self.posed.len() != self.local.len() {
            self.posed = self
                .local
                .iter()
                .zip(&self.motions)
                .map(|(p, m)| {
                    let pose = m.pose(t);
                    let mat = motes_render::Mat4::from_scale_rotation_translation(
                        motes::Vec3::splat(pose.scale),
                        pose.rotation,
                        pose.translation,
                    );
                    Prop { mesh: p.mesh.transformed(mat), ..p.clone() }
                })
                .collect();
        }
        &self.posed
    }
}

/// The scene's props as meshes in their own frames.
pub(crate) fn props(scene: &Scene) -> Result<Props, CliError> {
    let local = scene
        .props
        .iter()
        .map(|p| {
            let mesh = motes_view::gizmos::prop_mesh(&p.shape);
            let texture = texture(p.texture.as_deref())?;
            Ok(Prop { mesh, color: p.color, texture })
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let motions: Vec<motes::Motion> = scene.props.iter().map(|p| p.motion.clone()).collect();
    let moving = motions.iter().any(motes::Motion::is_moving);
    Ok(Props { local, motions, posed: Vec::new(), moving })
}

pub fn render(a: &RenderArgs) -> Result<(), CliError> {
    let mut scene = frames::load(&a.sim, a.quiet)?;
    let out = output_kind(&a.out)?;
    let (camera, s) = settings(&scene.render, a)?;
    give_history(&mut scene, &s);
    let pool = frames::pool(a.sim.threads)?;
    let interrupted = frames::interrupt_flag();
    let fps = scene.fps;
    if let Some(n) = a.frames {
        scene.set_duration(n as f64 / fps as f64);
    }
    if let Some(t) = a.time
        && !(t.is_finite() && t >= 0.0)
    {
        return Err(CliError::Usage(format!("--time must be a time in seconds, 0 or more, got {t}")));
    }
    // A still is the frame at --time (or --frame, or the scene's `[render] still`), by
    // default the frame with the most light: found in one run, which keeps a snapshot of the
    // brightest frame so far and draws it at the end.
    if let Output::Still(path) = &out
        && a.frame.is_none()
        && a.time.or(scene.render.still).is_none()
    {
        frames::within_limits(&scene)?;
        if a.profile {
            scene.system.set_profiling(true);
        }
        let clock = std::time::Instant::now();
        let (index, snapshot) = brightest_frame(&mut scene, &pool, &interrupted)?;
        scene.system.restore(&snapshot).map_err(|e| CliError::Run(format!("cannot return to frame {index}: {e}")))?;
        let mut props = props(&scene)?;
        // The search for the brightest frame counts as simulation.
        let mut totals = RenderTotals { simulate: clock.elapsed().as_secs_f64(), ..Default::default() };
        let drawing = std::time::Instant::now();
        let rgba = frame_timed(
            &mut Renderer::default(),
            &scene,
            props.at(scene.system.time() as f32),
            &camera,
            &s,
            &mut totals,
        );
        let png = motes_render::encode_png(s.width, s.height, &rgba).map_err(CliError::Run)?;
        write_atomic(path, &png).map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))?;
        if a.profile {
            totals.encode = (drawing.elapsed().as_secs_f64() - totals.drawing()).max(0.0);
            print_profile(&scene, &totals);
        }
        if !a.quiet {
            out!(
                "frame {index} (t = {:.3} s, the one with the most light) rendered at {}x{} to {}",
                scene.system.time(),
                s.width,
                s.height,
                path.display()
            );
        }
        return Ok(());
    }
    let still_frame = match (&out, a.frame, a.time.or(scene.render.still)) {
        (Output::Still(_), Some(f), _) => Some(f),
        (Output::Still(_), None, Some(t)) => Some(((t * fps).round() as usize).max(1) - 1),
        _ => None,
    };
    // The run ends with the still's frame, which is then its last frame (with steps longer
    // than frames, frames are one per step: the last is the one at or before the still's time).
    let still_frame = still_frame.map(|f| {
        scene.set_duration(f.saturating_add(1) as f64 / fps as f64);
        frames::frame_count(scene.steps, scene.step_length(), fps as f64) - 1
    });
    // --frame, --time and --frames may ask for a longer run than the scene.
    frames::within_limits(&scene)?;
    // A GIF streams to its temporary file frame by frame: a full disk fails at that frame.
    let mut gif = match &out {
        Output::Gif(path) => Some(GifFile::start(path, s.width, s.height, fps)?),
        _ => None,
    };
    let mut renderer = Renderer::default();
    let mut props = props(&scene)?;
    let mut ffmpeg = match &out {
        Output::Mp4(path) => Some(start_ffmpeg(path, s.width, s.height, fps)?),
        _ => None,
    };
    let mut written = 0usize;
    if a.profile {
        scene.system.set_profiling(true);
    }
    let mut totals = RenderTotals::default();
    // Time in the frame callback (drawing, encoding, writing): the rest of the run simulates.
    let mut in_frames = 0.0f64;
    let run_clock = std::time::Instant::now();
    let ran = pool.install(|| {
        frames::run_frames(
            &mut scene,
            0,
            a.quiet,
            &interrupted,
            |_, _| Ok(()),
            |fs, scene| {
                let frame_clock = std::time::Instant::now();
                let drawn = totals.drawing();
                let props = props.at(scene.system.time() as f32);
                let write = |path: &Path, bytes: Vec<u8>| {
                    let png = motes_render::encode_png(s.width, s.height, &bytes).map_err(CliError::Run)?;
                    write_atomic(path, &png).map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
                };
                match &out {
                    Output::Still(path) if Some(fs.index) == still_frame => {
                        write(path, frame_timed(&mut renderer, scene, props, &camera, &s, &mut totals))?
                    }
                    Output::Still(_) => return Ok(()),
                    Output::Sequence(p) => {
                        let path = PathBuf::from(numbered(p, fs.index));
                        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                            std::fs::create_dir_all(dir)
                                .map_err(|e| CliError::Run(format!("cannot create {}: {e}", dir.display())))?;
                        }
                        write(&path, frame_timed(&mut renderer, scene, props, &camera, &s, &mut totals))?;
                    }
                    Output::Gif(_) => {
                        let rgba = frame_timed(&mut renderer, scene, props, &camera, &s, &mut totals);
                        gif.as_mut().expect("started").add(&rgba)?;
                    }
                    Output::Mp4(_) => {
                        let f = ffmpeg.as_mut().expect("started");
                        let stdin = f.child.stdin.as_mut().expect("piped");
                        stdin
                            .write_all(&frame_timed(&mut renderer, scene, props, &camera, &s, &mut totals))
                            .map_err(|e| CliError::Run(format!("ffmpeg stopped taking frames: {e}")))?;
                    }
                }
                written += 1;
                // What the frame took beyond the renderer's phases: tone map, encoding, writing.
                let frame = frame_clock.elapsed().as_secs_f64();
                totals.encode += (frame - (totals.drawing() - drawn)).max(0.0);
                in_frames += frame;
                Ok(())
            },
        )
    });
    totals.simulate = (run_clock.elapsed().as_secs_f64() - in_frames).max(0.0);
    // A run that blew up still says where its time went.
    if ran.is_err() && a.profile {
        print_profile(&scene, &totals);
    }
    let (done, stopped) = ran?;
    // Interrupted, a GIF or a video keeps the frames drawn so far (a shorter animation).
    let kept = |what: &str| {
        if written == 0 {
            format!("interrupted before the first frame; no {what} was written")
        } else {
            format!("interrupted after frame {done}; {} holds the {written} frames drawn so far", a.out.display())
        }
    };
    let finish_clock = std::time::Instant::now();
    let finished = (|| -> Result<(), CliError> {
        match &out {
            Output::Gif(path) => {
                let g = gif.take().expect("started");
                if stopped && written == 0 {
                    return Err(CliError::Interrupted(kept("GIF")));
                }
                g.finish(path)?;
                if stopped {
                    return Err(CliError::Interrupted(kept("GIF")));
                }
            }
            Output::Mp4(path) => {
                let mut f = ffmpeg.take().expect("started");
                drop(f.child.stdin.take());
                let status = f.child.wait().map_err(|e| CliError::Run(format!("ffmpeg: {e}")))?;
                if stopped && written == 0 {
                    return Err(CliError::Interrupted(kept("video")));
                }
                if !status.success() {
                    return Err(CliError::Run(format!("ffmpeg failed ({status}); no video was written")));
                }
                std::fs::rename(&f.tmp, path)
                    .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))?;
                f.done = true;
                if stopped {
                    return Err(CliError::Interrupted(kept("video")));
                }
            }
            _ => {}
        }
        Ok(())
    })();
    totals.finish = finish_clock.elapsed().as_secs_f64();
    if a.profile {
        print_profile(&scene, &totals);
    }
    finished?;
    if !a.quiet {
        let what = if written == 1 { "1 frame".to_string() } else { format!("{written} frames") };
        out!("{what} rendered at {}x{} to {}", s.width, s.height, a.out.display());
    }
    if stopped {
        return Err(CliError::Interrupted(format!("interrupted after frame {done}; every file written is complete")));
    }
    Ok(())
}

/// Gives the particles a position history (8 points) when a style draws through one (trails,
/// ribbons) and the scene keeps none.
pub(crate) fn give_history(scene: &mut Scene, s: &RenderSettings) {
    let needs = |st: Style| matches!(st, Style::Trail | Style::Ribbon { .. });
    if (needs(s.style) || s.layers.iter().any(|l| needs(l.style))) && scene.system.particles().history_len().is_none() {
        scene.system.particles_mut().enable_history(8);
    }
}

/// `--profile`'s tables: the step's stages, then the frame's phases.
fn print_profile(scene: &Scene, totals: &RenderTotals) {
    let mut stdout = std::io::stdout();
    if let Some(p) = scene.system.profile() {
        let steps = p.substeps / u64::from(scene.system.settings.substeps.max(1));
        crate::profile_report::print_step(&mut stdout, p, steps);
    }
    crate::profile_report::print_render(&mut stdout, totals);
}

/// The frame with the most light (the sum over particles of luminance × alpha × size², what an
/// additive image adds up; the camera's view is not considered) and a snapshot of the system
/// at it, from running `scene` to its end: the default still, so that a fireworks still shows
/// the bursts and not the empty sky after them. The earliest such frame on a tie.
fn brightest_frame(
    scene: &mut Scene,
    pool: &rayon::ThreadPool,
    interrupted: &std::sync::atomic::AtomicBool,
) -> Result<(usize, Vec<u8>), CliError> {
    let mut best = (f64::NEG_INFINITY, 0usize, Vec::new());
    let (_, stopped) = pool.install(|| {
        frames::run_frames(
            scene,
            0,
            true,
            interrupted,
            |_, _| Ok(()),
            |fs, scene| {
                let p = scene.system.particles();
                let light: f64 = p
                    .colors()
                    .iter()
                    .zip(p.sizes())
                    .map(|(c, s)| {
                        f64::from((0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z).max(0.0) * c.w.clamp(0.0, 1.0) * s * s)
                    })
                    .sum();
                if light > best.0 {
                    best = (light, fs.index, scene.system.snapshot());
                }
                Ok(())
            },
        )
    })?;
    if stopped {
        return Err(CliError::Interrupted(
            "interrupted while looking for the brightest frame; nothing was written".into(),
        ));
    }
    Ok((best.1, best.2))
}

/// A GIF being written to its temporary file beside `path`; unless finished, dropping it
/// removes the file.
struct GifFile {
    writer: Option<motes_render::GifWriter<std::io::BufWriter<std::fs::File>>>,
    tmp: PathBuf,
    path: PathBuf,
}

impl GifFile {
    fn start(path: &Path, w: u32, h: u32, fps: f32) -> Result<Self, CliError> {
        let fail = |e: String| CliError::Run(format!("cannot write {}: {e}", path.display()));
        let tmp = motes_io::temp_path(path).map_err(|e| fail(e.to_string()))?;
        motes_io::note_pending(&tmp);
        let file = std::fs::File::create(&tmp);
        let mut g = GifFile { writer: None, tmp, path: path.to_path_buf() };
        let file = file.map_err(|e| fail(e.to_string()))?;
        g.writer = Some(motes_render::GifWriter::new(std::io::BufWriter::new(file), w, h, fps).map_err(fail)?);
        Ok(g)
    }

    fn add(&mut self, rgba: &[u8]) -> Result<(), CliError> {
        let path = &self.path;
        self.writer
            .as_mut()
            .expect("open")
            .add(rgba)
            .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
    }

    fn finish(mut self, path: &Path) -> Result<(), CliError> {
        let fail = |e: String| CliError::Run(format!("cannot write {}: {e}", path.display()));
        let buf = self.writer.take().expect("open").finish().map_err(fail)?;
        let file = buf.into_inner().map_err(|e| fail(e.error().to_string()))?;
        file.sync_all().map_err(|e| fail(e.to_string()))?;
        std::fs::rename(&self.tmp, path).map_err(|e| fail(e.to_string()))
    }
}

impl Drop for GifFile {
    fn drop(&mut self) {
        // Not finished (an error, an interruption): nothing half-written is left. After a
        // finish the file was renamed and this removes nothing.
        self.writer = None;
        let _ = std::fs::remove_file(&self.tmp);
        motes_io::forget_pending(&self.tmp);
    }
}

/// A running ffmpeg and its temporary output: unless the video was completed, dropping it stops
/// ffmpeg and removes the temporary file, whatever error ended the render.
struct Ffmpeg {
    child: std::process::Child,
    tmp: PathBuf,
    done: bool,
}

impl Drop for Ffmpeg {
    fn drop(&mut self) {
        if !self.done {
            drop(self.child.stdin.take());
            let _ = self.child.kill();
            let _ = self.child.wait();
            let _ = std::fs::remove_file(&self.tmp);
        }
        motes_io::forget_pending(&self.tmp);
    }
}

/// ffmpeg reading raw RGBA frames on stdin, writing H.264 to a temporary file beside `path`.
fn start_ffmpeg(path: &Path, w: u32, h: u32, fps: f32) -> Result<Ffmpeg, CliError> {
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}.mp4",
        path.file_name().map_or("video".into(), |n| n.to_string_lossy()),
        std::process::id()
    ));
    motes_io::note_pending(&tmp);
    let mut cmd = Command::new("ffmpeg");
    cmd.args([
        "-loglevel",
        "error",
        "-y",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgba",
        "-s",
        &format!("{w}x{h}"),
        "-r",
        &fps.to_string(),
        "-i",
        "-",
    ])
    .args(["-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-movflags", "+faststart"])
    .arg(&tmp)
    .stdin(Stdio::piped());
    // Its own process group, so Ctrl-C reaches motes (which finishes the frame) and not ffmpeg.
    #[cfg(unix)]
    std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
    let child = cmd
        .spawn()
        .map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                CliError::Run("ffmpeg is not installed: install the Debian package `ffmpeg` (apt-get install ffmpeg), or render to a .gif instead".into())
            } else {
                CliError::Run(format!("cannot start ffmpeg: {e}"))
            }
        })?;
    Ok(Ffmpeg { child, tmp, done: false })
}
