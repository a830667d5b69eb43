//! Sub-emitters: an emitter fired by another emitter's particles — when they are born, when
//! they die, when they collide, or periodically while they live (fireworks: rocket → burst →
//! crackle). Triggers come from the step's event buffers after the per-particle stages, so no
//! callback runs in the hot loop; nesting is as deep as the chain of emitters.

/// What fires a sub-emitter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Trigger {
    /// A parent particle is born.
    Birth,
    /// A parent particle dies (of age, a kill rule or a killing collider).
    Death,
    /// A parent particle hits a collider.
    Collision,
    /// Every `interval` seconds of a parent particle's life.
    Periodic {
        /// Seconds between firings.
        interval: f32,
    },
}

/// Fires the emitter `child` from the particles of the emitter `parent`.
///
/// The new particles follow the child emitter's description (shape about the trigger point,
/// direction, distributions, over-life); the child's own rate and bursts still apply on their
/// own and are usually zero. They are born at the end of the step in which the trigger happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubEmitter {
    /// Index of the emitter whose particles trigger it.
    pub parent: u32,
    /// Index of the emitter that describes the new particles (their tag).
    pub child: u32,
    /// When it fires. Default [`Trigger::Death`].
    pub trigger: Trigger,
    /// Particles per firing. Default 10.
    pub count: u32,
    /// Probability in [0, 1] that a trigger fires. Default 1.
    pub probability: f32,
    /// Fraction of the parent's velocity the new particles inherit. Default 0.
    pub inherit_velocity: f32,
    /// Give the new particles the parent's colour. Default false.
    pub inherit_color: bool,
}

impl Default for SubEmitter {
    fn default() -> Self {
        SubEmitter {
            parent: 0,
            child: 1,
            trigger: Trigger::Death,
            count: 10,
            probability: 1.0,
            inherit_velocity: 0.0,
            inherit_color: false,
        }
    }
}
