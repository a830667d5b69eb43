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

/// One corner of a triangle to draw: on screen, its view depth, normal and texture coordinate.
#[derive(Clone, Copy)]
struct Corner {
    at: Vec2,
    z: f32,
    n: Vec3,
    uv: Vec2,
}

/// Draws `props` into `img` (opaque) and `zbuf` (view depth per pixel, metres). Triangles that
/// cross the near plane are clipped against it (the part in front drawn, as a walk-through
/// camera inside a room needs), not dropped.
pub(crate) fn draw_props(props: &[Prop], view: &View, img: &mut Image, zbuf: &mut [f32]) {
    let light = light_dir();
    for prop in props {
        let m = &prop.mesh;
        let screen: Vec<Option<(Vec2, f32)>> =
            m.positions.iter().map(|p| view.project(*p).map(|s| (Vec2::new(s.x, s.y), s.depth))).collect();
        for t in &m.triangles {
            let [i0, i1, i2] = t.map(|i| i as usize);
            let corner = |i: usize, (at, z): (Vec2, f32)| Corner { at, z, n: m.normals[i], uv: uv_of(m, i) };
            if let (Some(a), Some(b), Some(c)) = (screen[i0], screen[i1], screen[i2]) {
                fill(prop, [corner(i0, a), corner(i1, b), corner(i2, c)], view, light, img, zbuf);
                continue;
            }
            // Some corner is behind the near plane: keep the polygon in front of it
            // (Sutherland–Hodgman against one plane), then fan it into triangles.
            let Some((clipped, n)) = clip_near(m, [i0, i1, i2], view) else { continue };
            for k in 1..n - 1 {
                fill(prop, [clipped[0], clipped[k], clipped[k + 1]], view, light, img, zbuf);
            }
        }
    }
}

/// Corner `i`'s texture coordinate (zero for a mesh without them).
fn uv_of(m: &Mesh, i: usize) -> Vec2 {
    m.uvs.get(i).copied().unwrap_or(Vec2::ZERO)
}

/// The part of triangle `idx` in front of the near plane: up to four projected corners (the
/// first `n` of the array).
fn clip_near(m: &Mesh, idx: [usize; 3], view: &View) -> Option<([Corner; 4], usize)> {
    let depth = |i: usize| view.depth_and_near(m.positions[i]);
    // Just beyond the plane, so that the crossing points project.
    let near = depth(idx[0])?.1 * 1.001;
    let none = Corner { at: Vec2::ZERO, z: 0.0, n: Vec3::ZERO, uv: Vec2::ZERO };
    let (mut out, mut n) = ([none; 4], 0);
    for k in 0..3 {
        let (i, j) = (idx[k], idx[(k + 1) % 3]);
        let (di, dj) = (depth(i)?.0, depth(j)?.0);
        let vertex = |s: f32| {
            let p = m.positions[i].lerp(m.positions[j], s);
            let q = view.project(p)?;
            Some(Corner {
                at: Vec2::new(q.x, q.y),
                z: q.depth,
                n: m.normals[i].lerp(m.normals[j], s),
                uv: uv_of(m, i).lerp(uv_of(m, j), s),
            })
        };
        if di >= near {
            out[n] = vertex(0.0)?;
            n += 1;
        }
        if (di >= near) != (dj >= near) {
            out[n] = vertex((near - di) / (dj - di))?;
            n += 1;
        }
    }
    (n >= 3).then_some((out, n))
}

/// Rasterises one triangle of `prop` with depth test, Lambert shading and its texture.
fn fill(prop: &Prop, c: [Corner; 3], view: &View, light: Vec3, img: &mut Image, zbuf: &mut [f32]) {
    let (w, h) = (img.width as i32, img.height as i32);
    let perspective = view.is_perspective();
    let [(a, za), (b, zb), (cc, zc)] = c.map(|k| (k.at, k.z));
    let area = (b - a).perp_dot(cc - a);
    if area.abs() < 1e-12 {
        return;
    }
    let lo = a.min(b).min(cc).floor().max(Vec2::ZERO);
    let hi = a.max(b).max(cc).ceil().min(Vec2::new(w as f32, h as f32));
    let (inv_a, inv_b, inv_c) = (1.0 / za, 1.0 / zb, 1.0 / zc);
    for y in lo.y as i32..hi.y as i32 {
        for x in lo.x as i32..hi.x as i32 {
            let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            // Barycentric weights from the edge functions (either winding).
            let wa = (cc - b).perp_dot(q - b) / area;
            let wb = (a - cc).perp_dot(q - cc) / area;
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
            let n = (c[0].n * pa + c[1].n * pb + c[2].n * pc).normalize_or(Vec3::Y);
            let mut albedo = prop.color.truncate();
            if let Some(tex) = &prop.texture {
                let uv = c[0].uv * pa + c[1].uv * pb + c[2].uv * pc;
                albedo *= tex.sample(uv.x, uv.y).truncate();
            }
            let diffuse = n.dot(light).max(0.0);
            zbuf[idx] = z;
            img.pixels[idx] = (albedo * (0.18 + 0.82 * diffuse)).extend(1.0);
        }
    }
}
