//! Initial particles from a CSV or PLY file, so an experiment can start from a given state.
//!
//! A CSV header (or the PLY `vertex` element's properties) names the columns; `x, y, z` are
//! required, and `vx, vy, vz, mass, r, g, b, a, size, lifetime, rotation, spin` are read when
//! present (others are ignored). Defaults are those of `motes::NewParticle`. A PLY file written
//! by `motes export --format ply` loads back as the state it holds.

use motes::{NewParticle, ParticleSystem, Vec3, Vec4};
use std::path::Path;

/// The optional columns, in the order `particle` reads them.
const OPTIONAL: [&str; 12] = ["vx", "vy", "vz", "mass", "r", "g", "b", "a", "size", "lifetime", "rotation", "spin"];

/// One particle from the values of x, y, z and the optional columns (`None`: absent).
fn particle(xyz: [f32; 3], opt: [Option<f32>; 12], line: usize) -> Result<NewParticle, String> {
    let d = NewParticle::default();
    let o = |k: usize, default: f32| opt[k].unwrap_or(default);
    // Every value finite, except that a lifetime may be `inf` (immortal).
    let lifetime = 9;
    let named = ["x", "y", "z"].into_iter().zip(xyz.map(Some)).chain(OPTIONAL.into_iter().zip(opt));
    for (k, (name, v)) in named.enumerate() {
        if let Some(v) = v
            && !v.is_finite()
            && !(k == 3 + lifetime && v == f32::INFINITY)
        {
            return Err(format!("row {line}, column `{name}`: {v} is not finite"));
        }
    }
    let p = NewParticle {
        position: Vec3::from_array(xyz),
        velocity: Vec3::new(o(0, 0.0), o(1, 0.0), o(2, 0.0)),
        mass: o(3, d.mass),
        color: Vec4::new(o(4, 1.0), o(5, 1.0), o(6, 1.0), o(7, 1.0)),
        size: o(8, d.size),
        lifetime: o(9, d.lifetime),
        rotation: o(10, 0.0),
        spin: o(11, 0.0),
        ..d
    };
    if p.mass <= 0.0 {
        return Err(format!("row {line}: mass must be positive, found {}", p.mass));
    }
    Ok(p)
}

fn add(sys: &mut ParticleSystem, p: NewParticle, line: usize) -> Result<(), String> {
    sys.add_particle(p)
        .map(|_| ())
        .ok_or_else(|| format!("row {line}: the file holds more particles than the capacity {}", sys.settings.capacity))
}

/// Reads `path` (CSV, or PLY by its extension) and adds its particles to `sys`. Errors name
/// the row and column.
pub(crate) fn load_into(path: &Path, sys: &mut ParticleSystem) -> Result<usize, String> {
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply")) {
        return load_ply(path, sys);
    }
    let mut rd = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| e.to_string())?;
    let header: Vec<String> = rd.headers().map_err(|e| e.to_string())?.iter().map(|h| h.to_ascii_lowercase()).collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(x), Some(y), Some(z)) = (col("x"), col("y"), col("z")) else {
        return Err(format!("the header must name columns x, y and z; it has {}", header.join(", ")));
    };
    let opt = OPTIONAL.map(col);
    let mut n = 0;
    for (row, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| e.to_string())?;
        let line = row + 2;
        let get = |i: usize, name: &str| -> Result<f32, String> {
            let s = rec.get(i).unwrap_or("");
            s.parse().map_err(|_| format!("row {line}, column `{name}`: `{s}` is not a number"))
        };
        let mut values = [None; 12];
        for (k, c) in opt.iter().enumerate() {
            if let Some(i) = c {
                values[k] = Some(get(*i, OPTIONAL[k])?);
            }
        }
        add(sys, particle([get(x, "x")?, get(y, "y")?, get(z, "z")?], values, line)?, line)?;
        n += 1;
    }
    Ok(n)
}

/// The PLY `vertex` element, properties named as the CSV columns.
fn load_ply(path: &Path, sys: &mut ParticleSystem) -> Result<usize, String> {
    use ply_rs::ply::Property;
    let mut f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let ply = ply_rs::parser::Parser::<ply_rs::ply::DefaultElement>::new()
        .read_ply(&mut f)
        .map_err(|e| format!("not a readable PLY file: {e}"))?;
    let Some(verts) = ply.payload.get("vertex") else { return Err("the PLY file has no `vertex` element".into()) };
    let num = |p: &Property| -> Option<f32> {
        Some(match *p {
            Property::Float(v) => v,
            Property::Double(v) => v as f32,
            Property::Int(v) => v as f32,
            Property::UInt(v) => v as f32,
            Property::Short(v) => v as f32,
            Property::UShort(v) => v as f32,
            Property::Char(v) => v as f32,
            Property::UChar(v) => v as f32,
            _ => return None,
        })
    };
    for (row, v) in verts.iter().enumerate() {
        let line = row + 1;
        let req = |k: &str| {
            v.get(k)
                .and_then(num)
                .ok_or_else(|| format!("vertex {line} has no numeric property `{k}` (x, y and z are required)"))
        };
        let xyz = [req("x")?, req("y")?, req("z")?];
        let values = OPTIONAL.map(|k| v.get(k).and_then(num));
        add(sys, particle(xyz, values, line)?, line)?;
    }
    Ok(verts.len())
}
