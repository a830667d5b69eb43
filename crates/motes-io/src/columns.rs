//! The particle attributes every format writes, in one place: one frame as whole columns, named
//! by the convention the user picked.

use motes::Particles;

/// How exported attributes are named.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Naming {
    /// motes' own names: `position`, `velocity`, `mass`, `birth`, `lifetime`, `color`, `size`
    /// (diameter), `rotation`, `spin`, `tag`, `id`. Default.
    #[default]
    Motes,
    /// Houdini's: `P`, `v`, `mass`, `age` (time since birth), `life` (lifetime), `Cd` (linear
    /// RGB), `Alpha`, `pscale` (radius, half the size), `rotation`, `spin`, `tag`, `id`.
    Houdini,
}

/// What an export writes besides the standard attributes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExportOptions {
    /// Attribute names. Default [`Naming::Motes`].
    pub naming: Naming,
    /// Write the force accumulators (`force`, newtons) too. They hold the forces added into
    /// them in the last derivative evaluation (springs, pair laws, drags, fields); uniform
    /// accelerations such as gravity act without them, so for most effects they are zero.
    /// Default false.
    pub force: bool,
    /// PLY only: colour as linear float `r, g, b, a` instead of sRGB bytes `red, green, blue,
    /// alpha`. Default false.
    pub linear_color: bool,
}

/// The values of one column, component-interleaved (`x0 y0 z0 x1 y1 z1 …`).
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// 32-bit floats.
    F32(Vec<f32>),
    /// 64-bit floats (a double-precision store's positions, velocities and masses).
    F64(Vec<f64>),
    /// Unsigned 32-bit integers (tags).
    U32(Vec<u32>),
    /// Unsigned 64-bit integers (ids).
    U64(Vec<u64>),
}

impl Values {
    /// The values as 64-bit floats (exact for every f32, and for integers below 2⁵³).
    #[must_use]
    pub fn as_f64(&self, k: usize) -> f64 {
        match self {
            Values::F32(v) => f64::from(v[k]),
            Values::F64(v) => v[k],
            Values::U32(v) => f64::from(v[k]),
            Values::U64(v) => v[k] as f64,
        }
    }
}

/// What a column is, for formats that have a standard place for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Positions, metres.
    Position,
    /// Velocities, m/s.
    Velocity,
    /// Linear RGB colour.
    Color,
    /// Opacity, 0..1.
    Alpha,
    /// Size: a diameter (motes naming) or a radius (`pscale`, Houdini naming), metres.
    Size,
    /// Unique particle ids.
    Id,
    /// Anything else.
    Other,
}

/// One exported attribute of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The attribute's name in the chosen [`Naming`].
    pub name: &'static str,
    /// Component names, for formats with one scalar per component (CSV, PLY); one for scalars.
    pub components: &'static [&'static str],
    /// What the column is.
    pub role: Role,
    /// `components.len()` values per particle.
    pub values: Values,
}

impl Column {
    /// Components per particle.
    #[must_use]
    pub fn width(&self) -> usize {
        self.components.len()
    }
}

fn v3(v: impl Iterator<Item = [f32; 3]>) -> Values {
    Values::F32(v.flat_map(|a| a.into_iter()).collect())
}

fn d3(v: &[motes::DVec3]) -> Values {
    Values::F64(v.iter().flat_map(|a| [a.x, a.y, a.z]).collect())
}

/// The columns of frame at simulation time `time` (seconds), in export order. A double-precision
/// store's positions, velocities and masses are its f64 values; everything else is f32 (tags
/// and ids integers).
#[must_use]
pub fn columns(p: &Particles, time: f64, opts: &ExportOptions) -> Vec<Column> {
    let houdini = opts.naming == Naming::Houdini;
    let name = |motes: &'static str, h: &'static str| if houdini { h } else { motes };
    let mut out = Vec::with_capacity(14);
    let position = match p.positions64() {
        Some(x) => d3(x),
        None => v3(p.positions().iter().map(|v| v.to_array())),
    };
    out.push(Column {
        name: name("position", "P"),
        components: &["x", "y", "z"],
        role: Role::Position,
        values: position,
    });
    let velocity = match p.velocities64() {
        Some(v) => d3(v),
        None => v3(p.velocities().iter().map(|v| v.to_array())),
    };
    out.push(Column {
        name: name("velocity", "v"),
        components: &["vx", "vy", "vz"],
        role: Role::Velocity,
        values: velocity,
    });
    if opts.force {
        out.push(Column {
            name: "force",
            components: &["fx", "fy", "fz"],
            role: Role::Other,
            values: v3(p.forces().iter().map(|v| v.to_array())),
        });
    }
    let mass = match p.masses64() {
        Some(m) => Values::F64(m.to_vec()),
        None => Values::F32(p.masses().to_vec()),
    };
    out.push(Column { name: "mass", components: &["mass"], role: Role::Other, values: mass });
    if houdini {
        let age = p.births().iter().map(|&b| (time - f64::from(b)) as f32).collect();
        out.push(Column { name: "age", components: &["age"], role: Role::Other, values: Values::F32(age) });
        out.push(Column {
            name: "life",
            components: &["life"],
            role: Role::Other,
            values: Values::F32(p.lifetimes().to_vec()),
        });
        out.push(Column {
            name: "Cd",
            components: &["r", "g", "b"],
            role: Role::Color,
            values: v3(p.colors().iter().map(|c| c.truncate().to_array())),
        });
        out.push(Column {
            name: "Alpha",
            components: &["a"],
            role: Role::Alpha,
            values: Values::F32(p.colors().iter().map(|c| c.w).collect()),
        });
        out.push(Column {
            name: "pscale",
            components: &["pscale"],
            role: Role::Size,
            values: Values::F32(p.sizes().iter().map(|s| 0.5 * s).collect()),
        });
    } else {
        out.push(Column {
            name: "birth",
            components: &["birth"],
            role: Role::Other,
            values: Values::F32(p.births().to_vec()),
        });
        out.push(Column {
            name: "lifetime",
            components: &["lifetime"],
            role: Role::Other,
            values: Values::F32(p.lifetimes().to_vec()),
        });
        out.push(Column {
            name: "color",
            components: &["r", "g", "b", "a"],
            role: Role::Color,
            values: Values::F32(p.colors().iter().flat_map(|c| c.to_array()).collect()),
        });
        out.push(Column {
            name: "size",
            components: &["size"],
            role: Role::Size,
            values: Values::F32(p.sizes().to_vec()),
        });
    }
    out.push(Column {
        name: "rotation",
        components: &["rotation"],
        role: Role::Other,
        values: Values::F32(p.rotations().to_vec()),
    });
    out.push(Column {
        name: "spin",
        components: &["spin"],
        role: Role::Other,
        values: Values::F32(p.spins().to_vec()),
    });
    out.push(Column { name: "tag", components: &["tag"], role: Role::Other, values: Values::U32(p.tags().to_vec()) });
    out.push(Column { name: "id", components: &["id"], role: Role::Id, values: Values::U64(p.ids().to_vec()) });
    out
}

/// What each tag means: the emitter, fire or interaction group whose particles carry it, for
/// the side table every export writes (`tag,name`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TagNames(pub Vec<(u32, String)>);

impl TagNames {
    /// The name of `tag`, if the table has it.
    #[must_use]
    pub fn name(&self, tag: u32) -> Option<&str> {
        self.0.iter().find(|(t, _)| *t == tag).map(|(_, n)| n.as_str())
    }

    /// The table as CSV: a `tag,name` header and one row per tag (names quoted).
    #[must_use]
    pub fn to_csv(&self) -> String {
        let mut s = String::from("tag,name\n");
        for (t, n) in &self.0 {
            s.push_str(&format!("{t},\"{}\"\n", n.replace('"', "\"\"")));
        }
        s
    }
}

/// A simulation time as a cache should show it: `time` rounded to 12 significant digits, so
/// that 1,000 steps of 0.01 s read `10` and not `10.000000474974513` (the f32 step's or the
/// sum's noise), while two frames one step apart never print alike.
#[must_use]
pub fn clean_time(time: f64) -> f64 {
    if time == 0.0 || !time.is_finite() {
        return time;
    }
    format!("{time:.11e}").parse().unwrap_or(time)
}
