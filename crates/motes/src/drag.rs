//! Viscous drag in the three forms of lecture 000.

use crate::animate::{Domain, Param, ParamMut};
use glam::Vec3;
use std::f32::consts::PI;

/// Linear drag in a still fluid, F = −b·v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearDrag {
    /// Drag coefficient b in kg/s. Default 0.1.
    pub b: f32,
}

impl Default for LinearDrag {
    fn default() -> Self {
        LinearDrag { b: 0.1 }
    }
}

impl LinearDrag {
    /// Adds −b·v into `force`.
    pub fn apply(&self, vel: &[Vec3], force: &mut [Vec3]) {
        crate::kernels::linear_drag(vel, force, self.b);
    }
}

/// Stokes drag on a sphere of radius r = size/2 in a fluid moving at `fluid_velocity` (wind):
/// F = −6πηr(v − v_fluid).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StokesDrag {
    /// Dynamic viscosity η in Pa·s. Default 1.8e-5 (air).
    pub viscosity: f32,
    /// Fluid velocity in m/s. Default zero.
    pub fluid_velocity: Vec3,
}

impl Default for StokesDrag {
    fn default() -> Self {
        StokesDrag { viscosity: 1.8e-5, fluid_velocity: Vec3::ZERO }
    }
}

impl StokesDrag {
    /// Adds the drag into `force`; `size` holds diameters in metres.
    pub fn apply(&self, vel: &[Vec3], size: &[f32], force: &mut [Vec3]) {
        let k = 6.0 * PI * self.viscosity * 0.5;
        let w = self.fluid_velocity;
        for ((f, v), d) in force.iter_mut().zip(vel).zip(size) {
            *f -= (*v - w) * (k * d);
        }
    }
}

/// Quadratic (high-speed) drag, F = −½·c·ρ·A·|u|·u with u = v − v_fluid and A = π(size/2)².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticDrag {
    /// Drag coefficient c (dimensionless). Default 0.47 (a sphere).
    pub c: f32,
    /// Fluid density ρ in kg/m³. Default 1.2 (air).
    pub density: f32,
    /// Fluid velocity in m/s. Default zero.
    pub fluid_velocity: Vec3,
}

impl Default for QuadraticDrag {
    fn default() -> Self {
        QuadraticDrag { c: 0.47, density: 1.2, fluid_velocity: Vec3::ZERO }
    }
}

impl QuadraticDrag {
    /// Adds the drag into `force`; `size` holds diameters in metres.
    pub fn apply(&self, vel: &[Vec3], size: &[f32], force: &mut [Vec3]) {
        let k = 0.5 * self.c * self.density * PI * 0.25;
        let w = self.fluid_velocity;
        for ((f, v), d) in force.iter_mut().zip(vel).zip(size) {
            let u = *v - w;
            *f -= u * (k * d * d * u.length());
        }
    }
}

impl crate::force::ForceLaw for LinearDrag {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[Param::number("b", Domain::NonNegative)];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "b" => ParamMut::Number(&mut self.b),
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

    /// Relaxation rate k = b/m; explicit Euler is stable for k·Δt < 2.
    fn stable_dt(&self, m: f32, _size: f32) -> Option<f32> {
        (self.b > 0.0).then(|| 2.0 * m / self.b)
    }
}

impl crate::force::ForceLaw for StokesDrag {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[Param::number("viscosity", Domain::NonNegative), Param::vector("wind")];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "viscosity" => ParamMut::Number(&mut self.viscosity),
            "wind" => ParamMut::Vector(&mut self.fluid_velocity),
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
        self.apply(cols.vel, cols.size, force);
    }

    /// Relaxation rate 6πηr/m.
    fn stable_dt(&self, m: f32, size: f32) -> Option<f32> {
        let k = 6.0 * PI * self.viscosity * 0.5 * size;
        (k > 0.0).then(|| 2.0 * m / k)
    }
}

impl crate::force::ForceLaw for QuadraticDrag {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::number("c", Domain::NonNegative),
            Param::number("density", Domain::NonNegative),
            Param::vector("wind"),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "c" => ParamMut::Number(&mut self.c),
            "density" => ParamMut::Number(&mut self.density),
            "wind" => ParamMut::Vector(&mut self.fluid_velocity),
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
        self.apply(cols.vel, cols.size, force);
    }
}
