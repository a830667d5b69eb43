//! Eases and animated force parameters in scene files.
//!
//! - `ease = "smooth"` on a keyed curve (a key of `position`, `rotation` or a gust, or a
//!   `{ keys, ease }` curve) picks how the curve leaves its keys: `linear`, `hold`, `smooth`
//!   (slow-in/slow-out), `spline` or `bspline` ([`motes::Ease`]).
//! - `animate = { PARAM = CURVE, … }` in a `[[force]]` table puts any parameter the force's kind
//!   names on a curve over simulation time: `animate.strength = [[0, 0], [2, 6]]` or
//!   `animate.axis = { keys = [[0, [0, 1, 0]], [4, [1, 1, 0]]], ease = "spline" }`.

use crate::checker::{Checker, span_of};
use crate::spec::V3;
use glam::Vec3;
use motes::animate::{Animation, ParamKind, Track};
use motes::{Curve, Ease, ForceKind};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// The ease words, for hints and the editor.
pub const EASES: [&str; 5] = ["linear", "hold", "smooth", "spline", "bspline"];

/// `ease = "…"`: the ease it names (linear when absent); an unknown word is an error at `at`
/// (the key or curve holding it: inside a value that takes several forms, the word has no span
/// of its own).
pub(crate) fn ease(ck: &mut Checker, word: Option<&str>, at: Option<Range<usize>>) -> Ease {
    let Some(w) = word else { return Ease::Linear };
    match Ease::from_word(w) {
        Some(e) => e,
        None => {
            let hint = match crate::diagnostic::did_you_mean(w, EASES) {
                Some(s) => format!("did you mean \"{s}\"? The eases are {}", EASES.join(", ")),
                None => format!("the eases are {}", EASES.join(", ")),
            };
            ck.error(format!("unknown ease \"{w}\""), at, Some(&hint));
            Ease::Linear
        }
    }
}

/// One key of an animated parameter: `[t, number]` or `[t, [x, y, z]]`.
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(untagged)]
pub enum ParamKey {
    /// A number at a time (s).
    Number(f32, f32),
    /// A vector at a time (s).
    Vector(f32, V3),
}

impl ParamKey {
    fn t(&self) -> f32 {
        match self {
            ParamKey::Number(t, _) | ParamKey::Vector(t, _) => *t,
        }
    }
}

/// An animated parameter's curve: its keys, or `{ keys, ease }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum TrackSpec {
    /// Keys, linear between them.
    Keys(Vec<ParamKey>),
    /// Keys with an ease.
    Eased(EasedTrack),
}

/// `{ keys = [[t, value], …], ease = "smooth" }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct EasedTrack {
    /// The keys, in increasing time.
    pub keys: Vec<ParamKey>,
    /// How the curve leaves each key. Default linear.
    pub ease: Option<String>,
}

/// The `animate` table of a `[[force]]`: parameter name → curve.
pub type AnimateSpec = BTreeMap<Spanned<String>, Spanned<TrackSpec>>;

/// The animations `spec` describes for a force of kind `kind` (whose scene key is `key`);
/// problems go to `ck`.
pub(crate) fn animations(spec: &AnimateSpec, kind: &ForceKind, key: &str, ck: &mut Checker) -> Vec<Animation> {
    let params = kind.params();
    let named = kind.named_params();
    let mut names: Vec<&str> = params.iter().map(|p| p.name).collect();
    names.extend(named.iter().map(String::as_str));
    let mut out = Vec::new();
    for (name, track) in spec {
        // A formula force's own parameters (its `params`): any finite number.
        if let Some(n) = named.iter().find(|n| *n == name.get_ref()) {
            let kind = ParamKind::Number(motes::animate::Domain::Any);
            if let Some(t) = curve(track, kind, &format!("animate.{n}"), ck) {
                out.push(Animation { param: n.clone().into(), track: t });
            }
            continue;
        }
        // A kind written as a bare value (`gravity = [0, -9.81, 0]`, `linear_drag = 0.2`) names
        // its one parameter by its own key.
        let param = params
            .iter()
            .find(|p| p.name == name.get_ref())
            .or_else(|| (name.get_ref() == key && params.len() == 1).then(|| &params[0]));
        let Some(param) = param else {
            let bare = crate::forces::descriptions().iter().any(|d| d.key == key && (d.fields)().is_empty());
            let shown: Vec<&str> = if bare && params.len() == 1 { vec![key] } else { names.clone() };
            let hint = if shown.is_empty() {
                format!("a {} has no parameters to animate", kind.name())
            } else {
                format!("a {} can animate {}", kind.name(), shown.join(", "))
            };
            ck.error(
                format!("a {} has no parameter `{}` to animate", kind.name(), name.get_ref()),
                span_of(name),
                Some(&hint),
            );
            continue;
        };
        if let Some(t) = curve(track, param.kind, &format!("animate.{}", name.get_ref()), ck) {
            out.push(Animation { param: param.name.into(), track: t });
        }
    }
    out
}

/// The track for a parameter of kind `kind`, checked.
fn curve(spec: &Spanned<TrackSpec>, kind: ParamKind, what: &str, ck: &mut Checker) -> Option<Track> {
    let span = span_of(spec);
    let (keys, ease_word) = match spec.get_ref() {
        TrackSpec::Keys(k) => (k.as_slice(), None),
        TrackSpec::Eased(e) => (e.keys.as_slice(), e.ease.as_deref()),
    };
    let ease = ease(ck, ease_word, span.clone());
    if keys.is_empty() {
        ck.error(format!("{what} has no keys"), span, Some("give keys as [[time, value], …]"));
        return None;
    }
    if !ck.key_times(keys.iter().map(ParamKey::t), what, span.clone()) {
        return None;
    }
    match kind {
        ParamKind::Number(domain) => {
            let mut pairs = Vec::with_capacity(keys.len());
            for k in keys {
                let ParamKey::Number(t, v) = *k else {
                    ck.error(
                        format!("{what} is a number: its keys are [t, value]"),
                        span,
                        Some("for example [[0, 1.0], [2, 3.0]]"),
                    );
                    return None;
                };
                if !domain.contains(v) {
                    ck.error(format!("{what} must be {}, found {v} at t = {t} s", domain.words()), span, None);
                    return None;
                }
                pairs.push((t, v));
            }
            Some(Track::Number(Curve::eased(pairs, ease)))
        }
        ParamKind::Vector | ParamKind::Direction => {
            let mut pairs = Vec::with_capacity(keys.len());
            for k in keys {
                let ParamKey::Vector(t, v) = *k else {
                    ck.error(
                        format!("{what} is a vector: its keys are [t, [x, y, z]]"),
                        span,
                        Some("for example [[0, [0, 1, 0]], [2, [1, 1, 0]]]"),
                    );
                    return None;
                };
                let v = Vec3::from_array(v);
                if !v.is_finite() || (kind == ParamKind::Direction && v.length() < 1e-6) {
                    let need = if kind == ParamKind::Direction { "a direction: nonzero and finite" } else { "finite" };
                    ck.error(format!("{what} must be {need}, found {v} at t = {t} s"), span, None);
                    return None;
                }
                pairs.push((t, v));
            }
            Some(Track::Vector(Curve::eased(pairs, ease)))
        }
    }
}
