//! One step: the main loop of lecture 000, each stage a named function, called in order here.
//!
//! ```text
//! clear fire particles → pause unseen (park the particles of simulate-when-visible emitters
//! out of view, bring back those seen again) → plan forces → kill expired → emit (in priority
//! order under a budget, shedding the least important first; rates thinned by level of
//! detail) → spawn formulas → kill stillborn → reorder (the
//! store in the order an interaction asks for) → interactions
//! (forces between particles, held over the step by the one-evaluation integrators) → per tile
//! { integrate (clear forces → accumulate forces → derivative, once per evaluation) → modify
//! velocities → collide and constrain } (under Heun, RK4 and velocity Verlet with
//! interactions, integrate runs over the whole store with the interactions at every
//! evaluation, `staged.rs`) → follow parents → follow local-space emitters' frames →
//! interaction constraints (pins) → remove killed by contact → fire sub-emitters → over-life
//! modifiers → update formulas → burn fires (spines, break-aways, sampling) →
//! record history → publish events and check health
//! ```

use crate::collider::Collider;
use crate::emitter::EmitStep;
use crate::events::{CollisionEvent, DeathCause, DeathEvent};
use crate::force::ForceClass;
use crate::kill::KillWhen;
use crate::over_life::OverLife;
use crate::particles::ParticleId;
use crate::system::{BlowUp, ParticleSystem, StepStats};
use crate::tile::{StepCtx, TILE, TileOutput, for_each_tile};

impl ParticleSystem {
    /// Advances the system by `settings.dt` (in `settings.substeps` sub-steps). The events of
    /// this call replace the previous ones. Stops with [`BlowUp`] if a particle's state becomes
    /// non-finite or runs away, naming the likely cause.
    pub fn step(&mut self) -> Result<StepStats, BlowUp> {
        self.events.clear();
        for k in 0..self.settings.substeps.max(1) {
            self.substep(k)?;
        }
        Ok(StepStats {
            time: self.time(),
            alive: self.state.particles.len(),
            born: self.events.births.len(),
            died: self.events.deaths.len(),
            collisions: self.events.collisions.len(),
        })
    }

    /// Sub-step `k` of the current call to `step`.
    fn substep(&mut self, k: u32) -> Result<(), BlowUp> {
        // With profiling on, each stage's time is added to its total as it ends (`lap`).
        use crate::profile::Stage;
        let mut clock = self.lap_clock();
        self.count_substep();
        match self.settings.precision {
            crate::Precision::F64 => self.state.particles.enable_f64(),
            // An f64 store in an f32 system (a checkpoint or a live edit from an f64 scene):
            // its f32 view is current, and from now on the state.
            crate::Precision::F32 => self.state.particles.disable_f64(),
        }
        let t0 = self.time_of(self.state.substep_index);
        let t1 = self.time_of(self.state.substep_index + 1);
        let marks = (self.events.births.len(), self.events.deaths.len(), self.events.collisions.len());
        self.clear_fire_particles();
        self.lap(&mut clock, Stage::ClearFire);
        self.pause_unseen(t0);
        self.lap(&mut clock, Stage::PauseUnseen);
        self.plan_forces(t0);
        self.lap(&mut clock, Stage::PlanForces);
        self.kill_expired(t0, t1);
        self.lap(&mut clock, Stage::KillExpired);
        let newborns = self.emit(t0, t1);
        self.apply_spawn_formulas(t1 - t0, marks.0);
        let newborns = self.kill_stillborn(t1, newborns);
        self.lap(&mut clock, Stage::Emit);
        // Before any force: the store in the order the interactions want, newborns included.
        self.reorder_for_interactions(t0, t1 - t0);
        self.lap(&mut clock, Stage::Reorder);
        self.interact(t0, t1 - t0);
        self.lap(&mut clock, Stage::Interact);
        // Event times count from the start of the call, not of the sub-step.
        let offset = k as f32 * (t1 - t0);
        let outcome = if self.integrates_whole_store() {
            self.advance_whole_store(t0, t1 - t0, newborns, offset)
        } else {
            self.state.verlet.invalidate();
            self.advance(t0, t1 - t0, newborns, offset)
        };
        self.lap(&mut clock, Stage::Advance);
        if let Some(i) = outcome.bad {
            // Reported before any removal moves the particle's index.
            self.state.substep_index += 1;
            return Err(BlowUp {
                time: self.time(),
                particle: ParticleId(self.state.particles.ids()[i]),
                position: self.state.particles.positions()[i],
                velocity: self.state.particles.velocities()[i],
                cause: self.diagnose(i),
            });
        }
        if outcome.touched || !self.scratch.parent_frames.is_empty() {
            // A collider's response or a parent's motion moved particles after the forces.
            self.state.verlet.invalidate();
        }
        let parents = !self.scratch.parent_frames.is_empty();
        self.follow_parents();
        let followed = self.follow_emitters(t0, t1);
        if followed {
            self.state.verlet.invalidate();
        }
        let parents = parents || followed;
        self.lap(&mut clock, Stage::Follow);
        if self.constrain_interactions(t1, parents) {
            self.state.verlet.invalidate();
        }
        self.lap(&mut clock, Stage::Constrain);
        self.remove_killed_by_contact(t1);
        self.lap(&mut clock, Stage::ContactKills);
        self.fire_triggers(t1);
        self.lap(&mut clock, Stage::Triggers);
        self.fire_sub_emitters(t0, t1, marks);
        self.lap(&mut clock, Stage::SubEmitters);
        self.apply_over_life(t1);
        self.lap(&mut clock, Stage::OverLife);
        if self.apply_update_formulas(t1, t1 - t0) {
            self.state.verlet.invalidate();
        }
        self.lap(&mut clock, Stage::UpdateFormulas);
        self.burn_fires(t0, t1, k + 1 == self.settings.substeps.max(1));
        self.lap(&mut clock, Stage::Fire);
        self.record_history();
        self.lap(&mut clock, Stage::History);
        self.state.substep_index += 1;
        // A fault an interaction found (a network past its bound): the sub-step is whole.
        if let Some(cause) = self.interactions.iter().find_map(|i| i.fault()) {
            return Err(BlowUp::stopped(self.time(), cause));
        }
        #[cfg(any(debug_assertions, feature = "validate"))]
        if let Err(e) = self.state.particles.check_invariants() {
            panic!("invariant broken after step {}: {e}", self.state.substep_index);
        }
        self.lap(&mut clock, Stage::Checks);
        Ok(())
    }

    /// Stage: the interactions' forces at the start of the step (of `h` seconds), into the
    /// interaction-forces column, held through the step: all of them under the integrators with one
    /// evaluation, only the held ones (implicit solves) when the whole store integrates at
    /// once and evaluates the others at every stage.
    fn interact(&mut self, t0: f32, h: f32) {
        if self.interactions.is_empty() {
            self.scratch.interaction_forces.clear();
            return;
        }
        let staged = self.integrates_whole_store();
        let mut ext = std::mem::take(&mut self.scratch.interaction_forces);
        ext.clear();
        let step = self.substep_info(t0, h);
        self.interaction_energies.resize(self.interactions.len(), 0.0);
        if !staged || self.interactions.iter().any(|i| i.held()) {
            ext.resize(self.state.particles.len(), glam::Vec3::ZERO);
            for (k, i) in self.interactions.iter_mut().enumerate() {
                if !staged || i.held() {
                    self.interaction_energies[k] = i.forces(&self.state.particles, &step, &mut ext).unwrap_or(0.0);
                }
            }
        }
        self.scratch.interaction_forces = ext;
    }

    /// Stage: the interactions' constraints after integration (pins, wraps, tearing). Returns
    /// true if one changed what the forces would be. `parents_moved`: particles followed their
    /// parents this sub-step (an f32 edit an f64 store must adopt).
    fn constrain_interactions(&mut self, t1: f32, parents_moved: bool) -> bool {
        let mut changed = false;
        for i in &mut self.interactions {
            i.end_of_substep(t1);
        }
        if !self.state.particles.is_f64() {
            let (pos, vel, ids) = self.state.particles.state_mut();
            for i in &mut self.interactions {
                changed |= i.constrain(pos, vel, ids);
            }
            return changed;
        }
        // An f64 store: the f32 view's edits since the integration (colliders, velocity
        // modifiers, parents: the stages that write it) first; then each interaction on the f64
        // state, or, without an f64 version, on a fresh f32 view whose writes are taken back.
        if !self.colliders.is_empty() || !self.scratch.plan.modifiers.is_empty() || parents_moved {
            self.state.particles.adopt_f32_edits();
        }
        if self.interactions.is_empty() {
            return false;
        }
        let mut view_fresh = false;
        for i in &mut self.interactions {
            let (pos, vel, _, ids) = self.state.particles.state64_mut().expect("an f64 store");
            if let Some(c) = i.constrain64(pos, vel, ids) {
                changed |= c;
                view_fresh = false;
                continue;
            }
            if !view_fresh {
                self.state.particles.refresh_f32();
            }
            let (pos, vel, ids) = self.state.particles.state_mut();
            changed |= i.constrain(pos, vel, ids);
            self.state.particles.adopt_f32_edits();
            view_fresh = true;
        }
        if !view_fresh {
            self.state.particles.refresh_f32();
        }
        changed
    }

    /// Sorts the forces active at `t0` into the groups the stages apply.
    pub(crate) fn plan_forces(&mut self, t0: f32) {
        // Animated parameters take their values at the step's start.
        for f in self.forces.iter_mut().filter(|f| !f.animate.is_empty()) {
            f.animate_to(t0);
        }
        let plan = &mut self.scratch.plan;
        plan.uniform = glam::Vec3::ZERO;
        plan.accumulating.clear();
        plan.kinematic.clear();
        plan.modifiers.clear();
        plan.carried.clear();
        plan.interaction_forces = !self.interactions.is_empty();
        plan.penalties.clear();
        plan.penalties.extend(self.colliders.iter().filter(|c| c.penalty.is_some()).cloned());
        for f in self.forces.iter().filter(|f| f.active_at(t0)) {
            let Some(tag) = f.carrier else { continue };
            // One instance per living carrier, centred on it (a second-order system).
            let p = &self.state.particles;
            for (x, _) in p.positions().iter().zip(p.tags()).filter(|(_, t)| **t == tag) {
                let Some(kind) = f.kind.centred_at(*x) else { continue };
                plan.carried.push(crate::force::Force { scope: f.scope, ..kind.into() });
            }
        }
        for (i, f) in self.forces.iter().enumerate().filter(|(_, f)| f.active_at(t0) && f.carrier.is_none()) {
            // In an emitter's frame: a copy placed at the emitter's pose at the step's start.
            if let Some(e) = f.frame.and_then(|k| self.emitters.get(k as usize)) {
                let pose = e.transform.pose(t0 - e.start);
                if let Some(kind) = f.kind.placed(&pose) {
                    if kind.class() == ForceClass::Uniform && f.scope.is_all() {
                        plan.uniform += kind.uniform_acceleration();
                    } else {
                        plan.carried.push(crate::force::Force { scope: f.scope, ..kind.into() });
                    }
                    continue;
                }
            }
            match f.kind.class() {
                ForceClass::Uniform if f.scope.is_all() => plan.uniform += f.kind.uniform_acceleration(),
                // A layer's own gravity: m·a for its particles, through the accumulator.
                ForceClass::Uniform => plan.accumulating.push(i),
                ForceClass::Accumulating => plan.accumulating.push(i),
                ForceClass::Kinematic => plan.kinematic.push(i),
                ForceClass::VelocityModifier => {}
            }
            if f.kind.modifies_velocities() {
                plan.modifiers.push(i);
            }
        }
    }

    /// Stage: remove particles whose age passes their lifetime during this step, and those a
    /// kill rule catches. Removal is a swap-remove from the highest index down.
    fn kill_expired(&mut self, t0: f32, t1: f32) {
        self.scratch.dead.clear();
        let p = &self.state.particles;
        let (births, lives) = (p.births(), p.lifetimes());
        if self.kill_rules.is_empty() {
            // Nobody can die before the earliest death time (with a margin for rounding).
            let earliest = p.earliest_death();
            if t1 < earliest && (earliest == f32::INFINITY || t1 < earliest - earliest.abs() * 1e-6 - 1e-6) {
                return;
            }
            let next =
                age_scan(births, lives, t1, &mut self.scratch.dead, &mut self.scratch.scan_out, self.settings.parallel);
            self.state.particles.set_earliest_death(next);
        } else {
            self.scratch.sources.clear();
            for e in &self.emitters {
                self.scratch.sources.push(e.transform.pose(t0 - e.start).translation);
            }
            for i in 0..p.len() {
                if t1 - births[i] > lives[i] {
                    self.scratch.dead.push((i, DeathCause::Age));
                    continue;
                }
                let (x, tag) = (p.positions()[i], p.tags()[i]);
                let hit = self.kill_rules.iter().position(|r| {
                    r.scope.contains(tag)
                        && match r.when {
                            KillWhen::Enter(region) => region.contains(x),
                            KillWhen::Leave(region) => !region.contains(x),
                            KillWhen::DistanceFromSource { max } => {
                                self.scratch.sources.get(tag as usize).is_some_and(|s| (x - *s).length() > max)
                            }
                        }
                });
                if let Some(r) = hit {
                    self.scratch.dead.push((i, DeathCause::Rule(r as u32)));
                }
            }
        }
        self.remove_dead(|p, i, cause| match cause {
            DeathCause::Age => (p.births()[i] + p.lifetimes()[i]).max(t0),
            _ => t0,
        });
    }

    /// Removes the particles listed in `scratch.dead` (by ascending index, with their causes),
    /// each death recorded at the time `at` gives it; the list is left for reuse.
    pub(crate) fn remove_dead(&mut self, at: impl Fn(&crate::Particles, usize, DeathCause) -> f32) {
        let dead = std::mem::take(&mut self.scratch.dead);
        for &(i, cause) in dead.iter().rev() {
            let time = at(&self.state.particles, i, cause);
            self.record_death(i, time, cause);
        }
        self.state.particles.swap_remove_many(dead.iter().rev().map(|d| d.0));
        self.scratch.dead = dead;
    }

    fn record_death(&mut self, i: usize, time: f32, cause: DeathCause) {
        let p = &self.state.particles;
        let tag = p.tags()[i];
        if let Some(s) = self.state.emitter_states.get_mut(tag as usize) {
            s.alive = s.alive.saturating_sub(1);
        }
        self.events.deaths.push(DeathEvent {
            id: ParticleId(p.ids()[i]),
            tag,
            time,
            position: p.positions()[i],
            velocity: p.velocities()[i],
            color: p.colors()[i],
            cause,
        });
    }

    /// Stage: every emitter adds this step's newborns at the end of the store, each at its
    /// emitter's pose at its birth time. Returns how many were born.
    fn emit(&mut self, t0: f32, t1: f32) -> usize {
        while self.state.emitter_states.len() < self.emitters.len() {
            let k = self.state.emitter_states.len();
            self.state.emitter_states.push(crate::emitter::EmitterState::new(self.settings.seed, k));
        }
        self.scratch.newborn_dt.clear();
        // Under a budget the most important emitters go first; else in index order.
        let mut order = std::mem::take(&mut self.scratch.emit_order);
        order.clear();
        order.extend(0..self.emitters.len());
        if let Some(b) = self.settings.budget {
            order.sort_by_key(|&k| std::cmp::Reverse(self.emitters[k].priority));
            // Room for what each asks, in that order, shed from less important emitters: not
            // for a paused emitter or one at its max_alive, and once per parent for an attached
            // one.
            let mut asked = 0usize;
            for &k in &order {
                let e = &self.emitters[k];
                let paused = self.scratch.paused.get(k).copied().unwrap_or(false);
                let full = e.max_alive.is_some_and(|m| self.state.emitter_states.get(k).is_some_and(|s| s.alive >= m));
                if paused || full {
                    continue;
                }
                let runs = match e.attach {
                    Some(parent) => self.state.particles.tags().iter().filter(|t| **t == parent).count(),
                    None => 1,
                };
                let one = e.demand(t0, t1, e.detail(self.view.as_ref(), t0).0);
                asked = asked.saturating_add(one.saturating_mul(runs));
                let short = (self.state.particles.len().saturating_add(asked)).saturating_sub(b);
                if short > 0 {
                    crate::scalability::shed(&self.emitters, &mut self.state, &mut self.events, k, short, t0);
                }
            }
        }
        let before = self.state.particles.len();
        self.scratch.parent_frames.clear();
        self.scratch.spawned.clear();
        for &k in &order {
            let (e, s) = (&self.emitters[k], &mut self.state.emitter_states[k]);
            if self.scratch.paused.get(k).copied().unwrap_or(false) {
                continue;
            }
            let detail = e.detail(self.view.as_ref(), t0);
            let first = self.state.particles.len();
            // An attached emitter runs once per living parent, in the parent's frame; any other
            // emitter once, in the world.
            let start = self.scratch.parent_frames.len();
            if let Some(parent) = e.attach {
                let p = &self.state.particles;
                for i in (0..before).filter(|&i| p.tags()[i] == parent) {
                    self.scratch
                        .parent_frames
                        .push((i, crate::emitter::Frame::of(p.positions()[i], p.velocities()[i], p.ids()[i])));
                }
            }
            let runs = if e.attach.is_some() { self.scratch.parent_frames.len() - start } else { 1 };
            for r in 0..runs {
                let frame = e.attach.map(|_| self.scratch.parent_frames[start + r].1);
                // What the budget leaves, run by run (an attached emitter runs once per parent).
                let budget = self.settings.budget.map_or(usize::MAX, |b| b.saturating_sub(self.state.particles.len()));
                let step = EmitStep {
                    t0,
                    t1,
                    tag: k as u32,
                    remaining: &mut self.scratch.newborn_dt,
                    births: &mut self.events.births,
                    budget,
                    detail,
                };
                e.emit(s, &mut self.state.particles, step, frame);
            }
            let end = self.state.particles.len();
            if !e.formulas.spawn.is_empty() && end > first {
                self.scratch.spawned.push((k as u32, first..end));
            }
        }
        self.scratch.emit_order = order;
        self.state.particles.len() - before
    }

    /// Newborns whose lifetime ends before this step does die at once (they are born and die in
    /// the same step, both recorded), so no particle outlives its lifetime. Returns how many
    /// newborns remain.
    fn kill_stillborn(&mut self, t1: f32, newborns: usize) -> usize {
        let n = self.state.particles.len();
        let first = n - newborns;
        let mut left = newborns;
        for i in (first..n).rev() {
            let (birth, life) = (self.state.particles.births()[i], self.state.particles.lifetimes()[i]);
            if t1 - birth > life {
                self.record_death(i, birth + life.max(0.0), DeathCause::Age);
                self.state.particles.swap_remove(i);
                self.scratch.newborn_dt.swap_remove(i - first);
                left -= 1;
            }
        }
        left
    }

    /// Stages per tile: integrate, modify velocities, collide and constrain. Old particles take
    /// the whole step; newborns only the part of it after their birth.
    fn advance(&mut self, t0: f32, h: f32, newborns: usize, event_offset: f32) -> TileOutput {
        let n = self.state.particles.len();
        let n_old = n - newborns;
        let tiles_old = n_old.div_ceil(TILE);
        let tiles_new = newborns.div_ceil(TILE);
        if self.scratch.tile_out.len() < tiles_old + tiles_new {
            self.scratch.tile_out.resize_with(tiles_old + tiles_new, TileOutput::default);
        }
        let rest_speed = 2.0 * self.scratch.plan.uniform.length() * h + self.settings.contact_speed;
        Collider::poses_into(&self.colliders, t0, h, &mut self.scratch.collider_poses);
        let ctx = StepCtx {
            t0,
            h,
            forces: &self.forces,
            plan: &self.scratch.plan,
            integrator: self.settings.integrator,
            colliders: &self.colliders,
            poses: &self.scratch.collider_poses,
            rest_speed,
            fused_box: StepCtx::box_fusion(self.settings.integrator, &self.scratch.plan, &self.colliders, rest_speed),
            interaction_forces: if self.scratch.plan.interaction_forces {
                &self.scratch.interaction_forces
            } else {
                &[]
            },
        };
        let (old, mut new) = self.state.particles.tile_mut().split_at(n_old);
        new.dt = &self.scratch.newborn_dt;
        self.scratch.tiles_used = tiles_old + tiles_new;
        let (out_old, out_new) = self.scratch.tile_out[..tiles_old + tiles_new].split_at_mut(tiles_old);
        let parallel = self.settings.parallel;
        for_each_tile(&ctx, old, out_old, parallel);
        for_each_tile(&ctx, new, out_new, parallel);

        self.gather_tile_outputs(event_offset)
    }

    /// The collision events of the tiles the last advance used, in tile order (their times
    /// moved by `event_offset` to count from the start of the call), and what the tiles found:
    /// the first bad particle, whether any response moved a particle.
    pub(crate) fn gather_tile_outputs(&mut self, event_offset: f32) -> TileOutput {
        let mut total = TileOutput::default();
        for out in &self.scratch.tile_out[..self.scratch.tiles_used] {
            self.events
                .collisions
                .extend(out.collisions.iter().map(|c| CollisionEvent { time: c.time + event_offset, ..*c }));
            total.bad = total.bad.or(out.bad);
            total.touched |= out.touched;
        }
        total
    }

    /// Removes the particles that touched a killing collider this step, and those the
    /// interactions removed (merged walkers); a particle both killed once, by its collider.
    fn remove_killed_by_contact(&mut self, t1: f32) {
        let tiles = std::mem::take(&mut self.scratch.tile_out);
        let used = &tiles[..self.scratch.tiles_used];
        let mut mine = std::mem::take(&mut self.scratch.interaction_killed);
        self.scratch.dead.clear();
        for out in used {
            self.scratch.dead.extend(out.killed.iter().map(|&(i, c)| (i, DeathCause::Collider(c))));
        }
        let n = self.state.particles.len();
        for (k, i) in self.interactions.iter_mut().enumerate() {
            mine.clear();
            i.killed(&mut mine);
            let cause = DeathCause::Interaction(k as u32);
            self.scratch.dead.extend(mine.iter().filter(|&&m| (m as usize) < n).map(|&m| (m as usize, cause)));
        }
        self.scratch.interaction_killed = mine;
        if !self.scratch.dead.is_empty() {
            // Ascending and once each (a stable sort keeps the collider's cause first).
            self.scratch.dead.sort_by_key(|d| d.0);
            self.scratch.dead.dedup_by_key(|d| d.0);
            self.remove_dead(|_, _, _| t1);
        }
        self.scratch.tile_out = tiles;
    }

    /// Stage: colour, alpha and size over normalised age.
    fn apply_over_life(&mut self, now: f32) {
        let active = |e: &crate::Emitter| e.over_life.is_active() || e.formulas.updates_looks();
        if !self.over_life.is_active() && !self.emitters.iter().any(active) {
            return;
        }
        self.state.particles.enable_base_columns();
        let Some(cols) = self.state.particles.over_life_view() else { return };
        // Each particle follows its emitter's modifiers (by tag), or the system's.
        let (emitters, fallback) = (&self.emitters, &self.over_life);
        let of = |tag: u32| emitters.get(tag as usize).map_or(fallback, |e| &e.over_life);
        OverLife::apply_by_tag_parallel(now, cols, &of, self.settings.parallel);
    }

    /// Stage: the spawn formulas on this sub-step's newborns (of `h` seconds), each emitter's
    /// on its own; the birth events then report what the formulas made. `births` is where
    /// this sub-step's birth events start.
    fn apply_spawn_formulas(&mut self, h: f32, births: usize) {
        if self.scratch.spawned.is_empty() {
            return;
        }
        self.state.particles.enable_base_columns();
        let spawned = std::mem::take(&mut self.scratch.spawned);
        for (k, range) in &spawned {
            let run = crate::formulas::Run {
                time: 0.0,
                dt: h,
                seed: self.settings.seed,
                at_birth: true,
                tag: None,
                parallel: self.settings.parallel,
            };
            let formulas = &self.emitters[*k as usize].formulas.spawn;
            crate::formulas::run(
                formulas,
                &mut self.state.particles,
                range.clone(),
                &run,
                &mut self.scratch.formula_out,
            );
        }
        let p = &self.state.particles;
        // Ids within one emitter's newborns are consecutive: an event's index is its offset.
        let index_of = |id: u64| {
            spawned.iter().find_map(|(_, r)| {
                let i = r.start + id.checked_sub(p.ids()[r.start])? as usize;
                (i < r.end && p.ids()[i] == id).then_some(i)
            })
        };
        for ev in &mut self.events.births[births..] {
            if let Some(i) = index_of(ev.id.0) {
                ev.position = p.positions()[i];
                ev.velocity = p.velocities()[i];
                ev.color = p.colors()[i];
            }
        }
        self.scratch.spawned = spawned;
    }

    /// Stage: every emitter's update formulas on its living particles, at the step's end
    /// `now` (a step of `h` seconds). Returns true if velocities or masses changed.
    fn apply_update_formulas(&mut self, now: f32, h: f32) -> bool {
        let mut moved = false;
        if self.emitters.iter().any(|e| !e.formulas.update.is_empty()) {
            // `base_size` and `base_color` may be read even where nothing else keeps them.
            self.state.particles.enable_base_columns();
        }
        for (k, e) in self.emitters.iter().enumerate() {
            if e.formulas.update.is_empty() {
                continue;
            }
            let run = crate::formulas::Run {
                time: now,
                dt: h,
                seed: self.settings.seed,
                at_birth: false,
                tag: Some(k as u32),
                parallel: self.settings.parallel,
            };
            let n = self.state.particles.len();
            moved |= crate::formulas::run(
                &e.formulas.update,
                &mut self.state.particles,
                0..n,
                &run,
                &mut self.scratch.formula_out,
            );
        }
        moved
    }

    /// Stage: push current positions into the trail history, if one is kept.
    fn record_history(&mut self) {
        self.state.particles.record_history();
    }

    /// What the interactions are told of the current sub-step (from `t0`, `h` seconds long).
    pub(crate) fn substep_info(&self, t0: f32, h: f32) -> crate::interaction::SubStep {
        crate::interaction::SubStep {
            t: t0,
            h,
            uniform: self.scratch.plan.uniform,
            index: self.state.substep_index,
            stage: 0,
        }
    }

    /// Stage: the store permuted into the order the first interaction that asks wants (cell
    /// order, for the locality of its neighbour list), every column together.
    fn reorder_for_interactions(&mut self, t0: f32, h: f32) {
        let step = self.substep_info(t0, h);
        for i in &mut self.interactions {
            if let Some(order) = i.reorder(&self.state.particles, &step) {
                let before = self.state.particles.version();
                self.state.particles.permute(order);
                // The kept velocity-Verlet forces are the same forces, reordered with the store.
                self.state.verlet.follow_permutation(order, before, self.state.particles.version());
                return;
            }
        }
    }
}

/// Particles per chunk of the parallel age scan.
const SCAN_CHUNK: usize = 1 << 16;

/// The age test over every particle, in chunks on the thread pool; deaths in index order.
/// Returns a lower bound on the next death time.
fn age_scan(
    births: &[f32],
    lives: &[f32],
    t1: f32,
    dead: &mut Vec<(usize, DeathCause)>,
    chunks: &mut Vec<Vec<(usize, DeathCause)>>,
    parallel: bool,
) -> f32 {
    let n = births.len();
    let k = n.div_ceil(SCAN_CHUNK);
    if k <= 1 || !cfg!(feature = "parallel") || !parallel {
        return crate::kernels::age_scan(births, lives, t1, dead);
    }
    if chunks.len() < k {
        chunks.resize_with(k, Vec::new);
    }
    let scan = |c: usize, out: &mut Vec<(usize, DeathCause)>| {
        out.clear();
        let range = c * SCAN_CHUNK..((c + 1) * SCAN_CHUNK).min(n);
        let next = crate::kernels::age_scan(&births[range.clone()], &lives[range.clone()], t1, out);
        out.iter_mut().for_each(|d| d.0 += range.start);
        next
    };
    #[cfg(feature = "parallel")]
    let next = {
        use rayon::prelude::*;
        chunks[..k].par_iter_mut().enumerate().map(|(c, out)| scan(c, out)).reduce(|| f32::INFINITY, f32::min)
    };
    #[cfg(not(feature = "parallel"))]
    let next = chunks[..k].iter_mut().enumerate().map(|(c, out)| scan(c, out)).fold(f32::INFINITY, f32::min);
    for out in &chunks[..k] {
        dead.extend_from_slice(out);
    }
    next
}

impl ParticleSystem {
    /// Stage: sub-emitters fire from this sub-step's births, deaths and collisions (and from the
    /// ages of living parents), in a fixed order: sub-emitter by sub-emitter, event by event.
    /// New particles are born at `t1` where their trigger happened; births they cause can fire
    /// birth-triggered sub-emitters in turn (up to eight generations in one step).
    fn fire_sub_emitters(&mut self, t0: f32, t1: f32, (births0, deaths0, collisions0): (usize, usize, usize)) {
        use crate::sub_emitter::Trigger;
        if self.sub_emitters.is_empty() {
            return;
        }
        while self.state.sub_rngs.len() < self.sub_emitters.len() {
            let k = self.state.sub_rngs.len() as u64;
            self.state.sub_rngs.push(crate::rng::Stream::new(self.settings.seed, 0x5B00_0000 + k));
        }
        while self.state.emitter_states.len() < self.emitters.len() {
            let k = self.state.emitter_states.len();
            self.state.emitter_states.push(crate::emitter::EmitterState::new(self.settings.seed, k));
        }
        // (sub-emitter, position, velocity, colour) of every firing, in order; the buffer is kept.
        let mut fire = std::mem::take(&mut self.scratch.sub_emitter_firings);
        fire.clear();
        let (deaths1, collisions1) = (self.events.deaths.len(), self.events.collisions.len());
        for (k, s) in self.sub_emitters.iter().enumerate() {
            match s.trigger {
                Trigger::Death => {
                    // A particle the budget shed makes no burst (that would undo the shedding).
                    for d in &self.events.deaths[deaths0..deaths1] {
                        if d.tag == s.parent && d.cause != DeathCause::Budget {
                            fire.push((k, d.position, d.velocity, d.color));
                        }
                    }
                }
                Trigger::Collision => {
                    for c in &self.events.collisions[collisions0..collisions1] {
                        if c.tag == s.parent {
                            fire.push((k, c.point, c.normal * c.normal_speed, glam::Vec4::ONE));
                        }
                    }
                }
                Trigger::Periodic { interval } if interval > 0.0 => {
                    let p = &self.state.particles;
                    for i in 0..p.len() {
                        let b = p.births()[i];
                        if p.tags()[i] == s.parent && ((t1 - b) / interval).floor() > ((t0 - b) / interval).floor() {
                            fire.push((k, p.positions()[i], p.velocities()[i], p.colors()[i]));
                        }
                    }
                }
                _ => {}
            }
        }
        self.spawn_from(&fire, t1);
        // Births, including those just made, for as many generations as the chain has.
        let mut from = births0;
        for _ in 0..8 {
            let to = self.events.births.len();
            if from == to {
                break;
            }
            fire.clear();
            for (k, s) in self.sub_emitters.iter().enumerate() {
                if s.trigger == Trigger::Birth {
                    for b in &self.events.births[from..to] {
                        if b.emitter == s.parent {
                            fire.push((k, b.position, b.velocity, b.color));
                        }
                    }
                }
            }
            self.spawn_from(&fire, t1);
            from = to;
        }
        self.scratch.sub_emitter_firings = fire;
    }

    fn spawn_from(&mut self, fire: &[(usize, glam::Vec3, glam::Vec3, glam::Vec4)], t1: f32) {
        for &(k, pos, vel, color) in fire {
            let s = self.sub_emitters[k];
            let rng = &mut self.state.sub_rngs[k];
            if s.probability < 1.0 && rng.unit() >= s.probability {
                continue;
            }
            let Some(e) = self.emitters.get(s.child as usize) else { continue };
            let state = &mut self.state.emitter_states[s.child as usize];
            // At most the room there is (and the budget leaves): a firing of 4e9 into a full
            // store costs nothing.
            let left = self.settings.budget.map_or(usize::MAX, |b| b.saturating_sub(self.state.particles.len()));
            let room = self.state.particles.room().min(left);
            state.dropped = state.dropped.saturating_add((s.count as u64).saturating_sub(room as u64));
            for _ in 0..(s.count as usize).min(room) {
                let mut p = e.sample_particle_at(t1 - e.start, s.child, Some(pos), &mut state.rng);
                p.birth = t1;
                p.velocity += vel * s.inherit_velocity;
                if s.inherit_color {
                    p.color = color;
                }
                match self.state.particles.push(p) {
                    Some(id) => {
                        state.alive += 1;
                        state.emitted += 1;
                        self.events.births.push(crate::events::BirthEvent {
                            id,
                            emitter: s.child,
                            position: p.position,
                            velocity: p.velocity,
                            color: p.color,
                        });
                    }
                    None => state.dropped += 1,
                }
            }
        }
    }
}

impl ParticleSystem {
    /// Stage: particles of local-space emitters carried along by their emitter's motion over
    /// the step, from `t0` (or their birth, for newborns) to `t1`: x ← T₁ + R₁R₀⁻¹(x − T₀),
    /// v ← R₁R₀⁻¹v. Returns true if any moved.
    fn follow_emitters(&mut self, t0: f32, t1: f32) -> bool {
        let mut moved = false;
        for (k, e) in self.emitters.iter().enumerate() {
            if e.space != crate::emitter::Space::Local || e.attach.is_some() {
                continue;
            }
            let (start, tr) = (e.start, &e.transform);
            let frame = |t: f32| {
                let p = tr.pose(t - start);
                (p.translation, p.rotation)
            };
            let (end_t, end_r) = frame(t1);
            let (begin_t, begin_r) = frame(t0);
            if (begin_t, begin_r) == (end_t, end_r)
                && tr.on.is_none()
                && tr.translation.is_constant()
                && tr.rotation.is_constant()
            {
                continue;
            }
            let turn = end_r * begin_r.inverse();
            let (cols, _) = self.state.particles.formula_outputs(false);
            for i in 0..cols.pos.len() {
                if cols.tag[i] != k as u32 {
                    continue;
                }
                // A newborn follows the frame from its birth on.
                let (from_t, turn) = if cols.birth[i] > t0 {
                    let (bt, br) = frame(cols.birth[i]);
                    (bt, end_r * br.inverse())
                } else {
                    (begin_t, turn)
                };
                cols.pos[i] = end_t + turn * (cols.pos[i] - from_t);
                cols.vel[i] = turn * cols.vel[i];
                moved = true;
            }
        }
        if moved && self.state.particles.is_f64() {
            self.state.particles.adopt_f32_edits();
        }
        moved
    }

    /// Stage: particles of attached (hierarchical) systems move with their parent's frame —
    /// translated with it and turned as its heading turns — as in a scene graph. Parents are
    /// those recorded before this sub-step's integration; a particle whose parent died stays
    /// where it is, in the world.
    fn follow_parents(&mut self) {
        if self.scratch.parent_frames.is_empty() {
            return;
        }
        let frames = std::mem::take(&mut self.scratch.parent_frames);
        // Old and new frames of every parent, looked up by id.
        let mut moved: Vec<(u64, crate::emitter::Frame, crate::emitter::Frame)> =
            std::mem::take(&mut self.scratch.moved);
        moved.clear();
        {
            let p = &self.state.particles;
            for &(i, old) in &frames {
                if i < p.len() && p.ids()[i] == old.parent {
                    moved.push((
                        old.parent,
                        old,
                        crate::emitter::Frame::of(p.positions()[i], p.velocities()[i], old.parent),
                    ));
                }
            }
        }
        moved.sort_unstable_by_key(|m| m.0);
        moved.dedup_by_key(|m| m.0);
        if let Some((parents, pos, vel)) = self.state.particles.parents_and_motion_mut() {
            for ((&parent, x), v) in parents.iter().zip(pos.iter_mut()).zip(vel.iter_mut()) {
                if parent == u64::MAX {
                    continue;
                }
                if let Ok(k) = moved.binary_search_by_key(&parent, |m| m.0) {
                    let (_, old, new) = moved[k];
                    let turn = new.rotation * old.rotation.inverse();
                    *x = new.origin + turn * (*x - old.origin);
                    *v = turn * *v;
                }
            }
        }
        self.scratch.moved = moved;
        self.scratch.parent_frames = frames;
        self.scratch.parent_frames.clear();
    }
}
