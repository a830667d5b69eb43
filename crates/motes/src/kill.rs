//! Kill rules besides old age: entering or leaving a region, straying from the source.

use glam::Vec3;

/// A region of space, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Region {
    /// The axis-aligned box between two corners.
    Box {
        /// Minimum corner.
        min: Vec3,
        /// Maximum corner.
        max: Vec3,
    },
    /// The ball about `center`.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: f32,
    },
}

impl Region {
    /// True if `p` lies in the region (boundary included).
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        match *self {
            Region::Box { min, max } => p.cmpge(min).all() && p.cmple(max).all(),
            Region::Sphere { center, radius } => (p - center).length_squared() <= radius * radius,
        }
    }
}

/// A rule that removes particles at the start of a step, for the particles of its scope. Old
/// age (age > lifetime) always applies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KillRule {
    /// When a particle dies.
    pub when: KillWhen,
    /// The particles it acts on. Default all.
    pub scope: crate::Scope,
}

impl From<KillWhen> for KillRule {
    fn from(when: KillWhen) -> Self {
        KillRule { when, scope: crate::Scope::All }
    }
}

/// The condition of a [`KillRule`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KillWhen {
    /// Kill particles inside the region.
    Enter(Region),
    /// Kill particles outside the region.
    Leave(Region),
    /// Kill emitted particles farther than `max` metres from their emitter's current origin.
    DistanceFromSource {
        /// Distance in metres.
        max: f32,
    },
}
