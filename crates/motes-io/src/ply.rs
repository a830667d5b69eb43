//! Binary little-endian PLY: one `vertex` element, one property per component, by the
//! conventions Blender, MeshLab and CloudCompare read: `x, y, z`, colour as sRGB bytes `red,
//! green, blue, alpha` (or, on request, linear floats `r, g, b, a`, which keep colours above 1)
//! and the radius as `radius` (half the size; Houdini naming writes `pscale`, also a radius). A double-precision store's positions, velocities and masses are
//! `double` properties.

use crate::columns::{Column, ExportOptions, Role, TagNames, Values, columns};
use motes::Particles;

/// One property of the vertex element.
enum Prop<'a> {
    /// A component of a column, as stored.
    Plain { col: &'a Column, k: usize, name: &'a str },
    /// Colour component `k` (alpha for 3) as an sRGB byte.
    Byte { k: usize, name: &'static str },
    /// Half the size (motes naming).
    Radius(&'a Column),
}

/// The bytes of a PLY file holding one frame at simulation time `time` (seconds); `comment`
/// goes into the header, and so does each tag's name (`comment tag 0 = sparks`).
#[must_use]
pub fn to_ply(p: &Particles, time: f64, comment: &str, tags: &TagNames, opts: &ExportOptions) -> Vec<u8> {
    let cols = columns(p, time, opts);
    let mut props: Vec<Prop> = Vec::new();
    let mut color_done = false;
    for c in &cols {
        match c.role {
            Role::Color | Role::Alpha if !opts.linear_color => {
                if !color_done {
                    props.extend(
                        ["red", "green", "blue", "alpha"]
                            .into_iter()
                            .enumerate()
                            .map(|(k, name)| Prop::Byte { k, name }),
                    );
                    color_done = true;
                }
            }
            Role::Size if c.name == "size" => props.push(Prop::Radius(c)),
            _ => props.extend(c.components.iter().enumerate().map(|(k, name)| Prop::Plain { col: c, k, name })),
        }
    }
    let mut header = String::from("ply\nformat binary_little_endian 1.0\n");
    header.push_str(&format!("comment {}\n", comment.replace(['\n', '\r'], " ")));
    for (t, name) in &tags.0 {
        header.push_str(&format!("comment tag {t} = {}\n", name.replace(['\n', '\r'], " ")));
    }
    header.push_str(&format!("element vertex {}\n", p.len()));
    for prop in &props {
        let (ty, name) = match prop {
            Prop::Plain { col, name, .. } => (
                match col.values {
                    Values::F32(_) => "float",
                    Values::F64(_) => "double",
                    Values::U32(_) => "uint",
                    Values::U64(_) => "double", // exact for ids below 2^53
                },
                *name,
            ),
            Prop::Byte { name, .. } => ("uchar", *name),
            Prop::Radius(_) => ("float", "radius"),
        };
        header.push_str(&format!("property {ty} {name}\n"));
    }
    header.push_str("end_header\n");
    let mut out = header.into_bytes();
    out.reserve(p.len() * props.len() * 4);
    for (i, color) in p.colors().iter().enumerate() {
        for prop in &props {
            match prop {
                Prop::Plain { col, k, .. } => {
                    let j = i * col.width() + k;
                    match &col.values {
                        Values::F32(v) => out.extend_from_slice(&v[j].to_le_bytes()),
                        Values::F64(v) => out.extend_from_slice(&v[j].to_le_bytes()),
                        Values::U32(v) => out.extend_from_slice(&v[j].to_le_bytes()),
                        Values::U64(v) => out.extend_from_slice(&(v[j] as f64).to_le_bytes()),
                    }
                }
                Prop::Byte { k, .. } => {
                    let c = color[*k];
                    let c = if *k < 3 { motes::color::linear_to_srgb(c.clamp(0.0, 1.0)) } else { c.clamp(0.0, 1.0) };
                    out.push((c * 255.0).round() as u8);
                }
                Prop::Radius(col) => {
                    // Half an f32 in f64 and back: exact.
                    out.extend_from_slice(&((0.5 * col.values.as_f64(i)) as f32).to_le_bytes());
                }
            }
        }
    }
    out
}
