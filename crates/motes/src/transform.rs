//! Animated rigid transforms for emitters and colliders: translation, rotation and uniform
//! scale, each a keyframed [`Curve`] over the owner's time.

use crate::curve::Curve;
use glam::{Quat, Vec3};

/// A transform whose parts are curves over time (seconds). Default: identity, not animated.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimatedTransform {
    /// Translation in metres.
    pub translation: Curve<Vec3>,
    /// Rotation (unit quaternion), interpolated spherically.
    pub rotation: Curve<Quat>,
    /// Uniform scale factor. Default 1.
    pub scale: Curve<f32>,
    /// The chain link the curves above are relative to ([`crate::chain`]); its motion adds its
    /// velocity, ω × r terms included. Default none (the world).
    pub on: Option<crate::chain::ChainLink>,
}

impl Default for AnimatedTransform {
    fn default() -> Self {
        AnimatedTransform {
            translation: Curve::Constant(Vec3::ZERO),
            rotation: Curve::Constant(Quat::IDENTITY),
            scale: Curve::Constant(1.0),
            on: None,
        }
    }
}

/// A transform at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Translation in metres.
    pub translation: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Uniform scale.
    pub scale: f32,
    /// Velocity of the origin in m/s (slope of the translation curve).
    pub velocity: Vec3,
}

impl Pose {
    /// A local point in world space.
    #[must_use]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.translation + self.rotation * (p * self.scale)
    }
    /// A local direction in world space (rotated, not scaled).
    #[must_use]
    pub fn direction(&self, d: Vec3) -> Vec3 {
        self.rotation * d
    }

    /// The world box `(min, max)` holding the local box `[lo, hi]` under this pose.
    #[must_use]
    pub fn bounds_of(&self, lo: Vec3, hi: Vec3) -> (Vec3, Vec3) {
        let (mut a, mut b) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
        for k in 0..8 {
            let c = Vec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let w = self.point(c);
            a = a.min(w);
            b = b.max(w);
        }
        (a, b)
    }

    /// A world point in the local frame (the inverse of [`Pose::point`]).
    #[must_use]
    pub fn to_local(&self, p: Vec3) -> Vec3 {
        (self.rotation.inverse() * (p - self.translation)) / self.scale
    }

    /// The pose a fraction `s` of the way to `other`: translation and scale linear, rotation
    /// spherical, velocity the mean over the interval.
    #[must_use]
    pub fn lerp(&self, other: &Pose, s: f32) -> Pose {
        Pose {
            translation: self.translation.lerp(other.translation, s),
            rotation: self.rotation.slerp(other.rotation, s),
            scale: self.scale + (other.scale - self.scale) * s,
            velocity: self.velocity,
        }
    }
}

impl AnimatedTransform {
    /// A fixed transform at `translation`.
    #[must_use]
    pub fn at(translation: Vec3) -> Self {
        AnimatedTransform { translation: Curve::Constant(translation), ..Default::default() }
    }

    /// The pose at time `t` (seconds).
    #[must_use]
    pub fn pose(&self, t: f32) -> Pose {
        let local = Pose {
            translation: self.translation.eval(t),
            rotation: self.rotation.eval(t).normalize(),
            scale: self.scale.eval(t),
            velocity: self.translation.derivative(t),
        };
        let Some(on) = &self.on else { return local };
        let link = on.chain.link(t + on.time_offset, on.link);
        let (lp, translation) = (link.pose, link.pose.point(local.translation));
        Pose {
            translation,
            rotation: (lp.rotation * local.rotation).normalize(),
            scale: lp.scale * local.scale,
            velocity: lp.velocity
                + link.omega.cross(translation - lp.translation)
                + lp.rotation * (local.velocity * lp.scale),
        }
    }

    /// True if the pose never changes: constant curves and no chain.
    #[must_use]
    pub fn is_still(&self) -> bool {
        self.on.is_none() && self.translation.is_constant() && self.rotation.is_constant() && self.scale.is_constant()
    }
}
