//! Blobby objects (lecture 000): each particle is a metaball, the field is the sum of their
//! kernels, and each pixel's ray is cast against it — either to the surface where the field
//! reaches a threshold (found by root finding, shaded with the field's gradient as the normal),
//! or accumulating the field along the ray as opacity.

use crate::camera::View;
use crate::image::Image;
use glam::Vec3;
use motes::Particles;
use rayon::prelude::*;

/// How the blobs are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlobMode {
    /// The implicit surface field = `threshold`, shaded.
    Surface {
        /// Iso-value of the surface, in (0, 1). Default 0.3.
        threshold: f32,
    },
    /// The field integrated along the ray as opacity: α = 1 − e^(−density·∫field).
    Density {
        /// Opacity per metre of unit field. Default 4.
        density: f32,
    },
}

/// Wyvill's kernel (1 − r²)³ for r < 1, in units of the ball radius, and its radial
/// derivative factor.
#[inline]
fn kernel(d2: f32, inv_r2: f32) -> f32 {
    let u = 1.0 - d2 * inv_r2;
    if u > 0.0 { u * u * u } else { 0.0 }
}

struct Ball {
    c: Vec3,
    r: f32,
    inv_r2: f32,
    color: Vec3,
}

/// Draws every particle as a metaball of radius `size × size_scale` (metres) over `img`, rays
/// stopping at the props' depths in `zbuf`.
pub(crate) fn render_blobs(p: &Particles, view: &View, size_scale: f32, mode: BlobMode, img: &mut Image, zbuf: &[f32]) {
    let width = view.width;
    let balls: Vec<Ball> = (0..p.len())
        .map(|i| {
            let r = (p.sizes()[i] * size_scale).max(1e-4);
            Ball { c: p.positions()[i], r, inv_r2: 1.0 / (r * r), color: p.colors()[i].truncate() }
        })
        .collect();
    let light = crate::raster::light_dir();
    let smallest = balls.iter().map(|b| b.r).fold(f32::INFINITY, f32::min);
    let forward = view.ray(0.5 * view.width as f32, 0.5 * view.height as f32).1;
    img.pixels.par_chunks_mut(width as usize).zip(zbuf.par_chunks(width as usize)).enumerate().for_each(
        |(y, (row, zrow))| {
            let mut near: Vec<usize> = Vec::new();
            for (x, px) in row.iter_mut().enumerate() {
                let (eye, dir) = view.ray(x as f32 + 0.5, y as f32 + 0.5);
                // Balls the ray passes within reach of, and the interval of the ray inside any.
                near.clear();
                let (mut t0, mut t1) = (f32::INFINITY, 0.0f32);
                for (k, b) in balls.iter().enumerate() {
                    let oc = b.c - eye;
                    let tc = oc.dot(dir);
                    let d2 = oc.length_squared() - tc * tc;
                    if d2 < b.r * b.r && tc + b.r > 0.0 {
                        let half = (b.r * b.r - d2).sqrt();
                        t0 = t0.min((tc - half).max(0.0));
                        t1 = t1.max(tc + half);
                        near.push(k);
                    }
                }
                if near.is_empty() {
                    continue;
                }
                // Stop at a prop in front (the z-buffer holds view depths along `forward`).
                let cos = dir.dot(forward).max(1e-6);
                t1 = t1.min(zrow[x] / cos);
                if t1 <= t0 {
                    continue;
                }
                let field = |q: Vec3| {
                    near.iter().map(|&k| kernel((q - balls[k].c).length_squared(), balls[k].inv_r2)).sum::<f32>()
                };
                // Steps small enough for the smallest ball to be seen.
                let steps = (((t1 - t0) / (0.25 * smallest)).ceil() as usize).clamp(96, 4096);
                let dt = (t1 - t0) / steps as f32;
                match mode {
                    BlobMode::Surface { threshold } => {
                        let mut prev_t = t0;
                        let mut prev_f = field(eye + dir * t0);
                        for s in 1..=steps {
                            let t = t0 + dt * s as f32;
                            let f = field(eye + dir * t);
                            if f >= threshold && prev_f < threshold {
                                // Bisection between the two samples.
                                let (mut a, mut b) = (prev_t, t);
                                for _ in 0..20 {
                                    let m = 0.5 * (a + b);
                                    if field(eye + dir * m) >= threshold { b = m } else { a = m }
                                }
                                let q = eye + dir * b;
                                // Normal = −∇field; colour = kernel-weighted mean of the balls'.
                                let (mut grad, mut wsum, mut col) = (Vec3::ZERO, 0.0f32, Vec3::ZERO);
                                for &k in &near {
                                    let bl = &balls[k];
                                    let d = q - bl.c;
                                    let u = 1.0 - d.length_squared() * bl.inv_r2;
                                    if u > 0.0 {
                                        grad += d * (-6.0 * u * u * bl.inv_r2);
                                        let w = u * u * u;
                                        wsum += w;
                                        col += bl.color * w;
                                    }
                                }
                                let n = (-grad).normalize_or(-dir);
                                let albedo = if wsum > 0.0 { col / wsum } else { Vec3::ONE };
                                let diffuse = n.dot(light).max(0.0);
                                let half = (light - dir).normalize_or(light);
                                let spec = n.dot(half).max(0.0).powf(40.0) * 0.35;
                                *px = (albedo * (0.15 + 0.85 * diffuse) + Vec3::splat(spec)).extend(1.0);
                                break;
                            }
                            prev_t = t;
                            prev_f = f;
                        }
                    }
                    BlobMode::Density { density } => {
                        let (mut integral, mut col, mut wsum) = (0.0f32, Vec3::ZERO, 0.0f32);
                        for s in 0..steps {
                            let q = eye + dir * (t0 + dt * (s as f32 + 0.5));
                            for &k in &near {
                                let w = kernel((q - balls[k].c).length_squared(), balls[k].inv_r2);
                                integral += w * dt;
                                col += balls[k].color * w;
                                wsum += w;
                            }
                        }
                        let alpha = 1.0 - (-density * integral).exp();
                        let c = if wsum > 0.0 { col / wsum } else { Vec3::ZERO };
                        *px = (c * alpha).extend(alpha) + *px * (1.0 - alpha);
                    }
                }
            }
        },
    );
}
