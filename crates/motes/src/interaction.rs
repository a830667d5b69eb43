//! Forces between particles, computed once per sub-step over the whole store by code outside
//! the core (springs, pairwise laws, n-body gravity: the `motes-interact` crate).
//!
//! The stage runs after emission and before integration: each interaction adds its forces into
//! one column, and the tiles add that column to every force evaluation of the step (it is held
//! constant over the step, which makes symplectic Euler — the default — a proper symplectic
//! integrator for these forces; multi-stage integrators see them at the step's start). After the
//! step each interaction may constrain the particles (pins) and change itself (tearing).
//!
//! This is a trait object called once per step, never per particle.

use crate::particles::Particles;
use glam::Vec3;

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
}

/// A force between particles.
pub trait Interaction: Send + Sync + std::fmt::Debug {
    /// Adds the forces (N) of the sub-step `step` on the particles of `p` into `force` (one
    /// entry per particle, in store order). Returns the potential energy (J) if it has one.
    fn forces(&mut self, p: &Particles, step: &SubStep, force: &mut [Vec3]) -> Option<f64>;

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

    /// After the sub-step: constrain positions and velocities (pinned particles), break
    /// springs. Default nothing.
    fn constrain(&mut self, _pos: &mut [Vec3], _vel: &mut [Vec3], _ids: &[u64]) {}

    /// A boxed copy (systems are `Clone`).
    fn clone_box(&self) -> Box<dyn Interaction>;
}

impl Clone for Box<dyn Interaction> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}
