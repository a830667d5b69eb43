//! Initial particles from a CSV or PLY file, so an experiment can start from a given state.
//!
//! A CSV header (or the PLY `vertex` element's properties) names the columns; `x, y, z` are
//! required, and `vx, vy, vz, mass, r, g, b, a, size, lifetime, rotation, spin, birth` are read
//! when present; so are the conventions of PLY tools, `red, green, blue, alpha` (sRGB, 0 to
//! 255) for the colour and `radius` (half the size). An `id` column keeps the file's ids (each must be unique, and not one the
//! scene's other particles hold), so that springs, exports and logs name the same particles;
//! without it ids count from 0 in row order. The columns an export writes that describe the
//! state rather than set it (`fx, fy, fz, tag, time, step`) are accepted and left aside; any other
//! column is an error that lists the known ones, so a misspelt `m` never silently becomes a mass
//! of 1. Defaults are those of `motes::NewParticle`. A PLY file written by `motes export
//! --format ply` loads back as the state it holds.

use glam::DVec3;
use motes::{NewParticle, ParticleSystem, Vec4};
use std::collections::HashSet;
use std::path::Path;

/// The optional columns, in the order `particle` reads them.
const OPTIONAL: [&str; 13] =
    ["vx", "vy", "vz", "mass", "r", "g", "b", "a", "size", "lifetime", "rotation", "spin", "birth"];

/// Columns an export writes that are derived from the state (or name the scene's emitters):
/// accepted and not read.
const DERIVED: [&str; 6] = ["fx", "fy", "fz", "tag", "time", "step"];

/// Ids in a file are below this (2^62), leaving room for the ids of particles born later.
const MAX_ID: u64 = 1 << 62;

/// The PLY tools' columns: sRGB bytes for the colour (in place of `r, g, b, a`) and the radius
/// (in place of `size`).
const CONVENTIONAL: [&str; 5] = ["red", "green", "blue", "alpha", "radius"];

/// Names people write for a known column.
const ALIASES: [(&str, &str); 5] = [("m", "mass"), ("px", "x"), ("py", "y"), ("pz", "z"), ("life", "lifetime")];

/// Every column the loader knows, for messages.
fn known() -> Vec<&'static str> {
    ["x", "y", "z", "id"].into_iter().chain(OPTIONAL).chain(CONVENTIONAL).chain(DERIVED).collect()
}

/// The optional values with the conventional columns' folded in: `red, green, blue, alpha`
/// (sRGB, 0 to 255) as the linear `r, g, b, a`, `radius` as half the `size`. A column given both
/// ways is an error.
fn fold_conventional(
    mut values: [Option<f64>; 13],
    extra: [Option<f64>; 5],
    line: usize,
) -> Result<[Option<f64>; 13], String> {
    for (k, v) in extra.iter().enumerate() {
        let Some(v) = *v else { continue };
        let (slot, value) = if k < 4 {
            if !(0.0..=255.0).contains(&v) {
                return Err(format!(
                    "row {line}, column `{}`: {v} is not a colour byte from 0 to 255",
                    CONVENTIONAL[k]
                ));
            }
            let c = (v / 255.0) as f32;
            (4 + k, if k < 3 { f64::from(motes::color::srgb_to_linear(c)) } else { f64::from(c) })
        } else {
            (8, 2.0 * v)
        };
        if values[slot].is_some() {
            return Err(format!("row {line}: both `{}` and `{}` are given; keep one", OPTIONAL[slot], CONVENTIONAL[k]));
        }
        values[slot] = Some(value);
    }
    Ok(values)
}

/// An error for an unknown column `name`, with a hint.
fn unknown_column(name: &str) -> String {
    let known = known();
    let hint = ALIASES
        .iter()
        .find(|(a, _)| *a == name)
        .map(|(_, k)| *k)
        .or_else(|| crate::diagnostic::did_you_mean(name, known.iter().copied()));
    let hint = hint.map_or(String::new(), |k| format!(" (did you mean `{k}`?)"));
    format!("unknown column `{name}`{hint}; the known columns are {}", known.join(", "))
}

/// Checks a header's names: all known, none twice.
fn check_header<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<(), String> {
    let known = known();
    let mut seen = HashSet::new();
    for name in names {
        if !known.contains(&name) {
            return Err(unknown_column(name));
        }
        if !seen.insert(name) {
            return Err(format!("column `{name}` appears twice"));
        }
    }
    Ok(())
}

/// Ids taken so far, so that the file's are checked unique against each other and the
/// scene's other particles.
struct Ids(HashSet<u64>);

impl Ids {
    fn of(sys: &ParticleSystem) -> Self {
        Ids(sys.particles().ids().iter().copied().collect())
    }

    fn take(&mut self, id: u64, line: usize) -> Result<(), String> {
        if !self.0.insert(id) {
            return Err(format!("row {line}: id {id} is already taken (ids must be unique)"));
        }
        Ok(())
    }
}

/// One particle from the values of x, y, z and the optional columns (`None`: absent), read
/// in f64: the particle for the f32 columns, and its exact position, velocity and mass.
struct Row {
    particle: NewParticle,
    position: DVec3,
    velocity: DVec3,
    mass: f64,
}

fn particle(xyz: [f64; 3], opt: [Option<f64>; 13], line: usize) -> Result<Row, String> {
    let d = NewParticle::default();
    let o = |k: usize, default: f64| opt[k].unwrap_or(default);
    // Every value finite, except that a lifetime may be `inf` (immortal).
    let lifetime = 9;
    let named = ["x", "y", "z"].into_iter().zip(xyz.map(Some)).chain(OPTIONAL.into_iter().zip(opt));
    for (k, (name, v)) in named.enumerate() {
        if let Some(v) = v
            && !v.is_finite()
            && !(k == 3 + lifetime && v == f64::INFINITY)
        {
            return Err(format!("row {line}, column `{name}`: {v} is not finite"));
        }
    }
    let position = DVec3::from_array(xyz);
    let velocity = DVec3::new(o(0, 0.0), o(1, 0.0), o(2, 0.0));
    let mass = o(3, d.mass as f64);
    if mass <= 0.0 {
        return Err(format!("row {line}: mass must be positive, found {mass}"));
    }
    let f = |k: usize, default: f32| opt[k].map_or(default, |v| v as f32);
    let particle = NewParticle {
        position: position.as_vec3(),
        velocity: velocity.as_vec3(),
        mass: mass as f32,
        color: Vec4::new(f(4, 1.0), f(5, 1.0), f(6, 1.0), f(7, 1.0)),
        size: f(8, d.size),
        lifetime: f(9, d.lifetime),
        rotation: f(10, 0.0),
        spin: f(11, 0.0),
        birth: f(12, d.birth),
        ..d
    };
    Ok(Row { particle, position, velocity, mass })
}

/// Adds a row's particle: in f64 systems with its exact f64 state.
fn add(sys: &mut ParticleSystem, row: Row, id: Option<u64>, line: usize) -> Result<(), String> {
    let p = sys.particles_mut();
    let added = if p.is_f64() {
        p.push_f64(row.particle, row.position, row.velocity, row.mass, id)
    } else {
        match id {
            Some(id) => p.push_with_id(row.particle, id),
            None => p.push(row.particle),
        }
    };
    added
        .map(|_| ())
        .ok_or_else(|| format!("row {line}: the file holds more particles than the capacity {}", sys.settings.capacity))
}

/// Reads `path` (CSV, or PLY by its extension) and adds its particles to `sys`. Errors name
/// the row and column.
pub(crate) fn load_into(path: &Path, sys: &mut ParticleSystem, max_bytes: u64) -> Result<usize, String> {
    // A device or a pipe (`/dev/zero`) is refused before a byte is read, a file beyond the
    // memory budget by its size (its particles could not fit anyway).
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file".into());
    }
    if meta.len() > max_bytes {
        return Err(format!(
            "the file is {}, beyond the memory limit of {}: raise it with `[limits] max_memory_mb` or --max-memory",
            crate::limits::human_bytes(meta.len()),
            crate::limits::human_bytes(max_bytes)
        ));
    }
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ply")) {
        return load_ply(path, sys);
    }
    let mut rd = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| e.to_string())?;
    let header: Vec<String> = rd.headers().map_err(|e| e.to_string())?.iter().map(|h| h.to_ascii_lowercase()).collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    if col("x").is_some() {
        check_header(header.iter().map(String::as_str))?;
    }
    let id_col = col("id");
    let mut ids = Ids::of(sys);
    let (Some(x), Some(y), Some(z)) = (col("x"), col("y"), col("z")) else {
        return Err(format!("the header must name columns x, y and z; it has {}", header.join(", ")));
    };
    let opt = OPTIONAL.map(col);
    let conventional = CONVENTIONAL.map(col);
    let mut n = 0;
    for (row, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| e.to_string())?;
        let line = row + 2;
        let get = |i: usize, name: &str| -> Result<f64, String> {
            let s = rec.get(i).unwrap_or("");
            s.parse().map_err(|_| format!("row {line}, column `{name}`: `{s}` is not a number"))
        };
        let mut values = [None; 13];
        for (k, c) in opt.iter().enumerate() {
            if let Some(i) = c {
                values[k] = Some(get(*i, OPTIONAL[k])?);
            }
        }
        let mut extra = [None; 5];
        for (k, c) in conventional.iter().enumerate() {
            if let Some(i) = c {
                extra[k] = Some(get(*i, CONVENTIONAL[k])?);
            }
        }
        let values = fold_conventional(values, extra, line)?;
        let id = match id_col {
            Some(i) => {
                let s = rec.get(i).unwrap_or("");
                let id = s.parse::<u64>().ok().filter(|&id| id < MAX_ID).ok_or_else(|| {
                    format!("row {line}, column `id`: `{s}` is not a whole number from 0 to 2^62 − 1")
                })?;
                ids.take(id, line)?;
                Some(id)
            }
            None => None,
        };
        add(sys, particle([get(x, "x")?, get(y, "y")?, get(z, "z")?], values, line)?, id, line)?;
        n += 1;
    }
    Ok(n)
}

/// The PLY `vertex` element, properties named as the CSV columns.
/// A PLY scalar property as a number (`None` for lists).
pub(crate) fn ply_number(p: &ply_rs::ply::Property) -> Option<f64> {
    use ply_rs::ply::Property;
    Some(match *p {
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        _ => return None,
    })
}

fn load_ply(path: &Path, sys: &mut ParticleSystem) -> Result<usize, String> {
    let mut f = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let ply = ply_rs::parser::Parser::<ply_rs::ply::DefaultElement>::new()
        .read_ply(&mut f)
        .map_err(|e| format!("not a readable PLY file: {e}"))?;
    let Some(verts) = ply.payload.get("vertex") else { return Err("the PLY file has no `vertex` element".into()) };
    let num = ply_number;
    if let Some(first) = verts.first() {
        check_header(first.keys().map(String::as_str))?;
    }
    let mut ids = Ids::of(sys);
    for (row, v) in verts.iter().enumerate() {
        let line = row + 1;
        let req = |k: &str| {
            v.get(k)
                .and_then(num)
                .ok_or_else(|| format!("vertex {line} has no numeric property `{k}` (x, y and z are required)"))
        };
        let xyz = [req("x")?, req("y")?, req("z")?];
        let values = fold_conventional(
            OPTIONAL.map(|k| v.get(k).and_then(num)),
            CONVENTIONAL.map(|k| v.get(k).and_then(num)),
            line,
        )?;
        let id = match v.get("id") {
            Some(ply_rs::ply::Property::UInt(id)) => Some(*id as u64),
            Some(ply_rs::ply::Property::Int(id)) if *id >= 0 => Some(*id as u64),
            Some(other) => match num(other) {
                Some(f) if f >= 0.0 && f.fract() == 0.0 => Some(f as u64),
                _ => return Err(format!("vertex {line}: property `id` is not a whole number")),
            },
            None => None,
        };
        if let Some(id) = id {
            if id >= MAX_ID {
                return Err(format!("vertex {line}: id {id} is above 2^62 − 1"));
            }
            ids.take(id, line)?;
        }
        add(sys, particle(xyz, values, line)?, id, line)?;
    }
    Ok(verts.len())
}
