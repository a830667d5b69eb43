//! Gusts: wind whose velocity follows keyframed curves over time, felt as linear drag towards
//! it — a force whose parameters are animated.

use crate::animate::{Domain, Param, ParamMut};
use crate::curve::Curve;
use glam::Vec3;

/// F = b·(w(t) − v): linear drag (b in kg/s) towards the wind velocity w(t) (m/s), a curve of
/// keyframes interpolated over simulation time (constant before the first key and after the
/// last). A particle of mass m relaxes to the wind with time constant m/b.
#[derive(Clone, Debug, PartialEq)]
pub struct Gust {
    /// The wind's velocity over time, m/s. Default still air.
    pub wind: Curve<Vec3>,
    /// Drag coefficient b, kg/s. Default 0.5.
    pub drag: f32,
}

impl Default for Gust {
    fn default() -> Self {
        Gust { wind: Curve::from(Vec3::ZERO), drag: 0.5 }
    }
}

impl Gust {
    /// Adds b·(w(t) − v) into `force` at time `t` (s).
    pub fn apply(&self, t: f32, vel: &[Vec3], force: &mut [Vec3]) {
        let w = self.wind.eval(t);
        for (v, f) in vel.iter().zip(force.iter_mut()) {
            *f += (w - *v) * self.drag;
        }
    }
}

impl crate::force::ForceLaw for Gust {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[Param::number("drag", Domain::NonNegative)];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "drag" => ParamMut::Number(&mut self.drag),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Accumulating
    }

    fn reads_velocity(&self) -> bool {
        true
    }

    fn accumulate(&self, t: f32, cols: &crate::force::ForceInputs<'_>, force: &mut [Vec3]) {
        self.apply(t, cols.vel, force);
    }

    /// Relaxation rate drag/m, as linear drag.
    fn stable_dt(&self, m: f32, _size: f32) -> Option<f32> {
        (self.drag > 0.0).then(|| 2.0 * m / self.drag)
    }
}
