//! Carrying a running simulation into an edited configuration (live editing, hot reload).
//!
//! An editor rebuilds the system from the edited scene; [`ParticleSystem::carry_over_from`]
//! then moves the live state of the old system into the new one, so the edit applies from the
//! next step on and nothing restarts: the particles (ids, colours, histories), the clock, each
//! emitter's random stream and counters, the sub-emitters' streams and the fires' flames.

use crate::emitter::EmitterState;
use crate::particles::NO_EMITTER;
use crate::system::{ParticleSystem, RunState};

impl ParticleSystem {
    /// Takes over `old`'s running state; `self` keeps its own configuration.
    ///
    /// - The clock keeps its time in seconds: with another `dt` or `substeps` the sub-step
    ///   count is the nearest one to the old time.
    /// - Emitters are matched by name, then (for the unmatched, so that renaming one keeps
    ///   its particles) by index; a matched emitter keeps its random stream and counters and its
    ///   particles their tag (renumbered if it moved). Particles of emitters that are gone live
    ///   on as nobody's (the system's over-life modifiers apply). New emitters start fresh.
    /// - Sub-emitters, fires and triggers keep their state by index; added ones start fresh,
    ///   dropped ones are forgotten. What fired triggers set (an emitter's start, a force's
    ///   window) is set again in the new configuration.
    /// - The optional particle columns the new configuration needs (trail history, birth
    ///   colours and sizes, parents) are added. The capacity becomes the new one, but never less
    ///   than the particles alive (births wait until there is room below the new capacity).
    /// - Interactions are not carried: the new ones find the particles by id.
    pub fn carry_over_from(&mut self, old: ParticleSystem) {
        let time = old.time();
        let map = match_emitters(&old, self);
        // Every field of the state, by name: a new one fails to compile here until it is
        // carried (or, like the kept forces, deliberately dropped).
        let RunState {
            mut particles,
            emitter_states,
            mut sub_rngs,
            mut fire_states,
            substep_index: _,
            verlet: _,
            mut parked,
            mut triggers,
        } = old.state;
        // Parked particles (their emitters out of view) come back first, ages as they were, in
        // the places they held.
        crate::scalability::unpark_into(&old.emitters, &mut particles, &mut parked, time as f32);
        particles.set_reserved(0);
        let fresh = &self.state.particles;
        particles.set_capacity(fresh.capacity().max(particles.len()));
        if let Some(k) = fresh.history_len() {
            particles.enable_history(k);
        }
        if fresh.base_colors().is_some() {
            particles.enable_base_columns();
        }
        if fresh.has_parents() {
            particles.enable_parents();
        }
        for t in particles.tags_mut() {
            if let Some(m) = map.get(*t as usize) {
                *t = m.map_or(NO_EMITTER, |k| k as u32);
            }
        }
        let h = self.substep_dt64();
        // The clock keeps its time in seconds; the forces kept for velocity Verlet belong to the
        // old configuration and are recomputed.
        let substep_index = if h > 0.0 { (time / h).round() as u64 } else { 0 };
        let mut states: Vec<EmitterState> =
            (0..self.emitters.len()).map(|k| EmitterState::new(self.settings.seed, k)).collect();
        for (i, s) in emitter_states.into_iter().enumerate() {
            if let Some(Some(k)) = map.get(i) {
                states[*k] = s;
            }
        }
        states.iter_mut().for_each(|s| s.alive = 0);
        for &t in particles.tags() {
            if let Some(s) = states.get_mut(t as usize) {
                s.alive += 1;
            }
        }
        sub_rngs.truncate(self.sub_emitters.len());
        fire_states.truncate(self.fires.len());
        triggers.truncate(self.triggers.len());
        self.state = RunState {
            particles,
            emitter_states: states,
            sub_rngs,
            fire_states,
            substep_index,
            verlet: Default::default(),
            parked: Vec::new(),
            triggers,
        };
        self.reapply_triggers();
        self.interaction_energies.clear();
        self.scratch.interaction_forces.clear();
    }
}

/// For each old emitter, the new emitter that continues it: same name first, then same index.
fn match_emitters(old: &ParticleSystem, new: &ParticleSystem) -> Vec<Option<usize>> {
    let mut map = vec![None; old.emitters.len()];
    let mut taken = vec![false; new.emitters.len()];
    for (i, e) in old.emitters.iter().enumerate() {
        if e.name.is_empty() {
            continue;
        }
        if let Some(k) = new.emitters.iter().position(|n| n.name == e.name)
            && !taken[k]
        {
            map[i] = Some(k);
            taken[k] = true;
        }
    }
    for (i, m) in map.iter_mut().enumerate() {
        let named_elsewhere = |k: usize| {
            let name = &new.emitters[k].name;
            !name.is_empty() && old.emitters.iter().any(|o| &o.name == name)
        };
        if m.is_none() && i < new.emitters.len() && !taken[i] && !named_elsewhere(i) {
            *m = Some(i);
            taken[i] = true;
        }
    }
    map
}
