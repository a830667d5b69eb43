//! Integrators over the solver interface of lecture 002.
//!
//! A system exposes its state (positions and velocities, 6 numbers per particle) and evaluates
//! its derivative; an [`Integrator`] advances any such system, whatever its forces. Adding an
//! integrator means adding a variant and one function here.

use glam::{DVec3, Vec3};
use std::ops::{Add, AddAssign, Div, Mul, Sub};

/// A position or velocity in the precision of a system: [`Vec3`] (f32) or [`DVec3`] (f64). The
/// integrators are written once over it.
pub trait StateVector:
    Copy
    + Send
    + Sync
    + Default
    + PartialEq
    + std::fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + AddAssign
    + Mul<Self::Scalar, Output = Self>
{
    /// Its scalar: f32 or f64.
    type Scalar: Copy
        + Send
        + Sync
        + PartialEq
        + std::fmt::Debug
        + From<f32>
        + Add<Output = Self::Scalar>
        + Mul<Output = Self::Scalar>
        + Div<Output = Self::Scalar>;
}

impl StateVector for Vec3 {
    type Scalar = f32;
}

impl StateVector for DVec3 {
    type Scalar = f64;
}

/// The solver interface: a system of particles whose state is `(x, v)`, in f32 ([`Vec3`], the
/// default) or f64 ([`DVec3`]).
pub trait OdeSystem<V: StateVector = Vec3> {
    /// Number of particles; the state dimension is `6 × len`.
    fn len(&self) -> usize;

    /// True for a system without particles.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// State dimension (lecture 002's `getDim`).
    fn dim(&self) -> usize {
        6 * self.len()
    }

    /// The state, in place: positions (m) and velocities (m/s). Writing to it is `setState`.
    fn state_mut(&mut self) -> (&mut [V], &mut [V]);

    /// `derivEval` at the current state and time `t`: clear forces, apply forces, then write
    /// dx/dt (normally v) into `dx` and dv/dt (f/m) into `dv`.
    fn derivative(&mut self, t: f32, dx: &mut [V], dv: &mut [V]);

    /// The derivative at the state at the start of a step (time `t`): the same as
    /// [`OdeSystem::derivative`], unless the system still holds it from the end of its last
    /// step — velocity Verlet's force at x(n+1) is the next step's force at x(n), so a
    /// system that keeps it evaluates its forces once per step, as LAMMPS does. Default:
    /// evaluate.
    fn start_derivative(&mut self, t: f32, dx: &mut [V], dv: &mut [V]) {
        self.derivative(t, dx, dv);
    }
}

/// A step length per particle: one for all, or one each (newborns finish a partial step), in
/// the scalar `S` of the system (f32 by default).
pub trait StepSize<S = f32>: Copy + Send + Sync {
    /// The step of particle `i`, seconds.
    fn at(&self, i: usize) -> S;

    /// The common step, when every particle has the same one.
    fn uniform(&self) -> Option<S>;
}

impl<S: Copy + Send + Sync> StepSize<S> for S {
    #[inline(always)]
    fn at(&self, _: usize) -> S {
        *self
    }
    fn uniform(&self) -> Option<S> {
        Some(*self)
    }
}

impl<S: Copy + Send + Sync> StepSize<S> for &[S] {
    #[inline(always)]
    fn at(&self, i: usize) -> S {
        self[i]
    }
    fn uniform(&self) -> Option<S> {
        None
    }
}

/// Buffers the multi-stage integrators need; reuse one to keep steps allocation-free.
#[derive(Default, Debug, Clone)]
pub struct Scratch<V: StateVector = Vec3> {
    bufs: [Vec<V>; 6],
}

impl<V: StateVector> Scratch<V> {
    /// Buffers for systems of up to `n` particles, allocated now.
    #[must_use]
    pub fn for_len(n: usize) -> Self {
        Scratch { bufs: std::array::from_fn(|_| vec![V::default(); n]) }
    }

    fn take(&mut self, n: usize) -> [&mut [V]; 6] {
        for b in &mut self.bufs {
            if b.len() < n {
                b.resize(n, V::default());
            }
        }
        let [a, b, c, d, e, f] = &mut self.bufs;
        [&mut a[..n], &mut b[..n], &mut c[..n], &mut d[..n], &mut e[..n], &mut f[..n]]
    }
}

/// The time-stepping scheme of a system.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Integrator {
    /// Explicit (forward) Euler: x += v·Δt, v += a·Δt. First order; adds energy to oscillators.
    Euler,
    /// The midpoint variant of lecture 000: v' = v + a·Δt, x += (v + v')/2·Δt.
    Midpoint,
    /// Improved Euler (Heun, RK2): the average of the slopes at both ends. Second order.
    Heun,
    /// Classical fourth-order Runge-Kutta.
    Rk4,
    /// Symplectic (semi-implicit) Euler: v += a·Δt, then x += v·Δt. First order, bounded
    /// energy for oscillators, one force evaluation. The default. Read as leapfrog, its
    /// velocities live half a step behind its positions: with x(n + 1) the store holds
    /// v(n + ½), the velocity that carried x(n) to x(n + 1).
    #[default]
    SymplecticEuler,
    /// Velocity Verlet (kick–drift–kick). Second order, symplectic; its velocities are on
    /// the step, like its positions. Two force evaluations, or one where the system keeps the
    /// end-of-step forces for the next step (a system with interactions whose forces do not
    /// read velocities).
    VelocityVerlet,
}

impl Integrator {
    /// Every integrator, for tests and tools.
    pub const ALL: [Integrator; 6] = [
        Integrator::Euler,
        Integrator::Midpoint,
        Integrator::Heun,
        Integrator::Rk4,
        Integrator::SymplecticEuler,
        Integrator::VelocityVerlet,
    ];

    /// The order of global accuracy in Δt.
    #[must_use]
    pub fn order(self) -> u32 {
        match self {
            Integrator::Euler | Integrator::SymplecticEuler => 1,
            Integrator::Midpoint => 1,
            Integrator::Heun | Integrator::VelocityVerlet => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// True for the integrators that keep an oscillator's energy bounded.
    #[must_use]
    pub fn is_symplectic(self) -> bool {
        matches!(self, Integrator::SymplecticEuler | Integrator::VelocityVerlet)
    }

    /// Force evaluations per step: 1 for Euler, the lecture's midpoint and symplectic Euler,
    /// 2 for Heun, 4 for RK4, and 1 for velocity Verlet where the system keeps the end-of-step
    /// forces for the next step (2 where it cannot).
    #[must_use]
    pub fn evaluations(self) -> u32 {
        match self {
            Integrator::Euler | Integrator::Midpoint | Integrator::SymplecticEuler | Integrator::VelocityVerlet => 1,
            Integrator::Heun => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// Lower-case name, as scene files spell it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::Midpoint => "midpoint",
            Integrator::Heun => "heun",
            Integrator::Rk4 => "rk4",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::VelocityVerlet => "velocity-verlet",
        }
    }

    /// Advances `sys` from time `t` by `dt` (per particle); `h` is the nominal step used for the
    /// times of intermediate stages.
    pub fn step<V: StateVector, S: OdeSystem<V>, D: StepSize<V::Scalar>>(
        self,
        sys: &mut S,
        t: f32,
        h: f32,
        dt: D,
        scratch: &mut Scratch<V>,
    ) {
        let n = sys.len();
        let [dx, dv, x0, v0, ax, av] = scratch.take(n);
        let c = |x: f32| -> V::Scalar { x.into() };
        match self {
            Integrator::Euler => {
                sys.derivative(t, dx, dv);
                let (x, v) = sys.state_mut();
                for i in 0..n {
                    let h = dt.at(i);
                    x[i] += dx[i] * h;
                    v[i] += dv[i] * h;
                }
            }
            Integrator::Midpoint => {
                sys.derivative(t, dx, dv);
                let (x, v) = sys.state_mut();
                for i in 0..n {
                    let h = dt.at(i);
                    x[i] += (dx[i] + dv[i] * (c(0.5) * h)) * h;
                    v[i] += dv[i] * h;
                }
            }
            Integrator::SymplecticEuler => {
                sys.derivative(t, dx, dv);
                let (x, v) = sys.state_mut();
                for i in 0..n {
                    let h = dt.at(i);
                    let dvh = dv[i] * h;
                    v[i] += dvh;
                    x[i] += (dx[i] + dvh) * h;
                }
            }
            Integrator::VelocityVerlet => {
                // Kick, drift, force at the new positions, kick. (Large stores in blocks on
                // the thread pool: each particle's update alone, so the same bits.)
                sys.start_derivative(t, dx, dv);
                {
                    let (x, v) = sys.state_mut();
                    each_block(x, v, |lo, x, v| {
                        for (k, (x, v)) in x.iter_mut().zip(v.iter_mut()).enumerate() {
                            let i = lo + k;
                            let half = dv[i] * (c(0.5) * dt.at(i));
                            *x += (dx[i] + half) * dt.at(i);
                            *v += half;
                        }
                    });
                }
                sys.derivative(t + h, dx, dv);
                let (x, v) = sys.state_mut();
                each_block(x, v, |lo, _, v| {
                    for (k, v) in v.iter_mut().enumerate() {
                        *v += dv[lo + k] * (c(0.5) * dt.at(lo + k));
                    }
                });
            }
            Integrator::Heun => {
                save(sys, x0, v0);
                sys.derivative(t, dx, dv);
                {
                    let (x, v) = sys.state_mut();
                    for i in 0..n {
                        ax[i] = dx[i];
                        av[i] = dv[i];
                        x[i] = x0[i] + dx[i] * dt.at(i);
                        v[i] = v0[i] + dv[i] * dt.at(i);
                    }
                }
                sys.derivative(t + h, dx, dv);
                let (x, v) = sys.state_mut();
                for i in 0..n {
                    let half = c(0.5) * dt.at(i);
                    x[i] = x0[i] + (ax[i] + dx[i]) * half;
                    v[i] = v0[i] + (av[i] + dv[i]) * half;
                }
            }
            Integrator::Rk4 => {
                save(sys, x0, v0);
                // k1
                sys.derivative(t, dx, dv);
                rk4_stage(sys, x0, v0, dx, dv, ax, av, dt, c(0.5), c(1.0), true);
                // k2
                sys.derivative(t + 0.5 * h, dx, dv);
                rk4_stage(sys, x0, v0, dx, dv, ax, av, dt, c(0.5), c(2.0), false);
                // k3
                sys.derivative(t + 0.5 * h, dx, dv);
                rk4_stage(sys, x0, v0, dx, dv, ax, av, dt, c(1.0), c(2.0), false);
                // k4
                sys.derivative(t + h, dx, dv);
                let (x, v) = sys.state_mut();
                for i in 0..n {
                    let sixth = dt.at(i) / c(6.0);
                    x[i] = x0[i] + (ax[i] + dx[i]) * sixth;
                    v[i] = v0[i] + (av[i] + dv[i]) * sixth;
                }
            }
        }
    }
}

fn save<V: StateVector, S: OdeSystem<V>>(sys: &mut S, x0: &mut [V], v0: &mut [V]) {
    let (x, v) = sys.state_mut();
    x0.copy_from_slice(x);
    v0.copy_from_slice(v);
}

/// Accumulates `weight·k` and moves the state to `y0 + c·Δt·k` for the next RK4 stage.
#[allow(clippy::too_many_arguments)]
fn rk4_stage<V: StateVector, S: OdeSystem<V>, D: StepSize<V::Scalar>>(
    sys: &mut S,
    x0: &[V],
    v0: &[V],
    dx: &[V],
    dv: &[V],
    ax: &mut [V],
    av: &mut [V],
    dt: D,
    c: V::Scalar,
    weight: V::Scalar,
    first: bool,
) {
    let (x, v) = sys.state_mut();
    for i in 0..x.len() {
        if first {
            ax[i] = dx[i];
            av[i] = dv[i];
        } else {
            ax[i] += dx[i] * weight;
            av[i] += dv[i] * weight;
        }
        let ch = c * dt.at(i);
        x[i] = x0[i] + dx[i] * ch;
        v[i] = v0[i] + dv[i] * ch;
    }
}

/// Particles per block of [`each_block`].
#[cfg(feature = "parallel")]
const BLOCK: usize = 8192;

/// `f(lo, x, v)` over blocks of the state (`lo`: the block's first index), on the thread pool
/// when there are several blocks; in one call otherwise.
pub(crate) fn each_block<V: StateVector>(x: &mut [V], v: &mut [V], f: impl Fn(usize, &mut [V], &mut [V]) + Sync) {
    #[cfg(feature = "parallel")]
    if x.len() > BLOCK {
        use rayon::prelude::*;
        x.par_chunks_mut(BLOCK).zip(v.par_chunks_mut(BLOCK)).enumerate().for_each(|(b, (x, v))| f(b * BLOCK, x, v));
        return;
    }
    f(0, x, v);
}
