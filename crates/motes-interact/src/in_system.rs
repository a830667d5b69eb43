//! The interacting forces as [`motes::Interaction`]s, so that an effects [`motes::ParticleSystem`]
//! — emitters, colliders, kill rules, the renderer — can have springs, pairwise laws and n-body
//! gravity. Forces are computed in f64, from the store's f64 columns in a double-precision system
//! (and from its f32 columns, widened, in a single-precision one). The system evaluates them at
//! every derivative evaluation of its integrator.

mod boids;
mod pair;
mod parabolas;
mod point_grid;
mod spread;
mod springs;
mod tree;
mod venation;

pub use boids::Boids;
pub use pair::PairInteraction;
pub use parabolas::Parabolas;
pub use spread::{Spread, Surface};
pub use springs::SpringInteraction;
pub use tree::TreeGravity;
pub use venation::{Venation, VenationRules};

use crate::cells::Domain;
use glam::DVec3;
use motes::particles::Particles;

/// Fewer particles than this are not reordered by cell (they fit in cache anyway).
pub(crate) const REORDER_FROM: usize = 2048;

/// The indices of the particles in `scope` into `members`, and their positions (and
/// velocities, when `vel` is given) in f64 into `pos`: the f64 columns of a double-precision
/// store, else the f32 ones widened. For the interactions that act on one layer (boids, spread).
pub(crate) fn read_members(
    p: &Particles,
    scope: motes::Scope,
    members: &mut Vec<u32>,
    pos: &mut Vec<DVec3>,
    mut vel: Option<&mut Vec<DVec3>>,
) {
    members.clear();
    members.extend((0..p.len() as u32).filter(|&i| scope.contains(p.tags()[i as usize])));
    let (x64, v64) = (p.positions64(), p.velocities64());
    pos.clear();
    pos.extend(members.iter().map(|&i| x64.map_or_else(|| p.positions()[i as usize].as_dvec3(), |x| x[i as usize])));
    if let Some(vel) = vel.as_mut() {
        vel.clear();
        vel.extend(
            members.iter().map(|&i| v64.map_or_else(|| p.velocities()[i as usize].as_dvec3(), |v| v[i as usize])),
        );
    }
}

/// The particles of tag `tag` whose ids are `first..first + count` and whose number k = id −
/// first `keep` accepts, as (store index, k) into `members` (the interactions that create their
/// own particles: the closed-form fountain, the venation's walkers).
pub(crate) fn members_by_id(
    p: &Particles,
    (first, count): (u64, u64),
    tag: u32,
    keep: impl Fn(u64) -> bool,
    members: &mut Vec<(u32, u32)>,
) {
    members.clear();
    for (i, (&id, &t)) in p.ids().iter().zip(p.tags()).enumerate() {
        let k = id.wrapping_sub(first);
        if t == tag && k < count && keep(k) {
            members.push((i as u32, k as u32));
        }
    }
}

/// Adds m·a for each member's acceleration `acc` into `force` (f32).
pub(crate) fn add_member_forces(p: &Particles, members: &[u32], acc: &[DVec3], force: &mut [glam::Vec3]) {
    for (&i, a) in members.iter().zip(acc) {
        let i = i as usize;
        force[i] += (*a * f64::from(p.masses()[i])).as_vec3();
    }
}

/// Adds m·a for each member's acceleration `acc` into `force` (f64, the store's f64 masses).
pub(crate) fn add_member_forces64(p: &Particles, members: &[u32], acc: &[DVec3], force: &mut [DVec3]) {
    let m64 = p.masses64();
    for (&i, a) in members.iter().zip(acc) {
        let i = i as usize;
        force[i] += *a * m64.map_or_else(|| f64::from(p.masses()[i]), |m| m[i]);
    }
}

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
