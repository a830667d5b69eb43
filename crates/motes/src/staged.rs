//! Integration of the whole store at once, for systems whose interactions (forces between
//! particles) must be evaluated at every stage of a multi-stage integrator.
//!
//! A tile can integrate on its own while its forces depend on its own particles only. Forces
//! between particles need every particle's stage state, so under Heun, RK4 and velocity Verlet
//! a system with interactions runs the integrator over the whole store: each derivative
//! evaluation computes the interactions at the stage's positions and velocities, then the
//! per-particle forces tile by tile in parallel; after the last stage the per-particle stages
//! that follow integration (velocity modifiers, collisions, health) run tile by tile as usual.
//!
//! Velocity Verlet keeps the accelerations it computed at the end of a step, at x(n + 1), and
//! uses them for the next step's first half-kick when nothing has changed the state since
//! (no birth, death, reorder, collision response, pin or edit; no force that reads
//! velocities, whose end-of-step velocities are half a kick behind): one force evaluation per
//! step. Checkpoints hold them, so a resumed run takes the same path bit for bit.

use crate::collider::Collider;
use crate::force::ForceKind;
use crate::integrator::{Integrator, OdeSystem, Scratch};
use crate::interaction::{Interaction, SubStep};
use crate::particles::Particles;
use crate::system::ParticleSystem;
use crate::tile::{ForcePlan, StepCtx, TILE, TileOutput, derivative_tiles, finish_tiles};
use glam::{DVec3, Vec3};

/// Velocity Verlet's accelerations at the end of the last sub-step, which are those at the
/// start of the next (part of the running state: checkpoints hold them).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct VerletForces {
    /// dv/dt of every particle, in store order, m/s² (f32 systems).
    pub accel: Vec<Vec3>,
    /// The same in f64 (f64 systems).
    pub accel64: Vec<DVec3>,
    /// Each interaction's potential energy there, J.
    pub energies: Vec<f64>,
    /// The sub-step whose start they belong to and the store's edit count then; `None` when
    /// there are none to reuse.
    pub valid_at: Option<(u64, u64)>,
    /// The forces that made them.
    pub plan_key: PlanKey,
}

/// The forces kept accelerations came from: the uniform acceleration, the accumulating forces
/// and the number of interactions. Compared in place every step; rebuilt only when it changes.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct PlanKey {
    uniform: Vec3,
    accumulating: Vec<ForceKind>,
    interactions: usize,
}

impl PlanKey {
    /// True if `sys`'s present plan is the one recorded.
    fn matches(&self, sys: &ParticleSystem) -> bool {
        self.uniform == sys.scratch.plan.uniform
            && self.interactions == sys.interactions.len()
            && self.accumulating.len() == sys.scratch.plan.accumulating.len()
            && self.accumulating.iter().zip(&sys.scratch.plan.accumulating).all(|(f, &k)| *f == sys.forces[k].kind)
    }

    /// Records `sys`'s present plan (allocating only when it differs from the recorded one).
    pub(crate) fn record(&mut self, sys: &ParticleSystem) {
        if !self.matches(sys) {
            self.uniform = sys.scratch.plan.uniform;
            self.interactions = sys.interactions.len();
            self.accumulating.clear();
            self.accumulating.extend(sys.scratch.plan.accumulating.iter().map(|&k| sys.forces[k].kind.clone()));
        }
    }
}

impl VerletForces {
    /// Forget them (the state changed in a way that changes the forces).
    pub(crate) fn invalidate(&mut self) {
        self.valid_at = None;
    }

    /// The store was put in the order `order` (new index k holds the old `order[k]`), taking
    /// its edit count from `before` to `after`: kept forces that were valid follow it.
    pub(crate) fn follow_permutation(&mut self, order: &[u32], before: u64, after: u64) {
        let Some((index, version)) = self.valid_at else { return };
        if version != before {
            self.valid_at = None;
            return;
        }
        fn gather<T: Copy>(c: &mut Vec<T>, order: &[u32]) {
            if c.len() == order.len() {
                let reordered: Vec<T> = order.iter().map(|&k| c[k as usize]).collect();
                *c = reordered;
            } else {
                c.clear();
            }
        }
        gather(&mut self.accel, order);
        gather(&mut self.accel64, order);
        self.valid_at = Some((index, after));
    }
}

/// Buffers of whole-store integration, reused from step to step.
#[derive(Clone, Debug, Default)]
pub(crate) struct StagedScratch {
    /// The interactions' forces at the present evaluation, N.
    force: Vec<Vec3>,
    /// Each particle's step (newborns take the rest of the step), seconds.
    dt: Vec<f32>,
    /// Positions before the step, for the collision segments.
    prev: Vec<Vec3>,
    integrator: Scratch,
    /// f64 systems: the interactions' forces, each particle's step, the integrator's buffers,
    /// the per-particle forces' dx/dt and dv/dt in f32 and the plan without the uniform
    /// acceleration (which is added in f64).
    force64: Vec<DVec3>,
    dt64: Vec<f64>,
    integrator64: Scratch<DVec3>,
    dx32: Vec<Vec3>,
    dv32: Vec<Vec3>,
    local_plan: ForcePlan,
}

impl ParticleSystem {
    /// True when this sub-step integrates the whole store at once: interactions that are
    /// forces (not held solves) under an integrator with more than one evaluation.
    pub(crate) fn integrates_whole_store(&self) -> bool {
        self.settings.precision == crate::Precision::F64
            || matches!(self.settings.integrator, Integrator::Heun | Integrator::Rk4 | Integrator::VelocityVerlet)
                && self.interactions.iter().any(|i| !i.held())
    }

    /// Force evaluations per step of the interactions that are not held solves: the
    /// integrator's ([`Integrator::evaluations`]), with velocity Verlet at 2 where it cannot keep
    /// its end-of-step forces (a force or an interaction reads velocities).
    #[must_use]
    pub fn interaction_evaluations_per_step(&self) -> u32 {
        match self.settings.integrator {
            Integrator::VelocityVerlet => {
                let reads = self.forces.iter().any(|f| f.kind.reads_velocity())
                    || self.interactions.iter().any(|i| i.reads_velocity() || i.held());
                if reads { 2 } else { 1 }
            }
            other => other.evaluations(),
        }
    }

    /// May velocity Verlet reuse its end-of-step forces under the present forces?
    fn verlet_reuse_allowed(&self) -> bool {
        let plan = &self.scratch.plan;
        self.settings.integrator == Integrator::VelocityVerlet
            && plan.kinematic.is_empty()
            && plan.carried.is_empty()
            && plan.accumulating.iter().all(|&k| !self.forces[k].kind.reads_velocity())
            && self.interactions.iter().all(|i| !i.held() && !i.reads_velocity())
    }

    /// Forgets velocity Verlet's kept end-of-step forces, so that the next step evaluates its
    /// forces afresh: call it after changing an interaction's parameters in place between
    /// steps (adding or removing forces and interactions, editing particles and changing the
    /// active forces are noticed without it).
    pub fn forget_kept_forces(&mut self) {
        self.state.verlet.invalidate();
    }

    /// Stages integrate (over the whole store, interactions at every evaluation), then per
    /// tile: modify velocities, collide and constrain, check health. Newborns integrate over
    /// the part of the step after their birth.
    pub(crate) fn advance_whole_store(&mut self, t0: f32, h: f32, newborns: usize, event_offset: f32) -> TileOutput {
        let n = self.state.particles.len();
        let mut scratch = std::mem::take(&mut self.scratch.staged);
        scratch.dt.clear();
        if newborns > 0 {
            scratch.dt.resize(n - newborns, h);
            scratch.dt.extend_from_slice(&self.scratch.newborn_dt);
        }
        scratch.prev.clear();
        if !self.colliders.is_empty() {
            scratch.prev.extend_from_slice(self.state.particles.positions());
        }
        let reuse = self.verlet_reuse_allowed();
        let cached = reuse
            && self.state.verlet.valid_at == Some((self.state.substep_index, self.state.particles.version()))
            && self.state.verlet.plan_key.matches(self);
        if cached {
            self.interaction_energies.clone_from(&self.state.verlet.energies);
            self.interaction_energies.resize(self.interactions.len(), 0.0);
        }
        let rest_speed = 2.0 * self.scratch.plan.uniform.length() * h + self.settings.contact_speed;
        let step = self.substep_info(t0, h);
        if self.state.particles.is_f64() {
            self.integrate_f64(&mut scratch, step, cached, reuse);
        } else {
            let mut sys = WholeStore {
                particles: &mut self.state.particles,
                interactions: &mut self.interactions,
                held: &self.scratch.interaction_forces,
                force: &mut scratch.force,
                energies: &mut self.interaction_energies,
                forces: &self.forces,
                plan: &self.scratch.plan,
                step,
                evaluations: 0,
                parallel: self.settings.parallel,
                verlet: reuse.then_some(&mut self.state.verlet),
                cached,
            };
            let integrator = self.settings.integrator;
            if scratch.dt.is_empty() {
                integrator.step(&mut sys, t0, h, h, &mut scratch.integrator);
            } else {
                integrator.step(&mut sys, t0, h, &scratch.dt[..], &mut scratch.integrator);
            }
        }
        if reuse {
            self.state.verlet.valid_at = Some((self.state.substep_index + 1, self.state.particles.version()));
            let mut key = std::mem::take(&mut self.state.verlet.plan_key);
            key.record(self);
            self.state.verlet.plan_key = key;
        } else {
            self.state.verlet.invalidate();
        }

        let tiles = n.div_ceil(TILE);
        if self.scratch.tile_out.len() < tiles {
            self.scratch.tile_out.resize_with(tiles, TileOutput::default);
        }
        self.scratch.tiles_used = tiles;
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
            fused_box: None,
            interaction_forces: &[],
        };
        let mut cols = self.state.particles.tile_mut();
        cols.dt = &scratch.dt;
        finish_tiles(&ctx, cols, &scratch.prev, &mut self.scratch.tile_out[..tiles], self.settings.parallel);
        self.scratch.staged = scratch;
        self.gather_tile_outputs(event_offset)
    }
}

impl ParticleSystem {
    /// The integrator over the f64 state of the whole store (a double-precision system).
    fn integrate_f64(&mut self, scratch: &mut StagedScratch, step: SubStep, cached: bool, reuse: bool) {
        // Whatever wrote the f32 view since the last step (a tool, through an edit) is taken
        // first; the step's own stages were taken as they ran.
        if self.state.particles.version() != self.scratch.adopted_at {
            self.state.particles.adopt_f32_edits();
        }
        let h = self.substep_dt64();
        scratch.dt64.clear();
        scratch.dt64.extend(scratch.dt.iter().map(|&d| d as f64));
        let n_old = self.state.particles.len() - self.scratch.newborn_dt.len().min(scratch.dt.len());
        // Old particles take the whole f64 step; newborns the rest of it after their birth.
        scratch.dt64[..n_old.min(scratch.dt.len())].fill(h);
        scratch.local_plan.clone_from(&self.scratch.plan);
        scratch.local_plan.uniform = Vec3::ZERO;
        scratch.local_plan.interaction_forces = false;
        let local = scratch.local_plan.has_accumulating() || scratch.local_plan.has_kinematic();
        let StagedScratch { force64, dt64, integrator64, dx32, dv32, local_plan, .. } = scratch;
        let mut sys = WholeStore64 {
            particles: &mut self.state.particles,
            interactions: &mut self.interactions,
            held: &self.scratch.interaction_forces,
            force: force64,
            energies: &mut self.interaction_energies,
            forces: &self.forces,
            plan: local_plan,
            uniform: self.scratch.plan.uniform.as_dvec3(),
            local,
            dx32,
            dv32,
            step,
            evaluations: 0,
            parallel: self.settings.parallel,
            verlet: reuse.then_some(&mut self.state.verlet),
            cached,
        };
        let integrator = self.settings.integrator;
        if dt64.is_empty() {
            integrator.step(&mut sys, step.t, step.h, h, integrator64);
        } else {
            integrator.step(&mut sys, step.t, step.h, &dt64[..], integrator64);
        }
        // The force column holds the last evaluation's forces besides the uniform
        // acceleration (the per-particle ones its tiles left there, plus the interactions'),
        // as in f32: written once, not at every evaluation. (Under velocity Verlet with kept
        // forces and nothing else, the last evaluation is the step's end.)
        if force64.len() == self.state.particles.len() {
            let one = |(f, g): (&mut Vec3, &DVec3)| *f = if local { *f + g.as_vec3() } else { g.as_vec3() };
            let column = self.state.particles.force_column_mut();
            #[cfg(feature = "parallel")]
            if column.len() > 16_384 {
                use rayon::prelude::*;
                column.par_iter_mut().zip(force64.par_iter()).with_min_len(8192).for_each(one);
            } else {
                column.iter_mut().zip(force64.iter()).for_each(one);
            }
            #[cfg(not(feature = "parallel"))]
            column.iter_mut().zip(force64.iter()).for_each(one);
        }
        self.state.particles.refresh_f32();
        self.scratch.adopted_at = self.state.particles.version();
    }
}

/// Evaluation number `evaluation` of a sub-step: every interaction that is not a held solve,
/// through `eval`. The energies of the first evaluation (the step's start) become the step's
/// (`energies`); under velocity Verlet those of its last (the step's end) are kept with the
/// forces, for the next step.
fn evaluate_interactions(
    interactions: &mut [Box<dyn Interaction>],
    energies: &mut [f64],
    mut verlet: Option<&mut VerletForces>,
    evaluation: u32,
    mut eval: impl FnMut(&mut dyn Interaction) -> Option<f64>,
) {
    let first = evaluation == 0;
    let keep_end = verlet.is_some() && !first;
    if keep_end && let Some(v) = verlet.as_deref_mut() {
        v.energies.clear();
        v.energies.extend_from_slice(energies);
    }
    for (k, i) in interactions.iter_mut().enumerate() {
        if i.held() {
            continue;
        }
        let e = eval(i.as_mut()).unwrap_or(0.0);
        if first && let Some(slot) = energies.get_mut(k) {
            *slot = e;
        }
        if keep_end && let Some(slot) = verlet.as_deref_mut().and_then(|v| v.energies.get_mut(k)) {
            *slot = e;
        }
    }
}

/// The whole f64 store seen through the solver interface: each evaluation computes the
/// interactions in f64, the per-particle forces (when there are any besides the uniform
/// acceleration) in f32 tile by tile on the f32 view of the stage, and sums them in f64.
struct WholeStore64<'s> {
    particles: &'s mut Particles,
    interactions: &'s mut [Box<dyn Interaction>],
    held: &'s [Vec3],
    force: &'s mut Vec<DVec3>,
    energies: &'s mut Vec<f64>,
    forces: &'s [crate::force::Force],
    /// The plan without its uniform acceleration, which is `uniform`, in f64.
    plan: &'s ForcePlan,
    uniform: DVec3,
    /// Some per-particle force or kinematic field besides the uniform acceleration acts.
    local: bool,
    dx32: &'s mut Vec<Vec3>,
    dv32: &'s mut Vec<Vec3>,
    step: SubStep,
    evaluations: u32,
    parallel: bool,
    verlet: Option<&'s mut VerletForces>,
    cached: bool,
}

impl OdeSystem<DVec3> for WholeStore64<'_> {
    fn len(&self) -> usize {
        self.particles.len()
    }

    fn state_mut(&mut self) -> (&mut [DVec3], &mut [DVec3]) {
        let (pos, vel, _, _) = self.particles.state64_mut().expect("an f64 store");
        (pos, vel)
    }

    fn derivative(&mut self, t: f32, dx: &mut [DVec3], dv: &mut [DVec3]) {
        let n = self.particles.len();
        self.force.clear();
        if self.held.len() == n {
            self.force.extend(self.held.iter().map(|f| f.as_dvec3()));
        } else {
            self.force.resize(n, DVec3::ZERO);
        }
        let step = SubStep { t, stage: self.evaluations, ..self.step };
        // The f32 view of this stage, for interactions and per-particle forces that read it.
        if self.local || self.interactions.iter().any(|i| !i.held() && i.reads_f32_view()) {
            self.particles.refresh_f32();
        }
        let (particles, force) = (&*self.particles, &mut *self.force);
        evaluate_interactions(self.interactions, self.energies, self.verlet.as_deref_mut(), self.evaluations, |i| {
            i.forces64(particles, &step, force)
        });
        self.evaluations += 1;
        if self.local {
            self.dx32.resize(n, Vec3::ZERO);
            self.dv32.resize(n, Vec3::ZERO);
            let ctx = StepCtx::for_derivative(&self.step, self.forces, self.plan, &[]);
            derivative_tiles(&ctx, self.particles.tile_mut(), t, self.dx32, self.dv32, self.parallel);
        }
        let (vel, mass) = (self.particles.velocities64().expect("f64"), self.particles.masses64().expect("f64"));
        let (force, uniform) = (&*self.force, self.uniform);
        crate::integrator::each_block(dx, dv, |lo, dx, dv| {
            for (k, (dx, dv)) in dx.iter_mut().zip(dv).enumerate() {
                *dx = vel[lo + k];
                *dv = force[lo + k] / mass[lo + k] + uniform;
            }
        });
        if self.local {
            let v32 = self.particles.velocities();
            for i in 0..n {
                // The kinematic fields' share of dx/dt, and the per-particle forces' dv/dt.
                dx[i] += (self.dx32[i] - v32[i]).as_dvec3();
                dv[i] += self.dv32[i].as_dvec3();
            }
        }
        if let Some(v) = self.verlet.as_deref_mut() {
            v.accel64.clear();
            v.accel64.extend_from_slice(dv);
        }
    }

    fn start_derivative(&mut self, t: f32, dx: &mut [DVec3], dv: &mut [DVec3]) {
        match self.verlet.as_deref() {
            Some(v) if self.cached && v.accel64.len() == dv.len() => {
                dv.copy_from_slice(&v.accel64);
                dx.copy_from_slice(self.particles.velocities64().expect("an f64 store"));
                self.evaluations += 1;
            }
            _ => self.derivative(t, dx, dv),
        }
    }
}

/// The whole store seen through the solver interface: each evaluation computes the
/// interactions, then the per-particle forces tile by tile.
struct WholeStore<'s> {
    particles: &'s mut Particles,
    interactions: &'s mut [Box<dyn Interaction>],
    /// The held interactions' forces of this sub-step (empty when none), N.
    held: &'s [Vec3],
    force: &'s mut Vec<Vec3>,
    energies: &'s mut Vec<f64>,
    forces: &'s [crate::force::Force],
    plan: &'s ForcePlan,
    step: SubStep,
    evaluations: u32,
    parallel: bool,
    /// Where velocity Verlet keeps its end-of-step forces, when it may.
    verlet: Option<&'s mut VerletForces>,
    /// The kept forces are those at the start of this step.
    cached: bool,
}

impl OdeSystem for WholeStore<'_> {
    fn len(&self) -> usize {
        self.particles.len()
    }

    fn state_mut(&mut self) -> (&mut [Vec3], &mut [Vec3]) {
        let (pos, vel, _) = self.particles.state_mut();
        (pos, vel)
    }

    fn derivative(&mut self, t: f32, dx: &mut [Vec3], dv: &mut [Vec3]) {
        let n = self.particles.len();
        self.force.clear();
        if self.held.len() == n {
            self.force.extend_from_slice(self.held);
        } else {
            self.force.resize(n, Vec3::ZERO);
        }
        let step = SubStep { t, stage: self.evaluations, ..self.step };
        let (particles, force) = (&*self.particles, &mut *self.force);
        evaluate_interactions(self.interactions, self.energies, self.verlet.as_deref_mut(), self.evaluations, |i| {
            i.forces(particles, &step, force)
        });
        self.evaluations += 1;
        let ctx = StepCtx::for_derivative(&self.step, self.forces, self.plan, self.force);
        derivative_tiles(&ctx, self.particles.tile_mut(), t, dx, dv, self.parallel);
        if let Some(v) = self.verlet.as_deref_mut() {
            v.accel.clear();
            v.accel.extend_from_slice(dv);
        }
    }

    fn start_derivative(&mut self, t: f32, dx: &mut [Vec3], dv: &mut [Vec3]) {
        match self.verlet.as_deref() {
            Some(v) if self.cached && v.accel.len() == dv.len() => {
                dv.copy_from_slice(&v.accel);
                // No kinematic fields when the forces are kept: dx/dt is the velocity.
                dx.copy_from_slice(self.particles.velocities());
                self.evaluations += 1;
            }
            _ => self.derivative(t, dx, dv),
        }
    }
}
