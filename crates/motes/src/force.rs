//! Forces on independent particles, as data.
//!
//! A [`Force`] is a plain description; the step sorts the active ones once per step into four
//! groups and applies each over whole columns of a tile (never a trait object per particle):
//!
//! - **uniform accelerations** ([`ForceKind::Gravity`], [`ForceKind::Acceleration`]) are summed
//!   into one vector and added to every particle's f/m without touching the accumulator (the
//!   "initialise the accumulators with gravity" trick of lecture 000);
//! - **accumulating forces** add into the force column (drag, Lorentz, attractors, springs,
//!   curl noise, radial acceleration, gusts);
//! - **kinematic fields** change dx/dt directly (the vortex, flow fields), and **velocity
//!   modifiers** change velocities after integration (the spiral, the speed limit).
//!
//! **Adding a kind.** A force is one file: its struct, its formula over columns and an
//! `impl` [`ForceLaw`] that says which group it belongs to and what the step and the diagnostics
//! may ask of it (every method but [`ForceLaw::class`] and [`ForceLaw::reads_velocity`] has a
//! default). One line in the `force_kinds!` list below makes it a [`ForceKind`] variant; the
//! enum's methods are generated from that list, so no match elsewhere needs a new arm.

use crate::attractor::{AnchorSpring, PointAttractor};
use crate::curl_noise::CurlNoise;
use crate::drag::{LinearDrag, QuadraticDrag, StokesDrag};
use crate::flow::FlowField;
use crate::gust::Gust;
use crate::integrator::StepSize;
use crate::lorentz::Lorentz;
use crate::radial::RadialAcceleration;
use crate::speed_limit::SpeedLimit;
use crate::spiral::Spiral;
use crate::vortex::Vortex;
use glam::{DVec3, Vec3};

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
    /// centred on it, acting on all the others while it lives. Only kinds with a centre to carry
    /// ([`ForceKind::can_be_carried`]: point attractors and vortices) use it. Default none.
    pub carrier: Option<u32>,
    /// The particles it acts on (a layer: the emitters named in the scene). Default all.
    pub scope: crate::Scope,
    /// Acts in this emitter's frame: its points and directions are in the emitter's local
    /// frame and move and turn with it ([`ForceKind::can_be_placed`] kinds only; others act in
    /// the world). Default none (the world).
    pub frame: Option<u32>,
    /// Parameters that follow curves over simulation time ([`crate::animate`]). Default none.
    pub animate: Vec<crate::animate::Animation>,
}

impl From<ForceKind> for Force {
    fn from(kind: ForceKind) -> Self {
        Force {
            kind,
            start: None,
            end: None,
            carrier: None,
            scope: crate::Scope::All,
            frame: None,
            animate: Vec::new(),
        }
    }
}

impl Force {
    /// True if the force acts at simulation time `t`.
    #[must_use]
    pub fn active_at(&self, t: f32) -> bool {
        self.start.is_none_or(|s| t >= s) && self.end.is_none_or(|e| t < e)
    }

    /// Sets every animated parameter to its curve's value at time `t` (seconds). Tracks whose
    /// parameter the kind does not have, or whose kind does not fit it, are skipped (scene
    /// loaders refuse them).
    pub fn animate_to(&mut self, t: f32) {
        for a in &self.animate {
            if let Some(field) = self.kind.param_mut(&a.param) {
                a.write(t, field);
            }
        }
    }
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

/// What one kind of force does, over the columns of a tile. Static dispatch: [`ForceKind`]'s
/// generated methods match on the variant once per tile and call these.
pub trait ForceLaw: Sized {
    /// Which group of the step applies it.
    fn class(&self) -> ForceClass;

    /// True if it depends on the particles' velocities (the staged integrators then evaluate it
    /// at every stage's velocities).
    fn reads_velocity(&self) -> bool;

    /// The acceleration of a uniform force (m/s²). Default zero.
    fn uniform_acceleration(&self) -> Vec3 {
        Vec3::ZERO
    }

    /// Adds this force into `force` for a tile at time `t` (accumulating kinds; a uniform kind
    /// enters here only when scoped to a layer). Default nothing.
    fn accumulate(&self, _t: f32, _cols: &ForceInputs<'_>, _force: &mut [Vec3]) {}

    /// A kinematic field: adds to dx/dt (and dv/dt) at time `t`. Default nothing.
    fn move_field(&self, _t: f32, _pos: &[Vec3], _dx: &mut [Vec3], _dv: &mut [Vec3]) {}

    /// True if it also changes velocities after integration ([`ForceLaw::modify_velocities`]).
    /// Default: velocity modifiers do.
    fn modifies_velocities(&self) -> bool {
        self.class() == ForceClass::VelocityModifier
    }

    /// Changes velocities after integration: `t1` the step's end, `dt` each particle's step.
    /// Default nothing.
    fn modify_velocities<D: StepSize>(&self, _t1: f32, _dt: D, _id: &[u64], _pos: &[Vec3], _vel: &mut [Vec3]) {}

    /// The largest stable explicit Δt (seconds) for a particle of mass `m` (kg) and diameter
    /// `size` (m), if the force has one. Default none.
    fn stable_dt(&self, _m: f32, _size: f32) -> Option<f32> {
        None
    }

    /// The potential energy (J) of a particle of mass `m` (kg) at `x` (m), for conservative
    /// kinds; `None` (the default) for the others.
    fn potential(&self, _x: DVec3, _m: f64) -> Option<f64> {
        None
    }

    /// A copy centred at `center`, for a kind a particle can carry (a second-order system).
    /// Default none.
    fn centred_at(&self, _center: Vec3) -> Option<Self> {
        None
    }

    /// This force with its points and directions taken from an emitter's local frame into the
    /// world by `pose` (rotation and translation; the pose's scale is not applied), for a kind
    /// that can act in an emitter's frame. Default none.
    fn placed(&self, _pose: &crate::transform::Pose) -> Option<Self> {
        None
    }

    /// True if the motion it drives oscillates or orbits (explicit Euler then gains energy on
    /// every cycle). Default false.
    fn oscillates(&self) -> bool {
        false
    }

    /// The likely cause of a blow-up under this force with step `h` (s), when it has a more
    /// precise one than the time step. Default none.
    fn blow_up_cause(&self, _h: f32) -> Option<String> {
        None
    }

    /// The parameters that may follow curves over time ([`crate::animate`]), named as the
    /// scene format's keys. Default none.
    fn params(&self) -> &'static [crate::animate::Param] {
        &[]
    }

    /// The field of the parameter `name`, one of [`ForceLaw::params`] or
    /// [`ForceLaw::named_params`]. Default none.
    fn param_mut(&mut self, _name: &str) -> Option<crate::animate::ParamMut<'_>> {
        None
    }

    /// Numeric parameters the scene named (a formula force's `params`), which may also follow
    /// curves (any finite value). Default none.
    fn named_params(&self) -> Vec<String> {
        Vec::new()
    }
}

/// A uniform acceleration (gravity, or any acceleration the same for every mass), m/s².
impl ForceLaw for Vec3 {
    fn class(&self) -> ForceClass {
        ForceClass::Uniform
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn uniform_acceleration(&self) -> Vec3 {
        *self
    }

    fn placed(&self, pose: &crate::transform::Pose) -> Option<Self> {
        Some(pose.rotation * *self)
    }

    fn accumulate(&self, _t: f32, cols: &ForceInputs<'_>, force: &mut [Vec3]) {
        force.iter_mut().zip(cols.mass).for_each(|(f, m)| *f += *self * *m);
    }

    fn potential(&self, x: DVec3, m: f64) -> Option<f64> {
        Some(-m * self.as_dvec3().dot(x))
    }

    fn params(&self) -> &'static [crate::animate::Param] {
        const PARAMS: &[crate::animate::Param] = &[crate::animate::Param::vector("value")];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<crate::animate::ParamMut<'_>> {
        (name == "value").then_some(crate::animate::ParamMut::Vector(self))
    }
}

/// The list of kinds: `Variant(Type) = "name for messages"`. The enum and every method that
/// dispatches on it are generated from here.
macro_rules! force_kinds {
    ($($(#[$doc:meta])* $variant:ident($ty:ty) = $name:literal,)*) => {
        /// The forces motes knows; each variant's struct documents its formula and units.
        #[derive(Clone, Debug, PartialEq)]
        pub enum ForceKind {
            $($(#[$doc])* $variant($ty),)*
        }

        impl ForceKind {
            /// Every kind's name, in the order of the list.
            pub const NAMES: &[&str] = &[$($name),*];

            /// A short name for messages.
            #[must_use]
            pub fn name(&self) -> &'static str {
                match self {
                    $(ForceKind::$variant(_) => $name,)*
                }
            }

            /// Which group of the step applies this force.
            #[must_use]
            pub fn class(&self) -> ForceClass {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::class(f),)*
                }
            }

            /// See [`ForceLaw::reads_velocity`].
            #[must_use]
            pub fn reads_velocity(&self) -> bool {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::reads_velocity(f),)*
                }
            }

            /// The acceleration of a uniform force (m/s²); zero for the others.
            #[must_use]
            pub fn uniform_acceleration(&self) -> Vec3 {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::uniform_acceleration(f),)*
                }
            }

            /// Adds this force into `force` for a tile of particles at time `t`
            /// ([`ForceLaw::accumulate`]).
            pub fn accumulate(&self, t: f32, cols: &ForceInputs<'_>, force: &mut [Vec3]) {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::accumulate(f, t, cols, force),)*
                }
            }

            /// See [`ForceLaw::move_field`].
            pub fn move_field(&self, t: f32, pos: &[Vec3], dx: &mut [Vec3], dv: &mut [Vec3]) {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::move_field(f, t, pos, dx, dv),)*
                }
            }

            /// See [`ForceLaw::modifies_velocities`].
            #[must_use]
            pub fn modifies_velocities(&self) -> bool {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::modifies_velocities(f),)*
                }
            }

            /// See [`ForceLaw::modify_velocities`].
            pub fn modify_velocities<D: StepSize>(&self, t1: f32, dt: D, id: &[u64], pos: &[Vec3], vel: &mut [Vec3]) {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::modify_velocities(f, t1, dt, id, pos, vel),)*
                }
            }

            /// A bound on the explicit-integration stability limit of this force for a particle
            /// of mass `m` and diameter `size`: the largest stable Δt (seconds), if it has one.
            #[must_use]
            pub fn stable_dt(&self, m: f32, size: f32) -> Option<f32> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::stable_dt(f, m, size),)*
                }
            }

            /// See [`ForceLaw::potential`].
            #[must_use]
            pub fn potential(&self, x: DVec3, m: f64) -> Option<f64> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::potential(f, x, m),)*
                }
            }

            /// This force centred at `center`, if a particle can carry it.
            #[must_use]
            pub fn centred_at(&self, center: Vec3) -> Option<ForceKind> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::centred_at(f, center).map(ForceKind::$variant),)*
                }
            }

            /// True if a particle can carry it (it has a centre).
            #[must_use]
            pub fn can_be_carried(&self) -> bool {
                self.centred_at(Vec3::ZERO).is_some()
            }

            /// This force in an emitter's frame at `pose`, in the world ([`ForceLaw::placed`]).
            #[must_use]
            pub fn placed(&self, pose: &crate::transform::Pose) -> Option<ForceKind> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::placed(f, pose).map(ForceKind::$variant),)*
                }
            }

            /// True if it can act in an emitter's frame ([`ForceKind::placed`]).
            #[must_use]
            pub fn can_be_placed(&self) -> bool {
                self.placed(&crate::transform::AnimatedTransform::default().pose(0.0)).is_some()
            }

            /// See [`ForceLaw::oscillates`].
            #[must_use]
            pub fn oscillates(&self) -> bool {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::oscillates(f),)*
                }
            }

            /// See [`ForceLaw::blow_up_cause`].
            #[must_use]
            pub fn blow_up_cause(&self, h: f32) -> Option<String> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::blow_up_cause(f, h),)*
                }
            }

            /// See [`ForceLaw::params`].
            #[must_use]
            pub fn params(&self) -> &'static [crate::animate::Param] {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::params(f),)*
                }
            }

            /// See [`ForceLaw::named_params`].
            #[must_use]
            pub fn named_params(&self) -> Vec<String> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::named_params(f),)*
                }
            }

            /// See [`ForceLaw::param_mut`].
            pub fn param_mut(&mut self, name: &str) -> Option<crate::animate::ParamMut<'_>> {
                match self {
                    $(ForceKind::$variant(f) => ForceLaw::param_mut(f, name),)*
                }
            }
        }
    };
}

force_kinds! {
    /// Weight m·g. `g` in m/s², e.g. `(0, -9.81, 0)`.
    Gravity(Vec3) = "gravity",
    /// The same acceleration (m/s²) on every particle, whatever its mass.
    Acceleration(Vec3) = "acceleration",
    /// −b·v.
    LinearDrag(LinearDrag) = "linear drag",
    /// −6πηr(v − v_fluid): Stokes drag in a moving fluid (wind).
    StokesDrag(StokesDrag) = "Stokes drag",
    /// −½cρA|v − v_fluid|(v − v_fluid).
    QuadraticDrag(QuadraticDrag) = "quadratic drag",
    /// q(E + v×B).
    Lorentz(Lorentz) = "Lorentz force",
    /// Inverse-square attraction or repulsion towards a point, softened, within a radius.
    PointAttractor(PointAttractor) = "point attractor",
    /// A damped Hooke spring from every particle to a fixed anchor point.
    AnchorSpring(AnchorSpring) = "anchor spring",
    /// Divergence-free turbulence: an acceleration field that is the curl of a noise potential.
    CurlNoise(CurlNoise) = "curl noise",
    /// The vortex of lecture 000: rotation about an axis at a·f(r) rad/s (kinematic).
    Vortex(Vortex) = "vortex",
    /// A flow field that sets velocity directly: first-order motion x' = g(x, t).
    Flow(FlowField) = "flow field",
    /// The spiral of lecture 000: velocity turned by σ·Δt about a per-particle axis.
    Spiral(Spiral) = "spiral",
    /// Radial and tangential acceleration about a centre (Godot, bevy_hanabi).
    Radial(RadialAcceleration) = "radial acceleration",
    /// A speed limit: the excess over a maximum speed decays (Unity's Limit Velocity).
    SpeedLimit(SpeedLimit) = "speed limit",
    /// Drag towards a wind whose velocity follows keyframes (gusts).
    Gust(Gust) = "gust",
    /// A force, an acceleration or a velocity field written as a formula.
    Formula(crate::expr_force::ExprForce) = "formula force",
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
