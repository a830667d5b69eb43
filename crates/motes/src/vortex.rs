//! The vortex of lecture 000: particles rotate about an axis R at an angle rate a·f(r).
//!
//! The lecture rotates each particle by θ = a·f(r) per frame; motes takes the continuous form,
//! an angular velocity a·f(r) about the axis added to dx/dt, so the motion does not depend on
//! the step size and every integrator handles it.

use crate::animate::{Domain, Param, ParamMut};
use glam::Vec3;

/// How the vortex weakens with distance r from its axis (r measured in units of the radius).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Falloff {
    /// f(r) = 1/r^α (r clamped to at least 1e-3 so the axis stays finite).
    Power {
        /// Exponent α. Default 1.
        alpha: f32,
    },
    /// f(r) = (r⁴ − 2r² + 1)/(1 + d·r²) for r ≤ 1, else 0.
    Polynomial {
        /// Shape parameter d ≥ 0. Default 0.
        d: f32,
    },
}

/// A vortex about the line through `center` along `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vortex {
    /// A point on the axis, metres. Default origin.
    pub center: Vec3,
    /// Axis direction (normalised when used); rotation is counter-clockwise about it. Default +Y.
    pub axis: Vec3,
    /// Angular speed a at r = 1, rad/s. Default 1.
    pub strength: f32,
    /// Distance in metres that counts as r = 1. Default 1.
    pub radius: f32,
    /// The falloff f. Default `Polynomial { d: 0 }`.
    pub falloff: Falloff,
}

impl Default for Vortex {
    fn default() -> Self {
        Vortex {
            center: Vec3::ZERO,
            axis: Vec3::Y,
            strength: 1.0,
            radius: 1.0,
            falloff: Falloff::Polynomial { d: 0.0 },
        }
    }
}

impl Vortex {
    /// f(r) for r in units of the radius.
    #[must_use]
    pub fn falloff_at(&self, r: f32) -> f32 {
        match self.falloff {
            Falloff::Power { alpha } => r.max(1e-3).powf(-alpha),
            Falloff::Polynomial { d } => {
                if r > 1.0 {
                    0.0
                } else {
                    let r2 = r * r;
                    (r2 * r2 - 2.0 * r2 + 1.0) / (1.0 + d * r2)
                }
            }
        }
    }

    /// The vortex's velocity at `x`, m/s: ω(r)·(axis × (x − center)).
    #[must_use]
    pub fn velocity_at(&self, x: Vec3) -> Vec3 {
        let axis = self.axis.normalize_or(Vec3::Y);
        let d = x - self.center;
        let radial = d - axis * d.dot(axis);
        let r = radial.length() / self.radius.max(1e-12);
        axis.cross(radial) * (self.strength * self.falloff_at(r))
    }

    /// Adds the vortex velocity into `dx` (the position derivative).
    pub fn apply(&self, pos: &[Vec3], dx: &mut [Vec3]) {
        for (d, x) in dx.iter_mut().zip(pos) {
            *d += self.velocity_at(*x);
        }
    }
}

impl crate::force::ForceLaw for Vortex {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::vector("center"),
            Param::direction("axis"),
            Param::number("strength", Domain::Any),
            Param::number("radius", Domain::Positive),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "center" => ParamMut::Vector(&mut self.center),
            "axis" => ParamMut::Direction(&mut self.axis),
            "strength" => ParamMut::Number(&mut self.strength),
            "radius" => ParamMut::Number(&mut self.radius),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Kinematic
    }

    fn reads_velocity(&self) -> bool {
        true
    }

    fn move_field(&self, _t: f32, pos: &[Vec3], dx: &mut [Vec3], _dv: &mut [Vec3]) {
        self.apply(pos, dx);
    }

    fn centred_at(&self, center: Vec3) -> Option<Self> {
        Some(Vortex { center, ..*self })
    }

    fn placed(&self, pose: &crate::transform::Pose) -> Option<Self> {
        Some(Vortex {
            center: pose.translation + pose.rotation * self.center,
            axis: pose.rotation * self.axis,
            ..*self
        })
    }
}
