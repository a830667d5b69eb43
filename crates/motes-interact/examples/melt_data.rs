//! Writes the start of motes' Lennard-Jones melt (the fcc crystal and Maxwell–Boltzmann
//! velocities of `issue_5_lj_melt_matches_lammps`) as a LAMMPS data file, so that LAMMPS can run
//! the very same initial state (`benches/peers/in.lj-same-start`; `scripts/peers` does it).
//!
//! ```text
//! cargo run --release -p motes-interact --example melt_data -- melt.data
//! ```

use motes_interact::lattice::{fcc, maxwell_boltzmann};
use std::fmt::Write;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: melt_data OUT.data");
        std::process::exit(2);
    };
    let (pos, side) = fcc(20, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    let mut s = String::new();
    // Full precision (17 significant digits): LAMMPS reads back the same doubles.
    let _ = writeln!(s, "motes fcc melt start: density 0.8442, T 1.44, seed 87287\n");
    let _ = writeln!(s, "{} atoms\n1 atom types\n", pos.len());
    for axis in ["x", "y", "z"] {
        let _ = writeln!(s, "0 {side:.17e} {axis}lo {axis}hi");
    }
    let _ = writeln!(s, "\nMasses\n\n1 1.0\n\nAtoms # atomic\n");
    for (k, x) in pos.iter().enumerate() {
        let _ = writeln!(s, "{} 1 {:.17e} {:.17e} {:.17e}", k + 1, x.x, x.y, x.z);
    }
    let _ = writeln!(s, "\nVelocities\n");
    for (k, v) in vel.iter().enumerate() {
        let _ = writeln!(s, "{} {:.17e} {:.17e} {:.17e}", k + 1, v.x, v.y, v.z);
    }
    if let Err(e) = std::fs::write(&path, s) {
        eprintln!("cannot write {path}: {e}");
        std::process::exit(1);
    }
}
