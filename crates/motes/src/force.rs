//! Forces on independent particles, as data.
//!
//! A [`Force`] is a plain description; the step sorts the active ones once per step into three
//! groups and applies each over whole columns of a tile (never a trait object per particle):
//!
//! - **uniform accelerations** ([`ForceKind::Gravity`], [`ForceKind::Acceleration`]) are summed
//!   into one vector and added to every particle's f/m without touching the accumulator (the
//!   "initialise the accumulators with gravity" trick of lecture 000);
//! - **accumulating forces** add into the force column (drag, Lorentz, attractors, springs,
//!   curl noise, radial acceleration, gusts);
//! - **kinematic fields** change dx/dt directly (the vortex, flow fields), and **velocity
//!   modifiers** change velocities after integration (the spiral, the speed limit).

use crate::attractor::{AnchorSpring, PointAttractor};
use crate::curl_noise::CurlNoise;
use crate::drag::{LinearDrag, QuadraticDrag, StokesDrag};
use crate::flow::FlowField;
use crate::gust::Gust;
use crate::lorentz::Lorentz;
use crate::radial::RadialAcceleration;
use crate::speed_limit::SpeedLimit;
use crate::spiral::Spiral;
use crate::vortex::Vortex;
use glam::Vec3;

/// One force acting on every particle, optionally only during a time window.
#[derive(Clone, Debug, PartialEq)]
pub struct Force {
    /// What the force is.
    pub kind: ForceKind,
    /// Simulation time (seconds) from which it acts. Default: always.
    pub start: Option<f32>,
    /// Simulation time (seconds) from which it no longer acts. Default: never stops.
    pub end: Option<f32>,
    /// A second-order force (lecture 000): carried by every living particle of this emitter,
    /// centred on it, acting on all the others while it lives. Only point attractors and
    /// vortices have a centre to carry; other kinds ignore it. Default none.
    pub carrier: Option<u32>,
    /// The particles it acts on (a layer: the emitters named in the scene). Default all.
    pub scope: crate::Scope,
}

impl From<ForceKind> for Force {
    fn from(kind: ForceKind) -> Self {
        Force { kind, start: None, end: None, carrier: None, scope: crate::Scope::All }
    }
}

impl Force {
    /// True if the force acts at simulation time `t`.
    #[must_use]
    pub fn active_at(&self, t: f32) -> bool {
        self.start.is_none_or(|s| t >= s) && self.end.is_none_or(|e| t < e)
    }
}

/// The forces motes knows; each variant's struct documents its formula and units.
#[derive(Clone, Debug, PartialEq)]
pub enum ForceKind {
    /// Weight m·g. `g` in m/s², e.g. `(0, -9.81, 0)`.
    Gravity(Vec3),
    /// The same acceleration (m/s²) on every particle, whatever its mass.
    Acceleration(Vec3),
    /// −b·v.
    LinearDrag(LinearDrag),
    /// −6πηr(v − v_fluid): Stokes drag in a moving fluid (wind).
    StokesDrag(StokesDrag),
    /// −½cρA|v − v_fluid|(v − v_fluid).
    QuadraticDrag(QuadraticDrag),
    /// q(E + v×B).
    Lorentz(Lorentz),
    /// Inverse-square attraction or repulsion towards a point, softened, within a radius.
    PointAttractor(PointAttractor),
    /// A damped Hooke spring from every particle to a fixed anchor point.
    AnchorSpring(AnchorSpring),
    /// Divergence-free turbulence: an acceleration field that is the curl of a noise potential.
    CurlNoise(CurlNoise),
    /// The vortex of lecture 000: rotation about an axis at a·f(r) rad/s (kinematic).
    Vortex(Vortex),
    /// A flow field that sets velocity directly: first-order motion x' = g(x, t).
    Flow(FlowField),
    /// The spiral of lecture 000: velocity turned by σ·Δt about a per-particle axis.
    Spiral(Spiral),
    /// Radial and tangential acceleration about a centre (Godot, bevy_hanabi).
    Radial(RadialAcceleration),
    /// A speed limit: the excess over a maximum speed decays (Unity's Limit Velocity).
    SpeedLimit(SpeedLimit),
    /// Drag towards a wind whose velocity follows keyframes (gusts).
    Gust(Gust),
}

/// How the step uses a force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceClass {
    /// Adds the same acceleration to every particle.
    Uniform,
    /// Adds into the force accumulator.
    Accumulating,
    /// Changes dx/dt directly.
    Kinematic,
    /// Turns velocities after integration.
    VelocityModifier,
}

impl ForceKind {
    /// Which group of the step applies this force.
    #[must_use]
    pub fn class(&self) -> ForceClass {
        match self {
            ForceKind::Gravity(_) | ForceKind::Acceleration(_) => ForceClass::Uniform,
            ForceKind::LinearDrag(_)
            | ForceKind::StokesDrag(_)
            | ForceKind::QuadraticDrag(_)
            | ForceKind::Lorentz(_)
            | ForceKind::PointAttractor(_)
            | ForceKind::AnchorSpring(_)
            | ForceKind::CurlNoise(_)
            | ForceKind::Radial(_)
            | ForceKind::Gust(_) => ForceClass::Accumulating,
            ForceKind::Vortex(_) | ForceKind::Flow(_) => ForceClass::Kinematic,
            ForceKind::Spiral(_) | ForceKind::SpeedLimit(_) => ForceClass::VelocityModifier,
        }
    }

    /// The acceleration of a uniform force (m/s²); zero for the others.
    #[must_use]
    pub fn uniform_acceleration(&self) -> Vec3 {
        match self {
            ForceKind::Gravity(g) | ForceKind::Acceleration(g) => *g,
            _ => Vec3::ZERO,
        }
    }

    /// A short name for messages.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            ForceKind::Gravity(_) => "gravity",
            ForceKind::Acceleration(_) => "acceleration",
            ForceKind::LinearDrag(_) => "linear drag",
            ForceKind::StokesDrag(_) => "Stokes drag",
            ForceKind::QuadraticDrag(_) => "quadratic drag",
            ForceKind::Lorentz(_) => "Lorentz force",
            ForceKind::PointAttractor(_) => "point attractor",
            ForceKind::AnchorSpring(_) => "anchor spring",
            ForceKind::CurlNoise(_) => "curl noise",
            ForceKind::Vortex(_) => "vortex",
            ForceKind::Flow(_) => "flow field",
            ForceKind::Spiral(_) => "spiral",
            ForceKind::Radial(_) => "radial acceleration",
            ForceKind::SpeedLimit(_) => "speed limit",
            ForceKind::Gust(_) => "gust",
        }
    }

    /// Adds this force into `force` for a tile of particles at time `t`.
    /// Only [`ForceClass::Accumulating`] kinds do anything here.
    pub fn accumulate(&self, t: f32, cols: &ForceInputs<'_>, force: &mut [Vec3]) {
        match self {
            ForceKind::LinearDrag(d) => d.apply(cols.vel, force),
            ForceKind::StokesDrag(d) => d.apply(cols.vel, cols.size, force),
            ForceKind::QuadraticDrag(d) => d.apply(cols.vel, cols.size, force),
            ForceKind::Lorentz(l) => l.apply(cols.vel, force),
            ForceKind::PointAttractor(a) => a.apply(cols.pos, cols.mass, force),
            ForceKind::AnchorSpring(s) => s.apply(cols.pos, cols.vel, force),
            ForceKind::CurlNoise(n) => n.apply(t, cols.pos, cols.mass, force),
            ForceKind::Radial(r) => r.apply(cols.pos, cols.mass, force),
            ForceKind::Gust(g) => g.apply(t, cols.vel, force),
            // Uniform accelerations enter the accumulator only when scoped (m·a per particle);
            // unscoped, the step adds them to every particle's acceleration at once.
            ForceKind::Gravity(a) | ForceKind::Acceleration(a) => {
                force.iter_mut().zip(cols.mass).for_each(|(f, m)| *f += *a * *m);
            }
            _ => {}
        }
    }

    /// True if the force depends on the particles' velocities (drags, Lorentz, a damped
    /// anchor spring, the kinematic fields).
    #[must_use]
    pub fn reads_velocity(&self) -> bool {
        match self {
            ForceKind::Gravity(_)
            | ForceKind::Acceleration(_)
            | ForceKind::PointAttractor(_)
            | ForceKind::CurlNoise(_)
            | ForceKind::Radial(_)
            | ForceKind::Spiral(_) => false,
            ForceKind::AnchorSpring(s) => s.damping != 0.0,
            ForceKind::LinearDrag(_)
            | ForceKind::StokesDrag(_)
            | ForceKind::QuadraticDrag(_)
            | ForceKind::Lorentz(_)
            | ForceKind::Vortex(_)
            | ForceKind::Flow(_)
            | ForceKind::SpeedLimit(_)
            | ForceKind::Gust(_) => true,
        }
    }

    /// A bound on the explicit-integration stability limit of this force for a particle of mass
    /// `m` and diameter `size`: the largest stable Δt (seconds), if the force has one.
    #[must_use]
    pub fn stable_dt(&self, m: f32, size: f32) -> Option<f32> {
        match self {
            // Relaxation rate k = b/m; explicit Euler is stable for k·Δt < 2.
            ForceKind::LinearDrag(LinearDrag { b }) | ForceKind::Gust(Gust { drag: b, .. }) => {
                (*b > 0.0).then(|| 2.0 * m / b)
            }
            ForceKind::StokesDrag(d) => {
                let k = 6.0 * std::f32::consts::PI * d.viscosity * 0.5 * size;
                (k > 0.0).then(|| 2.0 * m / k)
            }
            // Oscillation ω = √(k/m); leapfrog-type schemes are stable for ω·Δt < 2.
            ForceKind::AnchorSpring(s) => (s.stiffness > 0.0).then(|| 2.0 * (m / s.stiffness).sqrt()),
            ForceKind::Lorentz(l) => {
                let w = (l.charge * l.b.length()).abs() / m;
                (w > 0.0).then(|| 2.0 / w)
            }
            _ => None,
        }
    }
}

/// The columns a force may read, for one tile.
pub struct ForceInputs<'a> {
    /// Positions, metres.
    pub pos: &'a [Vec3],
    /// Velocities, m/s.
    pub vel: &'a [Vec3],
    /// Masses, kg.
    pub mass: &'a [f32],
    /// Diameters, metres.
    pub size: &'a [f32],
}
