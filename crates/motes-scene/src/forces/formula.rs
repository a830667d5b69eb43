//! `formula = { force | acceleration | velocity = "vec3 formula", strength, params }`: a force
//! written as a formula of the particle's position, velocity, mass and size and of time.

use super::ForceEntry;
use crate::checker::{Checker, span_of};
use crate::formula_config::{ParamsSpec, params};
use crate::schema::{KeyInfo, k};
use motes::{ExprForce, ForceKind, Meaning};
use serde::Deserialize;
use std::ops::Range;
use toml::Spanned;

/// A formula force.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct FormulaSpec {
    /// A force in newtons.
    pub force: Option<Spanned<String>>,
    /// An acceleration in m/s².
    pub acceleration: Option<Spanned<String>>,
    /// A velocity field in m/s, of `pos` and `t`.
    pub velocity: Option<Spanned<String>>,
    /// For a velocity field: the share of its velocity taken, in [0, 1]. Default 1.
    pub strength: Option<Spanned<f32>>,
    /// Named numbers the formula uses.
    pub params: Option<ParamsSpec>,
}

impl ForceEntry for FormulaSpec {
    const TITLE: &'static str = "formula force";
    const DOC: &'static str = "a force (N), an acceleration (m/s²) or a velocity field (m/s) written as a vec3 formula of pos, vel, speed, mass, size and t (a velocity field: of pos and t), with named params";
    const TEMPLATE: &'static str = "{ acceleration = \"vec3(-pos.z, 0, pos.x) * 0.5\" }";
    const KEYS: &'static [(&'static str, KeyInfo)] = &[
        ("force", k("N", -100.0, 100.0, false, "vec3 formula: the force")),
        ("acceleration", k("m/s²", -100.0, 100.0, false, "vec3 formula: the acceleration, whatever the mass")),
        (
            "velocity",
            k("m/s", -20.0, 20.0, false, "vec3 formula of pos and t: the velocity field the particles follow"),
        ),
        ("strength", k("", 0.0, 1.0, false, "share of the velocity field's velocity taken")),
    ];
    const TABLES: &'static [&'static str] = &["params"];

    fn build(&self, at: Option<Range<usize>>, ck: &mut Checker) -> Option<ForceKind> {
        let given: Vec<(Meaning, &Spanned<String>)> = [
            (Meaning::Force, &self.force),
            (Meaning::Acceleration, &self.acceleration),
            (Meaning::Velocity, &self.velocity),
        ]
        .into_iter()
        .filter_map(|(m, t)| t.as_ref().map(|t| (m, t)))
        .collect();
        let &[(meaning, text)] = &given[..] else {
            ck.error(
                "a formula force needs exactly one of force, acceleration or velocity",
                at,
                Some("force = \"…\" in newtons, acceleration = \"…\" in m/s², or velocity = \"…\" in m/s"),
            );
            return None;
        };
        if self.strength.is_some() && meaning != Meaning::Velocity {
            ck.error("strength is for a velocity field", self.strength.as_ref().and_then(span_of), Some("remove it"));
        }
        let params = params(&self.params, ck);
        if params.iter().any(|(n, _)| n == "strength") {
            ck.error(
                "a formula force's params cannot be named strength (the velocity field's own key)",
                at,
                Some("give the param another name"),
            );
            return None;
        }
        match ExprForce::new(text.get_ref(), meaning, &params) {
            Ok(mut f) => {
                f.strength = ck.unit_interval(&self.strength, "the velocity field's strength", 1.0);
                Some(ForceKind::Formula(f))
            }
            Err(e) => {
                ck.formula_error(text, e);
                None
            }
        }
    }
}
