//! The interacting forces as [`motes::Interaction`]s, so that an effects [`motes::ParticleSystem`]
//! — emitters, colliders, kill rules, the renderer — can have springs, pairwise laws and n-body
//! gravity. Forces are computed in f64, from the store's f64 columns in a double-precision system
//! (and from its f32 columns, widened, in a single-precision one). The system evaluates them at
//! every derivative evaluation of its integrator.

mod boids;
mod pair;
mod spread;
mod springs;
mod tree;

pub use boids::Boids;
pub use pair::PairInteraction;
pub use spread::{Spread, Surface};
pub use springs::SpringInteraction;
pub use tree::TreeGravity;

use crate::cells::Domain;
use glam::DVec3;
use motes::particles::Particles;

/// Fewer particles than this are not reordered by cell (they fit in cache anyway).
pub(crate) const REORDER_FROM: usize = 2048;

/// Copies positions (and masses, when `mass` is given) out of the store into f64 columns:
/// the f64 columns of a double-precision store, else the f32 ones widened.
pub(crate) fn read(p: &Particles, domain: &Domain, pos: &mut Vec<DVec3>, mass: Option<&mut Vec<f64>>) {
    pos.clear();
    // Newborns may be outside a periodic box until the step's wrap (and a stage's positions
    // always may be): wrap those here.
    let wrap = |x: DVec3| domain.contain(x);
    // In blocks on the thread pool for large stores (each element alone: the same bits).
    use rayon::prelude::*;
    match p.positions64() {
        Some(x) if x.len() > 16_384 => pos.par_extend(x.par_iter().with_min_len(8192).map(|x| wrap(*x))),
        Some(x) => pos.extend(x.iter().map(|x| wrap(*x))),
        None => pos.extend(p.positions().iter().map(|x| wrap(x.as_dvec3()))),
    }
    if let Some(mass) = mass {
        mass.clear();
        match p.masses64() {
            Some(m) => mass.extend_from_slice(m),
            None => mass.extend(p.masses().iter().map(|&m| f64::from(m))),
        }
    }
}
