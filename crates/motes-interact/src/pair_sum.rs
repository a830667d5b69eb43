//! The sum of pairwise forces over a half neighbour list (or over all pairs when a law has no
//! cutoff), in f64, with Newton's third law: the force pass of every pairwise interaction.
//!
//! Rows are summed in fixed chunks of particles with a buffer each, reduced in chunk order: the
//! result does not depend on the thread count. With the energy asked for, the same pass sums the
//! pair virial Σ r_ij·F_ij (for the pressure), so that a thermo output costs no second pass.

use crate::cells::Domain;
use crate::lj_kernel::{self, LjConstants};
use crate::pair::{PairForce, PairKind, Weight};
use crate::verlet_list::VerletList;
use glam::DVec3;
use rayon::prelude::*;

/// Chunks of the force sum (fixed, so the sums are the same on any number of threads).
const CHUNKS: usize = 8;
/// Systems smaller than this run serially in one chunk.
pub(crate) const SERIAL_BELOW: usize = 2048;

/// The scalar sums of one force pass (both 0 from a lone Lennard-Jones law's rows when the
/// energy was not asked for).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairSums {
    /// Potential energy Σ U(r_ij), J.
    pub potential: f64,
    /// Virial Σ r_ij·F_ij, J.
    pub virial: f64,
}

impl std::ops::Add for PairSums {
    type Output = PairSums;
    fn add(self, o: PairSums) -> PairSums {
        PairSums { potential: self.potential + o.potential, virial: self.virial + o.virial }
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
    /// Whether the potential energy and the virial are wanted (the Lennard-Jones rows skip
    /// them otherwise).
    pub energy: bool,
}

/// Adds every pairwise force into `force` (Newton's third law, on `list` rebuilt as needed, or
/// over all pairs when a law has no cutoff), in fixed chunks with a buffer each from `buffers`,
/// reduced in chunk order; returns the potential energy and the virial (0 from a Lennard-Jones
/// law alone when `p.energy` is false).
pub fn pair_forces(
    p: &PairInputs<'_>,
    list: &mut VerletList,
    buffers: &mut Vec<Vec<DVec3>>,
    force: &mut [DVec3],
) -> PairSums {
    let PairInputs { pos, mass, charge, domain, pairs, energy: with_energy } = *p;
    let n = pos.len();
    let cutoff = pairs.iter().map(|p| p.cutoff).fold(0.0, f64::max);
    let all_pairs = !cutoff.is_finite();
    if !all_pairs && !pairs.is_empty() {
        list.cutoff = cutoff;
        list.update(pos, domain);
    }
    let list = &*list;
    // A list that stopped at its cap (more than `MAX_PAIRS_PER_PARTICLE` neighbours a particle:
    // everything within one reach) gives way to the sum over all pairs, each law still cut
    // off: the same forces, O(n²) time, no memory.
    let all_pairs = all_pairs || list.overfull;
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
        let mut sums = PairSums::default();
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
                    sums.potential += u;
                }
                // r_ij·F_ij with r_ij = x_i − x_j and F_ij = −d·s on i (d = x_j − x_i): −s·r².
                sums.virial -= s * r2;
                let f = d * s;
                fi += f;
                buf[j - lo] -= f;
            };
            if all_pairs {
                // A scoped law (the list's mask) sums only the pairs inside its scope.
                let keep = &list.keep;
                if keep.len() != n {
                    (i + 1..n).for_each(&mut pair);
                } else if keep[i] {
                    (i + 1..n).filter(|&j| keep[j]).for_each(&mut pair);
                }
            } else {
                list.of(i).iter().for_each(|&j| pair(j as usize));
            }
            buf[i - lo] += fi;
        }
        sums
    };
    let sums = if chunks == 1 {
        chunk((0, &mut buffers[0]))
    } else {
        // Summed in chunk order.
        buffers
            .par_iter_mut()
            .enumerate()
            .map(chunk)
            .collect::<Vec<PairSums>>()
            .into_iter()
            .fold(PairSums::default(), |a, b| a + b)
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
    sums
}
