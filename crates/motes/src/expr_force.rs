//! A force written as a formula: a force (N), an acceleration (m/s²) or a velocity field
//! (m/s) of the particle's position, velocity, mass and size and of time.

use crate::animate::{Domain, Param, ParamMut};
use crate::expr::{Context, ExprError, Inputs, LANES, Program, Type, compile, compile_live};
use crate::force::{ForceClass, ForceInputs, ForceLaw};
use glam::Vec3;

/// What the formula's vec3 is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meaning {
    /// A force in newtons, added to the accumulator.
    Force,
    /// An acceleration in m/s², added as m·a.
    Acceleration,
    /// A velocity field g(x, t) in m/s that the particles follow (as a flow field does:
    /// dx/dt blends towards g by `strength`). It may read only `pos` and `t`.
    Velocity,
}

/// A formula force (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ExprForce {
    /// The vec3 formula.
    pub value: Program,
    /// What it is.
    pub meaning: Meaning,
    /// For [`Meaning::Velocity`]: the blend in [0, 1], 1 sets the velocity to the field.
    /// Default 1.
    pub strength: f32,
    /// The named parameters it was compiled with.
    params: Vec<(String, f32)>,
}

impl ExprForce {
    /// Compiles `text` as a force of `meaning`, with named constants `params` (folded in; see
    /// [`ExprForce::make_live`] for those that follow curves).
    ///
    /// # Errors
    /// The formula's mistake, with its place in `text`.
    pub fn new(text: &str, meaning: Meaning, params: &[(String, f32)]) -> Result<ExprForce, ExprError> {
        let ctx = Self::context(meaning);
        Ok(ExprForce {
            value: compile(text, ctx, params, Type::Vec3)?,
            meaning,
            strength: 1.0,
            params: params.to_vec(),
        })
    }

    fn context(meaning: Meaning) -> Context {
        if meaning == Meaning::Velocity { Context::Field } else { Context::Force }
    }

    /// Compiles it again with the params named in `names` as live inputs, read at every
    /// evaluation, so that each may follow a curve ([`ForceLaw::param_mut`] by its name); the
    /// others stay folded.
    ///
    /// # Errors
    /// As [`ExprForce::new`].
    pub fn make_live(&mut self, names: &[&str]) -> Result<(), ExprError> {
        let text = self.value.source().to_string();
        self.value = compile_live(&text, Self::context(self.meaning), &self.params, names, Type::Vec3)?;
        Ok(())
    }

    /// The field's velocity for each of `pos` at `t`, blended into `target` by the strength.
    fn blend(&self, t: f32, pos: &[Vec3], target: &mut [Vec3]) {
        let s = self.strength.clamp(0.0, 1.0);
        let inputs = Inputs { time: t, pos, ..Default::default() };
        for start in (0..pos.len()).step_by(LANES) {
            let end = (start + LANES).min(pos.len());
            let target = &mut target[start..end];
            self.value.eval_block_with(&inputs.block(start, end), |g| {
                for (j, d) in target.iter_mut().enumerate() {
                    *d = *d * (1.0 - s) + Vec3::new(g[0][j], g[1][j], g[2][j]) * s;
                }
            });
        }
    }
}

impl ForceLaw for ExprForce {
    fn params(&self) -> &'static [Param] {
        const PARAMS: &[Param] = &[Param::number("strength", Domain::Fraction)];
        PARAMS
    }

    fn param_mut(&mut self, name: &str) -> Option<ParamMut<'_>> {
        match name {
            "strength" => Some(ParamMut::Number(&mut self.strength)),
            _ => self.value.live_param_mut(name).map(ParamMut::Number),
        }
    }

    fn named_params(&self) -> Vec<String> {
        self.params.iter().map(|(n, _)| n.clone()).collect()
    }

    fn class(&self) -> ForceClass {
        match self.meaning {
            Meaning::Velocity => ForceClass::Kinematic,
            _ => ForceClass::Accumulating,
        }
    }

    fn reads_velocity(&self) -> bool {
        self.meaning == Meaning::Velocity || self.value.reads_velocity()
    }

    fn accumulate(&self, t: f32, cols: &ForceInputs<'_>, force: &mut [Vec3]) {
        let inputs =
            Inputs { time: t, pos: cols.pos, vel: cols.vel, mass: cols.mass, size: cols.size, ..Default::default() };
        for start in (0..cols.pos.len()).step_by(LANES) {
            let end = (start + LANES).min(cols.pos.len());
            let f = &mut force[start..end];
            let m = &cols.mass[start..end];
            let acceleration = self.meaning == Meaning::Acceleration;
            self.value.eval_block_with(&inputs.block(start, end), |v| {
                let (x, y, z) = (v[0], v[1], v[2]);
                for j in 0..f.len() {
                    let g = Vec3::new(x[j], y[j], z[j]);
                    f[j] += if acceleration { g * m[j] } else { g };
                }
            });
        }
    }

    fn move_field(&self, t: f32, pos: &[Vec3], dx: &mut [Vec3], dv: &mut [Vec3]) {
        self.blend(t, pos, dx);
        let s = self.strength.clamp(0.0, 1.0);
        dv.iter_mut().for_each(|a| *a *= 1.0 - s);
    }

    fn modifies_velocities(&self) -> bool {
        self.meaning == Meaning::Velocity
    }

    fn modify_velocities<D: crate::StepSize>(&self, t1: f32, _dt: D, _id: &[u64], pos: &[Vec3], vel: &mut [Vec3]) {
        self.blend(t1, pos, vel);
    }
}
