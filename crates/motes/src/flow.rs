//! Flow fields: first-order motion x' = g(x, t) (lecture 002).
//!
//! A flow field sets a particle's velocity rather than pushing it: with `strength = 1` the
//! position follows dx/dt = g(x, t) exactly and forces no longer change the velocity; smaller
//! strengths blend the particle's own motion with the field's.

use crate::animate::{Domain, Param, ParamMut};
use crate::curl_noise::CurlNoise;
use glam::Vec3;

/// The velocity field g(x, t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field {
    /// g = `velocity` everywhere (m/s).
    Uniform {
        /// Velocity in m/s.
        velocity: Vec3,
    },
    /// Rigid rotation about the line through `center` along `axis`: g = ω·axis × (x − center).
    Rotation {
        /// A point on the axis, metres.
        center: Vec3,
        /// Axis direction (normalised when used).
        axis: Vec3,
        /// Angular speed ω in rad/s.
        angular_speed: f32,
    },
    /// A point source (negative: sink) of `rate` m³/s: g = rate·(x − c)/(4π|x − c|³).
    Source {
        /// Centre in metres.
        center: Vec3,
        /// Volume rate in m³/s.
        rate: f32,
    },
    /// A divergence-free noise field (the curl noise's acceleration read as a velocity, m/s).
    Noise(CurlNoise),
}

/// A flow field and how strongly it overrides the particles' own velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowField {
    /// The field.
    pub field: Field,
    /// Blend in [0, 1]: 1 sets velocity to the field, 0 does nothing. Default 1.
    pub strength: f32,
}

impl Field {
    /// g(x, t) in m/s.
    #[must_use]
    pub fn velocity_at(&self, x: Vec3, t: f32) -> Vec3 {
        match *self {
            Field::Uniform { velocity } => velocity,
            Field::Rotation { center, axis, angular_speed } => {
                axis.normalize_or(Vec3::Y).cross(x - center) * angular_speed
            }
            Field::Source { center, rate } => {
                let d = x - center;
                let r2 = d.length_squared().max(1e-12);
                d * (rate / (4.0 * std::f32::consts::PI * r2 * r2.sqrt()))
            }
            Field::Noise(n) => n.acceleration_at(x, t),
        }
    }
}

impl FlowField {
    /// Blends the field into the derivative: dx ← (1−s)·dx + s·g, dv ← (1−s)·dv.
    pub fn apply(&self, t: f32, pos: &[Vec3], dx: &mut [Vec3], dv: &mut [Vec3]) {
        let s = self.strength.clamp(0.0, 1.0);
        for ((d, a), x) in dx.iter_mut().zip(dv.iter_mut()).zip(pos) {
            *d = *d * (1.0 - s) + self.field.velocity_at(*x, t) * s;
            *a *= 1.0 - s;
        }
    }

    /// Blends the stored velocities towards the field at the end of the step.
    pub fn set_velocities(&self, t: f32, pos: &[Vec3], vel: &mut [Vec3]) {
        let s = self.strength.clamp(0.0, 1.0);
        for (v, x) in vel.iter_mut().zip(pos) {
            *v = *v * (1.0 - s) + self.field.velocity_at(*x, t) * s;
        }
    }
}

impl crate::force::ForceLaw for FlowField {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[Param::number("strength", Domain::Any)];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "strength" => ParamMut::Number(&mut self.strength),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Kinematic
    }

    fn reads_velocity(&self) -> bool {
        true
    }

    fn move_field(&self, t: f32, pos: &[Vec3], dx: &mut [Vec3], dv: &mut [Vec3]) {
        self.apply(t, pos, dx, dv);
    }

    /// After integration the velocities are set to the flow's at the step's end.
    fn modifies_velocities(&self) -> bool {
        true
    }

    fn modify_velocities<D: crate::StepSize>(&self, t1: f32, _dt: D, _id: &[u64], pos: &[Vec3], vel: &mut [Vec3]) {
        self.set_velocities(t1, pos, vel);
    }
}
