//! Carrying a running simulation into an edited configuration (live editing, hot reload).
//!
//! An editor rebuilds the system from the edited scene; [`ParticleSystem::carry_over_from`]
//! then moves the live state of the old system into the new one, so the edit applies from the
//! next step on and nothing restarts: the particles (ids, colours, histories), the clock, each
//! emitter's random stream and counters, the sub-emitters' streams and the fires' flames.

use crate::system::ParticleSystem;

impl ParticleSystem {
    /// Takes over `old`'s running state; `self` keeps its own configuration.
    ///
    /// - The clock keeps its time in seconds: with another `dt` or `substeps` the sub-step
    ///   count is the nearest one to the old time.
    /// - Emitters, sub-emitters and fires keep their state by index; those the new
    ///   configuration added start fresh, those it dropped are forgotten (their particles live
    ///   on, with the over-life modifiers of whichever emitter now has their tag, if any).
    /// - The optional particle columns the new configuration needs (trail history, birth
    ///   colours and sizes, parents) are added; the capacity becomes the new one (particles
    ///   above it stay alive, births wait until there is room).
    /// - Interactions are not carried: the new ones find the particles by id.
    pub fn carry_over_from(&mut self, mut old: ParticleSystem) {
        let time = old.time();
        let fresh = std::mem::replace(&mut self.particles, old.particles);
        let p = &mut self.particles;
        p.set_capacity(fresh.capacity());
        if let Some(k) = fresh.history_len() {
            p.enable_history(k);
        }
        if fresh.base_colors().is_some() {
            p.enable_base_columns();
        }
        if fresh.has_parents() {
            p.enable_parents();
        }
        let h = self.substep_dt() as f64;
        self.substep_index = if h > 0.0 { (time / h).round() as u64 } else { 0 };
        old.emitter_states.truncate(self.emitters.len());
        self.emitter_states = old.emitter_states;
        for (k, s) in self.emitter_states.iter_mut().enumerate() {
            s.alive = self.particles.tags().iter().filter(|&&t| t as usize == k).count();
        }
        old.sub_rngs.truncate(self.sub_emitters.len());
        self.sub_rngs = old.sub_rngs;
        old.fire_states.truncate(self.fires.len());
        self.fire_states = old.fire_states;
        self.interaction_energy = 0.0;
        self.external.clear();
    }
}
