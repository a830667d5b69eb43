//! The interacting forces as [`motes::Interaction`]s, so that an effects [`motes::ParticleSystem`]
//! — emitters, colliders, kill rules, the renderer — can have springs, pairwise laws and n-body
//! gravity. Forces are computed in f64, from the store's f64 columns in a double-precision system
//! (and from its f32 columns, widened, in a single-precision one). The system evaluates them at
//! every derivative evaluation of its integrator.

use crate::barnes_hut::Octree;
use crate::cells::{CellList, Domain};
use crate::implicit::Implicit;
use crate::pair::PairForce;
use crate::pair_sum::{PairInputs, PairSums, pair_forces};
use crate::springs::{Air, Spring, SpringNet, drop_torn_triangles, tear_springs, triangle_drag};
use crate::verlet_list::VerletList;
use glam::{DVec3, Vec3};
use motes::particles::Particles;
use motes::{Interaction, NewParticle, ParticleSystem, SubStep};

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
    last: Option<(PairSums, PairForce, Domain, Vec<f64>)>,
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

/// Fewer particles than this are not reordered by cell (they fit in cache anyway).
const REORDER_FROM: usize = 2048;

/// Copies positions (and masses, when `mass` is given) out of the store into f64 columns:
/// the f64 columns of a double-precision store, else the f32 ones widened.
fn read(p: &Particles, domain: &Domain, pos: &mut Vec<DVec3>, mass: Option<&mut Vec<f64>>) {
    pos.clear();
    // Newborns may be outside a periodic box until the step's wrap (and a stage's positions
    // always may be): wrap those here.
    let wrap = |x: DVec3| {
        if domain.periodic && (x.cmplt(domain.min).any() || x.cmpge(domain.max).any()) { domain.wrap(x) } else { x }
    };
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

    /// The forces at the present positions added into `out` (one per particle, f64); the
    /// potential energy and virial. With `rebuild_every`, only the first evaluation of sub-step
    /// `tick` counts towards the rebuilds (`None`: a diagnostic, which never counts), so that N
    /// means N steps.
    fn compute(&mut self, p: &Particles, tick: Option<u64>, out: &mut [DVec3]) -> PairSums {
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
        self.last = Some((sums, self.law, self.domain, self.charges.clone()));
        sums
    }

    /// The sums of a pass at the present state: the last pass's when the state, the law, the
    /// domain and the charges are those it used (after a velocity-Verlet step the diagnostics
    /// read the state the step's last force pass was at), else a new pass.
    fn sums_now(&mut self, p: &Particles) -> PairSums {
        if let Some((sums, law, domain, charges)) = &self.last
            && *law == self.law
            && *domain == self.domain
            && *charges == self.charges
            && self.pos.len() == p.len()
        {
            let wrap = |x: DVec3| {
                if domain.periodic && (x.cmplt(domain.min).any() || x.cmpge(domain.max).any()) {
                    domain.wrap(x)
                } else {
                    x
                }
            };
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
                    .all(|(&t, &q)| charges.get(t as usize).copied().unwrap_or(0.0) == q);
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
            let (lo, hi, domain) = (self.domain.min, self.domain.max, self.domain);
            let wrap = |x: &mut DVec3| {
                if x.cmplt(lo).any() || x.cmpge(hi).any() {
                    *x = domain.wrap(*x);
                }
            };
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
        let stale = match (p.positions64(), p.velocities64(), p.masses64()) {
            (Some(x), Some(v), Some(m)) => {
                let ahead = |i: usize| (v[i] + (force[i].as_dvec3() / m[i] + g) * (0.5 * h)) * h;
                self.list.stale_after(x, ahead, &self.domain)
            }
            _ => {
                let (v, m) = (p.velocities(), p.masses());
                let ahead = |i: usize| (v[i].as_dvec3() + (force[i].as_dvec3() / f64::from(m[i]) + g) * (0.5 * h)) * h;
                let x = &mut self.widened;
                x.clear();
                x.extend(p.positions().iter().map(|x| x.as_dvec3()));
                self.list.stale_after(x, ahead, &self.domain)
            }
        };
        if !stale {
            return None;
        }
        read(p, &self.domain, &mut self.pos, None);
        // `pos` is no longer what the last pass read: nothing may answer from that pass.
        self.last = None;
        let ahead = |i: usize| {
            let (_, v, m) = p.state64(i);
            (v + (force[i].as_dvec3() / m + g) * (0.5 * h)) * h
        };
        // The list is built where the particles will be when the forces next need it, carried
        // on for the sub-step as above (velocity Verlet's drift, to rounding),
        // and the order is those positions' cell order: the list then lasts as long as one
        // built at the forces would (built at the present positions, it would fall a step
        // behind at every rebuild), and the build takes the sorted path. Wherever the
        // integrator actually takes them, the list is checked against its build positions at
        // each evaluation, as always.
        let domain = self.domain;
        self.sorted_pos.clear();
        self.sorted_pos.extend(self.pos.iter().enumerate().map(|(i, x)| {
            let y = *x + ahead(i);
            if domain.periodic { domain.wrap(y) } else { y }
        }));
        self.sort_cells.build_fine(&self.sorted_pos, reach, 1, &self.domain);
        self.resort = false;
        if self.sort_cells.in_cell_order() {
            self.list.build_sorted(&self.sorted_pos, &self.domain);
            return None;
        }
        self.order.clear();
        self.order.extend_from_slice(self.sort_cells.order());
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
            format!("periodic box {:?} to {:?}", self.domain.min.to_array(), self.domain.max.to_array())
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
            "pair law {:?}{}, {cost}, {domain}",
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

/// Newton's gravitation between every two particles by Barnes–Hut.
#[derive(Clone, Debug)]
pub struct TreeGravity {
    /// The gravitational constant G (m³/(kg·s²), or 1 in reduced units).
    pub g: f64,
    /// Opening angle θ.
    pub theta: f64,
    /// Softening length, metres.
    pub softening: f64,
    /// How the interaction lists are summed. Default [`crate::barnes_hut::Accuracy::Fast`].
    pub accuracy: crate::barnes_hut::Accuracy,
    tree: Octree,
    pos: Vec<DVec3>,
    mass: Vec<f64>,
    acc: Vec<DVec3>,
}

impl TreeGravity {
    /// Gravity with constant `g`, opening angle `theta` and `softening`.
    #[must_use]
    pub fn new(g: f64, theta: f64, softening: f64) -> Self {
        TreeGravity {
            g,
            theta,
            softening,
            accuracy: Default::default(),
            tree: Octree::default(),
            pos: Vec::new(),
            mass: Vec::new(),
            acc: Vec::new(),
        }
    }
}

impl TreeGravity {
    /// Accelerations at the present positions into `self.acc`.
    fn compute(&mut self, p: &Particles) {
        read(p, &Domain::open(), &mut self.pos, Some(&mut self.mass));
        self.tree.build(&self.pos, &self.mass);
        self.acc.clear();
        self.acc.resize(self.pos.len(), DVec3::ZERO);
        self.tree.accelerations_with(self.g, self.theta, self.softening, self.accuracy, &mut self.acc);
    }
}

impl Interaction for TreeGravity {
    fn reads_velocity(&self) -> bool {
        false
    }

    /// To its force error (Barnes–Hut is not a sum of pairs).
    fn conserves_momentum(&self) -> bool {
        true
    }

    /// Nothing to constrain.
    fn constrain64(&mut self, _pos: &mut [DVec3], _vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        Some(false)
    }

    fn reads_f32_view(&self) -> bool {
        false
    }

    fn describe(&self) -> String {
        format!(
            "Barnes–Hut gravity, G = {}, θ = {}, softening {}, {:?} sums (a tree build and walk: about N log N per evaluation)",
            self.g, self.theta, self.softening, self.accuracy
        )
    }

    fn forces(&mut self, p: &Particles, _step: &SubStep, force: &mut [Vec3]) -> Option<f64> {
        self.compute(p);
        for ((f, a), m) in force.iter_mut().zip(&self.acc).zip(&self.mass) {
            *f += (*a * *m).as_vec3();
        }
        // The potential is not a by-product of the tree's forces: see `potential`.
        None
    }

    fn forces64(&mut self, p: &Particles, _step: &SubStep, force: &mut [DVec3]) -> Option<f64> {
        self.compute(p);
        for ((f, a), m) in force.iter_mut().zip(&self.acc).zip(&self.mass) {
            *f += *a * *m;
        }
        None
    }

    fn potential(&mut self, p: &Particles) -> Option<f64> {
        read(p, &Domain::open(), &mut self.pos, Some(&mut self.mass));
        self.tree.build(&self.pos, &self.mass);
        Some(self.tree.potential(self.g, self.theta, self.softening))
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}

/// Springs between particles named by id (so that they survive the store's reordering), with
/// pins, aerodynamic drag on triangles and tearing.
///
/// Explicit by default: the springs' forces at the start of the step, integrated with the rest
/// by the system's integrator (stable while h·ω < 2). [`SpringInteraction::implicit`] solves
/// backward Euler for the network instead ([`Implicit::solve`]: the springs' and the air's
/// velocity change Δv over the sub-step, by conjugate gradients) and hands the integrator the
/// force m·Δv/h that gives it; other forces (gravity, fields) stay explicit, colliders and pins
/// act after the step as ever. Under symplectic Euler (the default) that is the linearly
/// implicit Euler step of Baraff and Witkin for the springs: stable at any stiffness and step.
#[derive(Clone, Debug)]
pub struct SpringInteraction {
    /// Springs; `a` and `b` are particle ids.
    pub springs: Vec<Spring>,
    /// Triangles by particle id, for the air.
    pub triangles: Vec<[u32; 3]>,
    /// Ids of pinned particles, with where they are held (m).
    pub pins: Vec<(u64, DVec3)>,
    /// The air around the triangles.
    pub air: Air,
    /// Springs past this strain break. Default none.
    pub tear_strain: Option<f64>,
    /// Backward Euler for the network (see above) instead of explicit forces. Default false.
    pub implicit: bool,
    /// Where the implicit solve's conjugate gradients stop: the residual's fraction of the
    /// right-hand side. Default `None`: 1e-6 in a single-precision system (the forces are
    /// handed over in f32, good to 6e-8), 1e-10 in a double-precision one.
    pub tolerance: Option<f64>,
    index: Vec<u32>,
    /// One more than the largest id the network names.
    top: u64,
    /// Whether each id below `top` is one the network names (other particles, of another
    /// network or an emitter, may have ids in that range).
    member: Vec<bool>,
    /// For the implicit solve: the living network in its own numbering (ids ascending), its
    /// particles' store indices, each id's number there, the ids of the last solve (to know
    /// whether its answer is a fair start) and the solver with its buffers.
    net: SpringNet,
    store: Vec<usize>,
    local: Vec<u32>,
    solved_ids: Vec<u32>,
    solver: Implicit,
}

impl Default for SpringInteraction {
    fn default() -> Self {
        // An effects network moves steadily from step to step: each implicit solve starts from
        // the last (the tolerance is set at each solve, `tolerance`).
        let mut solver = Implicit::default();
        solver.warm_start = true;
        SpringInteraction {
            springs: Vec::new(),
            triangles: Vec::new(),
            pins: Vec::new(),
            air: Air::default(),
            tear_strain: None,
            implicit: false,
            tolerance: None,
            index: Vec::new(),
            top: 0,
            member: Vec::new(),
            net: SpringNet::default(),
            store: Vec::new(),
            local: Vec::new(),
            solved_ids: Vec::new(),
            solver,
        }
    }
}

impl SpringInteraction {
    /// Springs and triangles between particle ids, pinned ids held at their positions.
    #[must_use]
    pub fn new(
        springs: Vec<Spring>,
        triangles: Vec<[u32; 3]>,
        pins: Vec<(u64, DVec3)>,
        air: Air,
        tear_strain: Option<f64>,
    ) -> Self {
        let top = springs
            .iter()
            .flat_map(|s| [s.a, s.b])
            .chain(triangles.iter().flatten().copied())
            .map(u64::from)
            .chain(pins.iter().map(|p| p.0))
            .max()
            .map_or(0, |m| m + 1);
        let mut member = vec![false; top as usize];
        let named = springs.iter().flat_map(|s| [s.a, s.b]).chain(triangles.iter().flatten().copied());
        for id in named.map(u64::from).chain(pins.iter().map(|p| p.0)) {
            member[id as usize] = true;
        }
        SpringInteraction { springs, triangles, pins, air, tear_strain, top, member, ..Default::default() }
    }

    /// Puts `net` into `sys`: its particles (positions, velocities and masses in f64, each
    /// otherwise `particle`, immortal unless `particle` says otherwise) with new ids, and the
    /// interaction that joins them, its springs, triangles, air and tear strain, the pinned
    /// ones held where they are. Returns it (for the caller to push into `sys.interactions`)
    /// and the particles' ids in the network's order; `None`, with nothing added, when the
    /// system has not the room. The network's `gravity` and `drag` are the system's to apply
    /// (its forces), not the interaction's.
    pub fn join(sys: &mut ParticleSystem, net: &SpringNet, particle: NewParticle) -> Option<(Self, Vec<u64>)> {
        if sys.particles().len() + net.pos.len() > sys.particles().capacity() {
            return None;
        }
        let mut ids = Vec::with_capacity(net.pos.len());
        for ((x, v), m) in net.pos.iter().zip(&net.vel).zip(&net.mass) {
            ids.push(sys.particles_mut().push_f64(particle, *x, *v, *m, None)?.0);
        }
        let id = |i: u32| ids[i as usize] as u32;
        let springs = net.springs.iter().map(|sp| Spring { a: id(sp.a), b: id(sp.b), ..*sp }).collect();
        let triangles = net.triangles.iter().map(|t| t.map(id)).collect();
        let pins = (0..net.pos.len()).filter(|&i| net.pinned[i]).map(|i| (ids[i], net.pos[i])).collect();
        Some((SpringInteraction::new(springs, triangles, pins, net.air, net.tear_strain), ids))
    }

    /// The network's living particles as a [`SpringNet`] of their own (f64), under the
    /// system's uniform acceleration `g`, for the solver.
    fn gather(&mut self, p: &Particles, g: Vec3) {
        let net = &mut self.net;
        net.pos.clear();
        net.vel.clear();
        net.mass.clear();
        net.pinned.clear();
        net.springs.clear();
        net.triangles.clear();
        net.air = self.air;
        net.gravity = g.as_dvec3();
        self.store.clear();
        self.local.clear();
        self.local.resize(self.index.len(), u32::MAX);
        for (id, (&k, &member)) in self.index.iter().zip(&self.member).enumerate() {
            if k != u32::MAX && member {
                let k = k as usize;
                self.local[id] = self.store.len() as u32;
                self.store.push(k);
                // The f64 state in a double-precision store, the f32 one widened otherwise.
                let (x, v, m) = p.state64(k);
                net.pos.push(x);
                net.vel.push(v);
                net.mass.push(m);
                net.pinned.push(false);
            }
        }
        let local = &self.local;
        let at = |id: u32| local.get(id as usize).copied().filter(|&k| k != u32::MAX);
        for &(id, _) in &self.pins {
            if let Some(k) = at(id as u32) {
                net.pinned[k as usize] = true;
            }
        }
        for s in &self.springs {
            if let (Some(a), Some(b)) = (at(s.a), at(s.b)) {
                net.springs.push(Spring { a, b, ..*s });
            }
        }
        for t in &self.triangles {
            if let (Some(a), Some(b), Some(c)) = (at(t[0]), at(t[1]), at(t[2])) {
                net.triangles.push([a, b, c]);
            }
        }
    }

    /// The implicit path of [`Interaction::forces`]. Backward Euler over the sub-step with the
    /// springs, the air and the uniform acceleration g in the solve gives the velocity change
    /// Δv; the integrator will add h·g itself, so the force handed to it is m·(Δv/h − g).
    /// (Leaving g out of the solve would let the pinned particles' held velocity bias the
    /// cloth's rest shape near the pins.)
    fn implicit_forces(&mut self, p: &Particles, step: &SubStep, mut add: impl FnMut(usize, DVec3)) -> f64 {
        self.gather(p, step.uniform);
        // The last answer is a fair start only for the same particles in the same numbering.
        let ids = p.ids();
        let same = self.store.len() == self.solved_ids.len()
            && self.store.iter().zip(&self.solved_ids).all(|(&k, &id)| ids[k] == u64::from(id));
        if !same {
            self.solver.forget();
            self.solved_ids.clear();
            self.solved_ids.extend(self.store.iter().map(|&k| ids[k] as u32));
        }
        self.solver.tolerance = self.tolerance.unwrap_or(if p.is_f64() { 1e-10 } else { 1e-6 });
        // A step of no length changes no velocity (and m·Δv/h would divide by zero).
        if step.h > 0.0 {
            let h = f64::from(step.h);
            let g = step.uniform.as_dvec3();
            let dv = self.solver.solve(&self.net, h);
            for ((&k, d), m) in self.store.iter().zip(dv).zip(&self.net.mass) {
                add(k, (*d / h - g) * *m);
            }
        }
        self.elastic_energy(p)
    }

    /// The springs' elastic energy Σ ½k_s(|d| − s)² at positions `x` (store order; needs
    /// [`Self::map_ids`] for them), joules.
    fn elastic_energy(&self, p: &Particles) -> f64 {
        self.springs
            .iter()
            .filter_map(|s| {
                let (a, b) = (self.at(s.a)?, self.at(s.b)?);
                Some(s.energy(p.state64(a).0, p.state64(b).0))
            })
            .sum()
    }

    /// Index by id for the ids the network names (others: `u32::MAX`): the map is as large as
    /// the largest of them, however many particles are born later.
    fn map_ids(&mut self, ids: &[u64]) {
        self.index.clear();
        self.index.resize(self.top as usize, u32::MAX);
        for (k, &id) in ids.iter().enumerate() {
            if id < self.top {
                self.index[id as usize] = k as u32;
            }
        }
    }

    /// Breaks the springs stretched past the tear strain (`length(a, b)`: the distance between
    /// store indices a and b, m), and the triangles along them; whether any broke.
    fn tear(&mut self, length: impl Fn(usize, usize) -> f64) -> bool {
        let Some(limit) = self.tear_strain else { return false };
        let index = &self.index;
        let at = |id: u32| index.get(id as usize).filter(|&&k| k != u32::MAX).map(|&k| k as usize);
        let broken = tear_springs(&mut self.springs, |s| match (at(s.a), at(s.b)) {
            (Some(a), Some(b)) => length(a, b) <= s.rest * (1.0 + limit),
            _ => false,
        });
        drop_torn_triangles(&mut self.triangles, &broken);
        !broken.is_empty()
    }

    fn at(&self, id: u32) -> Option<usize> {
        self.index.get(id as usize).filter(|&&k| k != u32::MAX).map(|&k| k as usize)
    }
}

impl SpringInteraction {
    /// The explicit forces at the present state, each handed to `add` (particle index, N).
    fn explicit_forces(&self, p: &Particles, mut add: impl FnMut(usize, DVec3)) {
        for s in &self.springs {
            let (Some(a), Some(b)) = (self.at(s.a), self.at(s.b)) else { continue };
            let ((xa, va, _), (xb, vb, _)) = (p.state64(a), p.state64(b));
            let f = s.force(xa, xb, va, vb);
            add(a, f);
            add(b, -f);
        }
        if self.air.density != 0.0 {
            for t in &self.triangles {
                let (Some(a), Some(b), Some(c)) = (self.at(t[0]), self.at(t[1]), self.at(t[2])) else { continue };
                let ((xa, va, _), (xb, vb, _), (xc, vc, _)) = (p.state64(a), p.state64(b), p.state64(c));
                let f = triangle_drag([xa, xb, xc], [va, vb, vc], &self.air) / 3.0;
                add(a, f);
                add(b, f);
                add(c, f);
            }
        }
    }
}

impl Interaction for SpringInteraction {
    fn forces(&mut self, p: &Particles, step: &SubStep, force: &mut [Vec3]) -> Option<f64> {
        self.map_ids(p.ids());
        if self.implicit {
            return Some(self.implicit_forces(p, step, |k, f| force[k] += f.as_vec3()));
        }
        self.explicit_forces(p, |k, f| force[k] += f.as_vec3());
        Some(self.elastic_energy(p))
    }

    fn forces64(&mut self, p: &Particles, step: &SubStep, force: &mut [DVec3]) -> Option<f64> {
        self.map_ids(p.ids());
        if self.implicit {
            return Some(self.implicit_forces(p, step, |k, f| force[k] += f));
        }
        self.explicit_forces(p, |k, f| force[k] += f);
        Some(self.elastic_energy(p))
    }

    fn potential(&mut self, p: &Particles) -> Option<f64> {
        self.map_ids(p.ids());
        Some(self.elastic_energy(p))
    }

    fn held(&self) -> bool {
        self.implicit
    }

    fn conserves_momentum(&self) -> bool {
        self.pins.is_empty() && self.air.density == 0.0
    }

    /// The springs and triangles as they are (torn ones gone), so a resumed tearing cloth stays
    /// torn, and an implicit network's warm start (the ids of the last solve and its answer),
    /// so a resumed solve starts where the uninterrupted one would: bit for bit.
    fn save_state(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(16 + self.springs.len() * 32 + self.triangles.len() * 12);
        out.extend_from_slice(&(self.springs.len() as u64).to_le_bytes());
        for s in &self.springs {
            out.extend_from_slice(&s.a.to_le_bytes());
            out.extend_from_slice(&s.b.to_le_bytes());
            for v in [s.rest, s.ks, s.kd] {
                out.extend_from_slice(&v.to_bits().to_le_bytes());
            }
        }
        out.extend_from_slice(&(self.triangles.len() as u64).to_le_bytes());
        for t in &self.triangles {
            t.iter().for_each(|k| out.extend_from_slice(&k.to_le_bytes()));
        }
        let warm = self.solver.last_answer();
        out.extend_from_slice(&(self.solved_ids.len() as u64).to_le_bytes());
        self.solved_ids.iter().for_each(|id| out.extend_from_slice(&id.to_le_bytes()));
        out.extend_from_slice(&(warm.len() as u64).to_le_bytes());
        for x in warm {
            x.to_array().iter().for_each(|c| out.extend_from_slice(&c.to_bits().to_le_bytes()));
        }
        out
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let bad = || "a malformed spring-network state".to_string();
        // What is left to read, and what is left after the next n bytes.
        let left = std::cell::Cell::new(bytes);
        let take = |n: usize| -> Result<&[u8], String> {
            let (a, b) = left.get().split_at_checked(n).ok_or_else(bad)?;
            left.set(b);
            Ok(a)
        };
        let u32_of = |b: &[u8]| u32::from_le_bytes(b.try_into().expect("4 bytes"));
        let f64_of = |b: &[u8]| f64::from_bits(u64::from_le_bytes(b.try_into().expect("8 bytes")));
        let n = u64::from_le_bytes(take(8)?.try_into().expect("8 bytes")) as usize;
        if n > bytes.len() / 32 {
            return Err(bad());
        }
        let mut springs = Vec::with_capacity(n);
        for _ in 0..n {
            let b = take(32)?;
            springs.push(Spring {
                a: u32_of(&b[0..4]),
                b: u32_of(&b[4..8]),
                rest: f64_of(&b[8..16]),
                ks: f64_of(&b[16..24]),
                kd: f64_of(&b[24..32]),
            });
        }
        let m = u64::from_le_bytes(take(8)?.try_into().expect("8 bytes")) as usize;
        if m > bytes.len() / 12 {
            return Err(bad());
        }
        let mut triangles = Vec::with_capacity(m);
        for _ in 0..m {
            let b = take(12)?;
            triangles.push([u32_of(&b[0..4]), u32_of(&b[4..8]), u32_of(&b[8..12])]);
        }
        // The warm start (absent from checkpoints written before it was kept: a cold start).
        let (mut solved, mut warm) = (Vec::new(), Vec::new());
        if !left.get().is_empty() {
            let k = u64::from_le_bytes(take(8)?.try_into().expect("8 bytes")) as usize;
            if k > bytes.len() / 4 {
                return Err(bad());
            }
            for _ in 0..k {
                solved.push(u32_of(take(4)?));
            }
            let w = u64::from_le_bytes(take(8)?.try_into().expect("8 bytes")) as usize;
            if w > bytes.len() / 24 {
                return Err(bad());
            }
            for _ in 0..w {
                let b = take(24)?;
                warm.push(DVec3::new(f64_of(&b[0..8]), f64_of(&b[8..16]), f64_of(&b[16..24])));
            }
        }
        if !left.get().is_empty() {
            return Err(bad());
        }
        self.springs = springs;
        self.triangles = triangles;
        self.solved_ids = solved;
        self.solver.set_last_answer(&warm);
        Ok(())
    }

    fn describe(&self) -> String {
        let how = if self.implicit {
            "backward Euler by conjugate gradients, one solve per step"
        } else {
            "explicit, each evaluation costs the number of springs"
        };
        format!(
            "spring network: {} springs, {} triangles, {} pins{}; {how}",
            self.springs.len(),
            self.triangles.len(),
            self.pins.len(),
            self.tear_strain.map_or(String::new(), |s| format!(", tearing past strain {s}"))
        )
    }

    fn reads_velocity(&self) -> bool {
        self.implicit || self.air.density != 0.0 || self.springs.iter().any(|s| s.kd != 0.0)
    }

    fn constrain(&mut self, pos: &mut [Vec3], vel: &mut [Vec3], ids: &[u64]) -> bool {
        self.map_ids(ids);
        let mut changed = false;
        for &(id, x) in &self.pins {
            if let Some(k) = self.at(id as u32) {
                let x = x.as_vec3();
                changed |= pos[k] != x || vel[k] != Vec3::ZERO;
                pos[k] = x;
                vel[k] = Vec3::ZERO;
            }
        }
        changed | self.tear(|a, b| f64::from((pos[a] - pos[b]).length()))
    }

    fn constrain64(&mut self, pos: &mut [DVec3], vel: &mut [DVec3], ids: &[u64]) -> Option<bool> {
        self.map_ids(ids);
        let mut changed = false;
        for &(id, x) in &self.pins {
            if let Some(k) = self.at(id as u32) {
                changed |= pos[k] != x || vel[k] != DVec3::ZERO;
                pos[k] = x;
                vel[k] = DVec3::ZERO;
            }
        }
        Some(changed | self.tear(|a, b| (pos[a] - pos[b]).length()))
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}
