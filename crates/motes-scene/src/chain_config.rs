//! `[[chain]]`: a kinematic chain (lecture 002's robot arm) that emitters and props ride on.
//!
//! ```toml
//! [[chain]]
//! name = "arm"
//! position = [0, 0.4, 0]
//! joints = [
//!     { axis = [0, 0, 1], angle_deg = { keys = [[0, -30], [1.2, 70]], ease = "smooth" }, offset = [0, 1, 0] },
//!     { axis = [0, 0, 1], angle_deg = [[0, 40], [1.2, -20]], offset = [0, 0.8, 0] },
//! ]
//! ```
//!
//! An emitter or prop with `chain = "arm"` sits on the tip; `link = k` puts it on link k (0 the
//! first joint's) instead. Its own `position` and `rotation` are then in the link's frame, and
//! its velocity (which newborns inherit) is the chain's dQ/dt, joint rates and ω × r included.

use crate::checker::{Checker, span_of};
use crate::spec::{PositionSpec, RotationSpec, V3};
use motes::AnimatedTransform;
use motes::chain::{Chain, ChainLink, Joint};
use serde::Deserialize;
use std::sync::Arc;
use toml::Spanned;

/// One `[[chain]]` table.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ChainSpec {
    /// The name emitters and props give as `chain = "NAME"`.
    pub name: Spanned<String>,
    /// Where the base sits (fixed or keyed), m. Default the origin.
    pub position: Option<Spanned<PositionSpec>>,
    /// How the base is turned (fixed or keyed). Default not.
    pub rotation: Option<Spanned<RotationSpec>>,
    /// The joints from the base out.
    pub joints: Spanned<Vec<JointSpec>>,
}

/// One joint: `{ axis, angle_deg, offset }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// The axis it turns about, in the previous link's frame.
    pub axis: V3,
    /// Its angle over time, degrees: a number, keys or `{ keys, ease }`.
    pub angle_deg: crate::spec::CurveSpec,
    /// The link it carries: the offset to the next joint (or the tip), m, in its turned frame.
    pub offset: V3,
}

/// The chains of a scene, by name.
#[derive(Default)]
pub(crate) struct Chains(Vec<(String, Arc<Chain>)>);

impl Chains {
    /// Builds every `[[chain]]` table; problems go to `ck`.
    pub(crate) fn build(specs: &[Spanned<ChainSpec>], ck: &mut Checker) -> Chains {
        let mut out: Vec<(String, Arc<Chain>)> = Vec::new();
        for s in specs {
            let c = s.get_ref();
            let name = c.name.get_ref();
            if out.iter().any(|(n, _)| n == name) {
                ck.error(
                    format!("two chains are named \"{name}\""),
                    span_of(&c.name),
                    Some("give each chain its own name"),
                );
                continue;
            }
            if c.joints.get_ref().is_empty() {
                ck.error(
                    "a chain needs at least one joint",
                    span_of(&c.joints),
                    Some("joints = [{ axis = [0, 0, 1], angle_deg = 0, offset = [0, 1, 0] }]"),
                );
                continue;
            }
            if let Some(r) = &c.rotation
                && matches!(r.get_ref(), RotationSpec::Keys(_))
            {
                ck.error(
                    "a chain's base cannot turn by keys: its turning would add ω × r to every link's velocity, which the chain does not carry",
                    span_of(r),
                    Some("give the base a fixed rotation, and turn the chain with a first joint instead"),
                );
                continue;
            }
            let at = span_of(&c.joints);
            let joints = c
                .joints
                .get_ref()
                .iter()
                .map(|j| {
                    let axis = ck.direction(&Spanned::new(at.clone().unwrap_or(0..0), j.axis), "a joint's axis");
                    let angle = ck.curve(&j.angle_deg, "a joint's angle_deg", at.clone()).scaled(1f32.to_radians());
                    Joint { axis, angle, offset: ck.vec(j.offset, "a joint's offset", at.clone()) }
                })
                .collect();
            let base: AnimatedTransform = crate::convert::animated(&c.position, &c.rotation, &None, ck);
            out.push((name.clone(), Arc::new(Chain { base, joints })));
        }
        Chains(out)
    }

    /// The link `chain = "NAME"` with `link = k` names (the tip without `link`), or `None` after
    /// an error.
    pub(crate) fn link(
        &self,
        name: &Option<Spanned<String>>,
        link: &Option<Spanned<u32>>,
        ck: &mut Checker,
    ) -> Option<ChainLink> {
        let Some(name) = name else {
            if let Some(l) = link {
                ck.error("`link` needs a `chain`", span_of(l), Some("name the chain: chain = \"arm\""));
            }
            return None;
        };
        let Some((_, chain)) = self.0.iter().find(|(n, _)| n == name.get_ref()) else {
            let names: Vec<&str> = self.0.iter().map(|(n, _)| n.as_str()).collect();
            let hint = match crate::diagnostic::did_you_mean(name.get_ref(), names.iter().copied()) {
                Some(s) => format!("did you mean \"{s}\"?"),
                None if names.is_empty() => "define it in a [[chain]] table".to_string(),
                None => format!("the chains are {}", names.join(", ")),
            };
            ck.error(format!("no chain is named \"{}\"", name.get_ref()), span_of(name), Some(&hint));
            return None;
        };
        let n = chain.joints.len();
        let k = match link {
            None => n,
            Some(l) if *l.get_ref() as usize <= n => *l.get_ref() as usize,
            Some(l) => {
                ck.error(
                    format!("chain \"{}\" has {n} joints: link {} is past its tip", name.get_ref(), l.get_ref()),
                    span_of(l),
                    Some(&format!("links go from 0 (the first joint's) to {n} (the tip)")),
                );
                return None;
            }
        };
        Some(ChainLink { chain: chain.clone(), link: k, time_offset: 0.0 })
    }
}
