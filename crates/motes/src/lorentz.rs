//! The Lorentz force on a charged particle.

use crate::animate::{Domain, Param, ParamMut};
use glam::Vec3;

/// F = q(E + v×B), the same charge q on every particle it acts on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lorentz {
    /// Charge q in coulombs. Default 1.
    pub charge: f32,
    /// Electric field E in V/m. Default zero.
    pub e: Vec3,
    /// Magnetic field B in teslas. Default zero.
    pub b: Vec3,
}

impl Default for Lorentz {
    fn default() -> Self {
        Lorentz { charge: 1.0, e: Vec3::ZERO, b: Vec3::ZERO }
    }
}

impl Lorentz {
    /// Adds q(E + v×B) into `force`.
    pub fn apply(&self, vel: &[Vec3], force: &mut [Vec3]) {
        let (q, e, b) = (self.charge, self.e, self.b);
        for (f, v) in force.iter_mut().zip(vel) {
            *f += (e + v.cross(b)) * q;
        }
    }
}

impl crate::force::ForceLaw for Lorentz {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[Param::number("charge", Domain::Any), Param::vector("e"), Param::vector("b")];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "charge" => ParamMut::Number(&mut self.charge),
            "e" => ParamMut::Vector(&mut self.e),
            "b" => ParamMut::Vector(&mut self.b),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Accumulating
    }

    fn reads_velocity(&self) -> bool {
        true
    }

    fn accumulate(&self, _t: f32, cols: &crate::force::ForceInputs<'_>, force: &mut [Vec3]) {
        self.apply(cols.vel, force);
    }

    fn placed(&self, pose: &crate::transform::Pose) -> Option<Self> {
        Some(Lorentz { e: pose.rotation * self.e, b: pose.rotation * self.b, ..*self })
    }

    /// Gyration ω = |qB|/m.
    fn stable_dt(&self, m: f32, _size: f32) -> Option<f32> {
        let w = (self.charge * self.b.length()).abs() / m;
        (w > 0.0).then(|| 2.0 / w)
    }

    fn oscillates(&self) -> bool {
        true
    }
}
