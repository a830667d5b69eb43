//! Spring networks as an interaction: explicit forces or a backward-Euler solve, pins, air,
//! tearing.

use crate::implicit::Implicit;
use crate::springs::{Air, Spring, SpringNet, drop_torn_triangles, tear_springs, triangle_drag};
use glam::{DVec3, Vec3};
use motes::particles::Particles;
use motes::{Interaction, NewParticle, ParticleSystem, SubStep};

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

    /// The sizes of the pieces the network is in, largest first: groups of particles joined,
    /// directly or through others, by the springs still holding (a particle no spring holds is
    /// a piece of one).
    #[must_use]
    pub fn piece_sizes(&self) -> Vec<usize> {
        let n = self.top as usize;
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for s in &self.springs {
            let (a, b) = (root(&mut parent, s.a as usize), root(&mut parent, s.b as usize));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
        let mut size = vec![0usize; n];
        for i in (0..n).filter(|&i| self.member.get(i).copied().unwrap_or(false)) {
            size[root(&mut parent, i)] += 1;
        }
        let mut sizes: Vec<usize> = size.into_iter().filter(|&s| s > 0).collect();
        sizes.sort_unstable_by(|a, b| b.cmp(a));
        sizes
    }

    /// How many pieces the network is in ([`SpringInteraction::piece_sizes`]).
    #[must_use]
    pub fn pieces(&self) -> usize {
        self.piece_sizes().len()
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
