//! CSV: a header naming every component, one row per particle, in id order, with the frame's
//! time and step count on every row.

use crate::columns::{Column, ExportOptions, Values, clean_time, columns};
use motes::Particles;
use std::fmt::Write;

/// The CSV text of one frame at simulation time `time` (seconds) after `step` steps: every
/// column [`columns()`] gives, then `time` and `step`; rows sorted by id. Values are printed as
/// the shortest text that reads back to the same value (f64 for a double-precision store's
/// positions, velocities and masses, f32 otherwise).
#[must_use]
pub fn to_csv(p: &Particles, time: f64, step: u64, opts: &ExportOptions) -> String {
    let cols = columns(p, time, opts);
    let mut s = String::with_capacity(64 + p.len() * 160);
    let header: Vec<&str> = cols.iter().flat_map(|c| c.components.iter().copied()).chain(["time", "step"]).collect();
    s.push_str(&header.join(","));
    s.push('\n');
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_unstable_by_key(|&i| p.ids()[i]);
    let time = clean_time(time);
    for i in order {
        for c in &cols {
            write_values(&mut s, c, i);
        }
        let _ = writeln!(s, "{time},{step}");
    }
    s
}

/// Particle `i`'s components of `c`, each followed by a comma.
fn write_values(s: &mut String, c: &Column, i: usize) {
    let w = c.width();
    let range = i * w..(i + 1) * w;
    match &c.values {
        Values::F32(v) => v[range].iter().for_each(|x| {
            let _ = write!(s, "{x},");
        }),
        Values::F64(v) => v[range].iter().for_each(|x| {
            let _ = write!(s, "{x},");
        }),
        Values::U32(v) => v[range].iter().for_each(|x| {
            let _ = write!(s, "{x},");
        }),
        Values::U64(v) => v[range].iter().for_each(|x| {
            let _ = write!(s, "{x},");
        }),
    }
}
