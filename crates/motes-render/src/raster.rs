//! The z-buffer triangle rasteriser for props: perspective-correct normals and texture
//! coordinates, smooth (per-pixel Lambert) shading, a depth buffer the particles are tested
//! against.

use crate::Mesh;
use crate::camera::View;
use crate::image::{Image, Texture};
use glam::{Vec2, Vec3, Vec4};
use std::sync::Arc;

/// A mesh in the scene with its surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Prop {
    /// The mesh, in world space.
    pub mesh: Mesh,
    /// Base colour, linear RGB (alpha ignored: props are opaque). Default light grey.
    pub color: Vec4,
    /// Optional texture, sampled at the mesh's (u, v). Default none.
    pub texture: Option<Arc<Texture>>,
}

impl Prop {
    /// A plain prop of `color`.
    #[must_use]
    pub fn new(mesh: Mesh, color: Vec4) -> Self {
        Prop { mesh, color, texture: None }
    }
}

/// Direction towards the light (world space), shared by props and metaballs.
pub(crate) fn light_dir() -> Vec3 {
    Vec3::new(-0.4, 0.8, 0.45).normalize()
}

/// Draws `props` into `img` (opaque) and `zbuf` (view depth per pixel, metres).
pub(crate) fn draw_props(props: &[Prop], view: &View, img: &mut Image, zbuf: &mut [f32]) {
    let (w, h) = (img.width as i32, img.height as i32);
    let light = light_dir();
    let perspective = view.is_perspective();
    for prop in props {
        let m = &prop.mesh;
        let screen: Vec<Option<(Vec2, f32)>> =
            m.positions.iter().map(|p| view.project(*p).map(|s| (Vec2::new(s.x, s.y), s.depth))).collect();
        for t in &m.triangles {
            let [i0, i1, i2] = t.map(|i| i as usize);
            let (Some((a, za)), Some((b, zb)), Some((c, zc))) = (screen[i0], screen[i1], screen[i2]) else { continue };
            let area = (b - a).perp_dot(c - a);
            if area.abs() < 1e-12 {
                continue;
            }
            let lo = a.min(b).min(c).floor().max(Vec2::ZERO);
            let hi = a.max(b).max(c).ceil().min(Vec2::new(w as f32, h as f32));
            let (inv_a, inv_b, inv_c) = (1.0 / za, 1.0 / zb, 1.0 / zc);
            for y in lo.y as i32..hi.y as i32 {
                for x in lo.x as i32..hi.x as i32 {
                    let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    // Barycentric weights from the edge functions (either winding).
                    let wa = (c - b).perp_dot(q - b) / area;
                    let wb = (a - c).perp_dot(q - c) / area;
                    let wc = 1.0 - wa - wb;
                    if wa < 0.0 || wb < 0.0 || wc < 0.0 {
                        continue;
                    }
                    // Perspective-correct: interpolate attribute/z and 1/z (orthographic: linear).
                    let (z, pa, pb, pc) = if perspective {
                        let z = 1.0 / (wa * inv_a + wb * inv_b + wc * inv_c);
                        (z, wa * inv_a * z, wb * inv_b * z, wc * inv_c * z)
                    } else {
                        (wa * za + wb * zb + wc * zc, wa, wb, wc)
                    };
                    let idx = (y * w + x) as usize;
                    if z.is_nan() || z >= zbuf[idx] {
                        continue;
                    }
                    let n = (m.normals[i0] * pa + m.normals[i1] * pb + m.normals[i2] * pc).normalize_or(Vec3::Y);
                    let mut albedo = prop.color.truncate();
                    if let Some(tex) = &prop.texture {
                        let uv = m.uvs[i0] * pa + m.uvs[i1] * pb + m.uvs[i2] * pc;
                        albedo *= tex.sample(uv.x, uv.y).truncate();
                    }
                    let diffuse = n.dot(light).max(0.0);
                    zbuf[idx] = z;
                    img.pixels[idx] = (albedo * (0.18 + 0.82 * diffuse)).extend(1.0);
                }
            }
        }
    }
}
