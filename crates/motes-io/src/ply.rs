//! Binary little-endian PLY: one `vertex` element, one property per component; a
//! double-precision store's positions, velocities and masses as `double` properties.

use crate::attributes::{ATTRIBUTES, doubles, floats, is_f64};
use motes::Particles;

/// The bytes of a PLY file holding one frame; `comment` goes into the header.
#[must_use]
pub fn to_ply(p: &Particles, comment: &str) -> Vec<u8> {
    let mut header = String::from("ply\nformat binary_little_endian 1.0\n");
    header.push_str(&format!("comment {}\n", comment.replace('\n', " ")));
    header.push_str(&format!("element vertex {}\n", p.len()));
    for (k, a) in ATTRIBUTES.iter().enumerate() {
        for c in a.components {
            let ty = match a.name {
                "tag" => "uint",
                "id" => "double", // exact for ids below 2^53
                _ if is_f64(p, k) => "double",
                _ => "float",
            };
            header.push_str(&format!("property {ty} {c}\n"));
        }
    }
    header.push_str("end_header\n");
    let mut out = header.into_bytes();
    out.reserve(p.len() * 4 * 24);
    let (mut buf, mut wide) = ([0.0f32; 4], [0.0f64; 4]);
    for i in 0..p.len() {
        for a in 0..ATTRIBUTES.len() - 2 {
            if is_f64(p, a) {
                let n = doubles(p, a, i, &mut wide);
                wide[..n].iter().for_each(|v| out.extend_from_slice(&v.to_le_bytes()));
            } else {
                let n = floats(p, a, i, &mut buf);
                buf[..n].iter().for_each(|v| out.extend_from_slice(&v.to_le_bytes()));
            }
        }
        out.extend_from_slice(&p.tags()[i].to_le_bytes());
        out.extend_from_slice(&(p.ids()[i] as f64).to_le_bytes());
    }
    out
}
