//! Lecture 000's procedural modelling of plants with particles: walkers that start on a leaf
//! (or in a tree's crown) and flow to the stem, each step moving towards the nearest existing
//! path or the nearest other walker, and towards the stem —
//!
//! ```text
//! path nearer:   x′ = x + h·(α·w + (1 − α)·(β·v + (1 − β)·t)),  β = min(|x − g| / D, 1)
//! walker nearer: x′ = x + h·(γ·v + (1 − γ)·w)
//! ```
//!
//! with w towards the stem, v towards the path point g (or the walker Q), t the path's tangent
//! at g (downstream) and h = speed·Δt. Two walkers closer than the merge distance merge (sizes
//! add); a walker that reaches a path joins it, adding its size from there to the stem; one
//! that reaches the stem dies. Their trails are the [`Network`]: every node's flow is the
//! summed size that left it, so the flow out of a junction is the flow into it.

use super::point_grid::PointGrid;
use glam::{DVec3, Vec3};
use motes::interaction::{Interaction, SubStep};
use motes::network::{NONE, Network};
use motes::particles::{NewParticle, Particles};
use rayon::prelude::*;

/// The notes' weights and distances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VenationRules {
    /// α: weight of the pull towards the stem when a path is nearer. Default 0.3.
    pub alpha: f64,
    /// D, metres: β = min(|x − g| / D, 1), so walkers far from a path head straight for it
    /// and near ones run along it. Default 0.1.
    pub beta_distance: f64,
    /// γ: weight of the pull towards the nearest walker when it is nearer than any path.
    /// Default 0.5.
    pub gamma: f64,
    /// How fast walkers move, m/s (each step moves at most speed·Δt, and never more than the
    /// merge distance). Default 0.5.
    pub speed: f64,
    /// Walkers closer than this merge; closer than this to a path they join it, metres.
    /// Default 0.01.
    pub merge: f64,
    /// Closer than this to the stem, a walker dies there, metres. Default: the merge distance.
    pub stem_radius: f64,
}

impl Default for VenationRules {
    fn default() -> Self {
        VenationRules { alpha: 0.3, beta_distance: 0.1, gamma: 0.5, speed: 0.5, merge: 0.01, stem_radius: 0.01 }
    }
}

/// One walker: where it is, its size (cross-section, in units of one walker's), the network
/// node it is at, and the nodes of its trail (and those it absorbed) not yet joined to the stem.
#[derive(Clone, Debug, PartialEq)]
struct Walker {
    at: DVec3,
    size: f64,
    node: u32,
    alive: bool,
    pending: Vec<u32>,
}

/// Particles that flow to a stem and leave a branching network of veins or branches.
#[derive(Clone, Debug)]
pub struct Venation {
    /// The stem (the trunk's base), metres.
    pub stem: DVec3,
    /// The weights and distances.
    pub rules: VenationRules,
    /// The light the walkers were created under (a tree's crown), if any: kept to be read.
    pub light: Option<std::sync::Arc<crate::light_grid::LightGrid>>,
    /// The most network nodes it may grow (about 60 bytes each): past it the run stops with a
    /// message ([`Interaction::fault`]). Default 2·10⁷.
    pub max_nodes: usize,
    /// Walkers whose particles something else removed (a kill rule, a collider): their trails
    /// never reach the stem.
    lost: usize,
    seeds: Vec<DVec3>,
    walkers: Vec<Walker>,
    network: Network,
    /// Nodes joined to the stem: the paths walkers are drawn to.
    joined: PointGrid,
    /// Which nodes are joined.
    is_joined: Vec<bool>,
    /// The live walkers at the step's start.
    live: PointGrid,
    /// The id of the first walker's particle; the others follow it.
    first: u64,
    /// The walkers' tag: only particles of it are moved.
    tag: u32,
    /// (store index, walker) at the last force evaluation.
    members: Vec<(u32, u32)>,
    /// Store indices of walkers that died this step.
    dead: Vec<u32>,
    /// The sub-step's length, seconds.
    h: f64,
    /// Each live walker's move this step (scratch).
    moves: Vec<(u32, DVec3)>,
    /// Each walker's place at the step's start, if its particle is in the store (scratch).
    before: Vec<Option<DVec3>>,
}

impl Venation {
    /// Walkers at `seeds` flowing to `stem` by `rules`; each tube of unit flow has `radius`
    /// metres (a node's is radius·√flow).
    #[must_use]
    pub fn new(seeds: Vec<DVec3>, stem: DVec3, rules: VenationRules, radius: f64) -> Self {
        let mut min = seeds.iter().copied().fold(stem, DVec3::min);
        let mut max = seeds.iter().copied().fold(stem, DVec3::max);
        // Walkers stay near the hull of the seeds and the stem; a margin for the tangential runs.
        let margin = 0.1 * (max - min).max_element() + 2.0 * rules.merge.max(rules.stem_radius);
        (min, max) = (min - DVec3::splat(margin), max + DVec3::splat(margin));
        let cell = rules.merge.max(rules.stem_radius).max(1e-9);
        let network = Network::rooted_at(stem, radius);
        let mut joined = PointGrid::new(min, max, cell);
        joined.insert(0, stem);
        Venation {
            stem,
            rules,
            light: None,
            max_nodes: 20_000_000,
            lost: 0,
            seeds,
            walkers: Vec::new(),
            network,
            joined,
            is_joined: vec![true],
            live: PointGrid::new(min, max, cell),
            first: 0,
            tag: u32::MAX,
            members: Vec::new(),
            dead: Vec::new(),
            h: 0.0,
            moves: Vec::new(),
            before: Vec::new(),
        }
    }

    /// The network grown so far (walkers' trails not yet joined included, as dangling nodes).
    #[must_use]
    pub fn network(&self) -> &Network {
        &self.network
    }

    /// Walkers still on their way.
    #[must_use]
    pub fn live(&self) -> usize {
        self.walkers.iter().filter(|w| w.alive).count()
    }

    /// How many walkers there were.
    #[must_use]
    pub fn seeds(&self) -> &[DVec3] {
        &self.seeds
    }

    /// Adds the walkers to `sys` as immortal particles like `particle` (each with its first
    /// network node); `None`, with nothing added, if the system has not the room.
    pub fn add_to(&mut self, sys: &mut motes::ParticleSystem, particle: NewParticle) -> Option<()> {
        if sys.particles().len() + self.seeds.len() > sys.particles().capacity() {
            return None;
        }
        self.tag = particle.tag;
        for (k, &at) in self.seeds.iter().enumerate() {
            let id = sys.add_particle(NewParticle { position: at.as_vec3(), lifetime: f32::INFINITY, ..particle })?;
            if k == 0 {
                self.first = id.0;
            }
            let node = self.network.push(at, 1.0, 1.0);
            self.is_joined.push(false);
            self.walkers.push(Walker { at, size: 1.0, node, alive: true, pending: vec![node] });
        }
        Some(())
    }

    /// Grows the network by one step of `h` seconds without a particle system (the walkers'
    /// particles, if any, are not moved): for tests and benchmarks. Returns the walkers left.
    pub fn grow(&mut self, h: f64) -> usize {
        if self.walkers.is_empty() {
            for &at in &self.seeds {
                let node = self.network.push(at, 1.0, 1.0);
                self.is_joined.push(false);
                self.walkers.push(Walker { at, size: 1.0, node, alive: true, pending: vec![node] });
            }
        }
        self.h = h;
        self.advance();
        self.live()
    }

    /// Marks a walker's trail (and what it absorbed) as joined to the stem.
    fn join(&mut self, k: usize) {
        for n in std::mem::take(&mut self.walkers[k].pending) {
            self.is_joined[n as usize] = true;
            self.joined.insert(n, self.network.positions[n as usize]);
        }
    }

    /// The direction of walker `k`'s next step (length at most 1), from the state at the step's
    /// start.
    fn heading(&self, k: u32) -> DVec3 {
        let r = &self.rules;
        let x = self.walkers[k as usize].at;
        let to_stem = self.stem - x;
        let w = to_stem.normalize_or_zero();
        let pos = |n: u32| self.network.positions[n as usize];
        let q = self.live.nearest(x, f64::INFINITY, |j| self.walkers[j as usize].at, |j| j == k);
        // A path matters only if it is nearer than the nearest walker: search no farther.
        let g = self.joined.nearest(x, q.map_or(f64::INFINITY, |q| q.1), pos, |_| false);
        match (g, q) {
            (Some((n, dg)), q) if q.is_none_or(|(_, dq)| dg < dq) => {
                let v = (pos(n) - x).normalize_or_zero();
                let down = self.network.down[n as usize];
                let t = if down == NONE { w } else { (pos(down) - pos(n)).normalize_or(w) };
                let beta = (dg / r.beta_distance).min(1.0);
                r.alpha * w + (1.0 - r.alpha) * (beta * v + (1.0 - beta) * t)
            }
            (_, Some((j, _))) => {
                let v = (self.walkers[j as usize].at - x).normalize_or_zero();
                r.gamma * v + (1.0 - r.gamma) * w
            }
            _ => w,
        }
    }

    /// One step: every live walker moves (from the step's start state, so the order does not
    /// matter), then, in walker order, each that reached the stem, a path or another walker
    /// finishes or merges.
    fn advance(&mut self) {
        self.live.clear();
        for (k, w) in self.walkers.iter().enumerate().filter(|(_, w)| w.alive) {
            self.live.insert(k as u32, w.at);
        }
        if self.live.is_empty() {
            return;
        }
        let len = (self.rules.speed * self.h).min(self.rules.merge).max(0.0);
        let mut moves = std::mem::take(&mut self.moves);
        moves.clear();
        moves.extend(self.live.items.iter().map(|&k| (k, DVec3::ZERO)));
        if moves.len() >= 512 {
            moves.par_iter_mut().with_min_len(64).for_each(|(k, d)| *d = self.heading(*k));
        } else {
            moves.iter_mut().for_each(|(k, d)| *d = self.heading(*k));
        }
        for &(k, dir) in &moves {
            let w = &mut self.walkers[k as usize];
            w.at += dir * len;
            let node = self.network.push(w.at, w.size, 0.0);
            self.network.down[w.node as usize] = node;
            w.node = node;
            w.pending.push(node);
            self.is_joined.push(false);
        }
        self.live.clear();
        for &(k, _) in &moves {
            self.live.insert(k, self.walkers[k as usize].at);
        }
        let (merge, stem_r) = (self.rules.merge, self.rules.stem_radius);
        for &(k, _) in &moves {
            let k = k as usize;
            if !self.walkers[k].alive {
                continue;
            }
            let (x, node, size) = (self.walkers[k].at, self.walkers[k].node, self.walkers[k].size);
            let target = if x.distance(self.stem) < stem_r {
                Some(self.network.root)
            } else {
                let pos = &self.network.positions;
                self.joined.nearest(x, merge, |n| pos[n as usize], |_| false).map(|(n, _)| n)
            };
            if let Some(n) = target {
                // Reached the stem or a path: the trail joins, its size added down to the stem.
                self.network.down[node as usize] = n;
                self.network.add_downstream(n, size);
                self.walkers[k].alive = false;
                self.join(k);
                continue;
            }
            let walkers = &self.walkers;
            let q = self.live.nearest(
                x,
                merge,
                |j| walkers[j as usize].at,
                |j| j as usize == k || !walkers[j as usize].alive,
            );
            if let Some((j, _)) = q {
                // Merge into Q: the trail ends at Q's node, Q carries both sizes on.
                let j = j as usize;
                let qn = self.walkers[j].node;
                self.network.down[node as usize] = qn;
                self.network.flow[qn as usize] += size;
                self.walkers[j].size += size;
                let mine = std::mem::take(&mut self.walkers[k].pending);
                self.walkers[j].pending.extend(mine);
                self.walkers[k].alive = false;
            }
        }
        self.moves = moves;
    }
}

impl Interaction for Venation {
    /// No force: the walkers are moved by the rules, not integrated. Notes where they are.
    fn forces(&mut self, p: &Particles, step: &SubStep, _force: &mut [Vec3]) -> Option<f64> {
        self.h = f64::from(step.h);
        let walkers = &self.walkers;
        super::members_by_id(
            p,
            (self.first, walkers.len() as u64),
            self.tag,
            |k| walkers[k as usize].alive,
            &mut self.members,
        );
        None
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn reads_f32_view(&self) -> bool {
        false
    }

    /// Every walker one step on, at its new place; the finished ones marked for removal.
    fn constrain(&mut self, pos: &mut [Vec3], vel: &mut [Vec3], _ids: &[u64]) -> bool {
        self.step_members(pos.len(), |i, x, v| {
            pos[i] = x.as_vec3();
            vel[i] = v.as_vec3();
        })
    }

    fn constrain64(&mut self, pos: &mut [DVec3], vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        Some(self.step_members(pos.len(), |i, x, v| {
            pos[i] = x;
            vel[i] = v;
        }))
    }

    fn killed(&mut self, out: &mut Vec<u32>) {
        out.append(&mut self.dead);
    }

    fn fault(&self) -> Option<String> {
        (self.network.len() > self.max_nodes).then(|| {
            format!(
                "the venation's network passed {} nodes (about {} MiB) with {} walkers still on their way: they are not reaching the stem; raise merge, speed or stem_radius, or use fewer walkers",
                self.max_nodes,
                (self.max_nodes * 60) >> 20,
                self.live()
            )
        })
    }

    fn network(&self) -> Option<&Network> {
        Some(&self.network)
    }

    fn save_state(&self) -> Vec<u8> {
        let mut b = Vec::new();
        let f = |b: &mut Vec<u8>, x: f64| b.extend_from_slice(&x.to_le_bytes());
        let u = |b: &mut Vec<u8>, x: u64| b.extend_from_slice(&x.to_le_bytes());
        u(&mut b, self.first);
        u(&mut b, self.network.len() as u64);
        for n in 0..self.network.len() {
            let p = self.network.positions[n];
            [p.x, p.y, p.z, self.network.flow[n], self.network.source[n]].into_iter().for_each(|x| f(&mut b, x));
            u(&mut b, u64::from(self.network.down[n]));
            b.push(u8::from(self.is_joined[n]));
        }
        u(&mut b, self.walkers.len() as u64);
        for w in &self.walkers {
            [w.at.x, w.at.y, w.at.z, w.size].into_iter().for_each(|x| f(&mut b, x));
            u(&mut b, u64::from(w.node));
            b.push(u8::from(w.alive));
            u(&mut b, w.pending.len() as u64);
            w.pending.iter().for_each(|&n| u(&mut b, u64::from(n)));
        }
        u(&mut b, self.lost as u64);
        b
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let bad = || "the checkpoint's venation state is damaged".to_string();
        let mut r = Reader { b: bytes, at: 0 };
        let first = r.u64().ok_or_else(bad)?;
        let nodes = r.u64().ok_or_else(bad)? as usize;
        if nodes == 0 || nodes > bytes.len() / 49 {
            return Err(bad());
        }
        let mut net = Network::rooted_at(self.stem, self.network.radius);
        net.positions.clear();
        net.down.clear();
        net.flow.clear();
        net.source.clear();
        let mut joined = Vec::with_capacity(nodes);
        for _ in 0..nodes {
            let v: Vec<f64> = (0..5).map(|_| r.f64()).collect::<Option<_>>().ok_or_else(bad)?;
            let down = r.u64().ok_or_else(bad)?;
            let j = r.byte().ok_or_else(bad)?;
            if v.iter().any(|x| !x.is_finite()) || (down >= nodes as u64 && down != u64::from(NONE)) || j > 1 {
                return Err(bad());
            }
            net.positions.push(DVec3::new(v[0], v[1], v[2]));
            net.flow.push(v[3]);
            net.source.push(v[4]);
            net.down.push(down as u32);
            joined.push(j == 1);
        }
        if net.positions[0] != self.stem {
            return Err("the checkpoint's venation has another stem than the scene's".into());
        }
        // The walkers' first nodes follow the root in seed order.
        if nodes <= self.seeds.len() || self.seeds.iter().enumerate().any(|(k, s)| net.positions[k + 1] != *s) {
            return Err("the checkpoint's venation started its walkers elsewhere than the scene's".into());
        }
        let count = r.u64().ok_or_else(bad)? as usize;
        if count != self.seeds.len() {
            return Err("the checkpoint's venation has another number of walkers than the scene's".into());
        }
        let mut walkers = Vec::with_capacity(count);
        for _ in 0..count {
            let v: Vec<f64> = (0..4).map(|_| r.f64()).collect::<Option<_>>().ok_or_else(bad)?;
            let node = r.u64().ok_or_else(bad)?;
            let alive = r.byte().ok_or_else(bad)?;
            let n = r.u64().ok_or_else(bad)? as usize;
            if node >= nodes as u64 || n > nodes || alive > 1 || v.iter().any(|x| !x.is_finite()) || v[3] <= 0.0 {
                return Err(bad());
            }
            let alive = alive == 1;
            let pending: Vec<u32> = (0..n)
                .map(|_| r.u64().filter(|&p| p < nodes as u64).map(|p| p as u32))
                .collect::<Option<_>>()
                .ok_or_else(bad)?;
            walkers.push(Walker { at: DVec3::new(v[0], v[1], v[2]), size: v[3], node: node as u32, alive, pending });
        }
        let lost = r.u64().ok_or_else(bad)? as usize;
        if r.at != bytes.len() || lost > count {
            return Err(bad());
        }
        self.lost = lost;
        self.first = first;
        self.network = net;
        self.walkers = walkers;
        self.joined.clear();
        for (n, &j) in joined.iter().enumerate() {
            if j {
                self.joined.insert(n as u32, self.network.positions[n]);
            }
        }
        self.is_joined = joined;
        Ok(())
    }

    fn describe(&self) -> String {
        let r = &self.rules;
        format!(
            "venation (lecture 000's plants from particles): {} walkers to the stem at {}, α = {}, D = {} m, γ = {}, {} m/s, merging within {} m; {} left, {} network nodes{}",
            self.seeds.len(),
            self.stem,
            r.alpha,
            r.beta_distance,
            r.gamma,
            r.speed,
            r.merge,
            self.live(),
            self.network.len(),
            if self.lost > 0 {
                format!("; {} walkers lost to other kills (their trails do not reach the stem)", self.lost)
            } else {
                String::new()
            }
        )
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}

impl Venation {
    /// One growth step, then each member's particle set by `set(store index, position,
    /// velocity)`; the finished walkers' indices go to the dead list. True if anything moved.
    fn step_members(&mut self, len: usize, mut set: impl FnMut(usize, DVec3, DVec3)) -> bool {
        self.dead.clear();
        // A walker whose particle went missing (a kill rule, a budget) stops where it was.
        let mut before = std::mem::take(&mut self.before);
        before.clear();
        before.resize(self.walkers.len(), None);
        for &(_, k) in &self.members {
            before[k as usize] = Some(self.walkers[k as usize].at);
        }
        for (w, b) in self.walkers.iter_mut().zip(&before) {
            if w.alive && b.is_none() {
                w.alive = false;
                self.lost += 1;
            }
        }
        self.advance();
        let h = self.h.max(f64::MIN_POSITIVE);
        let mut moved = false;
        for &(i, k) in &self.members {
            let x0 = before[k as usize].unwrap_or_default();
            let (i, w) = (i as usize, &self.walkers[k as usize]);
            if i >= len {
                continue;
            }
            set(i, w.at, (w.at - x0) / h);
            moved = true;
            if !w.alive {
                self.dead.push(i as u32);
            }
        }
        self.before = before;
        moved
    }
}

/// Reads little-endian numbers from a byte slice.
struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let s = self.b.get(self.at..self.at + N)?;
        self.at += N;
        s.try_into().ok()
    }
    fn u64(&mut self) -> Option<u64> {
        self.take::<8>().map(u64::from_le_bytes)
    }
    fn f64(&mut self) -> Option<f64> {
        self.take::<8>().map(f64::from_le_bytes)
    }
    fn byte(&mut self) -> Option<u8> {
        self.take::<1>().map(|b| b[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    /// A pointed oval leaf from the stem at the origin to its tip at (0, 1).
    pub(crate) fn leaf_outline() -> motes::Outline {
        let pts: Vec<DVec2> = (0..32)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 32.0;
                DVec2::new(0.35 * a.sin() * (1.0 - 0.3 * a.cos()), 0.5 - 0.5 * a.cos())
            })
            .collect();
        motes::Outline::new(&pts).unwrap()
    }

    fn leaf(count: usize) -> Venation {
        let o = leaf_outline();
        let mut rng = motes::rng::Stream::new(11, 0);
        let seeds = (0..count).map(|_| o.inside([rng.unit64(), rng.unit64(), rng.unit64()]).extend(0.0)).collect();
        let rules = VenationRules { merge: 0.008, stem_radius: 0.01, ..VenationRules::default() };
        Venation::new(seeds, DVec3::ZERO, rules, 0.002)
    }

    #[test]
    fn every_walker_reaches_the_stem_and_every_junction_sums_its_inflows() {
        let mut v = leaf(400);
        let mut steps = 0;
        while v.grow(1.0 / 60.0) > 0 {
            steps += 1;
            assert!(steps < 20_000, "walkers still left after {steps} steps");
        }
        let net = v.network();
        assert!((0..net.len() as u32).all(|n| net.reaches_root(n)), "a trail does not reach the stem");
        assert!(net.worst_imbalance() < 1e-9, "flow not conserved: {}", net.worst_imbalance());
        assert_eq!(net.flow[net.root as usize], 400.0, "every walker's unit size arrives");
        // The walkers merged into a branching network, not 400 separate lines.
        let into = net.inflows();
        let junctions = into.iter().filter(|&&c| c >= 2).count();
        assert!(junctions >= 100, "{junctions} junctions");
        assert!(net.polylines().len() > 200);
        // The stem's vein is the thickest.
        let r0 = net.radius_at(net.root);
        assert!((0..net.len() as u32).all(|n| net.radius_at(n) <= r0));
    }

    #[test]
    fn a_walker_nearer_another_than_a_path_steps_by_the_gamma_rule() {
        let seeds = vec![DVec3::new(0.5, 1.0, 0.0), DVec3::new(0.56, 1.0, 0.0)];
        let rules = VenationRules { gamma: 0.4, speed: 0.6, merge: 0.02, ..VenationRules::default() };
        let mut v = Venation::new(seeds.clone(), DVec3::ZERO, rules, 0.001);
        v.grow(0.01);
        let (x, q) = (seeds[0], seeds[1]);
        let w = (-x).normalize();
        let step = 0.4 * (q - x).normalize() + 0.6 * w;
        assert!((v.walkers[0].at - (x + 0.006 * step)).length() < 1e-15);
    }

    #[test]
    fn a_walker_nearer_a_path_steps_by_the_alpha_beta_rule_along_its_tangent() {
        // Walker 0 starts at the stem and joins at once; its trail, (0, 0.004) → (0, 0.001)
        // → the stem, is then the path for walker 1.
        let seeds = vec![DVec3::new(0.0, 0.004, 0.0), DVec3::new(0.05, 0.9, 0.0)];
        let rules = VenationRules {
            alpha: 0.2,
            beta_distance: 2.0,
            speed: 0.3,
            merge: 0.005,
            stem_radius: 0.005,
            ..VenationRules::default()
        };
        let mut v = Venation::new(seeds.clone(), DVec3::ZERO, rules, 0.001);
        v.grow(0.01);
        assert!(!v.walkers[0].alive && v.walkers[1].alive);
        let x = v.walkers[1].at;
        v.grow(0.01);
        // The nearest path point g is the walker's old first node (0, 0.004): nearer than the stem.
        let g = seeds[0];
        let (w, gv) = ((-x).normalize(), (g - x).normalize());
        // Node 1 is walker 0's first node; the tangent there points down its trail.
        let t = (v.network.positions[v.network.down[1] as usize] - g).normalize();
        let beta = (x.distance(g) / 2.0).min(1.0);
        let dir = 0.2 * w + 0.8 * (beta * gv + (1.0 - beta) * t);
        assert!((v.walkers[1].at - (x + 0.003 * dir)).length() < 1e-14, "{} vs {}", v.walkers[1].at, x + 0.003 * dir);
    }

    #[test]
    fn a_network_past_its_node_bound_is_a_fault_naming_the_cause() {
        let mut v = leaf(200);
        v.max_nodes = 1000;
        assert!(v.fault().is_none());
        while v.network().len() <= 1000 && v.grow(1.0 / 60.0) > 0 {}
        let msg = v.fault().expect("past the bound");
        assert!(msg.contains("not reaching the stem"), "{msg}");
    }

    #[test]
    fn walkers_whose_particles_vanish_are_counted_lost() {
        let mut sys = motes::ParticleSystem::new(motes::Settings { dt: 1.0 / 60.0, ..Default::default() });
        let mut v = leaf(50);
        v.add_to(&mut sys, NewParticle::default()).unwrap();
        sys.interactions.push(Box::new(v));
        sys.step().unwrap();
        // Something else removes every particle left: those walkers are lost, not arrived.
        let left = sys.particles().len();
        assert!(left > 0);
        sys.kill_rules.push(motes::KillRule {
            when: motes::KillWhen::Enter(motes::Region::Sphere { center: Vec3::ZERO, radius: 100.0 }),
            scope: motes::Scope::All,
        });
        sys.step().unwrap();
        let v: &Venation = sys.interactions[0].as_any().unwrap().downcast_ref().unwrap();
        assert_eq!(v.lost, left);
        assert!(v.describe().contains(&format!("{left} walkers lost")));
    }

    #[test]
    fn a_checkpoint_resumes_the_growth_bit_for_bit() {
        let mut a = leaf(120);
        for _ in 0..40 {
            a.grow(1.0 / 60.0);
        }
        let saved = a.save_state();
        let mut b = leaf(120);
        b.grow(1.0 / 60.0);
        b.restore_state(&saved).unwrap();
        for _ in 0..200 {
            a.grow(1.0 / 60.0);
            b.grow(1.0 / 60.0);
        }
        assert_eq!(a.network(), b.network());
        assert!(b.restore_state(&saved[..saved.len() - 3]).is_err());
        assert!(leaf(7).restore_state(&saved).is_err(), "another number of walkers");
    }
}
