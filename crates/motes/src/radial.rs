//! Radial and tangential acceleration (Godot's and bevy_hanabi's): every particle pushed away
//! from (or towards) a centre and swung around an axis through it, whatever its mass.

use crate::animate::{Domain, Param, ParamMut};
use glam::Vec3;

/// a = a_r·r̂ + a_t·t̂ with r̂ the direction from `center` to the particle and t̂ = the unit
/// vector of axis × (x − center) (counter-clockwise about the axis). Accelerations in m/s²;
/// a particle on the centre (or on the axis, for the tangential part) gets none of that part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialAcceleration {
    /// Centre, metres. Default origin.
    pub center: Vec3,
    /// Axis of the swirl (normalised when used). Default +Y.
    pub axis: Vec3,
    /// Outward acceleration a_r, m/s² (negative pulls in). Default 1.
    pub radial: f32,
    /// Tangential acceleration a_t, m/s². Default 0.
    pub tangential: f32,
}

impl Default for RadialAcceleration {
    fn default() -> Self {
        RadialAcceleration { center: Vec3::ZERO, axis: Vec3::Y, radial: 1.0, tangential: 0.0 }
    }
}

impl RadialAcceleration {
    /// Adds m·a into `force`.
    pub fn apply(&self, pos: &[Vec3], mass: &[f32], force: &mut [Vec3]) {
        let axis = self.axis.normalize_or_zero();
        for ((x, m), f) in pos.iter().zip(mass).zip(force.iter_mut()) {
            let d = *x - self.center;
            let out = d.normalize_or_zero() * self.radial;
            let around = axis.cross(d).normalize_or_zero() * self.tangential;
            *f += (out + around) * *m;
        }
    }
}

impl crate::force::ForceLaw for RadialAcceleration {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::vector("center"),
            Param::direction("axis"),
            Param::number("radial", Domain::Any),
            Param::number("tangential", Domain::Any),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "center" => ParamMut::Vector(&mut self.center),
            "axis" => ParamMut::Direction(&mut self.axis),
            "radial" => ParamMut::Number(&mut self.radial),
            "tangential" => ParamMut::Number(&mut self.tangential),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Accumulating
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn accumulate(&self, _t: f32, cols: &crate::force::ForceInputs<'_>, force: &mut [Vec3]) {
        self.apply(cols.pos, cols.mass, force);
    }

    fn placed(&self, pose: &crate::transform::Pose) -> Option<Self> {
        let (center, axis) = (pose.translation + pose.rotation * self.center, pose.rotation * self.axis);
        Some(RadialAcceleration { center, axis, ..*self })
    }
}
