//! Formulas over particle columns: a small expression language, compiled once to a list of
//! scalar instructions and run over whole columns, [`LANES`] particles at a time.
//!
//! ```text
//! size  = "0.1 + 0.05 * sin(6.28 * age)"
//! alpha = "1 - age / lifetime"
//! vel   = "vec3(-pos.y, pos.x, 0) * 2"
//! ```
//!
//! **The language.** Numbers (`1`, `0.5`, `2e-3`), the particle's attributes and a few
//! constants by name ([`NAMES`]), the emitter's parameters by their names, `+ - * / %` (`%` is
//! the floored `mod`), `^` (power), comparisons and `&& || !` (true is 1, false 0), `c ? a : b`,
//! function calls ([`FUNCTIONS`]) and components (`.x .y .z .w`, `.r .g .b .a`, and swizzles of
//! three or four letters such as `.xyz` or `.rgb`). Values are scalars, `vec3` or `vec4`;
//! arithmetic between a scalar and a vector applies the scalar to every component, and the
//! functions of one number apply to each component of a vector. Everything is f32.
//!
//! **How it runs.** [`compile`] parses and type-checks the text, folds constants and emits a
//! flat list of scalar operations in single-assignment form (vectors become one register per
//! component). [`Program::eval_block`] runs that list over a block of up to [`LANES`]
//! particles, one operation across the whole block at a time, so the per-operation dispatch
//! is paid once per 256 particles and each operation's loop is a plain loop over `f32` lanes.
//! Each particle's result depends only on its own inputs, in a fixed order of operations: the
//! same bits whatever the block, tile or thread.
//!
//! **Errors** carry the byte range inside the formula ([`ExprError::span`]), so a scene loader
//! can point at the column of the mistake.
//!
//! Why hand-written: the well-kept expression crates (`evalexpr`, `fasteval`, `meval`) evaluate
//! one value at a time through a tree or a dynamic `Value`, in f64, and know no vectors; a
//! column evaluator needs the types known before running, the vector operations lowered to
//! scalar lanes, and the spans of every sub-expression for messages.

mod compile;
mod eval;

pub use compile::{ExprError, compile, compile_live};
pub use eval::{Inputs, LANES};

/// The type of a formula's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    /// One number.
    Scalar,
    /// Three numbers (`vec3`: positions, velocities, colours without alpha).
    Vec3,
    /// Four numbers (`vec4`: colours with alpha).
    Vec4,
}

impl Type {
    /// Components: 1, 3 or 4.
    #[must_use]
    pub fn width(self) -> usize {
        match self {
            Type::Scalar => 1,
            Type::Vec3 => 3,
            Type::Vec4 => 4,
        }
    }

    /// The name a formula writes (`float`, `vec3`, `vec4`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Type::Scalar => "a number",
            Type::Vec3 => "a vec3",
            Type::Vec4 => "a vec4",
        }
    }
}

/// Which inputs a formula may read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Context {
    /// Everything a particle has: attributes, age, birth values, its random numbers, time.
    Particle,
    /// What a force sees inside the integrator: position, velocity, mass, size and time.
    Force,
    /// What a velocity field sees: position and time.
    Field,
}

impl Context {
    /// What a formula here may read, for messages.
    #[must_use]
    pub fn sees(self) -> &'static str {
        match self {
            Context::Particle => "every attribute of the particle",
            Context::Force => "a force sees pos, vel, speed, mass, size and t",
            Context::Field => "a velocity field sees pos and t",
        }
    }
}

/// A per-particle input an instruction loads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    Pos(u8),
    Vel(u8),
    Color(u8),
    BaseColor(u8),
    Mass,
    Size,
    BaseSize,
    Lifetime,
    Age,
    Life,
    Rotation,
    Spin,
    Time,
    Dt,
    Rand(u32),
    /// A live parameter (index into the program's): its value as it is at evaluation, set
    /// from outside between evaluations (an animated force's curve).
    Param(u8),
}

impl Source {
    /// The same column's component `c`, for the vector columns.
    pub(crate) fn component(self, c: u8) -> Option<Source> {
        match self {
            Source::Pos(_) => Some(Source::Pos(c)),
            Source::Vel(_) => Some(Source::Vel(c)),
            Source::Color(_) => Some(Source::Color(c)),
            Source::BaseColor(_) => Some(Source::BaseColor(c)),
            _ => None,
        }
    }

    /// True if a formula in `ctx` can read it.
    pub(crate) fn available_in(self, ctx: Context) -> bool {
        if matches!(self, Source::Param(_)) {
            return true;
        }
        match ctx {
            Context::Particle => true,
            Context::Force => {
                matches!(self, Source::Pos(_) | Source::Vel(_) | Source::Mass | Source::Size | Source::Time)
            }
            Context::Field => matches!(self, Source::Pos(_) | Source::Time),
        }
    }
}

/// The names a formula can use for the particle's attributes and constants, with what each
/// means (for the docs and for "did you mean" hints).
pub const NAMES: &[(&str, &str)] = &[
    ("pos", "position, vec3, m (also x, y, z)"),
    ("vel", "velocity, vec3, m/s (also vx, vy, vz)"),
    ("speed", "|vel|, m/s"),
    ("mass", "mass, kg"),
    ("size", "diameter now (after the over-life ramps), m"),
    ("base_size", "diameter at birth, m"),
    ("color", "colour now (after the over-life ramps), linear RGBA vec4 (also alpha)"),
    ("base_color", "colour at birth, vec4"),
    ("age", "seconds since birth"),
    ("lifetime", "seconds it lives"),
    ("life", "age / lifetime, clamped to [0, 1] (0 for an endless life)"),
    ("rotation", "sprite rotation, rad"),
    ("spin", "rad/s"),
    ("rand", "a uniform number in [0, 1), fixed for the particle (rand(k) for more)"),
    ("t", "simulation time, s"),
    ("dt", "the step, s"),
    ("pi", "π"),
    ("tau", "2π"),
    ("e", "Euler's number"),
];

/// The functions a formula can call, with their arguments.
pub const FUNCTIONS: &[(&str, &str)] = &[
    ("sin cos tan asin acos atan sqrt abs floor ceil fract round sign exp log exp2 log2", "(x), per component"),
    ("atan2", "(y, x)"),
    ("pow min max mod step", "(a, b), per component; step(edge, x) is 0 below the edge, 1 above"),
    ("clamp", "(x, lo, hi)"),
    ("mix", "(a, b, t) = a + (b − a)·t"),
    ("smoothstep", "(edge0, edge1, x)"),
    ("length normalize", "(v)"),
    ("dot cross distance", "(a, b)"),
    ("vec3", "(x, y, z) or (s)"),
    ("vec4", "(x, y, z, w), (v3, w) or (s)"),
    ("rand", "(k): the particle's k-th random number in [0, 1), k a whole number"),
];

/// An operand: a register, or a constant folded at compile time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Arg {
    R(u16),
    K(f32),
}

/// Functions of one number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Un {
    Neg,
    Not,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sqrt,
    Abs,
    Floor,
    Ceil,
    Fract,
    Round,
    Sign,
    Exp,
    Ln,
    Exp2,
    Log2,
}

/// Functions of two numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Bin {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
    Atan2,
    Min,
    Max,
    Step,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
}

/// Functions of three numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Tri {
    /// `c ≠ 0 ? a : b`.
    Select,
    Clamp,
    Smoothstep,
}

/// One scalar instruction; `dst` is always a fresh register, above every register it reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Op {
    Load {
        dst: u16,
        src: Source,
    },
    /// The `width` components of a vector column from `src` (component 0) on, into the
    /// registers `dst..dst + width`, in one pass.
    LoadVec {
        dst: u16,
        src: Source,
        width: u8,
    },
    Un {
        dst: u16,
        f: Un,
        a: u16,
    },
    Bin {
        dst: u16,
        f: Bin,
        a: Arg,
        b: Arg,
    },
    Tri {
        dst: u16,
        f: Tri,
        a: Arg,
        b: Arg,
        c: Arg,
    },
}

/// A compiled formula: its instructions, its type and where each component of its value is.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    source: String,
    ty: Type,
    ops: Vec<Op>,
    registers: usize,
    out: [Arg; 4],
    /// The live parameters (compiled with [`compile_live`]): names and present values.
    live: Vec<(String, f32)>,
}

impl Program {
    /// The text it was compiled from.
    #[must_use]
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The names of its live parameters ([`compile_live`]), in the order given.
    pub fn live_params(&self) -> impl Iterator<Item = &str> {
        self.live.iter().map(|(n, _)| n.as_str())
    }

    /// The value of the live parameter `name`, to be set between evaluations.
    pub fn live_param_mut(&mut self, name: &str) -> Option<&mut f32> {
        self.live.iter_mut().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// The type of its value.
    #[must_use]
    pub fn ty(&self) -> Type {
        self.ty
    }

    /// Its instruction count (0 for a constant).
    #[must_use]
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// True for a formula that folded to a constant.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// True if it reads velocities (a force that does is evaluated at every stage's velocities).
    #[must_use]
    pub fn reads_velocity(&self) -> bool {
        self.ops
            .iter()
            .any(|op| matches!(op, Op::Load { src: Source::Vel(_), .. } | Op::LoadVec { src: Source::Vel(_), .. }))
    }
}

/// Scalar semantics shared by the evaluator and constant folding, so a folded constant has the
/// bits the instruction would have computed.
pub(crate) mod scalar {
    use super::{Bin, Tri, Un};

    #[inline(always)]
    pub fn un(f: Un, x: f32) -> f32 {
        match f {
            Un::Neg => -x,
            Un::Not => b(x == 0.0),
            Un::Sin => x.sin(),
            Un::Cos => x.cos(),
            Un::Tan => x.tan(),
            Un::Asin => x.asin(),
            Un::Acos => x.acos(),
            Un::Atan => x.atan(),
            Un::Sqrt => x.sqrt(),
            Un::Abs => x.abs(),
            Un::Floor => x.floor(),
            Un::Ceil => x.ceil(),
            Un::Fract => x - x.floor(),
            Un::Round => x.round(),
            Un::Sign => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else {
                    x
                }
            }
            Un::Exp => x.exp(),
            Un::Ln => x.ln(),
            Un::Exp2 => x.exp2(),
            Un::Log2 => x.log2(),
        }
    }

    #[inline(always)]
    fn b(v: bool) -> f32 {
        if v { 1.0 } else { 0.0 }
    }

    #[inline(always)]
    pub fn bin(f: Bin, x: f32, y: f32) -> f32 {
        match f {
            Bin::Add => x + y,
            Bin::Sub => x - y,
            Bin::Mul => x * y,
            Bin::Div => x / y,
            Bin::Mod => x - y * (x / y).floor(),
            Bin::Pow => x.powf(y),
            Bin::Atan2 => x.atan2(y),
            Bin::Min => x.min(y),
            Bin::Max => x.max(y),
            Bin::Step => b(y >= x),
            Bin::Lt => b(x < y),
            Bin::Le => b(x <= y),
            Bin::Gt => b(x > y),
            Bin::Ge => b(x >= y),
            Bin::Eq => b(x == y),
            Bin::Ne => b(x != y),
            Bin::And => b(x != 0.0 && y != 0.0),
            Bin::Or => b(x != 0.0 || y != 0.0),
        }
    }

    #[inline(always)]
    pub fn tri(f: Tri, x: f32, y: f32, z: f32) -> f32 {
        match f {
            Tri::Select => {
                if x != 0.0 {
                    y
                } else {
                    z
                }
            }
            // max then min, never panicking when lo > hi (f32::clamp would).
            Tri::Clamp => x.max(y).min(z),
            Tri::Smoothstep => {
                let t = ((z - x) / (y - x)).clamp(0.0, 1.0);
                t * t * (3.0 - 2.0 * t)
            }
        }
    }
}

#[cfg(test)]
mod tests;
