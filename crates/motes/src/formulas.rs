//! Attribute formulas: an emitter's attributes written as [`crate::expr`] formulas, evaluated
//! over whole columns, once at birth (`spawn`) or after every step (`update`).
//!
//! Spawn formulas run on the step's newborns right after the emitter has drawn their values,
//! so they can read them (`size = "size * (1 + rand)"`); in them `t` is the particle's birth
//! time and `age` is 0. Update formulas run after the over-life ramps, on every particle of
//! the emitter; in them `size` and `color` are the values the ramps left (the birth values if
//! there are none), so a formula of them never compounds from step to step, while `vel`,
//! `rotation`, `spin` and `mass` are the state as it is (a formula of them acts on it: `vel *
//! 0.99` is a drag). Formulas of one list run in order, each seeing what the one before wrote.

use crate::expr::{self, Context, ExprError, Inputs, LANES, Program, Type};
use crate::particles::Particles;
use glam::{Vec3, Vec4};
use std::ops::Range;

/// An attribute a formula sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attribute {
    /// Birth position, m (spawn only).
    Position,
    /// Velocity, m/s.
    Velocity,
    /// Diameter, m (clamped to at least 0).
    Size,
    /// Seconds the particle lives (spawn only; clamped to at least 0).
    Lifetime,
    /// kg (clamped to at least 1e-9).
    Mass,
    /// Sprite rotation, rad.
    Rotation,
    /// rad/s.
    Spin,
    /// Linear RGBA.
    Color,
    /// Linear RGB, alpha kept.
    Rgb,
    /// Alpha, colour kept.
    Alpha,
}

impl Attribute {
    /// Every attribute, with the key a scene file names it by.
    pub const ALL: [(Attribute, &'static str); 10] = [
        (Attribute::Position, "position"),
        (Attribute::Velocity, "velocity"),
        (Attribute::Size, "size"),
        (Attribute::Lifetime, "lifetime"),
        (Attribute::Mass, "mass"),
        (Attribute::Rotation, "rotation"),
        (Attribute::Spin, "spin"),
        (Attribute::Color, "color"),
        (Attribute::Rgb, "rgb"),
        (Attribute::Alpha, "alpha"),
    ];

    /// The key a scene file names it by.
    #[must_use]
    pub fn key(self) -> &'static str {
        Self::ALL.iter().find(|(a, _)| *a == self).map_or("?", |(_, k)| k)
    }

    /// The type its formula has.
    #[must_use]
    pub fn ty(self) -> Type {
        match self {
            Attribute::Position | Attribute::Velocity | Attribute::Rgb => Type::Vec3,
            Attribute::Color => Type::Vec4,
            _ => Type::Scalar,
        }
    }

    /// True if an update formula may set it (positions move by velocities, so the
    /// collisions see every path; lifetimes are fixed at birth).
    #[must_use]
    pub fn updatable(self) -> bool {
        !matches!(self, Attribute::Position | Attribute::Lifetime)
    }
}

/// One attribute's formula.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula {
    /// What it sets.
    pub attribute: Attribute,
    /// Its compiled value, of the attribute's type.
    pub program: Program,
}

impl Formula {
    /// Compiles `text` for `attribute`, with the emitter's named `params`. A `vec3` for
    /// [`Attribute::Color`] sets the colour's RGB and keeps its alpha.
    ///
    /// # Errors
    /// The formula's mistake, with its place in `text`.
    pub fn new(attribute: Attribute, text: &str, params: &[(String, f32)]) -> Result<Formula, ExprError> {
        if attribute == Attribute::Color
            && let Ok(program) = expr::compile(text, Context::Particle, params, Type::Vec3)
        {
            return Ok(Formula { attribute: Attribute::Rgb, program });
        }
        let program = expr::compile(text, Context::Particle, params, attribute.ty())?;
        Ok(Formula { attribute, program })
    }
}

/// An emitter's formulas.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Formulas {
    /// Run once on each newborn, in order. Default none.
    pub spawn: Vec<Formula>,
    /// Run after every step on each living particle, in order. Default none.
    pub update: Vec<Formula>,
}

impl Formulas {
    /// True if there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.spawn.is_empty() && self.update.is_empty()
    }

    /// True if an update formula sets a colour or a size (the step then keeps the birth
    /// values and restores them before the formulas, so nothing compounds).
    #[must_use]
    pub(crate) fn updates_looks(&self) -> bool {
        self.update
            .iter()
            .any(|f| matches!(f.attribute, Attribute::Size | Attribute::Color | Attribute::Rgb | Attribute::Alpha))
    }
}

/// When and over what a list of formulas runs.
pub(crate) struct Run {
    /// Simulation time, s (the step's end for updates).
    pub time: f32,
    /// The step, s.
    pub dt: f32,
    /// The scene's seed.
    pub seed: u64,
    /// Spawn formulas: `t` is each particle's birth and `age` 0, and colours and sizes are
    /// written to the birth values too.
    pub at_birth: bool,
    /// Only the particles with this tag (updates; spawn ranges hold one emitter's).
    pub tag: Option<u32>,
    /// Evaluate on rayon's pool.
    pub parallel: bool,
}

/// Runs `formulas` over the particles in `range`, their values staged in `out` (kept by the
/// caller, so the steady state allocates nothing). Returns true if positions, velocities or
/// masses changed.
pub(crate) fn run(formulas: &[Formula], p: &mut Particles, range: Range<usize>, run: &Run, out: &mut Vec<f32>) -> bool {
    let mut moved = false;
    for f in formulas {
        evaluate(&f.program, p, range.clone(), run, out);
        write(f.attribute, p, range.clone(), run, out);
        moved |= matches!(f.attribute, Attribute::Position | Attribute::Velocity | Attribute::Mass);
    }
    if moved && p.is_f64() {
        p.adopt_f32_edits();
    }
    moved
}

/// The blocks of `range`: (start, end) of block `b`.
fn block(range: &Range<usize>, b: usize) -> (usize, usize) {
    let s = range.start + b * LANES;
    (s, (s + LANES).min(range.end))
}

/// True if block `[s, e)` has a particle the run is for.
fn wanted(run: &Run, tags: &[u32], s: usize, e: usize) -> bool {
    run.tag.is_none_or(|k| tags[s..e].contains(&k))
}

fn evaluate(program: &Program, p: &Particles, range: Range<usize>, run: &Run, out: &mut Vec<f32>) {
    let blocks = range.len().div_ceil(LANES);
    out.resize(blocks * 4 * LANES, 0.0);
    let full = Inputs { time: run.time, dt: run.dt, seed: run.seed, at_birth: run.at_birth, ..p.formula_inputs() };
    let tags = p.tags();
    let one = |b: usize, chunk: &mut [f32]| {
        let (s, e) = block(&range, b);
        if !wanted(run, tags, s, e) {
            return;
        }
        let (lanes, _) = chunk.as_chunks_mut::<LANES>();
        let lanes: &mut [[f32; LANES]; 4] = lanes.try_into().expect("a block's chunk holds four lanes");
        program.eval_block(&full.block(s, e), lanes);
    };
    #[cfg(feature = "parallel")]
    if run.parallel && blocks > 16 {
        use rayon::prelude::*;
        out[..blocks * 4 * LANES].par_chunks_mut(4 * LANES).enumerate().for_each(|(b, c)| one(b, c));
        return;
    }
    for (b, c) in out[..blocks * 4 * LANES].chunks_mut(4 * LANES).enumerate() {
        one(b, c);
    }
}

fn write(attribute: Attribute, p: &mut Particles, range: Range<usize>, run: &Run, out: &[f32]) {
    let (cols, mut base) = p.formula_outputs(attribute == Attribute::Lifetime);
    let blocks = range.len().div_ceil(LANES);
    for b in 0..blocks {
        let (s, e) = block(&range, b);
        if !wanted(run, cols.tag, s, e) {
            continue;
        }
        let o = &out[b * 4 * LANES..][..4 * LANES];
        let c = |k: usize, j: usize| o[k * LANES + j];
        let v3 = |j: usize| Vec3::new(c(0, j), c(1, j), c(2, j));
        for (j, i) in (s..e).enumerate() {
            if run.tag.is_some_and(|k| cols.tag[i] != k) {
                continue;
            }
            match attribute {
                Attribute::Position => cols.pos[i] = v3(j),
                Attribute::Velocity => cols.vel[i] = v3(j),
                Attribute::Size => {
                    cols.size[i] = c(0, j).max(0.0);
                    if run.at_birth
                        && let Some((_, size)) = &mut base
                    {
                        size[i] = cols.size[i];
                    }
                }
                Attribute::Lifetime => cols.lifetime[i] = c(0, j).max(0.0),
                Attribute::Mass => cols.mass[i] = c(0, j).max(1e-9),
                Attribute::Rotation => cols.rotation[i] = c(0, j),
                Attribute::Spin => cols.spin[i] = c(0, j),
                Attribute::Color | Attribute::Rgb | Attribute::Alpha => {
                    let old = cols.color[i];
                    cols.color[i] = match attribute {
                        Attribute::Color => Vec4::new(c(0, j), c(1, j), c(2, j), c(3, j)),
                        Attribute::Rgb => v3(j).extend(old.w),
                        _ => old.truncate().extend(c(0, j)),
                    };
                    if run.at_birth
                        && let Some((color, _)) = &mut base
                    {
                        color[i] = cols.color[i];
                    }
                }
            }
        }
    }
}
