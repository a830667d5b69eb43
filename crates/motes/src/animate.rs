//! Animated force parameters (lectures 000 and 002): any parameter a force kind names may
//! follow a keyframed [`Curve`] over simulation time — the vortex's axis along a spline, the
//! spiral's rate, an attractor's strength pulsing.
//!
//! Each kind lists what it lets animate ([`crate::force::ForceLaw::params`]) and hands out the
//! field by name ([`crate::force::ForceLaw::param_mut`]). The step writes every track's value
//! at the step's start into the force before it sorts the forces
//! ([`crate::force::Force::animate_to`]), so every stage, integrator and diagnostic sees the
//! animated value, held over the step as the force's start and end window and its frame's
//! pose are. A force with no tracks costs nothing.

use crate::curve::Curve;
use glam::Vec3;

/// The values a numeric parameter may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Domain {
    /// Any finite number.
    Any,
    /// Zero or more.
    NonNegative,
    /// More than zero.
    Positive,
    /// From 0 to 1.
    Fraction,
}

impl Domain {
    /// True if `v` lies in the domain (and is finite).
    #[must_use]
    pub fn contains(self, v: f32) -> bool {
        v.is_finite()
            && match self {
                Domain::Any => true,
                Domain::NonNegative => v >= 0.0,
                Domain::Positive => v > 0.0,
                Domain::Fraction => (0.0..=1.0).contains(&v),
            }
    }

    /// The domain in words, for messages ("at least 0").
    #[must_use]
    pub fn words(self) -> &'static str {
        match self {
            Domain::Any => "any finite number",
            Domain::NonNegative => "at least 0",
            Domain::Positive => "greater than 0",
            Domain::Fraction => "from 0 to 1",
        }
    }
}

/// What kind of value a parameter holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// A number in a domain.
    Number(Domain),
    /// A point or vector (metres, m/s, …).
    Vector,
    /// A direction: normalised when set; the force keeps its last direction where the curve
    /// passes through zero.
    Direction,
}

/// One parameter a force kind lets animate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Param {
    /// Its name: the key of the kind's table in a scene file.
    pub name: &'static str,
    /// What it holds.
    pub kind: ParamKind,
}

impl Param {
    /// A numeric parameter.
    #[must_use]
    pub const fn number(name: &'static str, domain: Domain) -> Param {
        Param { name, kind: ParamKind::Number(domain) }
    }
    /// A point or vector.
    #[must_use]
    pub const fn vector(name: &'static str) -> Param {
        Param { name, kind: ParamKind::Vector }
    }
    /// A direction.
    #[must_use]
    pub const fn direction(name: &'static str) -> Param {
        Param { name, kind: ParamKind::Direction }
    }
}

/// A parameter's field, handed out to be set.
pub enum ParamMut<'a> {
    /// A number.
    Number(&'a mut f32),
    /// A point or vector.
    Vector(&'a mut Vec3),
    /// A direction (set normalised).
    Direction(&'a mut Vec3),
    /// A rate (a velocity) whose accumulated travel the law uses: set to the curve's value,
    /// and `travel` to (∫₀ᵗ of the curve, t), so that a pattern moving at an animated rate
    /// is where the rate's history took it (not rate·t).
    Rate {
        /// The rate.
        value: &'a mut Vec3,
        /// The travel up to time `t` and that time, when the rate follows a curve.
        travel: &'a mut Option<(Vec3, f32)>,
    },
}

/// The curve a parameter follows.
#[derive(Clone, Debug, PartialEq)]
pub enum Track {
    /// For a numeric parameter.
    Number(Curve<f32>),
    /// For a vector or direction parameter.
    Vector(Curve<Vec3>),
}

/// One animated parameter of a force: its name and its curve over simulation time (seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// The parameter's name, one of its kind's [`crate::force::ForceLaw::params`] or
    /// [`crate::force::ForceLaw::named_params`].
    pub param: std::borrow::Cow<'static, str>,
    /// Its values over time.
    pub track: Track,
}

impl Animation {
    /// Writes the track's value at time `t` into `field`; false if the track's kind does not
    /// fit the field (a numeric curve for a vector).
    pub fn write(&self, t: f32, field: ParamMut<'_>) -> bool {
        match (field, &self.track) {
            (ParamMut::Number(x), Track::Number(c)) => *x = c.eval(t),
            (ParamMut::Vector(v), Track::Vector(c)) => *v = c.eval(t),
            (ParamMut::Rate { value, travel }, Track::Vector(c)) => {
                *value = c.eval(t);
                *travel = Some((c.integral(t), t));
            }
            (ParamMut::Direction(v), Track::Vector(c)) => {
                let d = c.eval(t);
                let len = d.length();
                if len > 1e-6 * d.abs().max_element().max(f32::MIN_POSITIVE) && len.is_finite() {
                    *v = d / len;
                }
            }
            _ => return false,
        }
        true
    }
}
