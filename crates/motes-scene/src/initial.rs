//! Initial particles from a CSV file, so an experiment can start from a given state.
//!
//! The header names the columns; `x, y, z` are required, and `vx, vy, vz, mass, r, g, b, a,
//! size, lifetime, rotation, spin` are read when present (other columns are ignored). Defaults
//! are those of `motes::NewParticle`.

use motes::{NewParticle, ParticleSystem, Vec3, Vec4};
use std::path::Path;

/// Reads `path` and adds its particles to `sys`. Errors name the row and column.
pub(crate) fn load_into(path: &Path, sys: &mut ParticleSystem) -> Result<usize, String> {
    let mut rd = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| e.to_string())?;
    let header: Vec<String> = rd.headers().map_err(|e| e.to_string())?.iter().map(|h| h.to_ascii_lowercase()).collect();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(x), Some(y), Some(z)) = (col("x"), col("y"), col("z")) else {
        return Err(format!("the header must name columns x, y and z; it has {}", header.join(", ")));
    };
    let opt = ["vx", "vy", "vz", "mass", "r", "g", "b", "a", "size", "lifetime", "rotation", "spin"].map(col);
    let mut n = 0;
    for (row, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| e.to_string())?;
        let line = row + 2;
        let get = |i: usize, name: &str| -> Result<f32, String> {
            let s = rec.get(i).unwrap_or("");
            let v: f32 = s.parse().map_err(|_| format!("row {line}, column `{name}`: `{s}` is not a number"))?;
            if !v.is_finite() && name != "lifetime" {
                return Err(format!("row {line}, column `{name}`: {v} is not finite"));
            }
            Ok(v)
        };
        let o = |k: usize, name: &str, default: f32| opt[k].map_or(Ok(default), |i| get(i, name));
        let d = NewParticle::default();
        let p = NewParticle {
            position: Vec3::new(get(x, "x")?, get(y, "y")?, get(z, "z")?),
            velocity: Vec3::new(o(0, "vx", 0.0)?, o(1, "vy", 0.0)?, o(2, "vz", 0.0)?),
            mass: o(3, "mass", d.mass)?,
            color: Vec4::new(o(4, "r", 1.0)?, o(5, "g", 1.0)?, o(6, "b", 1.0)?, o(7, "a", 1.0)?),
            size: o(8, "size", d.size)?,
            lifetime: o(9, "lifetime", d.lifetime)?,
            rotation: o(10, "rotation", 0.0)?,
            spin: o(11, "spin", 0.0)?,
            ..d
        };
        if p.mass <= 0.0 {
            return Err(format!("row {line}: mass must be positive, found {}", p.mass));
        }
        if sys.add_particle(p).is_none() {
            return Err(format!(
                "row {line}: the file holds more particles than the capacity {}",
                sys.settings.capacity
            ));
        }
        n += 1;
    }
    Ok(n)
}
