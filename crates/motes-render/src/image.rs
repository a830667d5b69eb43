//! Images: linear-light, premultiplied RGBA in f32, tone-mapped and sRGB-encoded on output.

use glam::Vec4;

/// A floating-point image, row-major from the top-left, linear light, premultiplied alpha.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` pixels.
    pub pixels: Vec<Vec4>,
}

/// How linear light is brought into [0, 1] before encoding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToneMap {
    /// Clamp to [0, 1].
    Clamp,
    /// 1 − e^(−exposure·c): highlights roll off instead of clipping (good for additive glow).
    Exponential {
        /// Exposure multiplier. Default 1.
        exposure: f32,
    },
    /// A filmic curve (Narkowicz's fit of ACES, x(2.51x + 0.03)/(x(2.43x + 0.59) + 0.14) of
    /// exposure·c): a toe in the shadows, a long shoulder that keeps HDR highlights' colour.
    Filmic {
        /// Exposure multiplier. Default 1.
        exposure: f32,
    },
}

impl ToneMap {
    /// The displayed linear value of scene-linear `c` (before the sRGB transfer), in [0, 1].
    #[must_use]
    pub fn map(&self, c: glam::Vec3) -> glam::Vec3 {
        match *self {
            ToneMap::Clamp => c,
            ToneMap::Exponential { exposure } => glam::Vec3::ONE - (-c * exposure).exp(),
            ToneMap::Filmic { exposure } => {
                let x = (c * exposure).max(glam::Vec3::ZERO);
                (x * (x * 2.51 + 0.03)) / (x * (x * 2.43 + 0.59) + 0.14)
            }
        }
    }
}

/// Linear to sRGB transfer, per channel.
#[must_use]
pub fn linear_to_srgb(c: f32) -> f32 {
    motes::color::linear_to_srgb(c)
}

impl Image {
    /// An image filled with `color` (straight alpha, linear).
    #[must_use]
    pub fn filled(width: u32, height: u32, color: Vec4) -> Self {
        let pre = Vec4::new(color.x * color.w, color.y * color.w, color.z * color.w, color.w);
        Image { width, height, pixels: vec![pre; (width * height) as usize] }
    }

    /// Resizes to `width × height` (keeping the memory) and fills with `color`.
    pub fn fill(&mut self, width: u32, height: u32, color: Vec4) {
        let pre = Vec4::new(color.x * color.w, color.y * color.w, color.z * color.w, color.w);
        self.width = width;
        self.height = height;
        self.pixels.clear();
        self.pixels.resize((width * height) as usize, pre);
    }

    /// 8-bit sRGB RGBA, tone-mapped (alpha un-premultiplied).
    #[must_use]
    pub fn to_srgb8(&self, tone: ToneMap) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for p in &self.pixels {
            let a = p.w.clamp(0.0, 1.0);
            let mut rgb = if a > 0.0 { p.truncate() / a } else { glam::Vec3::ZERO };
            rgb = tone.map(rgb);
            for c in rgb.to_array() {
                out.push((linear_to_srgb(c) * 255.0 + 0.5) as u8);
            }
            out.push((a * 255.0 + 0.5) as u8);
        }
        out
    }
}

/// A sprite texture: linear light, premultiplied alpha, sampled bilinearly.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Texels, row-major from the top-left.
    pub texels: Vec<Vec4>,
}

impl Texture {
    /// A texture from 8-bit sRGB RGBA pixels (straight alpha), as PNG files hold them.
    #[must_use]
    pub fn from_srgb8(width: u32, height: u32, rgba: &[u8]) -> Self {
        let texels = rgba
            .chunks_exact(4)
            .map(|p| {
                let c = motes::color::srgb8_to_linear([p[0], p[1], p[2], p[3]]);
                (c.truncate() * c.w).extend(c.w)
            })
            .collect();
        Texture { width, height, texels }
    }

    /// The built-in textures, by name, for scenes that ship without image files:
    /// `puff` (a soft, lumpy smoke puff, 64 × 64: a radial falloff modulated by a few octaves
    /// of value noise) and `spark` (a bright core with a four-pointed glint, 32 × 32). White,
    /// premultiplied; the particle's colour tints them.
    #[must_use]
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "puff" => Some(Texture::procedural(64, |u, v| {
                let r2 = u * u + v * v;
                let lumps = (0..3).map(|o| value_noise(u * (3 << o) as f32, v * (3 << o) as f32, o) / (1 << o) as f32);
                let n = lumps.sum::<f32>() / 1.75;
                ((1.0 - r2).max(0.0).powf(1.5) * (0.55 + 0.45 * n)).clamp(0.0, 1.0)
            })),
            "spark" => Some(Texture::procedural(32, |u, v| {
                let core = (-(u * u + v * v) * 18.0).exp();
                let glint = (-(u * u) * 400.0).exp() * (1.0 - v.abs()) + (-(v * v) * 400.0).exp() * (1.0 - u.abs());
                (core + 0.6 * glint).clamp(0.0, 1.0)
            })),
            // Flipbook sheets (4 × 4 frames of 64 texels): a smoke puff that grows, thins and
            // curls over its frames; a flame tongue that licks upward and flickers.
            "smoke-sheet" => Some(Texture::sheet(64, 4, 4, |k, u, v| {
                let age = k as f32 / 15.0;
                let grow = 0.55 + 0.45 * age;
                let (u, v) = (u / grow, v / grow);
                let r2 = u * u + v * v;
                let curl = (0..3)
                    .map(|o| {
                        let f = (3 << o) as f32;
                        value_noise(u * f + 1.7 * age * f, v * f - 1.1 * age * f, 7 + o) / (1 << o) as f32
                    })
                    .sum::<f32>()
                    / 1.75;
                ((1.0 - r2).max(0.0).powf(1.2) * (0.35 + 0.65 * curl) * (1.0 - 0.6 * age)).clamp(0.0, 1.0)
            })),
            "flame-sheet" => Some(Texture::sheet(64, 4, 4, |k, u, v| {
                // v = −1 at the top: the tongue narrows upward and sways with the frame.
                let up = (1.0 - v) * 0.5;
                let sway = 0.18 * (k as f32 * 0.785 + up * 5.0).sin() * up;
                let width = 0.6 * (1.0 - up).max(0.0).powf(0.7);
                let across = ((u - sway) / width.max(1e-3)).abs();
                let body = (1.0 - across * across).max(0.0) * (1.0 - up * up);
                let flicker = 0.75 + 0.25 * value_noise(u * 6.0, v * 6.0 + k as f32 * 0.9, 21);
                (body * flicker * 1.3).clamp(0.0, 1.0)
            })),
            _ => None,
        }
    }

    /// The names [`Texture::builtin`] knows.
    pub const BUILTIN: [&'static str; 4] = ["puff", "spark", "smoke-sheet", "flame-sheet"];

    /// The flipbook layout of a built-in sheet: (rows, columns); none for single textures.
    #[must_use]
    pub fn builtin_sheet(name: &str) -> Option<(u32, u32)> {
        matches!(name, "smoke-sheet" | "flame-sheet").then_some((4, 4))
    }

    /// A white sheet of `rows` × `cols` square frames of side `n`, frame k's alpha
    /// `alpha(k, u, v)` with u and v in [−1, 1].
    fn sheet(n: u32, rows: u32, cols: u32, alpha: impl Fn(u32, f32, f32) -> f32) -> Self {
        let (w, h) = (n * cols, n * rows);
        let texels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let k = (y / n) * cols + x / n;
                let at = |i: u32| 2.0 * ((i % n) as f32 + 0.5) / n as f32 - 1.0;
                let a = alpha(k, at(x), at(y));
                Vec4::new(a, a, a, a)
            })
            .collect();
        Texture { width: w, height: h, texels }
    }

    /// A white square texture of side `n` whose alpha is `alpha(u, v)`, u and v in [−1, 1].
    fn procedural(n: u32, alpha: impl Fn(f32, f32) -> f32) -> Self {
        let texels = (0..n * n)
            .map(|k| {
                let (x, y) = (k % n, k / n);
                let at = |i: u32| 2.0 * (i as f32 + 0.5) / n as f32 - 1.0;
                let a = alpha(at(x), at(y));
                Vec4::new(a, a, a, a)
            })
            .collect();
        Texture { width: n, height: n, texels }
    }

    /// A texture from a PNG file's bytes.
    pub fn from_png(bytes: &[u8]) -> Result<Self, String> {
        let (w, h, rgba) = decode_png(bytes)?;
        Ok(Texture::from_srgb8(w, h, &rgba))
    }

    /// Bilinear sample at `(u, v)` in [0, 1]² (clamped at the edges).
    #[must_use]
    pub fn sample(&self, u: f32, v: f32) -> Vec4 {
        let x = (u * self.width as f32 - 0.5).clamp(0.0, (self.width - 1) as f32);
        let y = (v * self.height as f32 - 0.5).clamp(0.0, (self.height - 1) as f32);
        let (x0, y0) = (x as u32, y as u32);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let t = |x: u32, y: u32| self.texels[(y * self.width + x) as usize];
        let top = t(x0, y0).lerp(t(x1, y0), fx);
        let bottom = t(x0, y1).lerp(t(x1, y1), fx);
        top.lerp(bottom, fy)
    }
}

/// Smooth value noise in [0, 1] on the integer lattice of octave `seed` (a hash per corner,
/// smoothstep between), for the built-in textures.
fn value_noise(x: f32, y: f32, seed: u32) -> f32 {
    let hash = |i: i32, j: i32| {
        let mut h = (i as u32).wrapping_mul(0x8da6_b343)
            ^ (j as u32).wrapping_mul(0xd816_3841)
            ^ seed.wrapping_mul(0xcb1a_b31f);
        h ^= h >> 13;
        h = h.wrapping_mul(0x5bd1_e995);
        h ^= h >> 15;
        (h & 0xffff) as f32 / 65535.0
    };
    let (i, j) = (x.floor() as i32, y.floor() as i32);
    let (fx, fy) = (x - x.floor(), y - y.floor());
    let s = |t: f32| t * t * (3.0 - 2.0 * t);
    let (sx, sy) = (s(fx), s(fy));
    let top = hash(i, j) + (hash(i + 1, j) - hash(i, j)) * sx;
    let bottom = hash(i, j + 1) + (hash(i + 1, j + 1) - hash(i, j + 1)) * sx;
    top + (bottom - top) * sy
}

/// PNG bytes of 8-bit RGBA pixels.
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut w = enc.write_header().map_err(|e| e.to_string())?;
        w.write_image_data(rgba).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Decodes an 8-bit RGBA PNG (for golden tests and textures): width, height, pixels.
pub fn decode_png(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), String> {
    let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
    dec.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = dec.read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size().ok_or("image too large")?];
    let info = reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf.chunks(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        png::ColorType::GrayscaleAlpha => buf.chunks(2).flat_map(|c| [c[0], c[0], c[0], c[1]]).collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        other => return Err(format!("unsupported PNG colour type {other:?}")),
    };
    Ok((info.width, info.height, rgba))
}

/// GIF bytes of frames of 8-bit RGBA pixels at `fps`, looping forever.
pub fn encode_gif(width: u32, height: u32, frames: &[Vec<u8>], fps: f32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut gif = GifWriter::new(&mut out, width, height, fps)?;
        for f in frames {
            gif.add(f)?;
        }
    }
    Ok(out)
}

/// A looping GIF written frame by frame as the frames come (each with its own palette), so a
/// long render holds no frames in memory and a write error (a full disk) shows at the frame
/// that met it, not after the whole render.
pub struct GifWriter<W: std::io::Write> {
    enc: gif::Encoder<W>,
    size: (u16, u16),
    delay: u16,
}

impl<W: std::io::Write> GifWriter<W> {
    /// Starts a GIF of `width` × `height` pixels at `fps` frames per second on `out`.
    pub fn new(out: W, width: u32, height: u32, fps: f32) -> Result<Self, String> {
        let (w, h) = (
            u16::try_from(width).map_err(|_| "GIF width above 65535")?,
            u16::try_from(height).map_err(|_| "GIF height above 65535")?,
        );
        let mut enc = gif::Encoder::new(out, w, h, &[]).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(|e| e.to_string())?;
        Ok(GifWriter { enc, size: (w, h), delay: (100.0 / fps.max(1.0)).round().max(1.0) as u16 })
    }

    /// Appends one frame of straight RGBA bytes (`width × height × 4`).
    pub fn add(&mut self, rgba: &[u8]) -> Result<(), String> {
        let mut rgba = rgba.to_vec();
        let mut frame = gif::Frame::from_rgba_speed(self.size.0, self.size.1, &mut rgba, 10);
        frame.delay = self.delay;
        frame.dispose = gif::DisposalMethod::Background;
        self.enc.write_frame(&frame).map_err(|e| e.to_string())
    }

    /// Ends the GIF (its trailer) and hands back the writer.
    pub fn finish(self) -> Result<W, String> {
        self.enc.into_inner().map_err(|e| e.to_string())
    }
}
