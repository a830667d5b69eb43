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

use crate::force::ForceKind;
use crate::integrator::{Integrator, OdeSystem, Scratch};
use crate::interaction::{Interaction, SubStep};
use crate::particles::Particles;
use crate::system::ParticleSystem;
use crate::tile::{ForcePlan, StepCtx, TILE, TileOutput, derivative_tiles, finish_tiles};
use glam::Vec3;

/// Velocity Verlet's accelerations at the end of the last sub-step, which are those at the
/// start of the next (part of the running state: checkpoints hold them).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct VerletForces {
    /// dv/dt of every particle, in store order, m/s².
    pub accel: Vec<Vec3>,
    /// Each interaction's potential energy there, J.
    pub energies: Vec<f64>,
    /// The sub-step whose start they belong to and the store's edit count then; `None` when
    /// there are none to reuse.
    pub valid_at: Option<(u64, u64)>,
    /// The forces that made them: the uniform acceleration and the accumulating forces.
    pub plan_key: (Vec3, Vec<ForceKind>),
}

impl VerletForces {
    /// Forget them (the state changed in a way that changes the forces).
    pub(crate) fn invalidate(&mut self) {
        self.valid_at = None;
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
}

impl ParticleSystem {
    /// True when this sub-step integrates the whole store at once: interactions that are
    /// forces (not held solves) under an integrator with more than one evaluation.
    pub(crate) fn integrates_whole_store(&self) -> bool {
        matches!(self.settings.integrator, Integrator::Heun | Integrator::Rk4 | Integrator::VelocityVerlet)
            && self.interactions.iter().any(|i| !i.held())
    }

    /// May velocity Verlet reuse its end-of-step forces under the present forces?
    fn verlet_reuse_allowed(&self) -> bool {
        let plan = &self.plan;
        self.settings.integrator == Integrator::VelocityVerlet
            && plan.kinematic.is_empty()
            && plan.carried.is_empty()
            && plan.accumulating.iter().all(|&k| !self.forces[k].kind.reads_velocity())
            && self.interactions.iter().all(|i| !i.held() && !i.reads_velocity())
    }

    pub(crate) fn plan_key(&self) -> (Vec3, Vec<ForceKind>) {
        (self.plan.uniform, self.plan.accumulating.iter().map(|&k| self.forces[k].kind.clone()).collect())
    }

    /// Stages integrate (over the whole store, interactions at every evaluation), then per
    /// tile: modify velocities, collide and constrain, check health. Newborns integrate over
    /// the part of the step after their birth.
    pub(crate) fn advance_whole_store(&mut self, t0: f32, h: f32, newborns: usize, event_offset: f32) -> TileOutput {
        let n = self.particles.len();
        let mut scratch = std::mem::take(&mut self.staged);
        scratch.dt.clear();
        if newborns > 0 {
            scratch.dt.resize(n - newborns, h);
            scratch.dt.extend_from_slice(&self.newborn_dt);
        }
        scratch.prev.clear();
        if !self.colliders.is_empty() {
            scratch.prev.extend_from_slice(self.particles.positions());
        }
        let reuse = self.verlet_reuse_allowed();
        let key = if reuse { Some(self.plan_key()) } else { None };
        let cached = reuse
            && self.verlet.valid_at == Some((self.substep_index, self.particles.version()))
            && key.as_ref() == Some(&self.verlet.plan_key);
        if cached {
            self.interaction_energies.clone_from(&self.verlet.energies);
        }
        let rest_speed = 2.0 * self.plan.uniform.length() * h + self.settings.contact_speed;
        let step = self.substep_info(t0, h);
        {
            let mut sys = WholeStore {
                particles: &mut self.particles,
                interactions: &mut self.interactions,
                held: &self.external,
                force: &mut scratch.force,
                energies: &mut self.interaction_energies,
                forces: &self.forces,
                plan: &self.plan,
                step,
                evaluations: 0,
                parallel: self.settings.parallel,
                verlet: reuse.then_some(&mut self.verlet),
                cached,
            };
            let integrator = self.settings.integrator;
            if scratch.dt.is_empty() {
                integrator.step(&mut sys, t0, h, h, &mut scratch.integrator);
            } else {
                integrator.step(&mut sys, t0, h, &scratch.dt[..], &mut scratch.integrator);
            }
        }
        match key {
            Some(key) => {
                self.verlet.valid_at = Some((self.substep_index + 1, self.particles.version()));
                self.verlet.plan_key = key;
            }
            None => self.verlet.invalidate(),
        }

        let tiles = n.div_ceil(TILE);
        if self.tile_out.len() < tiles {
            self.tile_out.resize_with(tiles, TileOutput::default);
        }
        self.tiles_used = tiles;
        let ctx = StepCtx {
            t0,
            h,
            forces: &self.forces,
            plan: &self.plan,
            integrator: self.settings.integrator,
            colliders: &self.colliders,
            rest_speed,
            fused_box: None,
            external: &[],
        };
        let mut cols = self.particles.tile_mut();
        cols.dt = &scratch.dt;
        finish_tiles(&ctx, cols, &scratch.prev, &mut self.tile_out[..tiles], self.settings.parallel);
        self.staged = scratch;

        let mut total = TileOutput::default();
        for out in &self.tile_out[..tiles] {
            self.events.collisions.extend(
                out.collisions.iter().map(|c| crate::events::CollisionEvent { time: c.time + event_offset, ..*c }),
            );
            total.bad = total.bad.or(out.bad);
            total.touched |= out.touched;
        }
        total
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
        let first = self.evaluations == 0;
        // The energies of the first evaluation (the step's start) are the step's; velocity
        // Verlet's last (the step's end) are kept for the next step.
        let keep_end = self.verlet.is_some() && !first;
        if keep_end && let Some(v) = self.verlet.as_deref_mut() {
            v.energies.clone_from(self.energies);
        }
        for (k, i) in self.interactions.iter_mut().enumerate() {
            if i.held() {
                continue;
            }
            let e = i.forces(self.particles, &step, self.force).unwrap_or(0.0);
            if first && let Some(slot) = self.energies.get_mut(k) {
                *slot = e;
            }
            if keep_end && let Some(slot) = self.verlet.as_deref_mut().and_then(|v| v.energies.get_mut(k)) {
                *slot = e;
            }
        }
        self.evaluations += 1;
        let ctx = StepCtx {
            t0: self.step.t,
            h: self.step.h,
            forces: self.forces,
            plan: self.plan,
            integrator: Integrator::Euler,
            colliders: &[],
            rest_speed: 0.0,
            fused_box: None,
            external: self.force,
        };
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
