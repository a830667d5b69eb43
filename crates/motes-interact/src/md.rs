//! A system of interacting particles integrated by velocity Verlet: pairwise forces on a Verlet
//! neighbour list (or over all pairs when a force has no cutoff), in f64.
//!
//! Forces are summed with Newton's third law over the half list, in fixed chunks of particles
//! with a buffer each, reduced in chunk order: the result does not depend on the thread count.

use crate::cells::Domain;
use crate::diagnostics;
use crate::lj_kernel::{self, LjConstants};
use crate::pair::{PairForce, PairKind, Weight};
use crate::verlet_list::VerletList;
use glam::DVec3;
use rayon::prelude::*;

/// Chunks of the force sum (fixed, so the sums are the same on any number of threads).
const CHUNKS: usize = 8;
/// Systems smaller than this run serially in one chunk.
const SERIAL_BELOW: usize = 2048;

/// Interacting particles and their forces.
#[derive(Clone, Debug)]
pub struct Md {
    /// Positions.
    pub pos: Vec<DVec3>,
    /// Velocities.
    pub vel: Vec<DVec3>,
    /// Forces of the last evaluation.
    pub force: Vec<DVec3>,
    /// Masses.
    pub mass: Vec<f64>,
    /// Charges (for Coulomb forces).
    pub charge: Vec<f64>,
    /// Stable ids (they follow the particles through [`Md::reorder_by_cell`]).
    pub id: Vec<u64>,
    /// Open or periodic.
    pub domain: Domain,
    /// The pairwise forces, all summed on one neighbour list.
    pub pairs: Vec<PairForce>,
    /// A uniform acceleration (gravity), m/s². Default zero.
    pub gravity: DVec3,
    /// Time step.
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Potential energy of the last evaluation.
    pub potential: f64,
    /// The neighbour list (its skin is the list's `skin`).
    pub list: VerletList,
    /// Put particles in cell order at every list rebuild (systems of 2048 or more). Default true.
    pub sort_by_cell: bool,
    /// Sum the potential energy at every force evaluation. Default true; off, [`Md::potential`]
    /// (and so [`Md::total_energy`]) is NaN and a lone Lennard-Jones law's force pass skips
    /// its energy terms, as LAMMPS does between its thermo outputs (for benchmarks; turn it
    /// back on and call [`Md::compute_forces`] to read the energy).
    pub potential_every_step: bool,
    sort_cells: crate::cells::CellList,
    buffers: Vec<Vec<DVec3>>,
}

impl Md {
    /// A system with unit masses, no charges, ids 0..n, and a neighbour list with `skin`; forces
    /// are evaluated once so that the first step can start.
    #[must_use]
    pub fn new(pos: Vec<DVec3>, vel: Vec<DVec3>, domain: Domain, pairs: Vec<PairForce>, dt: f64, skin: f64) -> Self {
        let n = pos.len();
        assert_eq!(vel.len(), n, "one velocity per position");
        let cutoff = pairs.iter().map(|p| p.cutoff).fold(0.0, f64::max);
        let mut md = Md {
            pos,
            vel,
            force: vec![DVec3::ZERO; n],
            mass: vec![1.0; n],
            charge: vec![0.0; n],
            id: (0..n as u64).collect(),
            domain,
            pairs,
            gravity: DVec3::ZERO,
            dt,
            steps: 0,
            potential: 0.0,
            list: VerletList::new(cutoff, skin),
            sort_by_cell: true,
            potential_every_step: true,
            sort_cells: crate::cells::CellList::default(),
            buffers: Vec::new(),
        };
        md.compute_forces();
        md
    }

    /// Evaluates every force at the current positions into [`Md::force`] and [`Md::potential`].
    pub fn compute_forces(&mut self) {
        // Before the list is rebuilt, put the particles in cell order (ids follow): the build
        // and the force pass then walk memory nearly in order.
        let cutoff = self.pairs.iter().map(|p| p.cutoff).fold(0.0, f64::max);
        if self.sort_by_cell
            && cutoff.is_finite()
            && self.pos.len() >= SERIAL_BELOW
            && self.list.stale(&self.pos, &self.domain)
        {
            let mut cells = std::mem::take(&mut self.sort_cells);
            // The list's own grid (cells one reach wide): the build then finds the particles in
            // its cell order and takes its fast path.
            cells.build_fine(&self.pos, cutoff + self.list.skin, 1, &self.domain);
            let order = cells.order().to_vec();
            self.permute(&order);
            self.sort_cells = cells;
            // Rebuilt now, in the new order (the list's reference positions are in the old one).
            self.list.cutoff = cutoff;
            self.list.build_sorted(&self.pos, &self.domain);
        }
        let gravity = self.gravity;
        self.force.iter_mut().zip(&self.mass).for_each(|(f, m)| *f = gravity * *m);
        let p = PairInputs {
            pos: &self.pos,
            mass: &self.mass,
            charge: &self.charge,
            domain: &self.domain,
            pairs: &self.pairs,
            energy: self.potential_every_step,
        };
        self.potential = pair_forces(&p, &mut self.list, &mut self.buffers, &mut self.force);
        self.potential -= self.pos.iter().zip(&self.mass).map(|(x, m)| m * gravity.dot(*x)).sum::<f64>();
        if !self.potential_every_step {
            self.potential = f64::NAN;
        }
    }

    /// One velocity-Verlet step: half kick, drift (wrapped into a periodic box), forces, half
    /// kick.
    pub fn step(&mut self) {
        let h = 0.5 * self.dt;
        let dt = self.dt;
        let domain = self.domain;
        kick(&mut self.vel, &self.force, &self.mass, h);
        if self.pos.len() < SERIAL_BELOW {
            self.pos.iter_mut().zip(&self.vel).for_each(|(x, v)| *x = domain.wrap(*x + *v * dt));
        } else {
            self.pos.par_iter_mut().zip(&self.vel).with_min_len(4096).for_each(|(x, v)| *x = domain.wrap(*x + *v * dt));
        }
        // A wrapped particle moved by ~L against the list's reference: the minimum image in
        // the staleness test sees its true displacement.
        self.compute_forces();
        kick(&mut self.vel, &self.force, &self.mass, h);
        self.steps += 1;
    }

    /// Kinetic energy Σ ½mv².
    #[must_use]
    pub fn kinetic_energy(&self) -> f64 {
        diagnostics::kinetic_energy(&self.vel, &self.mass)
    }

    /// Kinetic plus potential energy.
    #[must_use]
    pub fn total_energy(&self) -> f64 {
        self.kinetic_energy() + self.potential
    }

    /// Total momentum Σ mv.
    #[must_use]
    pub fn momentum(&self) -> DVec3 {
        diagnostics::momentum(&self.vel, &self.mass)
    }

    /// Angular momentum about the origin (open domains).
    #[must_use]
    pub fn angular_momentum(&self) -> DVec3 {
        diagnostics::angular_momentum(&self.pos, &self.vel, &self.mass)
    }

    /// Puts particles in cell order for memory locality, permuting every column through one
    /// hook; ids follow their particles. Forces are evaluated again (same values, new order).
    pub fn reorder_by_cell(&mut self) {
        if self.list.builds == 0 || self.list.len() != self.pos.len() {
            self.list.build(&self.pos, &self.domain);
        }
        let order: Vec<u32> = self.list.cells().order().to_vec();
        self.permute(&order);
        // The rows name the old indices: build again (keeping the list's settings).
        let every = self.list.every;
        self.list = VerletList::new(self.list.cutoff, self.list.skin);
        self.list.every = every;
        self.compute_forces();
    }

    /// The one hook that permutes every column: new index k holds old particle `order[k]`.
    fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let old = std::mem::take(v);
            v.extend(order.iter().map(|&k| old[k as usize]));
        }
        apply(&mut self.pos, order);
        apply(&mut self.vel, order);
        apply(&mut self.force, order);
        apply(&mut self.mass, order);
        apply(&mut self.charge, order);
        apply(&mut self.id, order);
    }
}

/// What a pair sum reads.
pub struct PairInputs<'a> {
    /// Positions.
    pub pos: &'a [DVec3],
    /// Masses (for gravity).
    pub mass: &'a [f64],
    /// Charges (for Coulomb).
    pub charge: &'a [f64],
    /// Open or periodic.
    pub domain: &'a Domain,
    /// The laws, summed on one neighbour list.
    pub pairs: &'a [PairForce],
    /// Whether the potential energy is wanted (the Lennard-Jones rows skip it otherwise).
    pub energy: bool,
}

/// Adds every pairwise force into `force` (Newton's third law, on `list` rebuilt as needed, or
/// over all pairs when a law has no cutoff), in fixed chunks with a buffer each from `buffers`,
/// reduced in chunk order; returns the potential energy (0 from a Lennard-Jones law alone when
/// `p.energy` is false).
pub fn pair_forces(
    p: &PairInputs<'_>,
    list: &mut VerletList,
    buffers: &mut Vec<Vec<DVec3>>,
    force: &mut [DVec3],
) -> f64 {
    let PairInputs { pos, mass, charge, domain, pairs, energy: with_energy } = *p;
    let n = pos.len();
    let cutoff = pairs.iter().map(|p| p.cutoff).fold(0.0, f64::max);
    let all_pairs = !cutoff.is_finite();
    if !all_pairs && !pairs.is_empty() {
        list.cutoff = cutoff;
        list.update(pos, domain);
    }
    let list = &*list;
    // Small systems in one chunk, serially (thread hand-offs would cost more than the sum).
    let chunks = if n < SERIAL_BELOW { 1 } else { CHUNKS };
    buffers.resize_with(chunks, Vec::new);
    buffers.truncate(chunks);
    let per = n.div_ceil(chunks).max(1);
    // Chunk c holds rows lo..hi and writes only to particles lo..=top (its rows' neighbours
    // are later particles): its buffer covers just that span, so clearing and reducing touch
    // a few chunks' worth of memory rather than chunks × n.
    let span = |c: usize| -> (usize, usize) {
        let (lo, hi) = ((c * per).min(n), ((c + 1) * per).min(n));
        let top = if all_pairs || lo == hi {
            n
        } else {
            (lo..hi).filter_map(|i| list.of(i).last()).map(|&j| j as usize + 1).max().unwrap_or(hi).max(hi)
        };
        (lo, top)
    };
    let lj_only = match (all_pairs, pairs) {
        (false, [PairForce { kind: PairKind::LennardJones { epsilon, sigma }, cutoff, shift }]) => {
            Some(LjConstants::new(*epsilon, *sigma, *cutoff, *shift))
        }
        _ => None,
    };
    let chunk = |(c, buf): (usize, &mut Vec<DVec3>)| {
        let (lo, top) = span(c);
        let hi = ((c + 1) * per).min(n);
        buf.clear();
        buf.resize(top - lo, DVec3::ZERO);
        // The common case, one Lennard-Jones law on the list, has its own loop.
        if let Some(lj) = &lj_only {
            let periodic = domain.periodic.then(|| domain.size());
            let rows = lj_kernel::Rows { pos, list, lj, periodic, energy: with_energy };
            return lj_kernel::rows(&rows, lo, hi, buf);
        }
        let mut energy = 0.0;
        for i in lo..hi {
            let xi = pos[i];
            let mut fi = DVec3::ZERO;
            let mut pair = |j: usize| {
                let d = domain.delta(xi, pos[j]);
                let r2 = d.length_squared();
                if r2 == 0.0 {
                    // Two particles on the same spot: no direction, no force (and no NaN).
                    return;
                }
                let mut s = 0.0;
                for p in pairs {
                    let w = match p.weight() {
                        Weight::None => 1.0,
                        Weight::Charge => charge[i] * charge[j],
                        Weight::Mass => mass[i] * mass[j],
                    };
                    let (sp, u) = p.eval(r2, w);
                    s += sp;
                    energy += u;
                }
                let f = d * s;
                fi += f;
                buf[j - lo] -= f;
            };
            if all_pairs {
                (i + 1..n).for_each(&mut pair);
            } else {
                list.of(i).iter().for_each(|&j| pair(j as usize));
            }
            buf[i - lo] += fi;
        }
        energy
    };
    let potential = if chunks == 1 {
        chunk((0, &mut buffers[0]))
    } else {
        buffers.par_iter_mut().enumerate().map(chunk).collect::<Vec<f64>>().iter().sum()
    };
    let buffers = &*buffers;
    let starts: Vec<usize> = (0..chunks).map(|c| (c * per).min(n)).collect();
    let reduce = |(k, f): (usize, &mut DVec3)| {
        // In chunk order, so the sum's bits do not depend on the threads.
        for (b, &lo) in buffers.iter().zip(&starts) {
            if k >= lo
                && let Some(x) = b.get(k - lo)
            {
                *f += *x;
            }
        }
    };
    if chunks == 1 {
        force.iter_mut().enumerate().for_each(reduce);
    } else {
        force.par_iter_mut().enumerate().with_min_len(4096).for_each(reduce);
    }
    potential
}

/// v += F/m · h.
fn kick(vel: &mut [DVec3], force: &[DVec3], mass: &[f64], h: f64) {
    let one = |((v, f), m): ((&mut DVec3, &DVec3), &f64)| *v += *f * (h / m);
    if vel.len() < SERIAL_BELOW {
        vel.iter_mut().zip(force).zip(mass).for_each(one);
    } else {
        vel.par_iter_mut().zip(force).zip(mass).with_min_len(4096).for_each(one);
    }
}
