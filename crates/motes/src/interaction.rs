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

/// A force between particles.
pub trait Interaction: Send + Sync + std::fmt::Debug {
    /// Adds this sub-step's forces (N) on the particles of `p` into `force` (one entry per
    /// particle, in store order), at simulation time `t` (s). Returns the potential energy (J)
    /// if it has one.
    fn forces(&mut self, p: &Particles, t: f32, force: &mut [Vec3]) -> Option<f64>;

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
