//! Forces towards a fixed point: inverse-square attraction and a damped anchor spring.

use crate::animate::{Domain, Param, ParamMut};
use glam::Vec3;

/// Inverse-square attraction (or repulsion, for negative strength) towards `center`:
/// a = k·d/(|d|² + ε²)^{3/2} with d = center − x, so F = m·a. Zero beyond `radius`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointAttractor {
    /// Centre in metres. Default origin.
    pub center: Vec3,
    /// Strength k = G·M in m³/s²; positive attracts, negative repels. Default 1.
    pub strength: f32,
    /// Softening length ε in metres, which keeps the force finite at the centre. Default 0.01.
    pub softening: f32,
    /// Range in metres beyond which the force is zero; 0 means unlimited. Default 0.
    pub radius: f32,
}

impl Default for PointAttractor {
    fn default() -> Self {
        PointAttractor { center: Vec3::ZERO, strength: 1.0, softening: 0.01, radius: 0.0 }
    }
}

impl PointAttractor {
    /// Adds m·a into `force`.
    pub fn apply(&self, pos: &[Vec3], mass: &[f32], force: &mut [Vec3]) {
        let eps2 = self.softening * self.softening;
        let r2_max = if self.radius > 0.0 { self.radius * self.radius } else { f32::INFINITY };
        for ((f, x), m) in force.iter_mut().zip(pos).zip(mass) {
            let d = self.center - *x;
            let r2 = d.length_squared();
            let s = r2 + eps2;
            // At the centre itself (its own carrier, or ε = 0) there is no direction: no force.
            if r2 <= r2_max && s > 0.0 {
                *f += d * (self.strength * m / (s * s.sqrt()));
            }
        }
    }

    /// Potential energy per unit mass at `x` (J/kg), −k/√(r² + ε²), for energy checks.
    #[must_use]
    pub fn potential(&self, x: Vec3) -> f32 {
        -self.strength / ((self.center - x).length_squared() + self.softening * self.softening).sqrt()
    }
}

/// A damped Hooke spring from each particle to a fixed anchor: F = −k(x − anchor) − c·v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnchorSpring {
    /// Anchor point in metres. Default origin.
    pub anchor: Vec3,
    /// Stiffness k in N/m. Default 1.
    pub stiffness: f32,
    /// Damping c in N·s/m. Default 0.
    pub damping: f32,
}

impl Default for AnchorSpring {
    fn default() -> Self {
        AnchorSpring { anchor: Vec3::ZERO, stiffness: 1.0, damping: 0.0 }
    }
}

impl AnchorSpring {
    /// Adds the spring force into `force`.
    pub fn apply(&self, pos: &[Vec3], vel: &[Vec3], force: &mut [Vec3]) {
        let (k, c, a) = (self.stiffness, self.damping, self.anchor);
        for ((f, x), v) in force.iter_mut().zip(pos).zip(vel) {
            *f -= (*x - a) * k + *v * c;
        }
    }
}

impl crate::force::ForceLaw for PointAttractor {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::vector("center"),
            Param::number("strength", Domain::Any),
            Param::number("softening", Domain::NonNegative),
            Param::number("radius", Domain::NonNegative),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "center" => ParamMut::Vector(&mut self.center),
            "strength" => ParamMut::Number(&mut self.strength),
            "softening" => ParamMut::Number(&mut self.softening),
            "radius" => ParamMut::Number(&mut self.radius),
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

    /// −m·k/√(min(r², R²) + ε²): constant beyond the radius R, where the force is zero.
    fn potential(&self, x: glam::DVec3, m: f64) -> Option<f64> {
        let (c, k, eps2) = (self.center.as_dvec3(), self.strength as f64, (self.softening as f64).powi(2));
        let r2_max = if self.radius > 0.0 { (self.radius as f64).powi(2) } else { f64::INFINITY };
        Some(-m * k / ((x - c).length_squared().min(r2_max) + eps2).sqrt())
    }

    fn centred_at(&self, center: Vec3) -> Option<Self> {
        Some(PointAttractor { center, ..*self })
    }

    fn placed(&self, pose: &crate::transform::Pose) -> Option<Self> {
        Some(PointAttractor { center: pose.translation + pose.rotation * self.center, ..*self })
    }

    fn oscillates(&self) -> bool {
        true
    }

    fn blow_up_cause(&self, h: f32) -> Option<String> {
        Some(format!(
            "a particle passed close to the point attractor with Δt = {h} s: raise its softening length or lower dt"
        ))
    }
}

impl crate::force::ForceLaw for AnchorSpring {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[
            Param::vector("anchor"),
            Param::number("stiffness", Domain::NonNegative),
            Param::number("damping", Domain::NonNegative),
        ];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        Some(match name {
            "anchor" => ParamMut::Vector(&mut self.anchor),
            "stiffness" => ParamMut::Number(&mut self.stiffness),
            "damping" => ParamMut::Number(&mut self.damping),
            _ => return None,
        })
    }

    fn class(&self) -> crate::ForceClass {
        crate::ForceClass::Accumulating
    }

    fn reads_velocity(&self) -> bool {
        self.damping != 0.0
    }

    fn placed(&self, pose: &crate::transform::Pose) -> Option<Self> {
        Some(AnchorSpring { anchor: pose.translation + pose.rotation * self.anchor, ..*self })
    }

    fn accumulate(&self, _t: f32, cols: &crate::force::ForceInputs<'_>, force: &mut [Vec3]) {
        self.apply(cols.pos, cols.vel, force);
    }

    /// Oscillation ω = √(k/m); leapfrog-type schemes are stable for ω·Δt < 2.
    fn stable_dt(&self, m: f32, _size: f32) -> Option<f32> {
        (self.stiffness > 0.0).then(|| 2.0 * (m / self.stiffness).sqrt())
    }

    fn potential(&self, x: glam::DVec3, _m: f64) -> Option<f64> {
        Some(0.5 * self.stiffness as f64 * (x - self.anchor.as_dvec3()).length_squared())
    }

    fn oscillates(&self) -> bool {
        true
    }
}
