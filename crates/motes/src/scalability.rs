//! Scalability (Niagara's word): what an emitter costs when it is out of view or far away, and
//! who gives way when a scene holds more particles than its budget.
//!
//! - [`Simulate::WhenVisible`]: while the emitter's bounds are outside the view
//!   ([`crate::ParticleSystem::view`]), it does not emit and its particles are parked out of the
//!   store (no stage sees them, so they cost nothing), their ages stopped; when the bounds come
//!   back into view they resume where they were. Nothing is caught up: births the rate would
//!   have made meanwhile are not made. The emitter's own clock (its keyed motion) runs on, so
//!   a moving emitter can come into view. Without a view every emitter is simulated.
//! - [`Lod`]: far from the view's eye, the births are thinned by f = (distance / d)⁻² (at least
//!   `min_fraction`: the rate's expectation times f, each burst's count times f rounded, each
//!   per-metre birth kept with chance f by a hash of its index) and each newborn is 1/√f larger,
//!   so the number of particles times their area, the light they add, stays the same.
//! - The budget ([`crate::Settings::budget`]): births are granted in order of the emitters'
//!   `priority` (highest first, then index), each only while the store holds fewer than the
//!   budget; when an emitter asks for more than the budget leaves, the oldest particles of less
//!   important emitters are removed to make room (cause [`crate::DeathCause::Budget`], which
//!   fires no death sub-emitter). Sub-emitter bursts take only what the budget leaves.

use crate::bounds::{Aabb, Bounds, Frustum};
use crate::emitter::Emitter;
use crate::particles::Particles;

/// When an emitter is simulated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Simulate {
    /// Every step, seen or not.
    #[default]
    Always,
    /// Only while its bounds are in the view; paused (parked) otherwise.
    WhenVisible,
}

/// Level of detail by distance from the view's eye.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lod {
    /// Distance (m) within which the emitter is at full detail. Default 10.
    pub distance: f32,
    /// The least share of the rate kept, however far. Default 0.05.
    pub min_fraction: f32,
}

impl Default for Lod {
    fn default() -> Self {
        Lod { distance: 10.0, min_fraction: 0.05 }
    }
}

impl Lod {
    /// The share of the rate kept at `distance` metres from the eye, in [min_fraction, 1].
    #[must_use]
    pub fn fraction(&self, distance: f32) -> f32 {
        let f = if distance > self.distance { (self.distance / distance).powi(2) } else { 1.0 };
        f.max(self.min_fraction.clamp(1e-6, 1.0)).min(1.0)
    }
}

impl Emitter {
    /// The share of its rate it keeps and the factor on its newborns' sizes, seen from
    /// `view` at simulation time `t`: (1, 1) without a view or a level of detail.
    pub(crate) fn detail(&self, view: Option<&Frustum>, t: f32) -> (f32, f32) {
        match (self.lod, view) {
            (Some(lod), Some(v)) => {
                let at = self.transform.pose(t - self.start).translation;
                let f = lod.fraction(at.distance(v.eye));
                (f, 1.0 / f.sqrt())
            }
            _ => (1.0, 1.0),
        }
    }

    /// Its bounds at simulation time `t`: the fixed box placed by its pose, or the balls of
    /// its particles (tag `tag`) and of those parked, with its origin.
    pub(crate) fn bounds_at(&self, t: f32, tag: u32, p: &Particles, parked: Option<&crate::particles::Parked>) -> Aabb {
        let pose = self.transform.pose(t - self.start);
        match self.bounds {
            Bounds::Fixed { min, max } => {
                let (min, max) = pose.bounds_of(min, max);
                Aabb { min, max }
            }
            Bounds::Computed => {
                let mut b = Aabb::EMPTY;
                b.grow(pose.translation, 0.0);
                for ((x, s), _) in p.positions().iter().zip(p.sizes()).zip(p.tags()).filter(|(_, k)| **k == tag) {
                    b.grow(*x, 0.5 * s);
                }
                parked.map_or(b, |q| b.union(q.bounds()))
            }
        }
    }
}

/// The box of each tag's balls (`n` tags; others ignored), a run of equal tags at a time.
fn boxes_of(pos: &[glam::Vec3], size: &[f32], tag: &[u32], n: usize, parallel: bool) -> Vec<Aabb> {
    const PIECE: usize = 1 << 15;
    #[cfg(feature = "parallel")]
    if parallel && pos.len() > 2 * PIECE {
        use rayon::prelude::*;
        let mid = pos.len() / 2;
        let (a, b) = rayon::join(
            || boxes_of(&pos[..mid], &size[..mid], &tag[..mid], n, true),
            || boxes_of(&pos[mid..], &size[mid..], &tag[mid..], n, true),
        );
        return a.into_par_iter().zip(b).map(|(x, y)| x.union(y)).collect();
    }
    let _ = (parallel, PIECE);
    let mut out = vec![Aabb::EMPTY; n];
    let mut i = 0;
    while i < pos.len() {
        let k = tag[i];
        let mut b = Aabb::EMPTY;
        while i < pos.len() && tag[i] == k {
            b.grow(pos[i], 0.5 * size[i]);
            i += 1;
        }
        if let Some(o) = out.get_mut(k as usize) {
            *o = o.union(b);
        }
    }
    out
}

/// Puts every parked particle of `parked` (one entry per emitter) back into `p` at time `now`
/// (see [`unpark_one`]).
pub(crate) fn unpark_into(emitters: &[Emitter], p: &mut Particles, parked: &mut [crate::particles::Parked], now: f32) {
    for (k, q) in parked.iter_mut().enumerate() {
        unpark_one(emitters.get(k), p, q, now);
    }
}

/// Puts the particles `q` of emitter `e` back into `p` at time `now`: births moved on by the
/// time they waited; a local-space emitter's particles carried by its frame's motion
/// meanwhile. Returns how many came back.
fn unpark_one(e: Option<&Emitter>, p: &mut Particles, q: &mut crate::particles::Parked, now: f32) -> usize {
    if q.is_empty() {
        return 0;
    }
    let local = e.filter(|e| e.space == crate::emitter::Space::Local && e.attach.is_none());
    let Some(e) = local else { return p.unpark(q, now, |_, x, v| (x, v)) };
    let to = e.transform.pose(now - e.start);
    p.unpark(q, now, |since, x, v| {
        let from = e.transform.pose(since - e.start);
        let turn = to.rotation * from.rotation.inverse();
        (to.translation + turn * (x - from.translation), turn * v)
    })
}

/// Removes up to `n` particles of emitters less important than emitter `k` (the least
/// important emitter first, within it the oldest first, then the highest index), recording
/// their deaths at `now` (cause [`crate::DeathCause::Budget`]).
pub(crate) fn shed(
    emitters: &[Emitter],
    state: &mut crate::system::RunState,
    events: &mut crate::events::Events,
    k: usize,
    n: usize,
    now: f32,
) {
    let p = &state.particles;
    let priority = emitters[k].priority;
    let rank = |tag: u32| emitters.get(tag as usize).map_or(i32::MIN, |e| e.priority);
    let mut victims: Vec<usize> = (0..p.len()).filter(|&i| rank(p.tags()[i]) < priority).collect();
    if victims.is_empty() {
        return;
    }
    // Least important first, oldest first, then by index from the end: a fixed order.
    victims.sort_by(|&a, &b| {
        (rank(p.tags()[a]), p.births()[a], std::cmp::Reverse(a))
            .partial_cmp(&(rank(p.tags()[b]), p.births()[b], std::cmp::Reverse(b)))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    victims.truncate(n);
    victims.sort_unstable_by(|a, b| b.cmp(a));
    for &i in &victims {
        let tag = p.tags()[i];
        if let Some(s) = state.emitter_states.get_mut(tag as usize) {
            s.alive = s.alive.saturating_sub(1);
        }
        events.deaths.push(crate::events::DeathEvent {
            id: crate::particles::ParticleId(p.ids()[i]),
            tag,
            time: now,
            position: p.positions()[i],
            velocity: p.velocities()[i],
            color: p.colors()[i],
            cause: crate::events::DeathCause::Budget,
        });
    }
    state.particles.swap_remove_many(victims.into_iter());
}

impl crate::ParticleSystem {
    /// Stage: at the start of the sub-step from `t0`, emitters that simulate only when visible
    /// are paused while their bounds are out of the view (their particles parked, marked in
    /// the scratch's `paused` for the emission) and resumed when they come back into it.
    pub(crate) fn pause_unseen(&mut self, t0: f32) {
        self.scratch.paused.clear();
        let Some(view) = self.view else {
            // No view: everything is simulated, and whatever waits comes back.
            if self.state.parked.iter().any(|q| !q.is_empty()) {
                for (k, q) in self.state.parked.iter_mut().enumerate() {
                    let n = unpark_one(self.emitters.get(k), &mut self.state.particles, q, t0);
                    if let Some(s) = self.state.emitter_states.get_mut(k) {
                        s.alive += n;
                    }
                }
            }
            return;
        };
        if !self.emitters.iter().any(|e| e.simulate == Simulate::WhenVisible) {
            return;
        }
        self.scratch.paused.resize(self.emitters.len(), false);
        if self.state.parked.len() < self.emitters.len() {
            self.state.parked.resize_with(self.emitters.len(), Default::default);
        }
        for (k, e) in self.emitters.iter().enumerate() {
            if e.simulate != Simulate::WhenVisible {
                continue;
            }
            let parked = &mut self.state.parked[k];
            let seen = view.intersects(&e.bounds_at(t0, k as u32, &self.state.particles, Some(parked)));
            let state = self.state.emitter_states.get_mut(k);
            if seen {
                let n = unpark_one(Some(e), &mut self.state.particles, parked, t0);
                if let Some(s) = state {
                    s.alive += n;
                }
            } else {
                self.scratch.paused[k] = true;
                let n = self.state.particles.park(k as u32, t0, parked);
                if let Some(s) = state {
                    s.alive = s.alive.saturating_sub(n);
                }
            }
        }
    }

    /// The box each emitter's particles occupy now (parked ones included), for culling: its
    /// fixed bounds placed by its pose, or the balls of its particles and its origin; into
    /// `out`, one per emitter.
    pub fn emitter_bounds(&self, out: &mut Vec<Aabb>) {
        let t = self.time() as f32;
        out.clear();
        if self.emitters.iter().all(|e| matches!(e.bounds, Bounds::Fixed { .. })) {
            out.extend(
                self.emitters.iter().enumerate().map(|(k, e)| e.bounds_at(t, k as u32, &self.state.particles, None)),
            );
            return;
        }
        // One pass over the store for every computed emitter at once, in pieces on the pool
        // (min and max: the same boxes in any order).
        let p = &self.state.particles;
        let n = self.emitters.len();
        let mut boxes = boxes_of(p.positions(), p.sizes(), p.tags(), n, self.settings.parallel);
        for (b, e) in boxes.iter_mut().zip(&self.emitters) {
            b.grow(e.transform.pose(t - e.start).translation, 0.0);
        }
        for (k, e) in self.emitters.iter().enumerate() {
            let parked = self.state.parked.get(k);
            out.push(match e.bounds {
                Bounds::Fixed { .. } => e.bounds_at(t, k as u32, p, None),
                Bounds::Computed => parked.map_or(boxes[k], |q| boxes[k].union(q.bounds())),
            });
        }
    }

    /// Particles waiting, out of the store, while their emitter is out of view.
    #[must_use]
    pub fn parked(&self) -> usize {
        self.state.parked.iter().map(|q| q.len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_of_detail_keeps_the_light_of_count_times_area() {
        let lod = Lod { distance: 10.0, min_fraction: 0.01 };
        for d in [1.0, 10.0, 20.0, 40.0, 95.0] {
            let f = lod.fraction(d);
            let size = 1.0 / f.sqrt();
            assert!((f * size * size - 1.0).abs() < 1e-5, "at {d} m");
        }
        assert_eq!(lod.fraction(20.0), 0.25);
        assert_eq!(lod.fraction(1000.0), 0.01, "never below the floor");
    }
}
