//! The pairwise law as an interaction: a Verlet list, the store kept in cell order, the sums of
//! its last pass kept for the thermo.

use super::{REORDER_FROM, read};
use crate::cells::{CellList, Domain};
use crate::pair::PairForce;
use crate::pair_sum::{PairInputs, PairSums, pair_forces};
use crate::verlet_list::VerletList;
use glam::{DVec3, Vec3};
use motes::particles::Particles;
use motes::{Interaction, SubStep};

/// A pairwise law between every two particles of the system, on a Verlet list, in an open
/// domain or a periodic box (minimum image; particles leaving the box re-enter on the other
/// side, a constraint applied after each step).
#[derive(Clone, Debug)]
pub struct PairInteraction {
    /// The law with its cutoff (finite: a neighbour list; infinite: all pairs).
    pub law: PairForce,
    /// Open (default) or periodic.
    pub domain: Domain,
    /// Charge of the particles of each emitter, coulombs, by emitter index (the particles'
    /// tag); particles of other tags carry none. Default: none (Coulomb's law does nothing).
    pub charges: Vec<f64>,
    /// The particles the law acts among (a layer: emitters' tags); the others neither feel nor
    /// exert it. Default all.
    pub scope: motes::Scope,
    /// Ask the system to put the particles in cell order ([`Interaction::reorder`]; from
    /// 2,048 particles, with a finite cutoff) when the list is about to need rebuilding (some
    /// particle carried on for a sub-step by its velocity and acceleration would have moved 0.49 skin,
    /// [`VerletList::stale_after`]), and rebuild the list in that order at once: the sorted fast path, and force
    /// passes that walk memory nearly in order. Ids are unchanged; the list's build positions
    /// are in checkpoints ([`Interaction::save_state`]), so resumed runs reorder at the same
    /// steps and stay bit-identical. Default true.
    pub reorder: bool,
    /// Cells one reach (cutoff + skin) wide, for the order; the order asked for; whether the
    /// list must be rebuilt in it at the next forces.
    sort_cells: CellList,
    order: Vec<u32>,
    resort: bool,
    /// The positions in the order asked for, to build the list in.
    sorted_pos: Vec<DVec3>,
    /// The last sub-step whose first evaluation counted towards `rebuild_every`.
    counted: Option<u64>,
    list: VerletList,
    buffers: Vec<Vec<DVec3>>,
    pos: Vec<DVec3>,
    mass: Vec<f64>,
    charge: Vec<f64>,
    force: Vec<DVec3>,
    /// The sums of the last force pass, with the law, domain and charges it used: at the same
    /// state (`pos`, `mass`, `charge` as they are read again), [`Interaction::potential`] and
    /// [`Interaction::virial`] answer from them without another pass.
    last: Option<(PairSums, PairForce, Domain)>,
    /// The charges by emitter the last pass used (kept apart, so that the buffer is reused).
    last_charges: Vec<f64>,
    /// An f32 store's positions widened, for the reorder's staleness test.
    widened: Vec<DVec3>,
}

impl PairInteraction {
    /// `law` on a list with `skin` (metres).
    #[must_use]
    pub fn new(law: PairForce, skin: f64) -> Self {
        PairInteraction {
            law,
            domain: Domain::open(),
            charges: Vec::new(),
            scope: motes::Scope::All,
            reorder: true,
            sort_cells: CellList::default(),
            order: Vec::new(),
            resort: false,
            sorted_pos: Vec::new(),
            counted: None,
            list: VerletList::new(law.cutoff, skin),
            buffers: Vec::new(),
            pos: Vec::new(),
            mass: Vec::new(),
            charge: Vec::new(),
            force: Vec::new(),
            last: None,
            last_charges: Vec::new(),
            widened: Vec::new(),
        }
    }
}

impl PairInteraction {
    /// LAMMPS's `neigh_modify every N check no`: rebuild the neighbour list every `n` updates
    /// without looking at how far particles moved (pairs that come within the cutoff between
    /// rebuilds are missed: for reproducing benchmarks run that way). `None`, the default:
    /// rebuild exactly when some particle has moved half the skin.
    pub fn set_rebuild_every(&mut self, n: Option<u32>) {
        self.list.every = n;
    }

    /// The neighbour list as the last evaluation left it (its pairs, builds, whether the last
    /// build took the sorted path).
    #[must_use]
    pub fn list(&self) -> &VerletList {
        &self.list
    }
}

impl PairInteraction {
    /// The charges by emitter (the store has no charge column) into `out`, for the laws that
    /// read them; empty for the others.
    fn read_charges(&self, p: &Particles, out: &mut Vec<f64>) {
        out.clear();
        if self.law.weight() == crate::pair::Weight::Charge {
            let charges = &self.charges;
            out.extend(p.tags().iter().map(|&t| charges.get(t as usize).copied().unwrap_or(0.0)));
        }
    }

    /// The list's mask for a scoped law: which particles, in `order` of the store (or its own
    /// order), are in the scope.
    fn mark(&mut self, tags: &[u32], order: Option<&[u32]>) {
        if self.scope.is_all() {
            return;
        }
        let scope = self.scope;
        match order {
            Some(o) => self.list.set_keep(o.iter().map(|&k| scope.contains(tags[k as usize]))),
            None => self.list.set_keep(tags.iter().map(|&t| scope.contains(t))),
        }
    }

    /// The forces at the present positions added into `out` (one per particle, f64); the
    /// potential energy and virial. With `rebuild_every`, only the first evaluation of sub-step
    /// `tick` counts towards the rebuilds (`None`: a diagnostic, which never counts), so that N
    /// means N steps.
    fn compute(&mut self, p: &Particles, tick: Option<u64>, out: &mut [DVec3]) -> PairSums {
        self.mark(p.tags(), None);
        // A list built before the mask was known (a restored one) is filtered now.
        self.list.apply_keep();
        let weight = self.law.weight();
        let mass = (weight == crate::pair::Weight::Mass).then_some(&mut self.mass);
        read(p, &self.domain, &mut self.pos, mass);
        self.list.hold = match tick {
            Some(t) if self.counted != Some(t) => {
                self.counted = Some(t);
                false
            }
            _ => true,
        };
        if std::mem::take(&mut self.resort) {
            // Just put in cell order (the list's reference positions are in the old order).
            self.list.build_sorted(&self.pos, &self.domain);
        }
        let mut charge = std::mem::take(&mut self.charge);
        self.read_charges(p, &mut charge);
        self.charge = charge;
        let inputs = PairInputs {
            pos: &self.pos,
            mass: &self.mass,
            charge: &self.charge,
            domain: &self.domain,
            pairs: std::slice::from_ref(&self.law),
            energy: true,
        };
        let sums = pair_forces(&inputs, &mut self.list, &mut self.buffers, out);
        self.last = Some((sums, self.law, self.domain));
        self.last_charges.clone_from(&self.charges);
        sums
    }

    /// The sums of a pass at the present state: the last pass's when the state, the law, the
    /// domain and the charges are those it used (after a velocity-Verlet step the diagnostics
    /// read the state the step's last force pass was at), else a new pass.
    fn sums_now(&mut self, p: &Particles) -> PairSums {
        if let Some((sums, law, domain)) = &self.last
            && *law == self.law
            && *domain == self.domain
            && self.last_charges == self.charges
            && self.pos.len() == p.len()
        {
            let wrap = |x: DVec3| domain.contain(x);
            let same_pos = match p.positions64() {
                Some(x) => x.iter().zip(&self.pos).all(|(x, y)| wrap(*x) == *y),
                None => p.positions().iter().zip(&self.pos).all(|(x, y)| wrap(x.as_dvec3()) == *y),
            };
            let same_mass = law.weight() != crate::pair::Weight::Mass
                || match p.masses64() {
                    Some(m) => m == self.mass.as_slice(),
                    None => p.masses().iter().zip(&self.mass).all(|(&m, &n)| f64::from(m) == n),
                };
            let same_charge = law.weight() != crate::pair::Weight::Charge
                || p.tags()
                    .iter()
                    .zip(&self.charge)
                    .all(|(&t, &q)| self.charges.get(t as usize).copied().unwrap_or(0.0) == q);
            if same_pos && same_mass && same_charge {
                return *sums;
            }
        }
        let mut force = std::mem::take(&mut self.force);
        force.clear();
        force.resize(p.len(), DVec3::ZERO);
        let sums = self.compute(p, None, &mut force);
        self.force = force;
        sums
    }
}

impl Interaction for PairInteraction {
    fn forces(&mut self, p: &Particles, step: &SubStep, force: &mut [Vec3]) -> Option<f64> {
        let mut f64s = std::mem::take(&mut self.force);
        f64s.clear();
        f64s.resize(p.len(), DVec3::ZERO);
        let sums = self.compute(p, Some(step.index), &mut f64s);
        for (f, g) in force.iter_mut().zip(&f64s) {
            *f += g.as_vec3();
        }
        self.force = f64s;
        Some(sums.potential)
    }

    fn forces64(&mut self, p: &Particles, step: &SubStep, force: &mut [DVec3]) -> Option<f64> {
        // Added straight into the system's f64 force column.
        Some(self.compute(p, Some(step.index), force).potential)
    }

    fn reads_f32_view(&self) -> bool {
        // Positions and masses come from the f64 columns (`read`); tags do not change.
        false
    }

    /// The neighbour list and the last sub-step counted towards `rebuild_every`.
    fn save_state(&self) -> Vec<u8> {
        let mut out = self.list.save();
        out.extend_from_slice(&self.counted.unwrap_or(u64::MAX).to_le_bytes());
        out
    }

    fn virial(&mut self, p: &Particles) -> Option<f64> {
        Some(self.sums_now(p).virial)
    }

    fn periodic_volume(&self) -> Option<f64> {
        self.domain.periodic.then(|| {
            let l = self.domain.size();
            l.x * l.y * l.z
        })
    }

    fn conserves_momentum(&self) -> bool {
        true
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.resort = false;
        let split = bytes.len().checked_sub(8).ok_or("a malformed pair-law state")?;
        let (list, counted) = bytes.split_at(split);
        let counted = u64::from_le_bytes(counted.try_into().expect("8 bytes"));
        self.counted = (counted != u64::MAX).then_some(counted);
        self.list.restore(list, &self.domain)
    }

    fn constrain64(&mut self, pos: &mut [DVec3], _vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        if self.domain.periodic {
            let domain = self.domain;
            let wrap = |x: &mut DVec3| *x = domain.contain(*x);
            use rayon::prelude::*;
            if pos.len() > 16_384 {
                pos.par_iter_mut().with_min_len(8192).for_each(wrap);
            } else {
                pos.iter_mut().for_each(wrap);
            }
        }
        // A wrap keeps every minimum-image distance: the forces stay what they were.
        Some(false)
    }

    fn potential(&mut self, p: &Particles) -> Option<f64> {
        Some(self.sums_now(p).potential)
    }

    fn reorder(&mut self, p: &Particles, step: &SubStep) -> Option<&[u32]> {
        let reach = self.law.cutoff + self.list.skin;
        if !self.reorder || !reach.is_finite() || p.len() < REORDER_FROM {
            return None;
        }
        // When the list will need rebuilding within the next sub-step (some particle carried on
        // at its velocity for the sub-step would have moved nearly half the skin since the
        // build, or the count changed): then the store is put in cell order and the list built
        // in it, the fast path, and the force passes walk memory nearly in order. The list's
        // build positions are in the checkpoint (`save_state`), so a resumed run reorders at
        // the same steps.
        let h = f64::from(step.h);
        // Where each particle will be after the sub-step, to O(h³): x + h·v + h²·a/2, the
        // acceleration from the force column (the last evaluation's forces) and the uniform
        // field. The f64 columns are read as they are (the minimum image sees through a
        // particle outside the box), or the f32 ones widened.
        let (force, g) = (p.forces(), step.uniform.as_dvec3());
        let ahead = |i: usize| {
            let (_, v, m) = p.state64(i);
            (v + (force[i].as_dvec3() / m + g) * (0.5 * h)) * h
        };
        let stale = match p.positions64() {
            Some(x) => self.list.stale_after(x, ahead, &self.domain),
            None => {
                self.widened.clear();
                self.widened.extend(p.positions().iter().map(|x| x.as_dvec3()));
                self.list.stale_after(&self.widened, ahead, &self.domain)
            }
        };
        if !stale {
            return None;
        }
        read(p, &self.domain, &mut self.pos, None);
        // `pos` is no longer what the last pass read: nothing may answer from that pass.
        self.last = None;
        // The list is built where the particles will be when the forces next need it, carried
        // on for the sub-step as above (velocity Verlet's drift, to rounding),
        // and the order is those positions' cell order: the list then lasts as long as one
        // built at the forces would (built at the present positions, it would fall a step
        // behind at every rebuild), and the build takes the sorted path. Wherever the
        // integrator actually takes them, the list is checked against its build positions at
        // each evaluation, as always.
        let domain = self.domain;
        self.sorted_pos.clear();
        self.sorted_pos.extend(self.pos.iter().enumerate().map(|(i, x)| domain.wrap(*x + ahead(i))));
        self.sort_cells.build_fine(&self.sorted_pos, reach, 1, &self.domain);
        self.resort = false;
        if self.sort_cells.in_cell_order() {
            self.mark(p.tags(), None);
            self.list.build_sorted(&self.sorted_pos, &self.domain);
            return None;
        }
        self.order.clear();
        self.order.extend_from_slice(self.sort_cells.order());
        let order = std::mem::take(&mut self.order);
        self.mark(p.tags(), Some(&order));
        self.order = order;
        // Built now, in the order the store will hold (`resort` would have waited for the
        // forces, after velocity Verlet's drift has moved the particles).
        self.pos.clear();
        self.pos.extend(self.order.iter().map(|&k| self.sorted_pos[k as usize]));
        self.list.build_sorted(&self.pos, &self.domain);
        Some(&self.order)
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn describe(&self) -> String {
        let domain = if self.domain.periodic {
            let (a, b) = (self.domain.min, self.domain.max);
            format!("periodic box from ({}, {}, {}) to ({}, {}, {})", a.x, a.y, a.z, b.x, b.y, b.z)
        } else {
            "open space".to_string()
        };
        let cost = if self.law.cutoff.is_finite() {
            let rebuilt = match self.list.every {
                Some(n) => format!("rebuilt every {n} steps unchecked"),
                None => "rebuilt when a particle has moved half the skin".to_string(),
            };
            format!(
                "cutoff {}, skin {} (Verlet list {rebuilt}: each evaluation costs N × the neighbours within {})",
                self.law.cutoff,
                self.list.skin,
                self.law.cutoff + self.list.skin
            )
        } else {
            "no cutoff (every pair: N²/2 per evaluation)".to_string()
        };
        format!(
            "pair law {}{}, {cost}, {domain}",
            self.law.kind,
            if self.law.shift { " shifted to 0 at the cutoff" } else { "" }
        )
    }

    fn constrain(&mut self, pos: &mut [Vec3], _vel: &mut [Vec3], _ids: &[u64]) -> bool {
        if self.domain.periodic {
            let (lo, hi) = (self.domain.min.as_vec3(), self.domain.max.as_vec3());
            for x in pos.iter_mut().filter(|x| x.cmplt(lo).any() || x.cmpge(hi).any()) {
                *x = self.domain.wrap(x.as_dvec3()).as_vec3();
            }
        }
        // A wrap keeps every minimum-image distance: the forces stay what they were.
        false
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}
