//! Backward Euler for stiff springs (Baraff and Witkin 1998): solve
//! (M − h·∂f/∂v − h²·∂f/∂x)·Δv = h·(f₀ + h·∂f/∂x·v₀) by conjugate gradients over the springs'
//! 3×3 blocks (each spring's h·∂f/∂v + h²·∂f/∂x, symmetric, kept as six numbers); the system
//! then takes v += Δv, x += h·v ([`crate::in_system::SpringInteraction`] hands its integrator
//! the force m·Δv/h). Pinned particles are filtered out of
//! the solve (their Δv is zero). Stable at stiffness and step size where explicit Euler
//! explodes. Aerodynamic drag enters explicitly (in f₀); springs past the tear strain break
//! after the step.

use crate::springs::SpringNet;
use glam::{DMat3, DVec3};

/// Buffers and settings of the implicit step, kept between steps.
#[derive(Clone, Debug)]
pub struct Implicit {
    /// Stop when the residual is below this fraction of the right-hand side. Default 1e-8.
    pub tolerance: f64,
    /// At most this many CG iterations. Default 500.
    pub max_iterations: usize,
    /// Iterations of the last solve.
    pub iterations: usize,
    /// Start each solve from the last one's Δv (when the particle count is unchanged) instead
    /// of zero. Default false. It pays where the motion is steady (a cloth draped in a wind:
    /// 274 iterations per step from zero, far fewer from the last step's answer) and not in
    /// a free fall (272 instead of 264 on a falling 100 × 100 cloth).
    pub warm_start: bool,
    /// Per spring: the symmetric block h·∂f_a/∂v_a + h²·∂f_a/∂x_a of the system matrix, as
    /// (xx, xy, xz, yy, yz, zz) (the other three blocks follow by sign).
    blocks: Vec<Sym3>,
    force: Vec<DVec3>,
    b: Vec<DVec3>,
    x: Vec<DVec3>,
    r: Vec<DVec3>,
    p: Vec<DVec3>,
    ap: Vec<DVec3>,
}

impl Default for Implicit {
    fn default() -> Self {
        Implicit {
            tolerance: 1e-8,
            max_iterations: 500,
            iterations: 0,
            warm_start: false,
            blocks: Vec::new(),
            force: Vec::new(),
            b: Vec::new(),
            x: Vec::new(),
            r: Vec::new(),
            p: Vec::new(),
            ap: Vec::new(),
        }
    }
}

impl Implicit {
    /// Drops the last answer, so that the next solve starts from zero even with
    /// [`Implicit::warm_start`] (for when the particles are no longer the same).
    pub fn forget(&mut self) {
        self.x.clear();
    }

    /// The last solve's answer Δv, the next solve's start under [`Implicit::warm_start`] (for
    /// checkpoints).
    #[must_use]
    pub fn last_answer(&self) -> &[DVec3] {
        &self.x
    }

    /// Sets the next solve's start (from a checkpoint: [`Implicit::last_answer`]).
    pub fn set_last_answer(&mut self, x: &[DVec3]) {
        self.x.clear();
        self.x.extend_from_slice(x);
    }

    /// The velocity change Δv of one backward-Euler step of `h` seconds for every particle of
    /// `net` (zero for pinned ones), without moving them: the solution of
    /// (M − h·∂f/∂v − h²·∂f/∂x)·Δv = h·(f₀ + h·∂f/∂x·v₀) by conjugate gradients.
    pub fn solve(&mut self, net: &SpringNet, h: f64) -> &[DVec3] {
        let n = net.pos.len();
        net.forces(&mut self.force);
        // Jacobian blocks of each spring, the transverse stiffness dropped under compression
        // so that the system stays positive definite: K·v₀ for the right-hand side at once,
        // and the system's block h·D + h²·K kept for the iterations.
        self.blocks.clear();
        let mut kv = std::mem::take(&mut self.ap);
        kv.clear();
        kv.resize(n, DVec3::ZERO);
        for s in &net.springs {
            let (a, b) = (s.a as usize, s.b as usize);
            let d = net.pos[a] - net.pos[b];
            let l = d.length().max(1e-12);
            let u = d / l;
            let uu = outer(u, u);
            let transverse = (1.0 - s.rest / l).max(0.0);
            let k = -(uu + (DMat3::IDENTITY - uu) * transverse) * s.ks;
            let y = k * (net.vel[a] - net.vel[b]);
            kv[a] += y;
            kv[b] -= y;
            self.blocks.push(Sym3::of(-uu * (s.kd * h) + k * (h * h)));
        }
        // b = h·(f₀ + h·K·v₀), filtered.
        self.b.clear();
        self.b.extend((0..n).map(|i| if net.pinned[i] { DVec3::ZERO } else { (self.force[i] + kv[i] * h) * h }));
        self.ap = kv;
        // CG on A·Δv = b, A = M − h·D − h²·K, from zero or from the last Δv. (A block-Jacobi
        // preconditioner did not save iterations on a uniform 100 × 100 cloth: 266 against
        // 264 plain.)
        let warm = self.warm_start && self.x.len() == n;
        if !warm {
            self.x.clear();
            self.x.resize(n, DVec3::ZERO);
        }
        for (x, &pinned) in self.x.iter_mut().zip(&net.pinned) {
            if pinned {
                *x = DVec3::ZERO;
            }
        }
        self.r.clear();
        self.r.extend_from_slice(&self.b);
        if warm {
            let mut ax = std::mem::take(&mut self.ap);
            multiply(net, &self.blocks, h, &self.x, &mut ax);
            for (r, q) in self.r.iter_mut().zip(&ax) {
                *r -= *q;
            }
            self.ap = ax;
        }
        self.p.clear();
        self.p.extend_from_slice(&self.r);
        let b_norm = dot(&self.b, &self.b).sqrt();
        let mut rr = dot(&self.r, &self.r);
        self.iterations = 0;
        while rr.sqrt() > self.tolerance * b_norm.max(1e-300) && self.iterations < self.max_iterations {
            let mut ap = std::mem::take(&mut self.ap);
            multiply(net, &self.blocks, h, &self.p, &mut ap);
            let alpha = rr / dot(&self.p, &ap);
            for ((x, r), (p, q)) in self.x.iter_mut().zip(&mut self.r).zip(self.p.iter().zip(&ap)) {
                *x += *p * alpha;
                *r -= *q * alpha;
            }
            let rr_new = dot(&self.r, &self.r);
            let beta = rr_new / rr;
            for (p, r) in self.p.iter_mut().zip(&self.r) {
                *p = *r + *p * beta;
            }
            rr = rr_new;
            self.ap = ap;
            self.iterations += 1;
        }
        &self.x
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

fn dot(a: &[DVec3], b: &[DVec3]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x.dot(*y)).sum()
}

/// A symmetric 3×3 matrix as (xx, xy, xz, yy, yz, zz): half the memory of a full one, which is
/// what the conjugate-gradient iterations stream through once per product.
#[derive(Clone, Copy, Debug)]
struct Sym3([f64; 6]);

impl Sym3 {
    /// The upper triangle of `m` (symmetric).
    fn of(m: DMat3) -> Self {
        Sym3([m.x_axis.x, m.y_axis.x, m.z_axis.x, m.y_axis.y, m.z_axis.y, m.z_axis.z])
    }

    fn mul(&self, v: DVec3) -> DVec3 {
        let [xx, xy, xz, yy, yz, zz] = self.0;
        DVec3::new(xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z, xz * v.x + yz * v.y + zz * v.z)
    }
}

/// out = (M − h·D − h²·K)·p (D includes the air drag's −drag·I), with pinned entries filtered:
/// `p` is zero there (the iterations keep it so) and so is `out`.
fn multiply(net: &SpringNet, blocks: &[Sym3], h: f64, p: &[DVec3], out: &mut Vec<DVec3>) {
    debug_assert!(p.iter().zip(&net.pinned).all(|(p, &pinned)| !pinned || *p == DVec3::ZERO));
    out.clear();
    out.resize(p.len(), DVec3::ZERO);
    for (s, block) in net.springs.iter().zip(blocks) {
        let (a, b) = (s.a as usize, s.b as usize);
        let y = block.mul(p[a] - p[b]);
        out[a] -= y;
        out[b] += y;
    }
    for (i, o) in out.iter_mut().enumerate() {
        *o = if net.pinned[i] { DVec3::ZERO } else { *o + p[i] * (net.mass[i] + h * net.drag) };
    }
}
