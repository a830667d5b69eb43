//! Kinematic chains (lecture 002's robot arm): joints that turn about their axes by keyframed
//! angles, each followed by a fixed offset to the next,
//! Q = B·R₁(θ₁)·T₁·R₂(θ₂)·T₂·…·Rₙ(θₙ)·Tₙ·P,
//! with B the chain's base placement.
//!
//! Emitters, props and colliders ride on a link ([`ChainLink`] in their
//! [`crate::AnimatedTransform`]). Their velocity comes from the chain itself, not from
//! differencing positions: a point p on link k moves at
//! v = v_B + Σ_{j ≤ k} ω_j × (p − o_j), with ω_j = θ̇_j·a_j the j-th joint's angular velocity
//! about its world axis a_j through its world position o_j and θ̇_j the slope of its angle curve.
//! A particle an emitter on the tip throws inherits exactly dQ/dt.

use crate::curve::Curve;
use crate::transform::{AnimatedTransform, Pose};
use glam::{Quat, Vec3};
use std::sync::Arc;

/// One joint of a [`Chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The axis it turns about, in the frame of the link before it (unit length).
    pub axis: Vec3,
    /// Its angle over time, radians (counter-clockwise about `axis`).
    pub angle: Curve<f32>,
    /// The offset from this joint to the next (or to the tip), metres, in this joint's turned
    /// frame: the length and direction of the link it carries.
    pub offset: Vec3,
}

/// A kinematic chain: a base placement and joints from the base outwards.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chain {
    /// Where the base sits and how it moves: its translation's velocity is carried into the
    /// links', its own angular velocity is not (scene files refuse a keyed base rotation; turn
    /// a chain with a joint). Default the world origin.
    pub base: AnimatedTransform,
    /// The joints, from the base out.
    pub joints: Vec<Joint>,
}

/// One link's frame at an instant: its pose (origin at the link's joint; the tip's at the end of
/// the last offset) and its angular velocity (rad/s, world axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkFrame {
    /// The frame: translation, rotation, the velocity of its origin.
    pub pose: Pose,
    /// Its angular velocity.
    pub omega: Vec3,
}

impl Chain {
    /// The frame of link `k` at time `t` (s): for `k` below the number of joints, the frame of
    /// joint `k` after it turns (origin at the joint); for `k` equal to it, the tip. Larger `k`
    /// are the tip too.
    #[must_use]
    pub fn link(&self, t: f32, k: usize) -> LinkFrame {
        let base = self.base.pose(t);
        let n = self.joints.len();
        let k = k.min(n);
        let (mut rotation, mut origin) = (base.rotation, base.translation);
        // v(p) = v_B + Σ ω_j × (p − o_j) = v_B + W × p − C, W = Σ ω_j, C = Σ ω_j × o_j.
        let (mut w_sum, mut c_sum) = (Vec3::ZERO, Vec3::ZERO);
        for (j, joint) in self.joints.iter().enumerate().take((k + 1).min(n)) {
            let w = (rotation * joint.axis) * joint.angle.slope(t).unwrap_or(0.0);
            w_sum += w;
            c_sum += w.cross(origin);
            rotation = (rotation * Quat::from_axis_angle(joint.axis, joint.angle.eval(t))).normalize();
            if j < k {
                origin += rotation * (joint.offset * base.scale);
            }
        }
        let velocity = base.velocity + w_sum.cross(origin) - c_sum;
        LinkFrame { pose: Pose { translation: origin, rotation, scale: base.scale, velocity }, omega: w_sum }
    }
}

/// A placement on a chain's link: an [`AnimatedTransform`]'s own curves are then in the link's
/// frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainLink {
    /// The chain.
    pub chain: Arc<Chain>,
    /// Which link: 0 the first joint's, the number of joints the tip ([`Chain::link`]).
    pub link: usize,
    /// Added to the rider's time to give the chain's (simulation) time: an emitter's `start`,
    /// whose transform runs on its own clock. Default 0.
    pub time_offset: f32,
}
