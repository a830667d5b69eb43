//! `[[trigger]]`: trigger volumes ([`motes::trigger`]) that fire when the camera (a walker) or
//! a layer's particles enter them.
//!
//! ```toml
//! [[trigger]]
//! name = "driver"
//! sphere = { center = [0, 1.2, 4], radius = 0.7 }
//! watch = "camera"              # or emitters = ["ball"]: any of their particles
//! kill = ["driver_face"]        # their death sub-emitters fire
//! start = ["driver_blast"]      # held until the trigger fires, then its clock starts
//! stop = ["hum"]
//! force_on = ["shock"]          # [[force]] tables by their name
//! force_off = []
//! once = true                   # the default
//! ```

use crate::checker::{Checker, span_of};
use crate::spec::{RegionBox, RegionSphere};
use glam::Vec3;
use motes::ParticleSystem;
use motes::kill::Region;
use motes::trigger::{Action, TriggerVolume, Watch};
use serde::Deserialize;
use toml::Spanned;

type Names = Option<Spanned<Vec<Spanned<String>>>>;

/// One `[[trigger]]` table.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct TriggerSpec {
    /// A name for messages.
    pub name: Option<Spanned<String>>,
    /// The volume: a box …
    #[serde(rename = "box")]
    pub aabb: Option<RegionBox>,
    /// … or a sphere.
    pub sphere: Option<RegionSphere>,
    /// `"camera"`: the observer (the default without `emitters`).
    pub watch: Option<Spanned<String>>,
    /// Watch these emitters' particles instead.
    pub emitters: Names,
    /// Kill these emitters' particles.
    pub kill: Names,
    /// Start these emitters.
    pub start: Names,
    /// Stop these emitters.
    pub stop: Names,
    /// Switch these forces (by `name`) on.
    pub force_on: Names,
    /// Switch these forces off.
    pub force_off: Names,
    /// Fire only the first time. Default true.
    pub once: Option<bool>,
}

/// The trigger a table describes; `forces` names the scene's forces by index.
pub(crate) fn trigger(
    spec: &Spanned<TriggerSpec>,
    sys: &ParticleSystem,
    forces: &[(String, usize)],
    ck: &mut Checker,
) -> Option<TriggerVolume> {
    let at = span_of(spec);
    let t = spec.get_ref();
    let region = match (&t.aabb, &t.sphere) {
        (Some(b), None) => {
            let (min, max) = (Vec3::from_array(*b.min.get_ref()), Vec3::from_array(b.max));
            if !(min.is_finite() && max.is_finite() && min.cmplt(max).all()) {
                ck.error(
                    format!("the trigger box's min {min} must be below its max {max} on every axis"),
                    span_of(&b.min),
                    None,
                );
                return None;
            }
            Region::Box { min, max }
        }
        (None, Some(s)) => Region::Sphere {
            center: ck.vec(s.center, "the trigger sphere's center", at.clone()),
            radius: ck.positive(&s.radius, "the trigger sphere's radius", "metres"),
        },
        _ => {
            ck.error(
                "a [[trigger]] needs one volume: `box = { min, max }` or `sphere = { center, radius }`",
                at,
                Some("for example sphere = { center = [0, 1, 4], radius = 0.7 }"),
            );
            return None;
        }
    };
    let watch = match (&t.watch, &t.emitters) {
        (Some(_), Some(e)) => {
            ck.error(
                "a trigger watches the camera or some emitters' particles, not both",
                span_of(e),
                Some("keep one of watch and emitters"),
            );
            return None;
        }
        (None, Some(_)) => Watch::Particles(crate::convert::scope_of(sys, &t.emitters, ck)),
        (None, None) => Watch::Observer,
        (Some(w), None) if w.get_ref() == "camera" => Watch::Observer,
        (Some(w), None) => {
            ck.error(
                format!("a trigger cannot watch \"{}\"", w.get_ref()),
                span_of(w),
                Some("watch = \"camera\" (the walker's eye), or emitters = [\"NAME\"] for their particles"),
            );
            return None;
        }
    };
    let mut actions = Vec::new();
    if t.kill.is_some() {
        actions.push(Action::Kill(crate::convert::scope_of(sys, &t.kill, ck)));
    }
    for (names, start) in [(&t.start, true), (&t.stop, false)] {
        for n in names.iter().flat_map(|l| l.get_ref()) {
            if let Some(k) = crate::convert::emitter_named(sys, n, "emitter to start or stop", ck) {
                if start && sys.emitters[k].transform.on.is_some() {
                    ck.error(
                        "an emitter on a chain cannot be started by a trigger",
                        span_of(n),
                        Some("it rides on the chain's clock from the start; give it bursts at a time instead"),
                    );
                    continue;
                }
                actions.push(if start { Action::Start(k as u32) } else { Action::Stop(k as u32) });
            }
        }
    }
    for (names, on) in [(&t.force_on, true), (&t.force_off, false)] {
        for n in names.iter().flat_map(|l| l.get_ref()) {
            match forces.iter().find(|(f, _)| f == n.get_ref()) {
                Some(&(_, k)) => actions.push(if on { Action::ForceOn(k as u32) } else { Action::ForceOff(k as u32) }),
                None => {
                    let known: Vec<&str> = forces.iter().map(|(f, _)| f.as_str()).collect();
                    let hint = match crate::diagnostic::did_you_mean(n.get_ref(), known.iter().copied()) {
                        Some(s) => format!("did you mean \"{s}\"?"),
                        None if known.is_empty() => "give the [[force]] a name: name = \"shock\"".to_string(),
                        None => format!("the named forces are {}", known.join(", ")),
                    };
                    ck.error(format!("no force is named \"{}\"", n.get_ref()), span_of(n), Some(&hint));
                }
            }
        }
    }
    if actions.is_empty() {
        ck.error(
            "a trigger does nothing: give it kill, start, stop, force_on or force_off",
            at,
            Some("for example kill = [\"face\"] to burst a sphere of particles"),
        );
        return None;
    }
    let name = t.name.as_ref().map_or_else(|| "trigger".to_string(), |n| n.get_ref().clone());
    Some(TriggerVolume { name, region, watch, actions, once: t.once.unwrap_or(true) })
}
