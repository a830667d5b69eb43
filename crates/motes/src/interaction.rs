//! Forces between particles, computed over the whole store by code outside the core (springs,
//! pairwise laws, n-body gravity: the `motes-interact` crate).
//!
//! Interactions are forces like the others: the integrator evaluates them at every derivative
//! evaluation of a step, at the stage's positions and velocities, so Heun is second order and
//! RK4 fourth order with springs, pair laws and gravity, and velocity Verlet kicks with the
//! force at the step's new positions (which it keeps for the next step's first half-kick: one
//! evaluation per step, as LAMMPS does). The one-evaluation schemes (Euler, the lecture's
//! midpoint, symplectic Euler) see them once, at the step's start. An interaction that is a
//! solve over the whole step rather than a force ([`Interaction::held`]: backward Euler for a
//! spring network) is evaluated once at the step's start and held through its stages.
//! After the step each interaction may constrain the particles (pins, periodic wraps) and change
//! itself (tearing).
//!
//! This is a trait object called once per evaluation over the whole store, never per particle.

use crate::particles::Particles;
use glam::{DVec3, Vec3};

/// What an interaction is told of the sub-step it computes forces for.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SubStep {
    /// Simulation time at its start, seconds.
    pub t: f32,
    /// Its length, seconds (an implicit interaction solves over it and adds the force m·Δv/h
    /// that gives its velocity change).
    pub h: f32,
    /// The uniform acceleration the system's forces give every particle this sub-step
    /// (gravity), m/s²: an implicit interaction takes it into its solve, as the velocity the
    /// integrator will add. Other forces stay unseen by the interaction.
    pub uniform: Vec3,
    /// Sub-steps since time 0 (this one's number): restored with the rest of the state by a
    /// checkpoint, so a schedule keyed to it continues the same after a resume.
    pub index: u64,
    /// Which evaluation of the sub-step this is: 0 at its start (or, under velocity Verlet, at
    /// the previous sub-step's end, which is the same state), then one more per stage of a
    /// multi-stage integrator, whose positions and velocities are those of the stage.
    pub stage: u32,
}

/// A force between particles.
pub trait Interaction: Send + Sync + std::fmt::Debug {
    /// Adds the forces (N) on the particles of `p`, at their present positions and velocities
    /// (a stage of the sub-step `step`), into `force` (one entry per particle, in store order).
    /// Returns the potential energy (J) if it has one.
    fn forces(&mut self, p: &Particles, step: &SubStep, force: &mut [Vec3]) -> Option<f64>;

    /// The same forces in f64 (N), at the f64 state of a double-precision system
    /// ([`Particles::positions64`]), added into `force`. Default: [`Interaction::forces`]
    /// widened (it allocates a buffer; the interactions of `motes-interact` compute in f64).
    fn forces64(&mut self, p: &Particles, step: &SubStep, force: &mut [DVec3]) -> Option<f64> {
        let mut narrow = vec![Vec3::ZERO; force.len()];
        let e = self.forces(p, step, &mut narrow);
        for (f, g) in force.iter_mut().zip(narrow) {
            *f += g.as_dvec3();
        }
        e
    }

    /// True if, in a double-precision system, [`Interaction::forces64`] reads the f32 view
    /// ([`Particles::positions`], [`Particles::velocities`]) rather than the f64 state
    /// ([`Particles::positions64`]): the system then refreshes the view at every stage first.
    /// Default true (the default `forces64` calls `forces`, which reads the view).
    fn reads_f32_view(&self) -> bool {
        true
    }

    /// True for an interaction that is a solve over the whole sub-step, not a force of the
    /// present state (backward Euler for a spring network hands over m·Δv/h): it is evaluated
    /// once, at the sub-step's start, and held through the integrator's stages. Default false.
    fn held(&self) -> bool {
        false
    }

    /// True if the forces depend on the velocities (damped springs, air drag). Velocity
    /// Verlet reuses the forces at the end of a step as the next step's only when no force of
    /// the system reads velocities (its end-of-step velocities are half a kick behind).
    /// Default true, the safe answer.
    fn reads_velocity(&self) -> bool {
        true
    }

    /// The potential energy (J) at the particles' present positions in `p`, for diagnostics
    /// ([`crate::ParticleSystem::diagnostics`]), which may call it between steps at about the
    /// cost of one force evaluation. Default `None`: the diagnostics then take what
    /// [`Interaction::forces`] returned at the last step's start.
    fn potential(&mut self, _p: &Particles) -> Option<f64> {
        None
    }

    /// At the end of the sub-step `step`, after the constraints and the removal of particles
    /// killed by contact (before sub-emitters and fires add theirs): an order the interaction
    /// wants the store in (new index k holds the particle now at `order[k]`), which the system
    /// applies to every column through [`crate::Particles::permute`]. The interactions are
    /// asked in order and the first answer is taken (at most one reorder per sub-step). Ids
    /// are unchanged, so state kept by id survives; state kept by store index does not survive
    /// any interaction's reorder. To keep checkpoints exact, ask on a schedule of
    /// [`SubStep::index`] and the store alone, never on history that a checkpoint does not
    /// hold. A pairwise law asks for cell order about as often as its list needs rebuilding.
    /// Default `None`.
    fn reorder(&mut self, _p: &Particles, _step: &SubStep) -> Option<&[u32]> {
        None
    }

    /// Told the time at the end of the sub-step (seconds) just before [`Interaction::constrain`]
    /// is called, for constraints that are functions of time (closed-form motion). Default
    /// nothing.
    fn end_of_substep(&mut self, _t1: f32) {}

    /// After the sub-step: constrain positions and velocities (pinned particles, periodic
    /// wraps), break springs. Returns true if it changed what the system's forces would be at
    /// the particles' state (a pin moved a particle, a spring tore), false if not (nothing
    /// happened, or a periodic wrap that leaves every minimum-image distance as it was).
    /// Default: nothing, false.
    fn constrain(&mut self, _pos: &mut [Vec3], _vel: &mut [Vec3], _ids: &[u64]) -> bool {
        false
    }

    /// After [`Interaction::constrain`]: the store indices (in this sub-step's order) of the
    /// particles the interaction removes, appended to `out` (a venation walker that merged into
    /// another or reached the stem). The system removes them, recording each death with cause
    /// [`crate::DeathCause::Interaction`]. Default none.
    fn killed(&mut self, _out: &mut Vec<u32>) {}

    /// After the sub-step: a fault that must stop the run, in words with what to change (a
    /// growing network past its memory bound). The step then returns a
    /// [`crate::BlowUp`] with it as the cause. Default none.
    fn fault(&self) -> Option<String> {
        None
    }

    /// The branching network of paths the interaction has grown (leaf veins, a tree's
    /// branches), for the renderer and exports. Default none.
    fn network(&self) -> Option<&crate::network::Network> {
        None
    }

    /// One line for `motes info`: what it is, its parameters, and what one evaluation costs.
    /// Default: the type's name.
    fn describe(&self) -> String {
        std::any::type_name::<Self>().rsplit("::").next().unwrap_or("interaction").to_string()
    }

    /// [`Interaction::constrain`] on the f64 state of a double-precision system, called
    /// instead of it: `Some(changed forces)`. Default `None`: there is no f64 version, and the
    /// system calls [`Interaction::constrain`] on a fresh f32 view and takes what it writes
    /// into the f64 state (fine for pins, which set values; a periodic wrap should be done here,
    /// exactly).
    fn constrain64(&mut self, _pos: &mut [DVec3], _vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        None
    }

    /// The virial Σ over pairs of r_ij·F_ij (J) at the present positions, for the pressure
    /// ([`crate::Diagnostics::pressure`]). Default `None`: not a pair law.
    fn virial(&mut self, _p: &Particles) -> Option<f64> {
        None
    }

    /// The volume of the periodic box it works in (m³), if it has one. Default `None`.
    fn periodic_volume(&self) -> Option<f64> {
        None
    }

    /// True if its forces sum to zero (Newton's third law, nothing pinned): a system of such
    /// interactions alone conserves momentum and has 3N − 3 degrees of freedom. Default false.
    fn conserves_momentum(&self) -> bool {
        false
    }

    /// The interaction's own running state that its forces depend on (a neighbour list, torn
    /// springs, a solver's warm start), as bytes only it reads: checkpoints hold it so that a
    /// resumed run is bit-identical. Default: none.
    fn save_state(&self) -> Vec<u8> {
        Vec::new()
    }

    /// Restores what [`Interaction::save_state`] gave. Default: accepts no state.
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes.is_empty() { Ok(()) } else { Err("this interaction keeps no state".into()) }
    }

    /// The interaction as [`std::any::Any`], for callers that know its type and want to read
    /// it (a neighbour list's statistics, how many springs are left). Default none.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }

    /// A boxed copy (systems are `Clone`).
    fn clone_box(&self) -> Box<dyn Interaction>;
}

impl Clone for Box<dyn Interaction> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
