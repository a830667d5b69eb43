//! `gust = { keys = [{ t, wind }, …], drag }`: drag towards a keyframed wind.

use super::ForceEntry;
use crate::checker::{Checker, span_of};
use crate::schema::{KeyInfo, k};
use crate::spec::V3;
use motes::{Curve, ForceKind, Gust, Key};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// Gusts of wind.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// The wind's keyframes, in increasing time.
    pub keys: Spanned<Vec<WindKey>>,
    /// Drag towards the wind, kg/s. Default the core's.
    pub drag: Option<Spanned<f32>>,
}

/// One keyframe of the wind.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct WindKey {
    /// Time, s.
    pub t: f32,
    /// Wind velocity, m/s.
    pub wind: V3,
    /// How the wind leaves this key: linear (default), hold, smooth, spline or bspline.
    pub ease: Option<String>,
}

impl ForceEntry for GustSpec {
    const TITLE: &'static str = "gusts";
    const DOC: &'static str = "F = drag·(w(t) − v): drag towards a wind w(t) that follows keyframes, each key's `ease` (default linear) to the next";
    const TEMPLATE: &'static str = "{ keys = [{ t = 0, wind = [0, 0, 0] }, { t = 1, wind = [6, 0, 0] }, { t = 2, wind = [1, 0, 0] }], drag = 0.5 }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("drag", k("kg/s", 0.0, 10.0, false, "drag towards the gust's wind")),
        ("t", k("s", 0.0, 60.0, false, "key time")),
        ("wind", k("m/s", -20.0, 20.0, false, "wind at the key")),
    ];
    const TABLES: &'static [&'static str] = &["keys"];
    const WORDS: &'static [(&'static str, &'static [&'static str])] = &[("ease", &crate::animation_config::EASES)];

    fn build(&self, _at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let keys = self.keys.get_ref();
        if keys.is_empty() {
            ck.error(
                "a gust needs at least one key",
                span_of(&self.keys),
                Some("keys = [{ t = 0, wind = [0, 0, 0] }, { t = 2, wind = [6, 0, 0] }]"),
            );
        }
        if keys.windows(2).any(|w| w[1].t <= w[0].t) || keys.iter().any(|k| !k.t.is_finite()) {
            ck.error("a gust's key times must be finite and increase", span_of(&self.keys), None);
            return None;
        }
        if keys.is_empty() {
            return None;
        }
        let wind = Curve::Keys(
            keys.iter()
                .map(|k| Key {
                    t: k.t,
                    value: ck.vec(k.wind, "wind", span_of(&self.keys)),
                    ease: crate::animation_config::ease(ck, k.ease.as_deref(), span_of(&self.keys)),
                })
                .collect(),
        );
        Some(ForceKind::Gust(Gust {
            wind,
            drag: self.drag.as_ref().map_or(Gust::default().drag, |b| ck.non_negative(b, "the gust's drag (kg/s)")),
        }))
    }
}
