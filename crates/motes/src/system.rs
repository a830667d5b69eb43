//! The particle system: configuration, particles, running state and events in one place.
//!
//! Configuration is public data (emitters, forces, colliders, kill rules, over-life modifiers,
//! [`Settings`]); edit it between steps as you like. The particles, the emitters' running state
//! and the event buffers are owned by the system and read through accessors.

use crate::collider::Collider;
use crate::emitter::{Emitter, EmitterState};
use crate::events::Events;
use crate::force::Force;
use crate::integrator::Integrator;
use crate::kill::KillRule;
use crate::over_life::OverLife;
use crate::particles::{NewParticle, ParticleId, Particles};
use crate::tile::{ForcePlan, TileOutput};
use glam::Vec3;

/// The floating-point precision of a system's state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Precision {
    /// Single precision: positions, velocities, masses, the step and the clock in f32 (the
    /// step is `dt` rounded to f32). Fast and enough for effects. The default.
    #[default]
    F32,
    /// Double precision for scientific runs: positions, velocities and masses are kept in f64
    /// columns beside the f32 ones (which the renderer and the per-particle effect stages
    /// read, refreshed after every step), the integrator and the interactions work in f64, and
    /// the step and the clock are f64.
    F64,
}

impl Precision {
    /// As scene files spell it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

/// Global parameters of a system.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Time advanced by one call to `step`, seconds (rounded to f32 in f32 systems). Default
    /// 1/60.
    pub dt: f64,
    /// Sub-steps per call to `step`, each of `dt / substeps`. Default 1.
    pub substeps: u32,
    /// The integrator. Default [`Integrator::SymplecticEuler`].
    pub integrator: Integrator,
    /// Scene seed from which every emitter's stream is derived. Default 0.
    pub seed: u64,
    /// Most particles alive at once. Default 100 000.
    pub capacity: usize,
    /// Run tiles on rayon's pool (when the `parallel` feature is on). Results are identical
    /// either way. Default true.
    pub parallel: bool,
    /// Impacts slower than this many m/s, on top of twice the speed uniform accelerations add
    /// in one step, end in resting contact instead of a bounce. Default 0.
    pub contact_speed: f32,
    /// Precision of the state. Default [`Precision::F32`].
    pub precision: Precision,
    /// Most particles the scene should hold, below the capacity: births are granted by the
    /// emitters' priorities, the least important giving way first ([`crate::scalability`]).
    /// Default none.
    pub budget: Option<usize>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            dt: 1.0 / 60.0,
            substeps: 1,
            integrator: Integrator::SymplecticEuler,
            seed: 0,
            capacity: 100_000,
            parallel: true,
            contact_speed: 0.0,
            precision: Precision::F32,
            budget: None,
        }
    }
}

/// What one call to `step` did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Simulation time after the step, seconds.
    pub time: f64,
    /// Particles alive after the step.
    pub alive: usize,
    /// Particles born during the step.
    pub born: usize,
    /// Particles that died during the step.
    pub died: usize,
    /// Collisions during the step (resting contacts excluded).
    pub collisions: usize,
}

/// A simulation that stopped because its state blew up.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowUp {
    /// Simulation time at which it was found, seconds.
    pub time: f64,
    /// The first particle found in a bad state.
    pub particle: ParticleId,
    /// Its position, metres.
    pub position: Vec3,
    /// Its velocity, m/s.
    pub velocity: Vec3,
    /// The likely cause, in words, with what to change.
    pub cause: String,
}

impl BlowUp {
    /// A stop that no one particle caused (an interaction's fault): particle `u64::MAX`.
    #[must_use]
    pub fn stopped(time: f64, cause: String) -> Self {
        BlowUp { time, particle: ParticleId(u64::MAX), position: Vec3::ZERO, velocity: Vec3::ZERO, cause }
    }
}

impl std::fmt::Display for BlowUp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.particle.0 == u64::MAX {
            return write!(f, "the simulation stopped at t = {:.6} s: {}", self.time, self.cause);
        }
        write!(
            f,
            "the simulation blew up at t = {:.6} s: particle {} reached position {} and velocity {}. Likely cause: {}",
            self.time, self.particle.0, self.position, self.velocity, self.cause
        )
    }
}

impl std::error::Error for BlowUp {}

/// A particle system: what it is made of, and where it stands.
#[derive(Clone, Debug)]
pub struct ParticleSystem {
    /// Global parameters.
    pub settings: Settings,
    /// Particle sources, in emission order; an emitter's index is its particles' tag.
    pub emitters: Vec<Emitter>,
    /// Forces, applied in order.
    pub forces: Vec<Force>,
    /// Colliders.
    pub colliders: Vec<Collider>,
    /// Kill rules besides old age.
    pub kill_rules: Vec<KillRule>,
    /// Over-life modifiers for particles no emitter made (each emitter has its own).
    pub over_life: OverLife,
    /// Emitters fired by other emitters' particles.
    pub sub_emitters: Vec<crate::sub_emitter::SubEmitter>,
    /// Fires (Lamorlette and Foster's flames), sampled into particles every step.
    pub fires: Vec<crate::fire::FireSource>,
    /// Forces between particles (springs, pairwise laws, n-body gravity), at every force
    /// evaluation of the integrator (see [`crate::Interaction`]).
    pub interactions: Vec<Box<dyn crate::interaction::Interaction>>,
    /// What the viewer or renderer sees, set by it before each step (or `None`, the default:
    /// nothing is culled and every emitter is at full detail). Emitters that simulate only
    /// when visible, and levels of detail, read it ([`crate::scalability`]).
    pub view: Option<crate::bounds::Frustum>,
    /// Trigger volumes ([`crate::trigger`]). Default none.
    pub triggers: Vec<crate::trigger::TriggerVolume>,
    /// The point triggers that watch the observer see: a walker's eye, set by the front end
    /// before each step. `None` (the default) uses the view's eye.
    pub observer: Option<Vec3>,
    /// The settings triggers change, as configured ([`ParticleSystem::hold_triggered`]).
    pub(crate) trigger_baseline: Option<crate::trigger::Baseline>,
    /// Potential energy of each interaction at the start of the last sub-step, J (0 for one
    /// that reported none).
    pub(crate) interaction_energies: Vec<f64>,
    /// What happened in the last step (births, deaths, collisions).
    pub(crate) events: Events,
    /// Where the run stands: what a checkpoint holds and a live edit carries over.
    pub(crate) state: RunState,
    /// Reused per-step buffers: steady-state steps do not allocate. Nothing in them outlives
    /// a step (or, for the kept forces' plan, is rebuilt from the state).
    pub(crate) scratch: StepScratch,
    /// Time per stage, when profiling is on ([`ParticleSystem::set_profiling`]).
    pub(crate) profile: Option<Box<crate::profile::Profile>>,
}

/// The running state of a system, listed once: [`ParticleSystem::snapshot`],
/// [`ParticleSystem::restore`] and [`ParticleSystem::carry_over_from`] each take it apart
/// field by field with an exhaustive pattern, so a field added here fails to compile until all
/// three handle it. (Interactions keep their own state inside themselves, saved through
/// [`crate::Interaction::save_state`].)
#[derive(Clone, Debug)]
pub(crate) struct RunState {
    /// The particles, their columns and their ids.
    pub(crate) particles: Particles,
    /// Each emitter's random stream and counters.
    pub(crate) emitter_states: Vec<EmitterState>,
    /// One random stream per sub-emitter (its firing probability).
    pub(crate) sub_rngs: Vec<crate::rng::Stream>,
    /// Each fire's flames and stream.
    pub(crate) fire_states: Vec<crate::fire::FireState>,
    /// Sub-steps taken since time 0.
    pub(crate) substep_index: u64,
    /// Velocity Verlet's forces at the end of the last sub-step, kept for the next.
    pub(crate) verlet: crate::staged::VerletForces,
    /// Each emitter's particles parked while it is out of view (simulate when visible).
    pub(crate) parked: Vec<crate::particles::Parked>,
    /// Each trigger's state: inside or not, when it fired.
    pub(crate) triggers: Vec<crate::trigger::TriggerState>,
}

/// Buffers the step reuses (configuration and state are elsewhere).
#[derive(Clone, Debug, Default)]
pub(crate) struct StepScratch {
    /// The interactions' forces held over this sub-step, one per particle.
    pub(crate) interaction_forces: Vec<Vec3>,
    /// Buffers of whole-store integration.
    pub(crate) staged: crate::staged::StagedScratch,
    /// The store's edit count when an f64 store last took in its f32 view's edits.
    pub(crate) adopted_at: u64,
    pub(crate) fire_scratch: crate::fire::FireScratch,
    /// (index, frame) of every parent of an attached emitter, before integration.
    pub(crate) parent_frames: Vec<(usize, crate::emitter::Frame)>,
    /// Old and new frames of the parents, by id.
    pub(crate) moved: Vec<(u64, crate::emitter::Frame, crate::emitter::Frame)>,
    /// This step's sub-emitter firings.
    pub(crate) sub_emitter_firings: Vec<(usize, Vec3, Vec3, glam::Vec4)>,
    /// The forces active this step, sorted into the stages' groups.
    pub(crate) plan: ForcePlan,
    /// Each newborn's share of the step, seconds.
    pub(crate) newborn_dt: Vec<f32>,
    pub(crate) tile_out: Vec<TileOutput>,
    /// Each collider's poses at the start and end of the current step (`None`: still).
    pub(crate) collider_poses: Vec<Option<(crate::transform::Pose, crate::transform::Pose)>>,
    /// Entries of `tile_out` the last advance wrote.
    pub(crate) tiles_used: usize,
    pub(crate) dead: Vec<(usize, crate::events::DeathCause)>,
    /// Store indices of the particles one interaction removed this sub-step.
    pub(crate) interaction_killed: Vec<u32>,
    /// Per-chunk results of the parallel age scan.
    pub(crate) scan_out: Vec<Vec<(usize, crate::events::DeathCause)>>,
    pub(crate) sources: Vec<Vec3>,
    /// (emitter, newborns) of this sub-step, for emitters with spawn formulas.
    pub(crate) spawned: Vec<(u32, std::ops::Range<usize>)>,
    /// The formulas' values, block by block.
    pub(crate) formula_out: Vec<f32>,
    /// Emitters paused this sub-step (out of view), by index; empty when none can be.
    pub(crate) paused: Vec<bool>,
    /// The order emitters emit in: by priority under a budget, else by index.
    pub(crate) emit_order: Vec<usize>,
}

impl ParticleSystem {
    /// An empty system with these settings.
    #[must_use]
    pub fn new(settings: Settings) -> Self {
        let capacity = settings.capacity;
        let mut particles = Particles::with_capacity(capacity);
        if settings.precision == Precision::F64 {
            particles.enable_f64();
        }
        ParticleSystem {
            settings,
            emitters: Vec::new(),
            forces: Vec::new(),
            colliders: Vec::new(),
            kill_rules: Vec::new(),
            over_life: OverLife::default(),
            sub_emitters: Vec::new(),
            fires: Vec::new(),
            interactions: Vec::new(),
            view: None,
            triggers: Vec::new(),
            observer: None,
            trigger_baseline: None,
            interaction_energies: Vec::new(),
            profile: None,
            events: Events::default(),
            state: RunState {
                particles,
                emitter_states: Vec::new(),
                sub_rngs: Vec::new(),
                fire_states: Vec::new(),
                substep_index: 0,
                verlet: Default::default(),
                parked: Vec::new(),
                triggers: Vec::new(),
            },
            scratch: StepScratch {
                adopted_at: u64::MAX,
                newborn_dt: Vec::with_capacity(capacity),
                dead: Vec::with_capacity(capacity.min(1 << 16)),
                interaction_killed: Vec::new(),
                ..Default::default()
            },
        }
    }

    /// The particles.
    #[must_use]
    pub fn particles(&self) -> &Particles {
        &self.state.particles
    }

    /// The particles, for editing state in place (initial conditions, tools). Adding and
    /// removing go through [`Particles`] too.
    pub fn particles_mut(&mut self) -> &mut Particles {
        &mut self.state.particles
    }

    /// Adds one particle by hand; `None` when full.
    pub fn add_particle(&mut self, p: NewParticle) -> Option<ParticleId> {
        self.state.particles.push(p)
    }

    /// The events of the last call to `step`.
    #[must_use]
    pub fn events(&self) -> &Events {
        &self.events
    }

    /// The running state of emitter `index`, once it has run.
    #[must_use]
    pub fn emitter_state(&self, index: usize) -> Option<&EmitterState> {
        self.state.emitter_states.get(index)
    }

    /// Potential energy of the interactions (J) at the start of the last sub-step.
    #[must_use]
    pub fn interaction_energy(&self) -> f64 {
        self.interaction_energies.iter().sum()
    }

    /// The running state of fire `index`, once it has run.
    #[must_use]
    pub fn fire_state(&self, index: usize) -> Option<&crate::fire::FireState> {
        self.state.fire_states.get(index)
    }

    /// The length of one sub-step in f32, seconds (what the f32 columns advance by).
    #[must_use]
    pub fn substep_dt(&self) -> f32 {
        self.settings.dt as f32 / self.settings.substeps.max(1) as f32
    }

    /// The length of one sub-step, seconds: in f64 systems `dt / substeps` in f64, in f32
    /// systems [`ParticleSystem::substep_dt`].
    #[must_use]
    pub fn substep_dt64(&self) -> f64 {
        match self.settings.precision {
            Precision::F32 => self.substep_dt() as f64,
            Precision::F64 => self.settings.dt / self.settings.substeps.max(1) as f64,
        }
    }

    /// Simulation time, seconds: the sub-step count times the sub-step (no sum drifts).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.state.substep_index as f64 * self.substep_dt64()
    }

    /// Sub-steps taken since time 0.
    #[must_use]
    pub fn substeps_done(&self) -> u64 {
        self.state.substep_index
    }

    /// Simulation time at the start of sub-step `k`, as the f32 the columns use.
    pub(crate) fn time_of(&self, k: u64) -> f32 {
        (k as f64 * self.substep_dt64()) as f32
    }

    /// Total kinetic energy Σ ½·m·|v|², joules (f64 sum).
    #[must_use]
    pub fn kinetic_energy(&self) -> f64 {
        let p = &self.state.particles;
        if p.is_f64() {
            return (0..p.len())
                .map(|i| {
                    let (_, v, m) = p.state64(i);
                    0.5 * m * v.length_squared()
                })
                .sum();
        }
        p.velocities().iter().zip(p.masses()).map(|(v, &m)| 0.5 * m as f64 * v.length_squared() as f64).sum()
    }

    /// Total momentum Σ m·v, kg·m/s (f64 sum).
    #[must_use]
    pub fn momentum(&self) -> glam::DVec3 {
        let p = &self.state.particles;
        (0..p.len())
            .map(|i| {
                let (_, v, m) = p.state64(i);
                v * m
            })
            .sum()
    }

    /// The likely cause of a blow-up of the particle at `index`, with what to change.
    pub(crate) fn diagnose(&self, index: usize) -> String {
        let h = self.substep_dt();
        let m = self.state.particles.masses()[index];
        let size = self.state.particles.sizes()[index];
        let t = self.time() as f32;
        let mut worst: Option<(f32, &'static str)> = None;
        for f in self.forces.iter().filter(|f| f.active_at(t)) {
            if let Some(limit) = f.kind.stable_dt(m, size)
                && h > limit
                && worst.is_none_or(|(l, _)| limit < l)
            {
                worst = Some((limit, f.kind.name()));
            }
        }
        if let Some((limit, name)) = worst {
            return format!(
                "the time step Δt = {h} s is above the stability limit {limit:.3e} s of the {name} for a particle of mass {m} kg \
                 (integrator {}); lower dt or raise substeps",
                self.settings.integrator.name()
            );
        }
        let oscillating = self.forces.iter().find(|f| f.kind.oscillates());
        if let (Integrator::Euler, Some(f)) = (self.settings.integrator, oscillating) {
            return format!(
                "explicit Euler gains energy on every cycle of oscillating or orbiting motion (here the {}); \
                 use symplectic-euler, velocity-verlet or rk4, or lower dt",
                f.kind.name()
            );
        }
        if let Some(cause) = self.forces.iter().find_map(|f| f.kind.blow_up_cause(h)) {
            return cause;
        }
        // The forces between particles on this one, when they are what grew: name them.
        if let Some(f) = self.scratch.interaction_forces.get(index).copied()
            && !self.interactions.is_empty()
            && (!f.is_finite() || f.length() > 1e6 * m.max(1e-30))
        {
            let names: Vec<String> = self.interactions.iter().map(|i| i.describe()).collect();
            let size = if f.is_finite() { format!("{:.3e} N", f.length()) } else { "a non-finite value".into() };
            return format!(
                "the forces between particles ({}) on this particle grew to {size} with Δt = {h} s: particles came \
                 too close or moved too far in one step; lower dt or raise substeps (a pair law: raise its softening; \
                 springs: implicit = true)",
                names.join("; ")
            );
        }
        format!("forces too strong for the time step Δt = {h} s; lower dt or raise substeps")
    }
}
