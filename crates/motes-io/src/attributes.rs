//! The particle attributes every format writes, in one place.

use motes::Particles;

/// One exported attribute: a name and its components per particle.
#[derive(Clone, Copy, Debug)]
pub struct Attribute {
    /// Attribute name (the column's name).
    pub name: &'static str,
    /// Component names; one for scalars.
    pub components: &'static [&'static str],
    /// True for integer attributes (tag, id).
    pub integer: bool,
}

/// Every column of the store, in export order.
pub const ATTRIBUTES: &[Attribute] = &[
    Attribute { name: "position", components: &["x", "y", "z"], integer: false },
    Attribute { name: "velocity", components: &["vx", "vy", "vz"], integer: false },
    Attribute { name: "force", components: &["fx", "fy", "fz"], integer: false },
    Attribute { name: "mass", components: &["mass"], integer: false },
    Attribute { name: "birth", components: &["birth"], integer: false },
    Attribute { name: "lifetime", components: &["lifetime"], integer: false },
    Attribute { name: "color", components: &["r", "g", "b", "a"], integer: false },
    Attribute { name: "size", components: &["size"], integer: false },
    Attribute { name: "rotation", components: &["rotation"], integer: false },
    Attribute { name: "spin", components: &["spin"], integer: false },
    Attribute { name: "tag", components: &["tag"], integer: true },
    Attribute { name: "id", components: &["id"], integer: true },
];

/// The float components of attribute `a` (index into [`ATTRIBUTES`]) of particle `i`.
pub(crate) fn floats(p: &Particles, a: usize, i: usize, out: &mut [f32; 4]) -> usize {
    let put3 = |out: &mut [f32; 4], v: motes::Vec3| {
        out[..3].copy_from_slice(&v.to_array());
        3
    };
    match a {
        0 => put3(out, p.positions()[i]),
        1 => put3(out, p.velocities()[i]),
        2 => put3(out, p.forces()[i]),
        3 => one(out, p.masses()[i]),
        4 => one(out, p.births()[i]),
        5 => one(out, p.lifetimes()[i]),
        6 => {
            out.copy_from_slice(&p.colors()[i].to_array());
            4
        }
        7 => one(out, p.sizes()[i]),
        8 => one(out, p.rotations()[i]),
        9 => one(out, p.spins()[i]),
        _ => 0,
    }
}

/// Whether attribute `a` is written in f64: positions, velocities and masses of a
/// double-precision store (its state); everything else is f32.
pub(crate) fn is_f64(p: &Particles, a: usize) -> bool {
    p.is_f64() && matches!(a, 0 | 1 | 3)
}

/// The f64 components of attribute `a` of particle `i`, for the attributes [`is_f64`] names.
pub(crate) fn doubles(p: &Particles, a: usize, i: usize, out: &mut [f64; 4]) -> usize {
    let (x, v, m) = p.state64(i);
    match a {
        0 => {
            out[..3].copy_from_slice(&x.to_array());
            3
        }
        1 => {
            out[..3].copy_from_slice(&v.to_array());
            3
        }
        3 => {
            out[0] = m;
            1
        }
        _ => 0,
    }
}

fn one(out: &mut [f32; 4], v: f32) -> usize {
    out[0] = v;
    1
}
