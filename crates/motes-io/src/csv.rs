//! CSV: a header naming every component, one row per particle.

use crate::attributes::{ATTRIBUTES, floats};
use motes::Particles;
use std::fmt::Write;

/// The CSV text of one frame.
#[must_use]
pub fn to_csv(p: &Particles) -> String {
    let mut s = String::with_capacity(64 + p.len() * 160);
    let header: Vec<&str> = ATTRIBUTES.iter().flat_map(|a| a.components.iter().copied()).collect();
    s.push_str(&header.join(","));
    s.push('\n');
    let mut buf = [0.0f32; 4];
    for i in 0..p.len() {
        for a in 0..ATTRIBUTES.len() - 2 {
            let n = floats(p, a, i, &mut buf);
            for v in &buf[..n] {
                // `{}` prints the shortest text that reads back to the same f32.
                let _ = write!(s, "{v},");
            }
        }
        let _ = writeln!(s, "{},{}", p.tags()[i], p.ids()[i]);
    }
    s
}
