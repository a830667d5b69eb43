//! `[[collider]]` tables (and props that collide): the analytic shapes, the signed-distance
//! primitives, height fields from images, noise or formulas, triangle meshes from OBJ and PLY
//! files, and the placement and motion every collider may have.

use crate::checker::{Checker, span_of};
use crate::convert::response;
use crate::spec::*;
use motes::prelude::*;
use motes::{HeightField, HeightFormula, Motion, Primitive, TriMesh, Vec2};
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;
use toml::Spanned;

/// Most samples per side of a height field (2049² samples, 16 MiB).
const MAX_SAMPLES: u32 = 2049;

pub(crate) fn collider(c: &ColliderSpec, at: Option<Range<usize>>, ck: &mut Checker) -> Option<Collider> {
    let mut out = vec![];
    if let Some(p) = &c.plane {
        let shape = ColliderShape::Plane {
            point: ck.vec(p.point, "point", None),
            normal: ck.direction(&p.normal, "the plane normal"),
        };
        out.push(response(ck, &p.resilience, &p.friction, p.kill, shape));
    }
    if let Some(s) = &c.sphere {
        let shape = ColliderShape::Sphere {
            center: ck.vec(s.center, "center", None),
            radius: ck.positive(&s.radius, "the sphere radius", "metres"),
            container: s.container,
        };
        out.push(response(ck, &s.resilience, &s.friction, s.kill, shape));
    }
    if let Some(b) = &c.aabb {
        let min = ck.vec(*b.min.get_ref(), "min", span_of(&b.min));
        let max = ck.vec(b.max, "max", span_of(&b.min));
        if !min.cmplt(max).all() {
            ck.error(format!("the box's min {min} must be below its max {max} on every axis"), span_of(&b.min), None);
        }
        out.push(response(
            ck,
            &b.resilience,
            &b.friction,
            b.kill,
            ColliderShape::Box { min, max, container: b.container },
        ));
    }
    if let Some(s) = &c.capsule {
        let a = ck.vec(s.a, "a", span_of(&s.b));
        let b = ck.vec(*s.b.get_ref(), "b", span_of(&s.b));
        let radius = ck.positive(&s.radius, "the capsule radius", "metres");
        let shape = ColliderShape::Primitive(Primitive::Capsule { a, b, radius });
        out.push(response(ck, &s.resilience, &s.friction, s.kill, shape));
    }
    if let Some(s) = &c.cylinder {
        let radius = ck.positive(&s.radius, "the cylinder radius", "metres");
        let top_radius = s.top_radius.as_ref().map_or(radius, |r| ck.non_negative(r, "top_radius"));
        let height = ck.positive(&s.height, "the cylinder height", "metres");
        let shape = ColliderShape::Primitive(Primitive::Cylinder { radius, top_radius, height });
        out.push(response(ck, &s.resilience, &s.friction, s.kill, shape));
    }
    if let Some(s) = &c.torus {
        let major = ck.positive(&s.major, "the torus major radius", "metres");
        let minor = ck.positive(&s.minor, "the torus minor radius", "metres");
        if minor >= major {
            ck.error(
                format!("the torus tube (minor = {minor}) must be thinner than its ring (major = {major})"),
                span_of(&s.minor),
                Some("a torus with minor ≥ major closes up on its axis; use a sphere or a capsule"),
            );
        }
        let shape = ColliderShape::Primitive(Primitive::Torus { major, minor });
        out.push(response(ck, &s.resilience, &s.friction, s.kill, shape));
    }
    if let Some(h) = &c.height_field
        && let Some(field) = height_field(h, ck)
    {
        let s = h.get_ref();
        out.push(response(ck, &s.resilience, &s.friction, s.kill, ColliderShape::HeightField(field)));
    }
    if let Some(m) = &c.mesh
        && let Some(mesh) = mesh_file(&m.get_ref().file, m.get_ref().solid.unwrap_or(true), ck)
    {
        let s = m.get_ref();
        let shape = match &s.sdf {
            None => ColliderShape::Mesh(mesh),
            Some(cells) if !(4..=256).contains(cells.get_ref()) => {
                ck.error(
                    format!(
                        "sdf is the distance grid's cells along the mesh's longest side, 4 to 256; found {}",
                        cells.get_ref()
                    ),
                    span_of(cells),
                    None,
                );
                ColliderShape::Mesh(mesh)
            }
            Some(_) if !mesh.is_solid() => {
                ck.error(
                    "a distance grid needs a closed mesh with an inside",
                    span_of(m),
                    Some("drop `solid = false`, or collide with the triangles (no `sdf`)"),
                );
                ColliderShape::Mesh(mesh)
            }
            Some(cells) => ColliderShape::Sdf(Arc::new(motes::SdfGrid::bake(&mesh, *cells.get_ref() as usize))),
        };
        out.push(response(ck, &s.resilience, &s.friction, s.kill, shape));
    }
    let motion = motion(&c.position, &c.rotation, &c.scale, &c.spin, ck);
    let penalty = c.penalty.as_ref().map(|p| penalty(p, ck));
    match out.len() {
        1 => out.pop().map(|mut c| {
            c.penalty = penalty;
            check_penalty_on_sheet(&c, at.clone(), ck);
            place(c, motion)
        }),
        0 => {
            if c.height_field.is_none() && c.mesh.is_none() {
                ck.error(
                    "a [[collider]] table needs one of plane, sphere, box, capsule, cylinder, torus, height_field or mesh",
                    at,
                    Some("for example `plane = { normal = [0, 1, 0] }`"),
                );
            }
            None
        }
        _ => {
            ck.error(
                "a [[collider]] table holds one collider; this one holds several",
                at,
                Some("start a new [[collider]] table for each"),
            );
            None
        }
    }
}

/// The collider placed by `motion`. A still placement of a mesh or a height field (and a
/// sphere) is baked into the shape, so the collider stays in world space with its fast paths
/// and its broad phase; anything else keeps the motion.
pub(crate) fn place(mut c: Collider, motion: Option<Motion>) -> Collider {
    let Some(motion) = motion else { return c };
    if motion.is_moving() {
        return c.with_motion(motion);
    }
    let pose = motion.pose(0.0);
    let upright = pose.rotation.abs_diff_eq(motes::Quat::IDENTITY, 1e-7);
    let baked = match &c.shape {
        ColliderShape::Mesh(m) => {
            let v = m.vertices().iter().map(|p| pose.point(*p)).collect();
            TriMesh::new(v, m.triangles().to_vec(), m.is_solid()).ok().map(|m| ColliderShape::Mesh(Arc::new(m)))
        }
        ColliderShape::HeightField(f) if upright => {
            let heights = f.heights.iter().map(|h| h * pose.scale).collect();
            let origin = pose.point(f.origin);
            Some(ColliderShape::HeightField(Arc::new(HeightField::new(
                origin,
                f.size * pose.scale,
                f.nx,
                f.nz,
                heights,
            ))))
        }
        ColliderShape::Sphere { center, radius, container } => Some(ColliderShape::Sphere {
            center: pose.point(*center),
            radius: radius * pose.scale,
            container: *container,
        }),
        _ => None,
    };
    match baked {
        Some(shape) => {
            c.shape = shape;
            c
        }
        None => c.with_motion(motion),
    }
}

/// A penalty on a two-sided mesh needs a reach: a sheet has no inside, so its distance is never
/// below 0.
pub(crate) fn check_penalty_on_sheet(c: &Collider, at: Option<Range<usize>>, ck: &mut Checker) {
    if let (Some(p), ColliderShape::Mesh(m)) = (c.penalty, &c.shape)
        && !m.is_solid()
        && p.reach <= 0.0
    {
        ck.error(
            "a penalty on a two-sided mesh needs a reach above 0",
            at,
            Some("a sheet has no inside: it pushes particles within `reach` of either side"),
        );
    }
}

/// Collision by repulsion: `penalty = { stiffness, damping, reach }`.
pub(crate) fn penalty(p: &Spanned<PenaltySpec>, ck: &mut Checker) -> motes::Penalty {
    let p = p.get_ref();
    motes::Penalty {
        stiffness: ck.positive(&p.stiffness, "the penalty stiffness", "N/m"),
        damping: p.damping.as_ref().map_or(0.0, |d| ck.non_negative(d, "the penalty damping")),
        reach: p.reach.as_ref().map_or(0.0, |r| ck.non_negative(r, "the penalty reach")),
    }
}

/// The placement and motion from `position`, `rotation`, `scale` and `spin`; `None` when the
/// table has none of them (the shape is in world space).
pub(crate) fn motion(
    position: &Option<Spanned<PositionSpec>>,
    rotation: &Option<Spanned<RotationSpec>>,
    scale: &Option<CurveSpec>,
    spin: &Option<Spanned<SpinSpec>>,
    ck: &mut Checker,
) -> Option<Motion> {
    if position.is_none() && rotation.is_none() && scale.is_none() && spin.is_none() {
        return None;
    }
    let transform = crate::convert::animated(position, rotation, scale, ck);
    if let Curve::Keys(keys) = &transform.scale
        && keys.iter().any(|k| k.value <= 0.0)
    {
        ck.error("a collider's scale must stay above 0", None, Some("scale is a uniform factor; 1 keeps the size"));
    }
    if let Curve::Constant(s) = transform.scale
        && s <= 0.0
    {
        ck.error(format!("a collider's scale must be above 0, found {s}"), None, None);
    }
    let spin = spin.as_ref().map_or(Vec3::ZERO, |s| {
        let axis = ck.direction(&s.get_ref().axis, "the spin axis");
        let rate = ck.finite(*s.get_ref().deg_per_s.get_ref(), "deg_per_s", span_of(&s.get_ref().deg_per_s));
        axis * rate.to_radians()
    });
    Some(Motion { transform, spin, frame: None })
}

/// A height field in its local frame: the footprint centred on the origin, heights above y = 0.
pub(crate) fn height_field(h: &Spanned<HeightFieldSpec>, ck: &mut Checker) -> Option<Arc<HeightField>> {
    let at = span_of(h);
    let s = h.get_ref();
    let [sx, sz] = *s.size.get_ref();
    if !(sx.is_finite() && sz.is_finite() && sx > 0.0 && sz > 0.0) {
        ck.error(
            format!("a height field's size must be two positive lengths, found [{sx}, {sz}]"),
            span_of(&s.size),
            Some("size = [x extent, z extent] in metres"),
        );
        return None;
    }
    let size = Vec2::new(sx, sz);
    let origin = Vec3::new(-0.5 * sx, 0.0, -0.5 * sz);
    let sources = [s.image.is_some(), s.noise.is_some(), s.formula.is_some()].iter().filter(|b| **b).count();
    if sources != 1 {
        ck.error(
            "a height field needs exactly one of image, noise or formula",
            at,
            Some("for example `noise = { frequency = 0.1, octaves = 5 }` or `image = \"terrain.png\"`"),
        );
        return None;
    }
    let (lo, hi) = match &s.heights {
        Some(r) => {
            let [a, b] = *r.get_ref();
            if !(a.is_finite() && b.is_finite() && a < b) {
                ck.error(format!("heights = [low, high] needs low below high, found [{a}, {b}]"), span_of(r), None);
                return None;
            }
            (a, b)
        }
        None => (0.0, 1.0),
    };
    let resolution = match &s.resolution {
        Some(r) if !(2..=MAX_SAMPLES).contains(r.get_ref()) => {
            ck.error(
                format!("resolution must be between 2 and {MAX_SAMPLES} samples per side, found {}", r.get_ref()),
                span_of(r),
                None,
            );
            return None;
        }
        Some(r) => *r.get_ref() as usize,
        None => 129,
    };
    if let Some(image) = &s.image {
        let path = resolve(ck, image, "height-field image")?;
        return match grey_png(&path) {
            Ok((w, hgt, values)) => {
                let heights = values.iter().map(|v| lo + (hi - lo) * v).collect();
                finite_field(origin, size, w, hgt, heights, at, ck)
            }
            Err(why) => {
                ck.error(
                    format!("the height-field image {}: {why}", path.display()),
                    span_of(image),
                    Some("give a grey-scale PNG (8 or 16 bits), black the lowest and white the highest"),
                );
                None
            }
        };
    }
    if let Some(n) = &s.noise {
        let spec = n.get_ref();
        let frequency = ck.positive(&spec.frequency, "the noise frequency", "cycles per metre");
        let octaves = spec.octaves.as_ref().map_or(5, |o| *o.get_ref());
        if !(1..=12).contains(&octaves) {
            ck.error(
                format!("octaves must be between 1 and 12, found {octaves}"),
                spec.octaves.as_ref().and_then(span_of),
                None,
            );
            return None;
        }
        let gain = spec.gain.as_ref().map_or(0.5, |g| ck.positive(g, "the noise gain", ""));
        let nyquist = (resolution - 1) as f32 / (2.0 * sx.max(sz));
        if frequency > nyquist {
            ck.warn(
                format!("noise of {frequency} cycles per metre is finer than the grid resolves ({nyquist} at most): it aliases"),
                span_of(&spec.frequency),
                "lower the frequency or raise the resolution",
            );
        }
        let raw = HeightField::sample_grid(origin, size, resolution, resolution, |x, z| {
            HeightField::fbm(x, z, frequency, octaves, gain, spec.seed)
        });
        // Spread the samples over [low, high].
        let (mn, mx) = raw.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), h| (a.min(*h), b.max(*h)));
        let span = (mx - mn).max(1e-12);
        let heights = raw.iter().map(|h| lo + (hi - lo) * (h - mn) / span).collect();
        return finite_field(origin, size, resolution, resolution, heights, at, ck);
    }
    let f = s.formula.as_ref().expect("one source");
    let formula = match f.get_ref().as_str() {
        "hill" => HeightFormula::Hill,
        "ripples" => HeightFormula::Ripples,
        "saddle" => HeightFormula::Saddle,
        "waves" => HeightFormula::Waves,
        other => {
            ck.error(
                format!("there is no height formula \"{other}\""),
                span_of(f),
                Some("the formulas are hill, ripples, saddle and waves"),
            );
            return None;
        }
    };
    let amplitude = s.amplitude.as_ref().map_or(1.0, |a| ck.finite(*a.get_ref(), "amplitude", span_of(a)));
    let width = s.width.as_ref().map_or(0.25 * sx.min(sz), |w| ck.positive(w, "the formula's width", "metres"));
    let heights = HeightField::sample_grid(origin, size, resolution, resolution, |x, z| {
        lo + formula.eval(x, z, amplitude, width)
    });
    finite_field(origin, size, resolution, resolution, heights, at, ck)
}

/// The field, if every height is a finite number (huge sizes, frequencies or heights, or a
/// vanishing width, can overflow).
fn finite_field(
    origin: Vec3,
    size: Vec2,
    nx: usize,
    nz: usize,
    heights: Vec<f32>,
    at: Option<Range<usize>>,
    ck: &mut Checker,
) -> Option<Arc<HeightField>> {
    if !origin.is_finite() || !size.is_finite() || heights.iter().any(|h| !h.is_finite()) {
        ck.error(
            "this height field's heights overflow to infinity or are not numbers",
            at,
            Some("check heights, size, frequency and width: they must stay well within f32's range"),
        );
        return None;
    }
    Some(Arc::new(HeightField::new(origin, size, nx, nz, heights)))
}

fn resolve(ck: &mut Checker, name: &Spanned<String>, what: &str) -> Option<std::path::PathBuf> {
    let path = ck.dir.clone().unwrap_or_default().join(name.get_ref());
    if path.is_file() {
        Some(path)
    } else {
        ck.error(
            format!("the {what} {} does not exist", path.display()),
            span_of(name),
            Some("paths are relative to the scene file's folder"),
        );
        None
    }
}

/// A grey-scale PNG as (width, height, values in [0, 1], row-major, the top row first).
fn grey_png(path: &Path) -> Result<(usize, usize, Vec<f32>), String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder.read_info().map_err(|e| format!("not a readable PNG ({e})"))?;
    let info = reader.info();
    let (w, h) = (info.width as usize, info.height as usize);
    let (color, depth) = (info.color_type, info.bit_depth);
    let channels = match color {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        other => return Err(format!("it is {other:?}, not grey-scale")),
    };
    if w < 2 || h < 2 {
        return Err(format!("it is {w} × {h} pixels; a height field needs at least 2 × 2"));
    }
    if w > MAX_SAMPLES as usize || h > MAX_SAMPLES as usize {
        return Err(format!("it is {w} × {h} pixels; a height field takes at most {MAX_SAMPLES} per side"));
    }
    let mut buf = vec![0; reader.output_buffer_size().ok_or("too large")?];
    let frame = reader.next_frame(&mut buf).map_err(|e| format!("not a readable PNG ({e})"))?;
    let bytes = &buf[..frame.buffer_size()];
    let values = match depth {
        png::BitDepth::Eight => bytes.chunks(channels).map(|c| c[0] as f32 / 255.0).collect(),
        png::BitDepth::Sixteen => {
            bytes.chunks(2 * channels).map(|c| u16::from_be_bytes([c[0], c[1]]) as f32 / 65535.0).collect()
        }
        other => return Err(format!("its samples are {other:?}; give 8 or 16 bits per sample")),
    };
    Ok((w, h, values))
}

/// A mesh from a file (OBJ or PLY, resolved against the scene's folder) or a built-in one.
pub(crate) fn mesh_file(file: &Spanned<String>, solid: bool, ck: &mut Checker) -> Option<Arc<TriMesh>> {
    mesh_file_with_colors(file, solid, ck).map(|(m, _)| m)
}

/// [`mesh_file`] with the file's vertex colours (linear RGBA, from sRGB), if it has them.
pub(crate) fn mesh_file_with_colors(
    file: &Spanned<String>,
    solid: bool,
    ck: &mut Checker,
) -> Option<(Arc<TriMesh>, Option<Vec<Vec4>>)> {
    let name = file.get_ref();
    let (vertices, triangles, colors) = if let Some(b) = name.strip_prefix("builtin:") {
        match crate::builtin_mesh::named(b) {
            Some((v, t)) => (v, t, None),
            None => {
                ck.error(
                    format!("there is no built-in mesh \"{b}\""),
                    span_of(file),
                    Some(&format!(
                        "the built-in meshes are {}",
                        crate::builtin_mesh::NAMES.map(|n| format!("builtin:{n}")).join(", ")
                    )),
                );
                return None;
            }
        }
    } else {
        let path = resolve(ck, file, "mesh file")?;
        let loaded = match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("obj") => load_obj(&path),
            Some("ply") => load_ply(&path),
            _ => Err("it is neither .obj nor .ply".to_string()),
        };
        match loaded {
            Ok(m) => m,
            Err(why) => {
                ck.error(
                    format!("the mesh file {}: {why}", path.display()),
                    span_of(file),
                    Some("give a Wavefront OBJ or a PLY file of triangles (polygons are split into fans)"),
                );
                return None;
            }
        }
    };
    match TriMesh::new(vertices, triangles, solid) {
        Ok(m) => Some((Arc::new(m), colors)),
        Err(e) => {
            let hint = match e {
                motes::MeshError::NotClosed { .. } => {
                    "close the mesh, or give `solid = false` to collide with both sides of an open sheet"
                }
                _ => "check the file in a mesh editor",
            };
            ck.error(format!("the mesh {name}: {e}"), span_of(file), Some(hint));
            None
        }
    }
}

/// Vertices, triangles, and vertex colours when the file has them.
type MeshData = (Vec<Vec3>, Vec<[u32; 3]>, Option<Vec<Vec4>>);

/// An sRGB colour channel in [0, 1] as linear light.
fn linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

fn load_obj(path: &Path) -> Result<MeshData, String> {
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let (models, _) = tobj::load_obj(path, &options).map_err(|e| format!("not a readable OBJ file ({e})"))?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut colors = Vec::new();
    let mut all_colored = true;
    for m in models {
        let base = vertices.len() as u32;
        let mesh = m.mesh;
        vertices.extend(mesh.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        triangles.extend(mesh.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
        if mesh.vertex_color.len() == mesh.positions.len() {
            colors.extend(
                mesh.vertex_color.chunks_exact(3).map(|c| Vec4::new(linear(c[0]), linear(c[1]), linear(c[2]), 1.0)),
            );
        } else {
            all_colored = false;
        }
    }
    if triangles.is_empty() {
        return Err("it has no faces".into());
    }
    Ok((vertices, triangles, (all_colored && !colors.is_empty()).then_some(colors)))
}

fn load_ply(path: &Path) -> Result<MeshData, String> {
    use ply_rs::ply::Property;
    let mut f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let ply = ply_rs::parser::Parser::<ply_rs::ply::DefaultElement>::new()
        .read_ply(&mut f)
        .map_err(|e| format!("not a readable PLY file ({e})"))?;
    let num = |p: &Property| crate::initial::ply_number(p).map(|x| x as f32);
    let verts = ply.payload.get("vertex").ok_or("it has no `vertex` element")?;
    let mut vertices = Vec::with_capacity(verts.len());
    let mut colors = Vec::with_capacity(verts.len());
    for (i, v) in verts.iter().enumerate() {
        let c = |k: &str| v.get(k).and_then(num).ok_or_else(|| format!("vertex {i} has no numeric `{k}`"));
        vertices.push(Vec3::new(c("x")?, c("y")?, c("z")?));
        // Colour as bytes (0–255, sRGB) or floats (0–1), alpha optional.
        let channel = |k: &str| match v.get(k) {
            Some(Property::UChar(b)) => Some(*b as f32 / 255.0),
            Some(p) => num(p),
            None => None,
        };
        if let (Some(r), Some(g), Some(b)) = (channel("red"), channel("green"), channel("blue")) {
            colors.push(Vec4::new(linear(r), linear(g), linear(b), channel("alpha").unwrap_or(1.0).clamp(0.0, 1.0)));
        }
    }
    let colors = (colors.len() == vertices.len()).then_some(colors);
    let faces = ply.payload.get("face").ok_or("it has no `face` element (a point cloud is not a mesh)")?;
    let mut triangles = Vec::new();
    for (i, f) in faces.iter().enumerate() {
        let list: Vec<i64> = match f.get("vertex_indices").or_else(|| f.get("vertex_index")) {
            Some(Property::ListInt(l)) => l.iter().map(|&x| x as i64).collect(),
            Some(Property::ListUInt(l)) => l.iter().map(|&x| x as i64).collect(),
            Some(Property::ListUChar(l)) => l.iter().map(|&x| x as i64).collect(),
            Some(Property::ListShort(l)) => l.iter().map(|&x| x as i64).collect(),
            Some(Property::ListUShort(l)) => l.iter().map(|&x| x as i64).collect(),
            Some(Property::ListChar(l)) => l.iter().map(|&x| x as i64).collect(),
            _ => return Err(format!("face {i} has no `vertex_indices` list")),
        };
        if list.len() < 3 || list.iter().any(|&x| x < 0 || x > u32::MAX as i64) {
            return Err(format!("face {i} is not a polygon of valid vertex indices"));
        }
        for k in 1..list.len() - 1 {
            triangles.push([list[0] as u32, list[k] as u32, list[k + 1] as u32]);
        }
    }
    Ok((vertices, triangles, colors))
}

/// One of lecture 001's procedural surfaces from a prop's `mesh` table.
pub(crate) fn procedural(m: &MeshSpec, at: Option<Range<usize>>, ck: &mut Checker) -> Option<motes::Surface> {
    let s = surface(m, at.clone(), ck)?;
    if s.positions.iter().any(|p| !p.is_finite()) {
        ck.error("this surface's points overflow to infinity or are not numbers", at, Some("check its numbers"));
        return None;
    }
    Some(s)
}

fn surface(m: &MeshSpec, at: Option<Range<usize>>, ck: &mut Checker) -> Option<motes::Surface> {
    use motes::Surface;
    let segs = |s: &Option<u32>, d: u32| s.unwrap_or(d).clamp(3, 1024);
    Some(match m {
        MeshSpec::Revolution { profile, slices } => {
            let pts = profile.get_ref();
            if pts.len() < 2 || pts.iter().any(|p| !(p[0].is_finite() && p[1].is_finite()) || p[0] < 0.0) {
                ck.error(
                    "a profile needs two or more [radius, height] points, radii not negative",
                    span_of(profile),
                    Some("for example profile = [[0.5, 0], [0.3, 1], [0, 1.2]]"),
                );
                return None;
            }
            let prof: Vec<(f32, f32)> = pts.iter().map(|p| (p[0], p[1])).collect();
            Surface::revolution(&prof, segs(slices, 32))
        }
        MeshSpec::Tube { points, radius, sides, segments } => {
            let pts: Vec<Vec3> = points.get_ref().iter().map(|p| Vec3::from_array(*p)).collect();
            if pts.len() < 2 || pts.iter().any(|p| !p.is_finite()) {
                ck.error("a tube needs two or more finite points along its spine", span_of(points), None);
                return None;
            }
            let r = ck.positive(radius, "the tube radius", "metres");
            Surface::tube(move |t| catmull_rom(&pts, t), r, segs(segments, 64), segs(sides, 12))
        }
        MeshSpec::RibbonCandy { radius, height, amplitude, waves, segments } => Surface::ribbon_candy(
            ck.positive(radius, "the radius", "metres"),
            ck.positive(height, "the height", "metres"),
            ck.finite(amplitude.unwrap_or(0.2 * radius.get_ref()), "amplitude", at.clone()),
            waves.unwrap_or(6).min(1000),
            segs(segments, 128),
        ),
        MeshSpec::DoubleHelix { radius, height, turns, segments } => Surface::double_helix(
            ck.positive(radius, "the radius", "metres"),
            ck.positive(height, "the height", "metres"),
            ck.finite(turns.unwrap_or(2.0), "turns", at.clone()).clamp(-1000.0, 1000.0),
            segs(segments, 96),
        ),
        MeshSpec::Mobius { radius, width, segments } => Surface::mobius(
            ck.positive(radius, "the radius", "metres"),
            ck.positive(width, "the width", "metres"),
            segs(segments, 96),
        ),
        MeshSpec::VaultedRoof { half, height, segments } => Surface::vaulted_roof(
            ck.positive(half, "the half-width", "metres"),
            ck.positive(height, "the height", "metres"),
            segs(segments, 24),
        ),
        MeshSpec::Coons { corners, bulge, segments } => {
            let c = corners.get_ref().map(Vec3::from_array);
            if c.iter().any(|p| !p.is_finite()) {
                ck.error("the patch's corners must be finite", span_of(corners), None);
                return None;
            }
            let b = bulge.unwrap_or([0.0; 4]).map(|x| ck.finite(x, "bulge", span_of(corners)));
            // Corners in order round the patch: (u, v) = (0, 0), (1, 0), (1, 1), (0, 1); each
            // edge a parabola from corner to corner, lifted by its bulge along +Y at its middle.
            let edge =
                move |a: Vec3, e: Vec3, lift: f32| move |t: f32| a.lerp(e, t) + Vec3::Y * (4.0 * lift * t * (1.0 - t));
            Surface::coons(
                edge(c[0], c[1], b[0]),
                edge(c[3], c[2], b[1]),
                edge(c[0], c[3], b[2]),
                edge(c[1], c[2], b[3]),
                segs(segments, 16),
            )
        }
        MeshSpec::Platonic { solid, radius } => {
            let r = ck.positive(radius, "the radius", "metres");
            match Surface::platonic(solid.get_ref(), r) {
                Some(m) => m,
                None => {
                    ck.error(
                        format!("there is no Platonic solid \"{}\"", solid.get_ref()),
                        span_of(solid),
                        Some("the five are tetrahedron, cube, octahedron, dodecahedron and icosahedron"),
                    );
                    return None;
                }
            }
        }
        MeshSpec::Cuboid { half } => {
            let h = Vec3::from_array(*half.get_ref());
            if !(h.is_finite() && h.min_element() > 0.0) {
                ck.error(format!("a box's half-extents must be positive, found {h}"), span_of(half), None);
                return None;
            }
            cuboid(h)
        }
        _ => {
            ck.error("not a procedural surface", at, None);
            return None;
        }
    })
}

/// A closed box of half-extents `h` about the origin, flat-shaded, faces outwards.
pub(crate) fn cuboid(h: Vec3) -> motes::Surface {
    let corner = |k: u32| {
        Vec3::new(
            if k & 1 == 0 { -h.x } else { h.x },
            if k & 2 == 0 { -h.y } else { h.y },
            if k & 4 == 0 { -h.z } else { h.z },
        )
    };
    let positions: Vec<Vec3> = (0..8).map(corner).collect();
    // Two triangles per face, counter-clockwise seen from outside.
    let faces: [[u32; 4]; 6] = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let triangles: Vec<[u32; 3]> = faces.iter().flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]]).collect();
    motes::Surface::faceted(&positions, &triangles)
}

/// The Catmull–Rom spline through `pts` at `t` in [0, 1] (clamped at the ends).
fn catmull_rom(pts: &[Vec3], t: f32) -> Vec3 {
    let n = pts.len() - 1;
    let x = (t.clamp(0.0, 1.0) * n as f32).min(n as f32 - 1e-6);
    let i = x.floor() as usize;
    let f = x - i as f32;
    let p = |k: isize| pts[(k.clamp(0, n as isize)) as usize];
    let (p0, p1, p2, p3) = (p(i as isize - 1), p(i as isize), p(i as isize + 1), p(i as isize + 2));
    let (f2, f3) = (f * f, f * f * f);
    0.5 * ((2.0 * p1)
        + (p2 - p0) * f
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * f2
        + (3.0 * p1 - p0 - 3.0 * p2 + p3) * f3)
}
