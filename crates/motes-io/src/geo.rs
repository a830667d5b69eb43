//! Houdini's classic ASCII geometry (`.geo`, `PGEOMETRY V5`, as SideFX documents it): the
//! particles as points with Houdini's attributes — `Cd`, `Alpha`, `pscale` (radius), `v`,
//! `age`, `life`, `mass`, `id`, and `emitter`, an index (string) attribute naming each
//! particle's emitter from the scene's tag table. Houdini's File SOP reads it as it reads `.bgeo`.

use crate::columns::{TagNames, clean_time};
use motes::Particles;
use std::fmt::Write;

/// A float as the format's readers parse it: the shortest text that reads back, exponent form
/// for large and small magnitudes, infinity as the largest float.
fn num(s: &mut String, v: f32) {
    let v = if v.is_nan() {
        0.0
    } else if v.is_infinite() {
        f32::MAX.copysign(v)
    } else {
        v
    };
    let _ = if v == 0.0 || (1e-5..1e7).contains(&v.abs()) { write!(s, "{v}") } else { write!(s, "{v:e}") };
}

/// The text of one frame at simulation time `time` (seconds).
#[must_use]
pub fn to_geo(p: &Particles, time: f64, tags: &TagNames) -> String {
    let n = p.len();
    // The emitter names, in the order of the index attribute; tags without a name get one.
    let mut names: Vec<String> = tags.0.iter().map(|(_, n)| n.replace(char::is_whitespace, "_")).collect();
    let mut index_of = |tag: u32| -> usize {
        if let Some(k) = tags.0.iter().position(|(t, _)| *t == tag) {
            return k;
        }
        let name = format!("tag_{tag}");
        names.iter().position(|n| *n == name).unwrap_or_else(|| {
            names.push(name);
            names.len() - 1
        })
    };
    let emitter: Vec<usize> = p.tags().iter().map(|&t| index_of(t)).collect();
    if names.is_empty() {
        names.push("none".into());
    }
    let mut s = String::with_capacity(256 + n * 120);
    s.push_str("PGEOMETRY V5\n");
    let _ = writeln!(s, "NPoints {n} NPrims 0");
    s.push_str("NPointGroups 0 NPrimGroups 0\n");
    s.push_str("NPointAttrib 9 NVertexAttrib 0 NPrimAttrib 0 NAttrib 0\n");
    s.push_str("PointAttrib\n");
    s.push_str("Cd 3 float 1 1 1\nAlpha 1 float 1\npscale 1 float 1\nv 3 vector 0 0 0\n");
    s.push_str("age 1 float 0\nlife 1 float 0\nmass 1 float 1\nid 1 int 0\n");
    let _ = writeln!(s, "emitter 1 index {} {}", names.len(), names.join(" "));
    let time = clean_time(time) as f32;
    for (i, emitter) in emitter.iter().enumerate() {
        let (x, v, c) = (p.positions()[i], p.velocities()[i], p.colors()[i]);
        for value in x.to_array() {
            num(&mut s, value);
            s.push(' ');
        }
        s.push_str("1 (");
        let values = [
            c.x,
            c.y,
            c.z,
            c.w,
            0.5 * p.sizes()[i],
            v.x,
            v.y,
            v.z,
            time - p.births()[i],
            p.lifetimes()[i],
            p.masses()[i],
        ];
        for value in values {
            num(&mut s, value);
            s.push(' ');
        }
        let _ = writeln!(s, "{} {emitter})", p.ids()[i]);
    }
    s.push_str("beginExtra\nendExtra\n");
    s
}
