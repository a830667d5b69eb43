//! Checking values as they come out of the file: finite, positive, in range, non-degenerate;
//! each problem becomes a finding at the value's place in the file.

use crate::diagnostic::Finding;
use crate::spec::*;
use motes::prelude::*;
use motes::{Ease, Key};
use std::ops::Range;
use toml::Spanned;

/// The renderer's built-in textures (`texture = "builtin:puff"`); this crate does not depend on
/// the renderer, whose `Texture::BUILTIN` a test checks this against.
pub const BUILTIN_TEXTURES: [&str; 4] = ["puff", "spark", "smoke-sheet", "flame-sheet"];

/// Collects findings while converting.
pub(crate) struct Checker {
    pub findings: Vec<Finding>,
    /// The scene file's folder, for relative paths.
    pub dir: Option<std::path::PathBuf>,
    /// The scene file's text, to place findings inside strings (formulas).
    pub source: std::sync::Arc<str>,
}

pub(crate) fn span_of<T>(s: &Spanned<T>) -> Option<Range<usize>> {
    Some(s.span())
}

impl Checker {
    /// The path of a file the scene names, resolved against the scene's folder; an error if it
    /// does not exist.
    pub(crate) fn existing_file(&mut self, name: &Spanned<String>, what: &str) -> std::path::PathBuf {
        // The renderer's built-in textures need no file.
        if let Some(builtin) = name.get_ref().strip_prefix("builtin:") {
            if !BUILTIN_TEXTURES.contains(&builtin) {
                self.error(
                    format!("there is no built-in texture \"{builtin}\""),
                    span_of(name),
                    Some(&format!(
                        "the built-in textures are {}",
                        BUILTIN_TEXTURES.map(|t| format!("builtin:{t}")).join(", ")
                    )),
                );
            }
            return std::path::PathBuf::from(name.get_ref());
        }
        let path = self.dir.clone().unwrap_or_default().join(name.get_ref());
        if !path.is_file() {
            self.error(
                format!("the {what} {} does not exist", path.display()),
                span_of(name),
                Some("give a PNG file, relative to the scene file"),
            );
        }
        path
    }

    pub(crate) fn error(&mut self, msg: impl Into<String>, span: Option<Range<usize>>, help: Option<&str>) {
        let mut f = Finding::error(msg, span);
        if let Some(h) = help {
            f = f.with_help(h);
        }
        self.findings.push(f);
    }

    pub(crate) fn warn(&mut self, msg: impl Into<String>, span: Option<Range<usize>>, help: &str) {
        self.findings.push(Finding::warning(msg, span).with_help(help));
    }

    /// A finite number, else an error (and a harmless stand-in).
    pub(crate) fn finite(&mut self, v: f32, what: &str, span: Option<Range<usize>>) -> f32 {
        if v.is_finite() {
            v
        } else {
            self.error(
                format!("{what} must be a finite number, found {v}"),
                span,
                Some("use an ordinary number such as 1.0"),
            );
            1.0
        }
    }

    pub(crate) fn positive(&mut self, s: &Spanned<f32>, what: &str, unit: &str) -> f32 {
        let v = self.finite(*s.get_ref(), what, span_of(s));
        if v <= 0.0 {
            self.error(
                format!("{what} must be positive, found {v}"),
                span_of(s),
                Some(&format!("give {what} in {unit}, greater than 0")),
            );
            return 1.0;
        }
        v
    }

    pub(crate) fn non_negative(&mut self, s: &Spanned<f32>, what: &str) -> f32 {
        let v = self.finite(*s.get_ref(), what, span_of(s));
        if v < 0.0 {
            self.error(format!("{what} must not be negative, found {v}"), span_of(s), None);
            return 0.0;
        }
        v
    }

    pub(crate) fn unit_interval(&mut self, s: &Option<Spanned<f32>>, what: &str, default: f32) -> f32 {
        let Some(s) = s else { return default };
        let v = self.finite(*s.get_ref(), what, span_of(s));
        if !(0.0..=1.0).contains(&v) {
            self.error(format!("{what} must lie in [0, 1], found {v}"), span_of(s), Some("0 is none, 1 is full"));
            return default;
        }
        v
    }

    pub(crate) fn direction(&mut self, s: &Spanned<V3>, what: &str) -> Vec3 {
        let v = Vec3::from_array(*s.get_ref());
        if !v.is_finite() {
            self.error(format!("{what} must have finite components, found {v}"), span_of(s), None);
            return Vec3::Y;
        }
        if v.length() < 1e-12 {
            self.error(
                format!("{what} has length zero"),
                span_of(s),
                Some("give a direction such as [0, 1, 0]; it is normalised for you"),
            );
            return Vec3::Y;
        }
        v.normalize()
    }

    pub(crate) fn vec(&mut self, v: V3, what: &str, span: Option<Range<usize>>) -> Vec3 {
        let v = Vec3::from_array(v);
        if !v.is_finite() {
            self.error(format!("{what} must have finite components, found {v}"), span, None);
            return Vec3::ZERO;
        }
        v
    }

    /// Keyframe times must be finite and increase: two keys at one time (or out of order) are
    /// an error, not a silent jump.
    pub(crate) fn key_times(
        &mut self,
        times: impl Iterator<Item = f32>,
        what: &str,
        span: Option<Range<usize>>,
    ) -> bool {
        let mut last = f32::NEG_INFINITY;
        for t in times {
            if !t.is_finite() {
                self.error(format!("{what}: a key's time must be a finite number, found {t}"), span, None);
                return false;
            }
            if t <= last {
                self.error(
                    format!("{what}: key times must increase, found {t} s after {last} s"),
                    span,
                    Some("give each key its own time, in order; for a jump, put two keys a little apart"),
                );
                return false;
            }
            last = t;
        }
        true
    }

    pub(crate) fn curve(&mut self, c: &CurveSpec, what: &str, span: Option<Range<usize>>) -> Curve<f32> {
        match c {
            CurveSpec::Constant(v) => Curve::Constant(self.finite(*v, what, span)),
            CurveSpec::Keys(keys) => self.keyed(keys, Ease::Linear, what, span),
            CurveSpec::Eased(e) => {
                let ease = crate::animation_config::ease(self, e.ease.as_deref(), span.clone());
                self.keyed(&e.keys, ease, what, span)
            }
        }
    }

    fn keyed(&mut self, keys: &[[f32; 2]], ease: Ease, what: &str, span: Option<Range<usize>>) -> Curve<f32> {
        if keys.is_empty() {
            self.error(
                format!("{what} has no keys"),
                span,
                Some("give at least one [time, value] pair, or a plain number"),
            );
            return Curve::Constant(0.0);
        }
        let mut out = Vec::with_capacity(keys.len());
        for [t, v] in keys {
            out.push((self.finite(*t, what, span.clone()), self.finite(*v, what, span.clone())));
        }
        if !self.key_times(keys.iter().map(|k| k[0]), what, span) {
            return Curve::Constant(out[0].1);
        }
        Curve::eased(out, ease)
    }

    /// A distribution; `lower` is the smallest mean allowed (exclusive when `strict`).
    pub(crate) fn dist(
        &mut self,
        s: &Spanned<DistSpec>,
        what: &str,
        unit: &str,
        lower: Option<(f32, bool)>,
    ) -> Distribution {
        let span = span_of(s);
        let d = match s.get_ref() {
            // An infinite lifetime is an immortal particle.
            DistSpec::Constant(v) if what == "lifetime" && *v == f32::INFINITY => Distribution::Constant(*v),
            DistSpec::Constant(v) => Distribution::Constant(self.finite(*v, what, span.clone())),
            DistSpec::Table(t) => {
                let mean = self.curve(&t.mean, what, span.clone());
                match (&t.range, &t.deviation) {
                    (Some(_), Some(_)) => {
                        self.error(
                            format!("{what} has both `range` (uniform) and `deviation` (normal)"),
                            span.clone(),
                            Some("keep one: `range` for mean ± range, `deviation` for a normal distribution"),
                        );
                        Distribution::Constant(0.0)
                    }
                    (Some(r), None) => Distribution::Uniform { mean, range: self.curve(r, what, span.clone()) },
                    (None, Some(d)) => Distribution::Normal { mean, deviation: self.curve(d, what, span.clone()) },
                    (None, None) => Distribution::Uniform { mean, range: 0.0.into() },
                }
            }
        };
        let min_mean = match &d {
            Distribution::Constant(v) => *v,
            Distribution::Uniform { mean, .. } | Distribution::Normal { mean, .. } => match mean {
                Curve::Constant(v) => *v,
                Curve::Keys(k) => k.iter().map(|k| k.value).fold(f32::INFINITY, f32::min),
            },
        };
        // The smallest value a uniform distribution draws, mean − |range|: linear curves have
        // it at one of their key times; eased ones are sampled between their keys as well.
        if let (Some((lo, strict)), Distribution::Uniform { mean, range }) = (lower, &d) {
            let times = |c: &Curve<f32>| match c {
                Curve::Constant(_) => vec![0.0],
                Curve::Keys(k) => k
                    .windows(2)
                    .flat_map(|w| {
                        let n = if w[0].ease == Ease::Linear { 1 } else { 32 };
                        (0..n).map(move |j| w[0].t + (w[1].t - w[0].t) * j as f32 / n as f32)
                    })
                    .chain(k.last().map(|k| k.t))
                    .collect(),
            };
            let low = times(mean)
                .into_iter()
                .chain(times(range))
                .map(|t| mean.eval(t) - range.eval(t).abs())
                .fold(f32::INFINITY, f32::min);
            if min_mean >= lo && (low < lo || (strict && low <= lo && what == "mass")) {
                self.error(
                    format!("{what} is drawn from mean − range = {low} up: below {lo} {unit}"),
                    span.clone(),
                    Some(&format!("keep range below the mean so that every {what} is above {lo}")),
                );
            }
        }
        if let Some((lo, strict)) = lower
            && (min_mean < lo || (strict && min_mean <= lo))
        {
            let cmp = if strict { "greater than" } else { "at least" };
            self.error(
                format!("{what} must be {cmp} {lo} {unit}, found a mean of {min_mean}"),
                span,
                Some(&format!("{what} is in {unit}")),
            );
        }
        d
    }

    pub(crate) fn color(&mut self, c: &ColorSpec, span: Option<Range<usize>>) -> Vec4 {
        match c {
            ColorSpec::Linear(v) => {
                let v = Vec4::from_array(*v);
                if !v.is_finite() {
                    self.error("colour components must be finite", span, None);
                    return Vec4::ONE;
                }
                v
            }
            ColorSpec::Hex(s) => match parse_hex(s) {
                Some(v) => v,
                None => {
                    self.error(
                        format!("`{s}` is not a colour"),
                        span,
                        Some("write \"#rrggbb\" or \"#rrggbbaa\" (sRGB hex), or [r, g, b, a] in linear light"),
                    );
                    Vec4::ONE
                }
            },
        }
    }

    /// An over-life ramp from its stops: values spread evenly over the life, or each `[t, value]`
    /// at normalised age t (from 0 to 1, increasing). The two forms do not mix.
    pub(crate) fn ramp<T: Copy + motes::curve::Lerp>(
        &mut self,
        stops: &[(Option<f32>, T)],
        what: &str,
        span: Option<Range<usize>>,
    ) -> Option<Curve<T>> {
        let keyed = stops.iter().filter(|s| s.0.is_some()).count();
        if keyed > 0 && keyed < stops.len() {
            self.error(
                format!("{what} mixes plain stops with [t, value] stops"),
                span,
                Some("give every stop as a value (spread evenly) or every stop as [t, value]"),
            );
            return None;
        }
        if keyed > 0 {
            let ts: Vec<f32> = stops.iter().filter_map(|s| s.0).collect();
            if ts.iter().any(|t| !(0.0..=1.0).contains(t)) || ts.windows(2).any(|w| w[1] <= w[0]) {
                self.error(
                    format!("the stops of {what} must be at ages t from 0 to 1, increasing; found {ts:?}"),
                    span,
                    Some("t is the particle's age over its lifetime: 0 at birth, 1 at death"),
                );
                return None;
            }
            return Some(match stops.len() {
                1 => Curve::Constant(stops[0].1),
                _ => Curve::Keys(stops.iter().map(|&(t, value)| Key::new(t.unwrap_or(0.0), value)).collect()),
            });
        }
        match stops.len() {
            0 => {
                self.error(
                    format!("{what} is a ramp with no stops"),
                    span,
                    Some("give at least one value; stops are spread evenly over the life"),
                );
                None
            }
            1 => Some(Curve::Constant(stops[0].1)),
            n => Some(Curve::Keys(
                stops.iter().enumerate().map(|(i, &(_, v))| Key::new(i as f32 / (n - 1) as f32, v)).collect(),
            )),
        }
    }
}

/// `#rrggbb` or `#rrggbbaa`, sRGB-encoded, to linear RGBA.
fn parse_hex(s: &str) -> Option<Vec4> {
    motes::color::hex_to_linear(s)
}
