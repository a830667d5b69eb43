//! Keyframed curves: a value that varies over time (or over normalised age).
//!
//! Curves drive the "average and variance functions over time" of lecture 000, animated emitter
//! transforms, animated force parameters and over-life ramps. Each key says how the curve
//! leaves it ([`Ease`]): linearly (the default), held, with slow-in/slow-out, along a spline
//! through the keys, or along a B-spline the keys control. Outside the keys the curve is clamped
//! to the first and last value.

use glam::{Quat, Vec3, Vec4};

/// A value that can be interpolated between two keys.
pub trait Lerp: Copy {
    /// The value a fraction `s` in `[0, 1]` of the way from `self` to `other`.
    #[must_use]
    fn lerp_to(self, other: Self, s: f32) -> Self;

    /// Its components, for the cubic eases ([`Ease::Spline`], [`Ease::BSpline`]); `None` for a
    /// value that does not combine linearly (a rotation), which then eases along its slerp
    /// with slow-in/slow-out instead.
    #[must_use]
    fn lanes(self) -> Option<[f32; 4]> {
        None
    }

    /// The value with components `lanes` (the inverse of [`Lerp::lanes`]).
    #[must_use]
    fn from_lanes(lanes: [f32; 4]) -> Self;
}

impl Lerp for f32 {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self + (other - self) * s
    }
    fn lanes(self) -> Option<[f32; 4]> {
        Some([self, 0.0, 0.0, 0.0])
    }
    fn from_lanes(l: [f32; 4]) -> Self {
        l[0]
    }
}

impl Lerp for Vec3 {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self + (other - self) * s
    }
    fn lanes(self) -> Option<[f32; 4]> {
        Some([self.x, self.y, self.z, 0.0])
    }
    fn from_lanes(l: [f32; 4]) -> Self {
        Vec3::new(l[0], l[1], l[2])
    }
}

impl Lerp for Vec4 {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self + (other - self) * s
    }
    fn lanes(self) -> Option<[f32; 4]> {
        Some(self.to_array())
    }
    fn from_lanes(l: [f32; 4]) -> Self {
        Vec4::from_array(l)
    }
}

impl Lerp for Quat {
    fn lerp_to(self, other: Self, s: f32) -> Self {
        self.slerp(other, s)
    }
    fn from_lanes(l: [f32; 4]) -> Self {
        Quat::from_array(l).normalize()
    }
}

/// How a curve goes from one key to the next. Default [`Ease::Linear`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ease {
    /// A straight line to the next key.
    #[default]
    Linear,
    /// The key's value held until the next key (a step).
    Hold,
    /// Slow-in/slow-out: a cubic Hermite segment with zero slope at both keys,
    /// v₀ + (v₁ − v₀)·s²(3 − 2s).
    Smooth,
    /// A C¹ cubic Hermite spline through the keys: the slope at each key is the mean of the
    /// secants on either side (one-sided at the ends), limited per component so that the curve
    /// never overshoots its keys (Fritsch–Carlson): monotone data stay monotone.
    Spline,
    /// A uniform cubic B-spline with the keys as control points, one segment per pair of keys
    /// (C² for evenly spaced keys). It passes through the first and last key but only near the
    /// others, and stays within the keys' range, component by component.
    BSpline,
}

impl Ease {
    /// Every ease by its scene-file word.
    pub const WORDS: &[(&str, Ease)] = &[
        ("linear", Ease::Linear),
        ("hold", Ease::Hold),
        ("smooth", Ease::Smooth),
        ("spline", Ease::Spline),
        ("bspline", Ease::BSpline),
    ];

    /// The ease a scene-file word names.
    #[must_use]
    pub fn from_word(word: &str) -> Option<Ease> {
        Ease::WORDS.iter().find(|(w, _)| *w == word).map(|(_, e)| *e)
    }
}

/// One key of a [`Curve`]: a value at a time (seconds, or normalised age for over-life curves).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key<T> {
    /// Where the key sits on the curve's axis.
    pub t: f32,
    /// The value at `t`.
    pub value: T,
    /// How the curve goes from this key to the next. Default linear.
    pub ease: Ease,
}

impl<T> Key<T> {
    /// A key with linear ease.
    pub fn new(t: f32, value: T) -> Self {
        Key { t, value, ease: Ease::Linear }
    }
}

/// A constant or a keyframed value.
#[derive(Clone, Debug, PartialEq)]
pub enum Curve<T> {
    /// The same value everywhere.
    Constant(T),
    /// Keys sorted by `t`, at least one, each easing to the next; clamped outside.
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
    /// A keyed curve from `(t, value)` pairs, sorted here by `t`, linear between keys.
    ///
    /// # Panics
    /// If `keys` is empty or a `t` is NaN. Scene loaders check this before calling.
    #[must_use]
    pub fn keys(keys: impl IntoIterator<Item = (f32, T)>) -> Self {
        Curve::eased(keys, Ease::Linear)
    }

    /// A keyed curve from `(t, value)` pairs, sorted here by `t`, every key easing by `ease`.
    ///
    /// # Panics
    /// If `keys` is empty or a `t` is NaN. Scene loaders check this before calling.
    #[must_use]
    pub fn eased(keys: impl IntoIterator<Item = (f32, T)>, ease: Ease) -> Self {
        let mut keys: Vec<Key<T>> = keys.into_iter().map(|(t, value)| Key { t, value, ease }).collect();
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
                // A B-spline passes near its inner keys, not through them: at a key the value
                // is the segment's start.
                if s > 0.0 || (keys[i].ease == Ease::BSpline && i + 1 < keys.len()) {
                    segment(keys, i, s)
                } else {
                    keys[i].value
                }
            }
        }
    }

    /// True if the curve is a constant (no keys to evaluate).
    #[must_use]
    pub fn is_constant(&self) -> bool {
        matches!(self, Curve::Constant(_)) || matches!(self, Curve::Keys(k) if k.len() == 1)
    }

    /// The slope of the curve at `t` (units per second), component by component: zero outside
    /// the keys, for constants, and for values without components (rotations).
    #[must_use]
    pub fn slope(&self, t: f32) -> Option<T> {
        let Curve::Keys(keys) = self else { return None };
        if keys.len() < 2 || t < keys[0].t || t >= keys[keys.len() - 1].t {
            return None;
        }
        let (i, s) = locate(keys, t);
        let span = keys[i + 1].t - keys[i].t;
        if span <= 0.0 {
            return None;
        }
        let (a, b) = (keys[i].value.lanes()?, keys[i + 1].value.lanes()?);
        let d = match keys[i].ease {
            Ease::Linear => lanes_map(|l| (b[l] - a[l]) / span),
            Ease::Hold => [0.0; 4],
            Ease::Smooth => lanes_map(|l| (b[l] - a[l]) / span * 6.0 * s * (1.0 - s)),
            Ease::Spline => {
                let (m0, m1) = (spline_tangent(keys, i)?, spline_tangent(keys, i + 1)?);
                let (d00, d10, d01, d11) = hermite_slopes(s);
                lanes_map(|l| (d00 * a[l] + d01 * b[l]) / span + d10 * m0[l] + d11 * m1[l])
            }
            Ease::BSpline => {
                let p = bspline_points(keys, i)?;
                let w = bspline_slopes(s);
                lanes_map(|l| (0..4).map(|k| w[k] * p[k][l]).sum::<f32>() / span)
            }
        };
        Some(T::from_lanes(d))
    }
}

/// The value a fraction `s` in (0, 1) along the segment from key `i` to key `i + 1`.
fn segment<T: Lerp>(keys: &[Key<T>], i: usize, s: f32) -> T {
    let (a, b) = (keys[i].value, keys[i + 1].value);
    let smooth = s * s * (3.0 - 2.0 * s);
    match keys[i].ease {
        Ease::Linear => a.lerp_to(b, s),
        Ease::Hold => a,
        Ease::Smooth => a.lerp_to(b, smooth),
        Ease::Spline => match (a.lanes(), b.lanes(), spline_tangent(keys, i), spline_tangent(keys, i + 1)) {
            (Some(pa), Some(pb), Some(m0), Some(m1)) => {
                let span = keys[i + 1].t - keys[i].t;
                let (h00, h10, h01, h11) = hermite(s);
                T::from_lanes(lanes_map(|l| h00 * pa[l] + h01 * pb[l] + span * (h10 * m0[l] + h11 * m1[l])))
            }
            _ => a.lerp_to(b, smooth),
        },
        Ease::BSpline => match bspline_points(keys, i) {
            Some(p) => {
                let w = bspline_weights(s);
                T::from_lanes(lanes_map(|l| (0..4).map(|k| w[k] * p[k][l]).sum()))
            }
            None => a.lerp_to(b, smooth),
        },
    }
}

fn lanes_map(f: impl Fn(usize) -> f32) -> [f32; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// The cubic Hermite basis h₀₀, h₁₀, h₀₁, h₁₁ at `s`.
fn hermite(s: f32) -> (f32, f32, f32, f32) {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2)
}

/// The basis's derivatives in `s`.
fn hermite_slopes(s: f32) -> (f32, f32, f32, f32) {
    let s2 = s * s;
    (6.0 * s2 - 6.0 * s, 3.0 * s2 - 4.0 * s + 1.0, -6.0 * s2 + 6.0 * s, 3.0 * s2 - 2.0 * s)
}

/// The secant from key `k` to key `k + 1`, per time unit.
fn secant(a: [f32; 4], b: [f32; 4], span: f32) -> [f32; 4] {
    lanes_map(|l| if span > 0.0 { (b[l] - a[l]) / span } else { 0.0 })
}

/// The spline's slope at key `k` (per time unit): the mean of the neighbouring secants, zero
/// where they differ in sign, and at most three times the smaller (Fritsch–Carlson), per lane.
fn spline_tangent<T: Lerp>(keys: &[Key<T>], k: usize) -> Option<[f32; 4]> {
    let p = keys[k].value.lanes()?;
    let before = if k > 0 { Some(secant(keys[k - 1].value.lanes()?, p, keys[k].t - keys[k - 1].t)) } else { None };
    let after =
        if k + 1 < keys.len() { Some(secant(p, keys[k + 1].value.lanes()?, keys[k + 1].t - keys[k].t)) } else { None };
    Some(match (before, after) {
        (Some(d0), Some(d1)) => lanes_map(|l| {
            if d0[l] * d1[l] <= 0.0 {
                0.0
            } else {
                let m = 0.5 * (d0[l] + d1[l]);
                m.signum() * m.abs().min(3.0 * d0[l].abs().min(d1[l].abs()))
            }
        }),
        (Some(d), None) | (None, Some(d)) => d,
        (None, None) => [0.0; 4],
    })
}

/// The four control points of B-spline segment `i`: keys i − 1 … i + 2. Where the run of
/// B-spline segments starts or ends (the first or last key, or a neighbouring segment of
/// another ease) the outer point is mirrored through the run's end key (2·P₀ − P₁), so that
/// the curve starts and ends on it and joins the other eases without a jump.
fn bspline_points<T: Lerp>(keys: &[Key<T>], i: usize) -> Option<[[f32; 4]; 4]> {
    let n = keys.len();
    let mirror = |end: usize, other: usize| -> Option<[f32; 4]> {
        let (a, b) = (keys[end].value.lanes()?, keys[other].value.lanes()?);
        Some(lanes_map(|l| 2.0 * a[l] - b[l]))
    };
    let before =
        if i > 0 && keys[i - 1].ease == Ease::BSpline { keys[i - 1].value.lanes()? } else { mirror(i, i + 1)? };
    let after =
        if i + 2 < n && keys[i + 1].ease == Ease::BSpline { keys[i + 2].value.lanes()? } else { mirror(i + 1, i)? };
    Some([before, keys[i].value.lanes()?, keys[i + 1].value.lanes()?, after])
}

/// The uniform cubic B-spline basis at `s`.
fn bspline_weights(s: f32) -> [f32; 4] {
    let (s2, s3) = (s * s, s * s * s);
    let u = 1.0 - s;
    [u * u * u / 6.0, (3.0 * s3 - 6.0 * s2 + 4.0) / 6.0, (-3.0 * s3 + 3.0 * s2 + 3.0 * s + 1.0) / 6.0, s3 / 6.0]
}

/// The basis's derivatives in `s`.
fn bspline_slopes(s: f32) -> [f32; 4] {
    let u = 1.0 - s;
    [-0.5 * u * u, (9.0 * s * s - 12.0 * s) / 6.0, (-9.0 * s * s + 6.0 * s + 3.0) / 6.0, 0.5 * s * s]
}

impl Curve<f32> {
    /// The curve with every value times `k` (a change of units); times and eases kept.
    #[must_use]
    pub fn scaled(self, k: f32) -> Self {
        match self {
            Curve::Constant(v) => Curve::Constant(v * k),
            Curve::Keys(keys) => Curve::Keys(keys.into_iter().map(|key| Key { value: key.value * k, ..key }).collect()),
        }
    }
}

impl Curve<Vec3> {
    /// ∫₀ᵗ of the curve (units × seconds): a rate's accumulated travel. Each key segment is
    /// integrated by 3-point Gauss–Legendre, exact for every ease (all are cubic or simpler
    /// between keys); outside the keys the curve holds its end values.
    #[must_use]
    pub fn integral(&self, t: f32) -> Vec3 {
        let keys = match self {
            Curve::Constant(v) => return *v * t,
            Curve::Keys(k) => k,
        };
        if t <= 0.0 {
            return self.eval(0.0) * t;
        }
        let (t, first, last) = (f64::from(t), &keys[0], &keys[keys.len() - 1]);
        let mut total = first.value.as_dvec3() * f64::from(first.t).clamp(0.0, t);
        const NODES: [(f64, f64); 3] =
            [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];
        for w in keys.windows(2) {
            let (a, b) = (f64::from(w[0].t).max(0.0), f64::from(w[1].t).min(t));
            if b <= a {
                continue;
            }
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            for (x, weight) in NODES {
                total += self.eval((mid + half * x) as f32).as_dvec3() * (weight * half);
            }
        }
        total += last.value.as_dvec3() * (t - f64::from(last.t).max(0.0)).max(0.0);
        total.as_vec3()
    }

    /// The slope of the curve at `t` (units per second): zero outside the keys and for constants.
    #[must_use]
    pub fn derivative(&self, t: f32) -> Vec3 {
        self.slope(t).unwrap_or(Vec3::ZERO)
    }

    /// The length of the path the curve traces from its start to `t` (metres for a position
    /// curve): 0 for a constant, the sum of the key segments' lengths up to `t` otherwise
    /// (curved segments measured along 32 chords).
    #[must_use]
    pub fn arc_length(&self, t: f32) -> f64 {
        let Curve::Keys(keys) = self else { return 0.0 };
        let mut total = 0.0f64;
        for i in 0..keys.len().saturating_sub(1) {
            let (k0, k1) = (&keys[i], &keys[i + 1]);
            if t <= k0.t {
                break;
            }
            let whole = t >= k1.t || k1.t <= k0.t;
            let s = if whole { 1.0 } else { (t - k0.t) / (k1.t - k0.t) };
            total += segment_length(keys, i, s);
            if !whole {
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
        for i in 0..keys.len().saturating_sub(1) {
            let (k0, k1) = (&keys[i], &keys[i + 1]);
            let seg = segment_length(keys, i, 1.0);
            if seg > 0.0 && total + seg >= length {
                let want = length - total;
                if k0.ease == Ease::Linear {
                    let f = (want / seg).clamp(0.0, 1.0) as f32;
                    return Some(k0.t + (k1.t - k0.t) * f);
                }
                // The length along the segment grows with s: bisect for it.
                let (mut lo, mut hi) = (0.0f32, 1.0f32);
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    if segment_length(keys, i, mid) < want { lo = mid } else { hi = mid }
                }
                return Some(k0.t + (k1.t - k0.t) * hi);
            }
            total += seg;
        }
        None
    }
}

/// The length of segment `i` of a path from its start to the fraction `s` along its time.
fn segment_length(keys: &[Key<Vec3>], i: usize, s: f32) -> f64 {
    let (k0, k1) = (&keys[i], &keys[i + 1]);
    let chord = (k1.value - k0.value).length() as f64;
    match k0.ease {
        Ease::Linear => chord * s as f64,
        // A held value jumps: no path is travelled.
        Ease::Hold => 0.0,
        Ease::Smooth => chord * (s * s * (3.0 - 2.0 * s)) as f64,
        Ease::Spline | Ease::BSpline => {
            const CHORDS: usize = 32;
            let mut prev = if s > 0.0 { segment(keys, i, 0.0) } else { return 0.0 };
            let mut total = 0.0f64;
            for c in 1..=CHORDS {
                let next = segment(keys, i, s * c as f32 / CHORDS as f32);
                total += (next - prev).length() as f64;
                prev = next;
            }
            total
        }
    }
}

/// The segment holding `t` and the fraction along it; `s == 0` means "exactly key `i`".
fn locate<T>(keys: &[Key<T>], t: f32) -> (usize, f32) {
    let last = keys.len() - 1;
    // A time that is not a number is held at the first key, not a panic.
    if t <= keys[0].t || last == 0 || t.is_nan() {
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

    /// The slope by central differences, for checking the analytic one.
    fn numeric_slope(c: &Curve<f32>, t: f32) -> f32 {
        let h = 1e-3;
        (c.eval(t + h) - c.eval(t - h)) / (2.0 * h)
    }

    /// Issue 19: slow-in/slow-out hits every key with its value and zero slope, and its slope
    /// between keys is the derivative of the Hermite segment.
    #[test]
    fn issue_19_smooth_ease_hits_its_keys_with_zero_slope() {
        let c = Curve::eased([(0.0, 1.0), (2.0, 5.0), (3.0, -1.0)], Ease::Smooth);
        for (t, v) in [(0.0, 1.0), (2.0, 5.0), (3.0, -1.0)] {
            assert_eq!(c.eval(t), v);
        }
        // Zero slope on both sides of every key: exactly at the key, and tending to zero.
        assert_eq!((c.slope(0.0), c.slope(2.0)), (Some(0.0), Some(0.0)));
        for t in [1e-4f32, 2.0 - 1e-4, 2.0 + 1e-4, 3.0 - 1e-4] {
            assert!(c.slope(t).unwrap().abs() < 5e-3, "slope {} at {t}", c.slope(t).unwrap());
        }
        // Half way the slope is 1.5× the secant; the numeric slope agrees everywhere.
        assert!((c.slope(1.0).unwrap() - 1.5 * 2.0).abs() < 1e-5);
        for t in [0.3f32, 1.1, 2.4] {
            assert!((c.slope(t).unwrap() - numeric_slope(&c, t)).abs() < 1e-2, "at {t}");
        }
        assert_eq!(c.eval(1.0), 3.0);
    }

    /// The spline passes through its keys with a continuous slope and never overshoots them:
    /// monotone keys give a monotone curve.
    #[test]
    fn spline_is_continuous_through_its_keys_and_does_not_overshoot() {
        let keys = [(0.0, 0.0), (1.0, 0.1), (1.5, 3.0), (3.0, 3.2), (4.0, 10.0)];
        let c = Curve::eased(keys, Ease::Spline);
        for (t, v) in keys {
            assert!((c.eval(t) - v).abs() < 1e-6);
        }
        let mut last = c.eval(0.0);
        for k in 1..=4000 {
            let v = c.eval(k as f32 * 0.001);
            assert!(v >= last - 1e-6, "not monotone at {}", k as f32 * 0.001);
            last = v;
        }
        // C¹: the slope on both sides of an inner key agrees.
        for (t, _) in &keys[1..4] {
            let (l, r) = (c.slope(t - 1e-4).unwrap(), c.slope(t + 1e-4).unwrap());
            assert!((l - r).abs() < 0.02 * l.abs().max(1.0), "kink at {t}: {l} vs {r}");
        }
        for t in [0.5f32, 1.2, 2.0, 3.7] {
            assert!((c.slope(t).unwrap() - numeric_slope(&c, t)).abs() < 2e-2, "at {t}");
        }
    }

    /// The B-spline starts and ends on its end keys, stays within the keys' range, and its
    /// slope is continuous at every key.
    #[test]
    fn bspline_ends_on_its_end_keys_and_stays_within_their_range() {
        let keys = [(0.0, 1.0), (1.0, 4.0), (2.0, -2.0), (3.0, 3.0), (4.0, 2.0)];
        let c = Curve::eased(keys, Ease::BSpline);
        assert!((c.eval(0.0) - 1.0).abs() < 1e-6 && (c.eval(4.0) - 2.0).abs() < 1e-6);
        assert!((c.eval(3.9999) - 2.0).abs() < 1e-3);
        for k in 0..=400 {
            let v = c.eval(k as f32 * 0.01);
            assert!((-2.0..=4.0).contains(&v), "{v} at {}", k as f32 * 0.01);
        }
        for (t, _) in &keys[1..4] {
            let (l, r) = (c.slope(t - 1e-4).unwrap(), c.slope(t + 1e-4).unwrap());
            assert!((l - r).abs() < 1e-2, "kink at {t}: {l} vs {r}");
        }
        assert!((c.slope(1.5).unwrap() - numeric_slope(&c, 1.5)).abs() < 1e-2);
    }

    /// At a key time the B-spline has the value it tends to on both sides (no jump), and a run
    /// of B-spline keys joins a linear one on its end key.
    #[test]
    fn bspline_is_continuous_at_its_keys_and_joins_other_eases() {
        let keys = [(0.0, 1.0), (1.0, 4.0), (2.0, -2.0), (3.0, 3.0)];
        let c = Curve::eased(keys, Ease::BSpline);
        for t in [1.0f32, 2.0] {
            let (l, at, r) = (c.eval(t - 1e-4), c.eval(t), c.eval(t + 1e-4));
            assert!((l - at).abs() < 1e-2 && (r - at).abs() < 1e-2, "jump at {t}: {l} {at} {r}");
        }
        let Curve::Keys(mut k) = c else { panic!() };
        k[2].ease = Ease::Linear;
        let mixed = Curve::Keys(k);
        assert!((mixed.eval(2.0 - 1e-5) + 2.0).abs() < 1e-3, "{}", mixed.eval(2.0 - 1e-5));
        assert_eq!(mixed.eval(2.5), 0.5);
        assert_eq!(Curve::keys([(0.0, 1.0), (1.0, 2.0)]).eval(f32::NAN), 1.0);
    }

    #[test]
    fn hold_keeps_each_value_until_the_next_key() {
        let c = Curve::eased([(0.0, 1.0), (1.0, 2.0)], Ease::Hold);
        assert_eq!(c.eval(0.999), 1.0);
        assert_eq!(c.eval(1.0), 2.0);
    }

    /// A curved path's length is measured along it: a spline through a quarter circle's points
    /// is longer than its chords and close to the arc, and the inverse finds the same time.
    #[test]
    fn spline_path_length_follows_the_curve() {
        let pts: Vec<(f32, Vec3)> = (0..=8)
            .map(|k| {
                let a = k as f32 / 8.0 * std::f32::consts::FRAC_PI_2;
                (k as f32, Vec3::new(a.cos(), a.sin(), 0.0))
            })
            .collect();
        let c = Curve::eased(pts, Ease::Spline);
        let l = c.arc_length(8.0);
        assert!((l - std::f64::consts::FRAC_PI_2).abs() < 2e-3, "{l}");
        let t = c.time_at_length(l / 2.0).unwrap();
        assert!((c.arc_length(t) - l / 2.0).abs() < 1e-4 && (t - 4.0).abs() < 0.05, "{t}");
        // Smooth keeps the straight path; only the timing changes.
        let s = Curve::eased([(0.0, Vec3::ZERO), (1.0, Vec3::X * 2.0)], Ease::Smooth);
        assert!((s.arc_length(0.5) - 1.0).abs() < 1e-6 && (s.time_at_length(1.0).unwrap() - 0.5).abs() < 1e-5);
    }

    #[test]
    fn rotations_ease_along_their_slerp() {
        let (a, b) = (Quat::IDENTITY, Quat::from_rotation_y(1.0));
        let c = Curve::eased([(0.0, a), (1.0, b)], Ease::Spline);
        let q = c.eval(0.25);
        let s = 0.25f32 * 0.25 * (3.0 - 2.0 * 0.25);
        assert!(q.angle_between(a.slerp(b, s)) < 1e-5);
    }
}
