//! Keyframed curves: a value that varies over time (or over normalised age).
//!
//! Curves drive the "average and variance functions over time" of lecture 000, animated emitter
//! transforms, and over-life ramps. Interpolation is piecewise linear (spherical for rotations),
//! clamped to the first and last key outside their range.

use glam::{Quat, Vec3, Vec4};

/// A value that can be interpolated between two keys.
pub trait Lerp: Copy {
    /// The value a fraction `s` in `[0, 1]` of the way from `self` to `other`.
    #[must_use]
    fn lerp_to(self, other: Self, s: f32) -> Self;
}

impl Lerp for f32 {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self + (other - self) * s
    }
}

impl Lerp for Vec3 {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self + (other - self) * s
    }
}

impl Lerp for Vec4 {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self + (other - self) * s
    }
}

impl Lerp for Quat {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self.slerp(other, s)
    }
}

/// One key of a [`Curve`]: a value at a time (seconds, or normalised age for over-life curves).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key<T> {
    /// Where the key sits on the curve's axis.
    pub t: f32,
    /// The value at `t`.
    pub value: T,
}

/// A constant or a piecewise-linear keyframed value.
#[derive(Clone, Debug, PartialEq)]
pub enum Curve<T> {
    /// The same value everywhere.
    Constant(T),
    /// Keys sorted by `t`, at least one. Linear between keys, clamped outside.
    Keys(Vec<Key<T>>),
}

impl<T: Default> Default for Curve<T> {
    fn default() -> Self {
        Curve::Constant(T::default())
    }
}

impl<T: Lerp> From<T> for Curve<T> {
    fn from(value: T) -> Self {
        Curve::Constant(value)
    }
}

impl<T: Lerp> Curve<T> {
    /// A keyed curve from `(t, value)` pairs, sorted here by `t`.
    ///
    /// # Panics
    /// If `keys` is empty or a `t` is NaN. Scene loaders check this before calling.
    #[must_use]
    pub fn keys(keys: impl IntoIterator<Item = (f32, T)>) -> Self {
        let mut keys: Vec<Key<T>> = keys.into_iter().map(|(t, value)| Key { t, value }).collect();
        assert!(!keys.is_empty(), "a keyed curve needs at least one key");
        keys.sort_by(|a, b| a.t.partial_cmp(&b.t).expect("curve key times must not be NaN"));
        Curve::Keys(keys)
    }

    /// The value at `t`.
    #[must_use]
    pub fn eval(&self, t: f32) -> T {
        match self {
            Curve::Constant(v) => *v,
            Curve::Keys(keys) => {
                let (i, s) = locate(keys, t);
                if s <= 0.0 { keys[i].value } else { keys[i].value.lerp_to(keys[i + 1].value, s) }
            }
        }
    }

    /// True if the curve is a constant (no keys to evaluate).
    #[must_use]
    pub fn is_constant(&self) -> bool {
        matches!(self, Curve::Constant(_)) || matches!(self, Curve::Keys(k) if k.len() == 1)
    }
}

impl Curve<Vec3> {
    /// The slope of the curve at `t` (units per second): zero outside the keys and for constants.
    #[must_use]
    pub fn derivative(&self, t: f32) -> Vec3 {
        match self {
            Curve::Constant(_) => Vec3::ZERO,
            Curve::Keys(keys) => {
                if keys.len() < 2 || t < keys[0].t || t >= keys[keys.len() - 1].t {
                    return Vec3::ZERO;
                }
                let (i, _) = locate(keys, t);
                let span = keys[i + 1].t - keys[i].t;
                if span > 0.0 { (keys[i + 1].value - keys[i].value) / span } else { Vec3::ZERO }
            }
        }
    }
}

impl Curve<Vec3> {
    /// The length of the path the curve traces from its start to `t` (metres for a position
    /// curve): 0 for a constant, the sum of the key segments' lengths up to `t` otherwise.
    #[must_use]
    pub fn arc_length(&self, t: f32) -> f64 {
        let Curve::Keys(keys) = self else { return 0.0 };
        let mut total = 0.0f64;
        for w in keys.windows(2) {
            let (k0, k1) = (&w[0], &w[1]);
            if t <= k0.t {
                break;
            }
            let seg = (k1.value - k0.value).length() as f64;
            if t >= k1.t || k1.t <= k0.t {
                total += seg;
            } else {
                total += seg * ((t - k0.t) / (k1.t - k0.t)) as f64;
                break;
            }
        }
        total
    }

    /// The first time at which the path has length `length` (the inverse of
    /// [`Curve::arc_length`]), or `None` past its end.
    #[must_use]
    pub fn time_at_length(&self, length: f64) -> Option<f32> {
        let Curve::Keys(keys) = self else { return None };
        let mut total = 0.0f64;
        for w in keys.windows(2) {
            let (k0, k1) = (&w[0], &w[1]);
            let seg = (k1.value - k0.value).length() as f64;
            if seg > 0.0 && total + seg >= length {
                let f = ((length - total) / seg).clamp(0.0, 1.0) as f32;
                return Some(k0.t + (k1.t - k0.t) * f);
            }
            total += seg;
        }
        None
    }
}

/// The segment holding `t` and the fraction along it; `s == 0` means "exactly key `i`".
fn locate<T>(keys: &[Key<T>], t: f32) -> (usize, f32) {
    let last = keys.len() - 1;
    if t <= keys[0].t || last == 0 {
        return (0, 0.0);
    }
    if t >= keys[last].t {
        return (last, 0.0);
    }
    // Keys are few; a binary search keeps long curves cheap all the same.
    let i = keys.partition_point(|k| k.t <= t) - 1;
    let span = keys[i + 1].t - keys[i].t;
    let s = if span > 0.0 { (t - keys[i].t) / span } else { 0.0 };
    (i, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_between_keys_and_clamped_outside() {
        let c = Curve::keys([(0.0, 1.0), (2.0, 3.0), (3.0, 0.0)]);
        assert_eq!(c.eval(-1.0), 1.0);
        assert_eq!(c.eval(1.0), 2.0);
        assert_eq!(c.eval(2.5), 1.5);
        assert_eq!(c.eval(9.0), 0.0);
    }

    #[test]
    fn arc_length_and_its_inverse_follow_the_keys() {
        let c = Curve::keys([(0.0, Vec3::ZERO), (1.0, Vec3::new(3.0, 4.0, 0.0)), (3.0, Vec3::new(3.0, 4.0, 10.0))]);
        assert_eq!(c.arc_length(0.5), 2.5);
        assert_eq!(c.arc_length(2.0), 10.0);
        assert_eq!(c.arc_length(9.0), 15.0);
        assert_eq!(c.time_at_length(2.5), Some(0.5));
        assert_eq!(c.time_at_length(10.0), Some(2.0));
        assert_eq!(c.time_at_length(16.0), None);
    }

    #[test]
    fn derivative_is_segment_slope() {
        let c = Curve::keys([(0.0, Vec3::ZERO), (2.0, Vec3::new(4.0, 0.0, -2.0))]);
        assert_eq!(c.derivative(1.0), Vec3::new(2.0, 0.0, -1.0));
        assert_eq!(c.derivative(5.0), Vec3::ZERO);
    }
}
