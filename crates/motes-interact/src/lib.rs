//! # motes-interact — particles that act on each other
//!
//! Lecture 001 sorts forces into three classes: independent of other particles (the core's
//! [`motes::ForceKind`]), coupled through a mesh (springs, [`springs`]), and pairwise, O(n²)
//! unless made cheaper by spatial boxes and neighbour lists ([`cells`], [`verlet_list`],
//! [`pair`], [`gravity`], [`barnes_hut`]).
//!
//! Scientific work needs more precision than effects: positions, velocities and accumulators
//! here are `f64` ([`glam::DVec3`]); the direct n-body kernel also has an `f32` form written for
//! the AVX2 and FMA units, chosen at run time ([`gravity::accelerations_f32`]; machines with
//! AVX-512 take the same AVX2 path, and machines without AVX2 a portable loop of eight lanes).
//!
//! [`in_system`] puts them into the one [`motes::ParticleSystem`] as [`motes::Interaction`]s,
//! evaluated at every derivative evaluation of its integrator, in f32 or f64 as the system is
//! ([`motes::Precision`]); [`scientific`] sets up a double-precision system of given particles for
//! the runs a scientist makes (a melt, an orbit, a cluster). Same input, same bits, whatever the
//! thread count.
//!
//! It also grows plants from particles, lecture 000's way ([`in_system::Venation`]): walkers
//! flowing to a stem leave a network of veins or branches, and [`light_grid`] lets the light a
//! tree's crown receives decide where they start.

#![warn(missing_docs)]

pub mod barnes_hut;
pub mod cells;
pub mod gravity;
pub mod implicit;
pub mod in_system;
pub mod lattice;
pub mod light_grid;
mod lj_kernel;
pub mod orbits;
pub mod pair;
pub mod pair_sum;
pub mod scientific;
pub mod springs;
pub mod verlet_list;

pub use cells::{CellList, Domain};
pub use pair::{PairForce, PairKind};
pub use verlet_list::VerletList;
