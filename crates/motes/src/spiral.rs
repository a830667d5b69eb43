//! The spiral of lecture 000: each particle's velocity turns by θ = σ·Δt about an axis, σ and
//! the axis varying randomly per particle (snow, smoke).
//!
//! The per-particle variation is a pure function of the particle id, so the spiral needs no
//! column of its own and gives the same result whatever the thread count.

use crate::animate::{Domain, Param, ParamMut};
use crate::rng::hash_unit;
use glam::{Quat, Vec3};

/// Turns velocities about per-particle axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spiral {
    /// Mean axis (normalised when used). Default +Y.
    pub axis: Vec3,
    /// Mean turning rate σ in rad/s. Default 2.
    pub rate: f32,
    /// Relative variation of σ: each particle's rate is σ·(1 + u·rate_variation), u ∈ [−1, 1].
    /// Default 0.5.
    pub rate_variation: f32,
    /// How far each particle's axis may tilt from the mean, radians. Default 0.3.
    pub axis_variation: f32,
}

impl Default for Spiral {
    fn default() -> Self {
        Spiral { axis: Vec3::Y, rate: 2.0, rate_variation: 0.5, axis_variation: 0.3 }
    }
}

impl Spiral {
    /// The turning rate (rad/s) and axis of the particle with id `id`.
    #[must_use]
    pub fn of_particle(&self, id: u64) -> (f32, Vec3) {
        let u = 2.0 * hash_unit(id, 0x51_u64) - 1.0;
        let rate = self.rate * (1.0 + u * self.rate_variation);
        let axis = self.axis.normalize_or(Vec3::Y);
        if self.axis_variation == 0.0 {
            return (rate, axis);
        }
        let tilt = self.axis_variation * hash_unit(id, 0x52_u64);
        let phi = std::f32::consts::TAU * hash_unit(id, 0x53_u64);
        let (a, b) = axis.any_orthonormal_pair();
        let tilted = axis * tilt.cos() + (a * phi.cos() + b * phi.sin()) * tilt.sin();
        (rate, tilted.normalize_or(axis))
    }

    /// Turns each velocity by its particle's σ·dt about its axis.
    pub fn apply(&self, dt: impl crate::integrator::StepSize, id: &[u64], vel: &mut [Vec3]) {
        for (i, (v, &pid)) in vel.iter_mut().zip(id).enumerate() {
            let (rate, axis) = self.of_particle(pid);
            *v = Quat::from_axis_angle(axis, rate * dt.at(i)) * *v;
        }
    }
}

impl crate::force::ForceLaw for Spiral {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::direction("axis"),
            Param::number("rate", Domain::Any),
            Param::number("rate_variation", Domain::NonNegative),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "axis" => ParamMut::Direction(&mut self.axis),
            "rate" => ParamMut::Number(&mut self.rate),
            "rate_variation" => ParamMut::Number(&mut self.rate_variation),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::VelocityModifier
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn modify_velocities<D: crate::StepSize>(&self, _t1: f32, dt: D, id: &[u64], _pos: &[Vec3], vel: &mut [Vec3]) {
        self.apply(dt, id, vel);
    }
}
