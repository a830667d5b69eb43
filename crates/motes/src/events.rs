//! Per-step event buffers: collisions, births and deaths, read by the caller after the step.
//!
//! No callback runs inside the step; sub-emitters, statistics and tools read these lists.

use crate::particles::ParticleId;
use glam::Vec3;

/// A particle hit a collider.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionEvent {
    /// The particle.
    pub id: ParticleId,
    /// Its tag (emitter index).
    pub tag: u32,
    /// Index of the collider in the system's list.
    pub collider: u32,
    /// Seconds from the start of the step to the impact.
    pub time: f32,
    /// Point of impact, metres.
    pub point: Vec3,
    /// Surface normal at the impact, pointing into free space.
    pub normal: Vec3,
    /// Speed into the surface just before the impact, m/s (≥ 0).
    pub normal_speed: f32,
}

/// Why a particle died.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeathCause {
    /// Its age passed its lifetime.
    Age,
    /// A kill rule (index into the system's list) removed it.
    Rule(u32),
    /// It touched a collider (index) that kills on contact.
    Collider(u32),
    /// The scene's particle budget shed it to make room for a more important emitter.
    Budget,
    /// A trigger (index into the system's list) killed it.
    Trigger(u32),
    /// An interaction (index into the system's list) removed it: a venation walker that
    /// merged into another or reached the stem.
    Interaction(u32),
}

/// A particle died.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeathEvent {
    /// The particle.
    pub id: ParticleId,
    /// Its tag (emitter index).
    pub tag: u32,
    /// Simulation time of death, seconds.
    pub time: f32,
    /// Where it died, metres.
    pub position: Vec3,
    /// Its velocity then, m/s.
    pub velocity: Vec3,
    /// Its colour then (linear RGBA).
    pub color: glam::Vec4,
    /// Why.
    pub cause: DeathCause,
}

/// A particle was born.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BirthEvent {
    /// The particle.
    pub id: ParticleId,
    /// The emitter that made it.
    pub emitter: u32,
    /// Where it was born, metres.
    pub position: Vec3,
    /// Its initial velocity, m/s.
    pub velocity: Vec3,
    /// Its birth colour (linear RGBA).
    pub color: glam::Vec4,
}

/// Everything that happened in the last call to `step` (all its sub-steps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Events {
    /// Collisions, in a fixed order (by tile, then particle, then time).
    pub collisions: Vec<CollisionEvent>,
    /// Deaths.
    pub deaths: Vec<DeathEvent>,
    /// Births, in birth order.
    pub births: Vec<BirthEvent>,
}

impl Events {
    /// Empties the buffers, keeping their memory.
    pub fn clear(&mut self) {
        self.collisions.clear();
        self.deaths.clear();
        self.births.clear();
    }
}
