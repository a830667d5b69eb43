//! `[[fire]]` tables: a Lamorlette–Foster fire, every key optional with `motes::FireSource`'s
//! defaults.

use crate::checker::{Checker, span_of};
use crate::spec::FireSpec;
use motes::FireSource;
use toml::Spanned;

/// The fire a `[[fire]]` table describes.
pub(crate) fn fire(spec: &Spanned<FireSpec>, ck: &mut Checker) -> FireSource {
    let at = span_of(spec);
    let f = spec.get_ref();
    let d = FireSource::default();
    let pos = |ck: &mut Checker, v: &Option<Spanned<f32>>, what: &str, unit: &str, default: f32| {
        v.as_ref().map_or(default, |v| ck.positive(v, what, unit))
    };
    let nonneg = |ck: &mut Checker, v: &Option<Spanned<f32>>, what: &str, default: f32| {
        v.as_ref().map_or(default, |v| ck.non_negative(v, what))
    };
    let count = |ck: &mut Checker, v: &Option<Spanned<u32>>, what: &str, default: u32| match v {
        Some(n) if *n.get_ref() == 0 => {
            ck.error(format!("{what} must be at least 1"), span_of(n), None);
            default
        }
        Some(n) if *n.get_ref() > 1_000_000 => {
            ck.error(
                format!("{what} is {}, more than a fire can sample (at most 1,000,000)", n.get_ref()),
                span_of(n),
                None,
            );
            default
        }
        Some(n) => *n.get_ref(),
        None => default,
    };
    let mut motion = d.motion;
    if let Some(w) = f.wind {
        motion.wind = ck.vec(w, "wind", at.clone());
    }
    if let Some(b) = &f.buoyancy {
        motion.buoyancy = ck.finite(*b.get_ref(), "buoyancy", span_of(b));
    }
    motion.cooling = pos(ck, &f.cooling, "the cooling time", "seconds", motion.cooling);
    motion.diffusion = nonneg(ck, &f.diffusion, "diffusion", motion.diffusion);
    let radius = match &f.radius {
        Some(r) => {
            for v in r.get_ref() {
                if !(v.is_finite() && *v >= 0.0) {
                    ck.error(format!("a flame radius must be ≥ 0 metres, not {v}"), span_of(r), None);
                }
            }
            let stops: Vec<_> = r.get_ref().iter().map(|&v| (None, v)).collect();
            ck.ramp(&stops, "the flame radius", span_of(r)).unwrap_or(d.radius.clone())
        }
        None => d.radius.clone(),
    };
    let color = match &f.color {
        Some(c) => {
            let stops: Vec<_> = c.get_ref().iter().map(|x| (None, ck.color(x, span_of(c)))).collect();
            ck.ramp(&stops, "the flame colour", span_of(c)).unwrap_or(d.color.clone())
        }
        None => d.color.clone(),
    };
    let height = pos(ck, &f.height, "the break-away height", "metres", d.height);
    let smoke_height = pos(ck, &f.smoke_height, "the smoke height", "metres", d.smoke_height);
    let fire = FireSource {
        position: f.position.map_or(d.position, |p| ck.vec(p, "fire position", at.clone())),
        flames: count(ck, &f.flames, "flames", d.flames),
        spread: nonneg(ck, &f.spread, "spread", d.spread),
        spine_points: count(ck, &f.spine_points, "spine_points", d.spine_points),
        spawn_interval: pos(ck, &f.spawn_interval, "the spawn interval", "seconds", d.spawn_interval),
        spine_lifetime: pos(ck, &f.spine_lifetime, "the spine lifetime", "seconds", d.spine_lifetime),
        motion,
        height,
        break_rate: nonneg(ck, &f.break_rate, "break_rate", d.break_rate),
        radius,
        samples: count(ck, &f.samples, "samples", d.samples),
        margin: nonneg(ck, &f.margin, "margin", d.margin),
        falloff: pos(ck, &f.falloff, "the falloff length", "metres", d.falloff),
        brightness: pos(ck, &f.brightness, "the brightness k", "alpha units (E = k·D/n)", d.brightness),
        color,
        smoke_height,
        smoke_color: f.smoke_color.as_ref().map_or(d.smoke_color, |c| ck.color(c.get_ref(), span_of(c))),
        size: pos(ck, &f.size, "the fire particle size", "metres", d.size),
    };
    if u64::from(fire.flames) * u64::from(fire.samples) > 20_000_000 {
        ck.error(
            format!(
                "{} flames × {} samples is more candidates per step than a fire can hold",
                fire.flames, fire.samples
            ),
            at,
            Some("keep flames × samples under 20,000,000"),
        );
    }
    fire
}
