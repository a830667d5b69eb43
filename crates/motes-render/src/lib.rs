//! # motes-render — a headless software renderer
//!
//! Draws a [`motes::Particles`] store as round splats, points, velocity-stretched sparks or
//! trails, alpha-blended back to front across the whole scene (lecture 000: A over B is not B over
//! A), or additively for glow, in linear light in a float buffer; then tone-maps and encodes
//! sRGB PNG or GIF. Screen tiles are blended in parallel.
//!
//! ```
//! use motes::prelude::*;
//! use motes_render::{Camera, RenderSettings, render, encode_png, ToneMap};
//!
//! let mut sys = ParticleSystem::new(Settings::default());
//! sys.add_particle(NewParticle { position: Vec3::new(0.0, 1.0, 0.0), size: 0.5, color: Vec4::new(1.0, 0.4, 0.1, 0.8), ..Default::default() });
//! let img = render(sys.particles(), &Camera::default(), 0.0, &RenderSettings { width: 64, height: 48, ..Default::default() });
//! let png = encode_png(img.width, img.height, &img.to_srgb8(ToneMap::Clamp)).unwrap();
//! assert!(png.starts_with(b"\x89PNG"));
//! ```

#![warn(missing_docs)]

mod bins;
mod blackbody;
mod blend;
mod bloom;
mod camera;
mod image;
mod metaballs;
mod paint;
mod raster;
mod render;
mod ribbon;
mod volume;

pub use blackbody::{chromaticity as blackbody_color, xyz as blackbody_xyz};
pub use bloom::{Bloom, BloomScratch, apply as apply_bloom};
pub use camera::{Camera, Projection, ScreenPoint, View};
pub use glam::Mat4;
pub use image::{GifWriter, Image, Texture, ToneMap, decode_png, encode_gif, encode_png, linear_to_srgb};
pub use metaballs::BlobMode;
/// A prop's triangles, normals and texture coordinates (the core's procedural surfaces).
pub use motes::surface::Surface as Mesh;
pub use paint::{FlipBy, Flipbook, Light, SplatFalloff};
pub use raster::Prop;
pub use render::{Blend, Layer, RenderSettings, Renderer, Style, Timings, difference, pixel, render, render_timed};
pub use volume::{Volume, VolumeLight};
