//! CSV: a header naming every component, one row per particle, in id order, with the frame's
//! time and step count on every row.

use crate::attributes::{ATTRIBUTES, floats};
use motes::Particles;
use std::fmt::Write;

/// The CSV text of one frame at simulation time `time` (seconds) after `step` steps: every
/// column of the store, then `time` and `step`; rows sorted by id. In an f64 store positions,
/// velocities and masses are its f64 values (printed so that they read back exactly), in an f32
/// store the f32 ones (likewise).
#[must_use]
pub fn to_csv(p: &Particles, time: f64, step: u64) -> String {
    let mut s = String::with_capacity(64 + p.len() * 180);
    let header: Vec<&str> =
        ATTRIBUTES.iter().flat_map(|a| a.components.iter().copied()).chain(["time", "step"]).collect();
    s.push_str(&header.join(","));
    s.push('\n');
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_unstable_by_key(|&i| p.ids()[i]);
    let mut buf = [0.0f32; 4];
    for i in order {
        for a in 0..ATTRIBUTES.len() - 2 {
            // `{}` prints the shortest text that reads back to the same value.
            match (a, p.positions64(), p.velocities64(), p.masses64()) {
                (0, Some(x), _, _) => {
                    let _ = write!(s, "{},{},{},", x[i].x, x[i].y, x[i].z);
                }
                (1, _, Some(v), _) => {
                    let _ = write!(s, "{},{},{},", v[i].x, v[i].y, v[i].z);
                }
                (3, _, _, Some(m)) => {
                    let _ = write!(s, "{},", m[i]);
                }
                _ => {
                    let n = floats(p, a, i, &mut buf);
                    for v in &buf[..n] {
                        let _ = write!(s, "{v},");
                    }
                }
            }
        }
        let _ = writeln!(s, "{},{},{time},{step}", p.tags()[i], p.ids()[i]);
    }
    s
}
