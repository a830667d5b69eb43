//! Running a [`Program`] over a block of particles: each instruction across the whole block,
//! registers in a per-thread scratch that is allocated once.

use super::{Arg, Bin, Op, Program, Source, Un, scalar};
use glam::{Vec3, Vec4};
use std::cell::RefCell;

/// Particles per block: one instruction runs over this many lanes before the next starts.
pub const LANES: usize = 256;

/// The columns a formula reads, for one block of particles (every slice the block's length,
/// or empty when the formula's [`super::Context`] does not read it).
#[derive(Clone, Copy, Debug, Default)]
pub struct Inputs<'a> {
    /// Simulation time, s.
    pub time: f32,
    /// The step, s.
    pub dt: f32,
    /// The scene's seed (the particles' random numbers derive from it and their ids).
    pub seed: u64,
    /// At birth (spawn formulas): `t` reads each particle's birth time, `age` and `life` 0.
    pub at_birth: bool,
    /// Positions, m.
    pub pos: &'a [Vec3],
    /// Velocities, m/s.
    pub vel: &'a [Vec3],
    /// Masses, kg.
    pub mass: &'a [f32],
    /// Diameters now, m.
    pub size: &'a [f32],
    /// Diameters at birth, m.
    pub base_size: &'a [f32],
    /// Colours now, linear RGBA.
    pub color: &'a [Vec4],
    /// Colours at birth.
    pub base_color: &'a [Vec4],
    /// Birth times, s.
    pub birth: &'a [f32],
    /// Lifetimes, s.
    pub lifetime: &'a [f32],
    /// Rotations, rad.
    pub rotation: &'a [f32],
    /// Spins, rad/s.
    pub spin: &'a [f32],
    /// Particle ids.
    pub id: &'a [u64],
}

impl<'a> Inputs<'a> {
    /// The particles `[start, end)` of these columns (an empty column stays empty).
    #[must_use]
    pub fn block(&self, start: usize, end: usize) -> Inputs<'a> {
        fn cut<T>(c: &[T], s: usize, e: usize) -> &[T] {
            if c.is_empty() { c } else { &c[s..e] }
        }
        Inputs {
            pos: cut(self.pos, start, end),
            vel: cut(self.vel, start, end),
            mass: cut(self.mass, start, end),
            size: cut(self.size, start, end),
            base_size: cut(self.base_size, start, end),
            color: cut(self.color, start, end),
            base_color: cut(self.base_color, start, end),
            birth: cut(self.birth, start, end),
            lifetime: cut(self.lifetime, start, end),
            rotation: cut(self.rotation, start, end),
            spin: cut(self.spin, start, end),
            id: cut(self.id, start, end),
            ..*self
        }
    }

    /// The block's particle count (from the position column).
    #[must_use]
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True for an empty block.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}

thread_local! {
    static REGISTERS: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// The salt of the particle's k-th random number under `seed`.
fn rand_salt(seed: u64, k: u32) -> u64 {
    crate::rng::mix64(seed ^ 0xF0E1_D2C3_B4A5_9687) ^ u64::from(k)
}

impl Program {
    /// Evaluates the formula for the block `inputs` (at most [`LANES`] particles); component
    /// `c` of particle `i`'s value lands in `out[c][i]`.
    ///
    /// # Panics
    /// If the block is longer than [`LANES`], or a column the formula reads is shorter than it.
    pub fn eval_block(&self, inputs: &Inputs<'_>, out: &mut [[f32; LANES]; 4]) {
        let n = inputs.len();
        self.eval_block_with(inputs, |lanes| {
            for (o, l) in out.iter_mut().zip(lanes) {
                o[..n].copy_from_slice(l);
            }
        });
    }

    /// Evaluates the formula for the block `inputs` (at most [`LANES`] particles) and hands
    /// `f` its value's components, each a slice of the block's length (as many as the type
    /// has), straight from the registers.
    ///
    /// # Panics
    /// If the block is longer than [`LANES`], or a column the formula reads is shorter than it.
    pub fn eval_block_with<R>(&self, inputs: &Inputs<'_>, f: impl FnOnce(&[&[f32]]) -> R) -> R {
        let n = inputs.len();
        assert!(n <= LANES, "a block holds at most {LANES} particles");
        REGISTERS.with(|cell| match cell.try_borrow_mut() {
            Ok(mut regs) => self.run(inputs, n, &mut regs, f),
            // Re-entered from inside an evaluation: a scratch of its own.
            Err(_) => self.run(inputs, n, &mut Vec::new(), f),
        })
    }

    fn run<R>(&self, inp: &Inputs<'_>, n: usize, regs: &mut Vec<f32>, f: impl FnOnce(&[&[f32]]) -> R) -> R {
        // Four registers past the program's hold constant components of the value.
        let total = (self.registers + 4) * LANES;
        if regs.len() < total {
            regs.resize(total, 0.0);
        }
        for op in &self.ops {
            match *op {
                Op::Load { dst, src } => load(src, inp, &self.live, lane_mut(regs, dst, n)),
                Op::LoadVec { dst, src, width } => {
                    let d = &mut regs[dst as usize * LANES..][..width as usize * LANES];
                    load_vec(src, inp, d, n);
                }
                Op::Un { dst, f, a } => {
                    let (lo, d) = split(regs, dst, n);
                    let a = &lo[a as usize * LANES..][..n];
                    un_lanes(f, a, d);
                }
                Op::Bin { dst, f, a, b } => {
                    let (lo, d) = split(regs, dst, n);
                    bin_lanes(f, arg(lo, a, n), arg(lo, b, n), d);
                }
                Op::Tri { dst, f, a, b, c } => {
                    let (lo, d) = split(regs, dst, n);
                    let (a, b, c) = (arg(lo, a, n), arg(lo, b, n), arg(lo, c, n));
                    for (i, d) in d.iter_mut().enumerate() {
                        *d = scalar::tri(f, a.at(i), b.at(i), c.at(i));
                    }
                }
            }
        }
        let w = self.ty.width();
        for c in 0..w {
            if let Arg::K(k) = self.out[c] {
                lane_mut(regs, (self.registers + c) as u16, n).fill(k);
            }
        }
        let lanes: [&[f32]; 4] = std::array::from_fn(|c| {
            let r = match self.out[c] {
                Arg::R(r) => r as usize,
                Arg::K(_) => self.registers + c,
            };
            &regs[r * LANES..][..n]
        });
        f(&lanes[..w])
    }
}

fn lane_mut(regs: &mut [f32], r: u16, n: usize) -> &mut [f32] {
    &mut regs[r as usize * LANES..][..n]
}

/// The registers below `dst` (read) and `dst`'s lanes (written).
fn split(regs: &mut [f32], dst: u16, n: usize) -> (&[f32], &mut [f32]) {
    let (lo, hi) = regs.split_at_mut(dst as usize * LANES);
    (lo, &mut hi[..n])
}

/// An operand's lanes, or its constant.
#[derive(Clone, Copy)]
enum Lanes<'a> {
    R(&'a [f32]),
    K(f32),
}

impl Lanes<'_> {
    #[inline(always)]
    fn at(self, i: usize) -> f32 {
        match self {
            Lanes::R(r) => r[i],
            Lanes::K(k) => k,
        }
    }
}

fn arg(lo: &[f32], a: Arg, n: usize) -> Lanes<'_> {
    match a {
        Arg::R(r) => Lanes::R(&lo[r as usize * LANES..][..n]),
        Arg::K(k) => Lanes::K(k),
    }
}

/// One binary instruction over the block; the arithmetic ones as plain loops the compiler
/// vectorises, the others through the shared scalar definition.
fn bin_lanes(f: Bin, a: Lanes<'_>, b: Lanes<'_>, d: &mut [f32]) {
    macro_rules! each {
        ($op:expr) => {
            match (a, b) {
                (Lanes::R(a), Lanes::R(b)) => {
                    for ((d, &x), &y) in d.iter_mut().zip(a).zip(b) {
                        *d = $op(x, y);
                    }
                }
                (Lanes::R(a), Lanes::K(y)) => {
                    for (d, &x) in d.iter_mut().zip(a) {
                        *d = $op(x, y);
                    }
                }
                (Lanes::K(x), Lanes::R(b)) => {
                    for (d, &y) in d.iter_mut().zip(b) {
                        *d = $op(x, y);
                    }
                }
                (Lanes::K(x), Lanes::K(y)) => d.fill($op(x, y)),
            }
        };
    }
    match f {
        Bin::Add => each!(|x: f32, y: f32| x + y),
        Bin::Sub => each!(|x: f32, y: f32| x - y),
        Bin::Mul => each!(|x: f32, y: f32| x * y),
        Bin::Div => each!(|x: f32, y: f32| x / y),
        Bin::Min => each!(|x: f32, y: f32| x.min(y)),
        Bin::Max => each!(|x: f32, y: f32| x.max(y)),
        f => each!(|x: f32, y: f32| scalar::bin(f, x, y)),
    }
}

fn un_lanes(f: Un, a: &[f32], d: &mut [f32]) {
    match f {
        Un::Neg => d.iter_mut().zip(a).for_each(|(d, &x)| *d = -x),
        Un::Sqrt => d.iter_mut().zip(a).for_each(|(d, &x)| *d = x.sqrt()),
        Un::Abs => d.iter_mut().zip(a).for_each(|(d, &x)| *d = x.abs()),
        f => d.iter_mut().zip(a).for_each(|(d, &x)| *d = scalar::un(f, x)),
    }
}

/// A vector column's components into consecutive registers, in one pass.
fn load_vec(src: Source, inp: &Inputs<'_>, d: &mut [f32], n: usize) {
    let (x, rest) = d.split_at_mut(LANES);
    let (y, rest) = rest.split_at_mut(LANES);
    let (x, y) = (&mut x[..n], &mut y[..n]);
    match src {
        Source::Pos(_) | Source::Vel(_) => {
            let col = if matches!(src, Source::Pos(_)) { inp.pos } else { inp.vel };
            let z = &mut rest[..n];
            for (i, v) in col[..n].iter().enumerate() {
                (x[i], y[i], z[i]) = (v.x, v.y, v.z);
            }
        }
        _ => {
            let col = if matches!(src, Source::Color(_)) { inp.color } else { inp.base_color };
            let (z, w) = rest.split_at_mut(LANES);
            let (z, w) = (&mut z[..n], &mut w[..n]);
            for (i, v) in col[..n].iter().enumerate() {
                (x[i], y[i], z[i], w[i]) = (v.x, v.y, v.z, v.w);
            }
        }
    }
}

fn load(src: Source, inp: &Inputs<'_>, live: &[(String, f32)], d: &mut [f32]) {
    let n = d.len();
    match src {
        Source::Pos(c) => d.iter_mut().zip(&inp.pos[..n]).for_each(|(d, v)| *d = v[c as usize]),
        Source::Vel(c) => d.iter_mut().zip(&inp.vel[..n]).for_each(|(d, v)| *d = v[c as usize]),
        Source::Color(c) => d.iter_mut().zip(&inp.color[..n]).for_each(|(d, v)| *d = v[c as usize]),
        Source::BaseColor(c) => d.iter_mut().zip(&inp.base_color[..n]).for_each(|(d, v)| *d = v[c as usize]),
        Source::Mass => d.copy_from_slice(&inp.mass[..n]),
        Source::Size => d.copy_from_slice(&inp.size[..n]),
        Source::BaseSize => d.copy_from_slice(&inp.base_size[..n]),
        Source::Lifetime => d.copy_from_slice(&inp.lifetime[..n]),
        Source::Rotation => d.copy_from_slice(&inp.rotation[..n]),
        Source::Spin => d.copy_from_slice(&inp.spin[..n]),
        Source::Age | Source::Life if inp.at_birth => d.fill(0.0),
        Source::Time if inp.at_birth => d.copy_from_slice(&inp.birth[..n]),
        Source::Age => d.iter_mut().zip(&inp.birth[..n]).for_each(|(d, b)| *d = inp.time - b),
        Source::Life => {
            for ((d, b), l) in d.iter_mut().zip(&inp.birth[..n]).zip(&inp.lifetime[..n]) {
                *d = crate::over_life::normalised_age(inp.time, *b, *l);
            }
        }
        Source::Time => d.fill(inp.time),
        Source::Dt => d.fill(inp.dt),
        Source::Param(k) => d.fill(live.get(k as usize).map_or(0.0, |p| p.1)),
        Source::Rand(k) => {
            let salt = rand_salt(inp.seed, k);
            d.iter_mut().zip(&inp.id[..n]).for_each(|(d, id)| *d = crate::rng::hash_unit(*id, salt));
        }
    }
}
