//! A speed limit (Unity's Limit Velocity over Lifetime): particles faster than a limit are
//! slowed towards it after each step's integration.

use crate::animate::{Domain, Param, ParamMut};
use glam::Vec3;

/// Speeds above `max` (m/s) lose their excess at `rate` (1/s): the excess s − max decays as
/// e^(−rate·Δt) over a step of Δt, so the slowing does not depend on the step; an infinite
/// rate (the default) clamps the speed to `max` at once. Directions are kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedLimit {
    /// The limit, m/s. Default 5.
    pub max: f32,
    /// How fast the excess decays, 1/s; infinite: a hard clamp. Default infinite.
    pub rate: f32,
}

impl Default for SpeedLimit {
    fn default() -> Self {
        SpeedLimit { max: 5.0, rate: f32::INFINITY }
    }
}

impl SpeedLimit {
    /// Slows the velocities `vel` after a step of `dt(i)` seconds each.
    pub fn apply(&self, dt: impl Fn(usize) -> f32, vel: &mut [Vec3]) {
        for (i, v) in vel.iter_mut().enumerate() {
            let s = v.length();
            if s > self.max {
                let keep = if self.rate.is_finite() { (-self.rate * dt(i)).exp() } else { 0.0 };
                *v *= (self.max + (s - self.max) * keep) / s;
            }
        }
    }
}

impl crate::force::ForceLaw for SpeedLimit {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] =
            &[Param::number("max", Domain::NonNegative), Param::number("rate", Domain::NonNegative)];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "max" => ParamMut::Number(&mut self.max),
            "rate" => ParamMut::Number(&mut self.rate),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::VelocityModifier
    }

    fn reads_velocity(&self) -> bool {
        true
    }

    fn modify_velocities<D: crate::StepSize>(&self, _t1: f32, dt: D, _id: &[u64], _pos: &[Vec3], vel: &mut [Vec3]) {
        self.apply(|i| dt.at(i), vel);
    }
}
