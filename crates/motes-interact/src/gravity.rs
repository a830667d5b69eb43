//! Direct-summation n-body gravitation, a_i = Σ_j G·m_j·(x_j − x_i)/(|x_j − x_i|² + ε²)^{3/2}.
//!
//! Two forms: [`accelerations_f64`], the reference (f64, plain loops), and
//! [`accelerations_f32`], laid out for the vector units: bodies as columns, sixteen targets in two
//! AVX2 registers against each broadcast source, reciprocal square roots refined by one Newton
//! step, products fused (FMA), chosen at run time (`is_x86_feature_detected!`); elsewhere one
//! target at a time in eight explicit lane accumulators. Targets are independent, so the result
//! is the same on any number of threads (the AVX2 and portable paths round differently).

use glam::DVec3;
use rayon::prelude::*;

/// Bodies in columns, f32.
#[derive(Clone, Debug, Default)]
pub struct Bodies32 {
    /// x coordinates.
    pub x: Vec<f32>,
    /// y coordinates.
    pub y: Vec<f32>,
    /// z coordinates.
    pub z: Vec<f32>,
    /// Masses.
    pub m: Vec<f32>,
}

impl Bodies32 {
    /// The f32 columns of f64 positions and masses.
    #[must_use]
    pub fn from_f64(pos: &[DVec3], mass: &[f64]) -> Self {
        Bodies32 {
            x: pos.iter().map(|p| p.x as f32).collect(),
            y: pos.iter().map(|p| p.y as f32).collect(),
            z: pos.iter().map(|p| p.z as f32).collect(),
            m: mass.iter().map(|&m| m as f32).collect(),
        }
    }

    /// Number of bodies.
    #[must_use]
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// Accelerations by direct summation in f64 (the reference), softening `eps`.
pub fn accelerations_f64(pos: &[DVec3], mass: &[f64], g: f64, eps: f64, acc: &mut [DVec3]) {
    let eps2 = eps * eps;
    acc.par_iter_mut().enumerate().with_min_len(64).for_each(|(i, a)| {
        let xi = pos[i];
        let mut sum = DVec3::ZERO;
        for (xj, mj) in pos.iter().zip(mass) {
            let d = *xj - xi;
            let r2 = d.length_squared() + eps2;
            if r2 > 0.0 {
                let inv = 1.0 / r2.sqrt();
                sum += d * (mj * inv * inv * inv);
            }
        }
        *a = sum * g;
    });
}

/// Gravitational potential energy −Σ_{i<j} G·m_i·m_j/√(r² + ε²), f64.
#[must_use]
pub fn potential_energy_f64(pos: &[DVec3], mass: &[f64], g: f64, eps: f64) -> f64 {
    let eps2 = eps * eps;
    (0..pos.len())
        .into_par_iter()
        .map(|i| {
            let mut u = 0.0;
            for j in i + 1..pos.len() {
                u -= g * mass[i] * mass[j] / ((pos[j] - pos[i]).length_squared() + eps2).sqrt();
            }
            u
        })
        .collect::<Vec<f64>>()
        .iter()
        .sum()
}

/// Targets per parallel task.
const BLOCK: usize = 256;

/// How the f32 kernels take 1/√r² on the vector path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Rsqrt {
    /// The 12-bit hardware estimate refined by one Newton step: relative error ~2e-7, as good
    /// as f32 division. Default.
    #[default]
    Refined,
    /// The 12-bit estimate alone (relative error up to 3.7e-4, so about 1e-3 in each
    /// interaction's 1/r³), three multiplications fewer in thirteen: for sums whose method
    /// errs more anyway (Barnes–Hut at θ ≳ 0.3 errs ~1 %). The portable path is exact either way.
    Estimate,
}

/// Accelerations by direct summation in f32 into `ax`, `ay`, `az`, softening `eps` (> 0 keeps
/// the self term zero without a branch), with 1/√r² [`Rsqrt::Refined`].
pub fn accelerations_f32(b: &Bodies32, g: f32, eps: f32, ax: &mut [f32], ay: &mut [f32], az: &mut [f32]) {
    accelerations_f32_with(b, g, eps, Rsqrt::Refined, ax, ay, az);
}

/// [`accelerations_f32`] with the reciprocal square root chosen.
pub fn accelerations_f32_with(
    b: &Bodies32,
    g: f32,
    eps: f32,
    rsqrt: Rsqrt,
    ax: &mut [f32],
    ay: &mut [f32],
    az: &mut [f32],
) {
    let n = b.len();
    assert!(ax.len() == n && ay.len() == n && az.len() == n, "one acceleration per body");
    // At least 1e-20: the self term's 1/r³ then stays finite in f32 (0·1e30, not 0·∞).
    let eps2 = (eps * eps).max(1e-20);
    let wide = wide_available();
    ax.par_chunks_mut(BLOCK).zip(ay.par_chunks_mut(BLOCK)).zip(az.par_chunks_mut(BLOCK)).enumerate().for_each(
        |(c, ((ax, ay), az))| {
            let i0 = c * BLOCK;
            let mut i = i0;
            #[cfg(target_arch = "x86_64")]
            if wide {
                while i + 16 <= i0 + ax.len() {
                    // SAFETY: AVX2 and FMA are present (checked at run time) and i + 16 ≤ n.
                    let (x, y, z) = unsafe {
                        match rsqrt {
                            Rsqrt::Refined => avx2::targets16::<true>(b, i, eps2),
                            Rsqrt::Estimate => avx2::targets16::<false>(b, i, eps2),
                        }
                    };
                    for k in 0..16 {
                        ax[i - i0 + k] = g * x[k];
                        ay[i - i0 + k] = g * y[k];
                        az[i - i0 + k] = g * z[k];
                    }
                    i += 16;
                }
            }
            let _ = wide;
            while i < i0 + ax.len() {
                let (x, y, z) = portable_target(b, i, eps2);
                ax[i - i0] = g * x;
                ay[i - i0] = g * y;
                az[i - i0] = g * z;
                i += 1;
            }
        },
    );
}

/// Σ_j m_j·(s_j − t)/(|s_j − t|² + ε²)^{3/2} for up to eight targets `t` (the first `count`
/// entries of `tx`, `ty`, `tz`) over sources in columns `s` (G = 1), into `out`. The vector
/// path of [`accelerations_f32`] for other solvers (Barnes–Hut's interaction lists).
pub fn sum_on_targets(
    t: ([f32; 8], [f32; 8], [f32; 8]),
    count: usize,
    s: &Bodies32,
    eps2: f32,
    rsqrt: Rsqrt,
) -> [[f32; 3]; 8] {
    let mut out = [[0f32; 3]; 8];
    #[cfg(target_arch = "x86_64")]
    if wide_available() {
        // SAFETY: AVX2 and FMA are present (checked at run time); ε² is floored at 1e-20.
        let (x, y, z) = unsafe {
            match rsqrt {
                Rsqrt::Refined => avx2::targets8::<true>(t, s, eps2.max(1e-20)),
                Rsqrt::Estimate => avx2::targets8::<false>(t, s, eps2.max(1e-20)),
            }
        };
        for k in 0..count.min(8) {
            out[k] = [x[k], y[k], z[k]];
        }
        return out;
    }
    for (k, o) in out.iter_mut().enumerate().take(count.min(8)) {
        let (mut ax, mut ay, mut az) = (0f32, 0f32, 0f32);
        for j in 0..s.len() {
            let (dx, dy, dz) = (s.x[j] - t.0[k], s.y[j] - t.1[k], s.z[j] - t.2[k]);
            let r2 = dx * dx + dy * dy + dz * dz + eps2;
            let inv = if r2 > 0.0 { 1.0 / r2.sqrt() } else { 0.0 };
            let w = s.m[j] * inv * inv * inv;
            ax += dx * w;
            ay += dy * w;
            az += dz * w;
        }
        *o = [ax, ay, az];
    }
    out
}

fn wide_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// One target against every source, with eight explicit lane accumulators (the compiler will
/// not reassociate a float sum by itself) so that the loop vectorises on any target.
fn portable_target(b: &Bodies32, i: usize, eps2: f32) -> (f32, f32, f32) {
    const L: usize = 8;
    let (xi, yi, zi) = (b.x[i], b.y[i], b.z[i]);
    let (mut sx, mut sy, mut sz) = ([0f32; L], [0f32; L], [0f32; L]);
    let n = b.len();
    let full = n / L * L;
    for j0 in (0..full).step_by(L) {
        for k in 0..L {
            let j = j0 + k;
            let (dx, dy, dz) = (b.x[j] - xi, b.y[j] - yi, b.z[j] - zi);
            let r2 = dx * dx + dy * dy + dz * dz + eps2;
            let inv = 1.0 / r2.sqrt();
            let s = b.m[j] * inv * inv * inv;
            sx[k] += dx * s;
            sy[k] += dy * s;
            sz[k] += dz * s;
        }
    }
    for j in full..n {
        let (dx, dy, dz) = (b.x[j] - xi, b.y[j] - yi, b.z[j] - zi);
        let r2 = dx * dx + dy * dy + dz * dz + eps2;
        let inv = 1.0 / r2.sqrt();
        let s = b.m[j] * inv * inv * inv;
        sx[0] += dx * s;
        sy[0] += dy * s;
        sz[0] += dz * s;
    }
    (sx.iter().sum(), sy.iter().sum(), sz.iter().sum())
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::Bodies32;
    use std::arch::x86_64::*;

    /// One source (a tuple of broadcast x, y, z, m) on eight targets `xi, yi, zi`, into the
    /// accumulators (refined ones eight times too large: the kernels scale their sums by ⅛ at
    /// the end): 1/√r² from the 12-bit estimate and one Newton step (relative error ~2e-7),
    /// products fused.
    macro_rules! interact {
        ($k:expr, $src:expr, ($xi:expr, $yi:expr, $zi:expr), $ax:ident, $ay:ident, $az:ident, $refine:expr) => {{
            let (e2, three) = $k;
            let (bx, by, bz, bm) = $src;
            let dx = _mm256_sub_ps(bx, $xi);
            let dy = _mm256_sub_ps(by, $yi);
            let dz = _mm256_sub_ps(bz, $zi);
            let r2 = _mm256_fmadd_ps(dz, dz, _mm256_fmadd_ps(dy, dy, _mm256_fmadd_ps(dx, dx, e2)));
            // y ≈ 1/√r2 from the 12-bit estimate, refined by one Newton step written as
            // u = y·(3 − r2·y²) = 2/√r2 (three operations: the step's factor ½ is left in u,
            // and the sums' (½)³ is applied once at the end); unrefined, u = y.
            let y = _mm256_rsqrt_ps(r2);
            let u = if $refine { _mm256_mul_ps(y, _mm256_fnmadd_ps(r2, _mm256_mul_ps(y, y), three)) } else { y };
            let s = _mm256_mul_ps(_mm256_mul_ps(bm, u), _mm256_mul_ps(u, u));
            $ax = _mm256_fmadd_ps(dx, s, $ax);
            $ay = _mm256_fmadd_ps(dy, s, $ay);
            $az = _mm256_fmadd_ps(dz, s, $az);
        }};
    }

    /// Eight targets against the sources `s`, as in [`targets16`].
    ///
    /// # Safety
    /// AVX2 and FMA must be available; `eps2 ≥ 1e-20` (a body and itself then add 0·1e30 = 0).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn targets8<const REFINE: bool>(
        t: ([f32; 8], [f32; 8], [f32; 8]),
        s: &Bodies32,
        eps2: f32,
    ) -> ([f32; 8], [f32; 8], [f32; 8]) {
        // SAFETY: each array holds 8 floats.
        let (xi, yi, zi) =
            unsafe { (_mm256_loadu_ps(t.0.as_ptr()), _mm256_loadu_ps(t.1.as_ptr()), _mm256_loadu_ps(t.2.as_ptr())) };
        let (mut ax, mut ay, mut az) = (_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps());
        let k = (_mm256_set1_ps(eps2), _mm256_set1_ps(3.0));
        let n = s.x.len();
        let (xs, ys, zs, ms) = (&s.x[..n], &s.y[..n], &s.z[..n], &s.m[..n]);
        for j in 0..n {
            let b = (_mm256_set1_ps(xs[j]), _mm256_set1_ps(ys[j]), _mm256_set1_ps(zs[j]), _mm256_set1_ps(ms[j]));
            interact!(k, b, (xi, yi, zi), ax, ay, az, REFINE);
        }
        let (mut x, mut y, mut z) = ([0f32; 8], [0f32; 8], [0f32; 8]);
        let eighth = _mm256_set1_ps(if REFINE { 0.125 } else { 1.0 });
        let (ax, ay, az) = (_mm256_mul_ps(ax, eighth), _mm256_mul_ps(ay, eighth), _mm256_mul_ps(az, eighth));
        // SAFETY: each array holds 8 floats.
        unsafe {
            _mm256_storeu_ps(x.as_mut_ptr(), ax);
            _mm256_storeu_ps(y.as_mut_ptr(), ay);
            _mm256_storeu_ps(z.as_mut_ptr(), az);
        }
        (x, y, z)
    }

    /// Sixteen targets i..i + 16 (two registers of eight) against every source: each source is
    /// broadcast once for both.
    ///
    /// # Safety
    /// AVX2 and FMA must be available, `i + 16 ≤ b.len()` and `eps2 ≥ 1e-20`.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn targets16<const REFINE: bool>(
        b: &Bodies32,
        i: usize,
        eps2: f32,
    ) -> ([f32; 16], [f32; 16], [f32; 16]) {
        debug_assert!(i + 16 <= b.len());
        // SAFETY: i + 16 ≤ len (the caller's contract).
        let (x0, y0, z0, x1, y1, z1) = unsafe {
            (
                _mm256_loadu_ps(b.x.as_ptr().add(i)),
                _mm256_loadu_ps(b.y.as_ptr().add(i)),
                _mm256_loadu_ps(b.z.as_ptr().add(i)),
                _mm256_loadu_ps(b.x.as_ptr().add(i + 8)),
                _mm256_loadu_ps(b.y.as_ptr().add(i + 8)),
                _mm256_loadu_ps(b.z.as_ptr().add(i + 8)),
            )
        };
        let zero = _mm256_setzero_ps();
        let (mut ax0, mut ay0, mut az0, mut ax1, mut ay1, mut az1) = (zero, zero, zero, zero, zero, zero);
        let k = (_mm256_set1_ps(eps2), _mm256_set1_ps(3.0));
        let (xs, ys, zs, ms) = (&b.x[..], &b.y[..b.x.len()], &b.z[..b.x.len()], &b.m[..b.x.len()]);
        for j in 0..xs.len() {
            let src = (_mm256_set1_ps(xs[j]), _mm256_set1_ps(ys[j]), _mm256_set1_ps(zs[j]), _mm256_set1_ps(ms[j]));
            interact!(k, src, (x0, y0, z0), ax0, ay0, az0, REFINE);
            interact!(k, src, (x1, y1, z1), ax1, ay1, az1, REFINE);
        }
        let (mut x, mut y, mut z) = ([0f32; 16], [0f32; 16], [0f32; 16]);
        let eighth = _mm256_set1_ps(if REFINE { 0.125 } else { 1.0 });
        let (ax0, ay0, az0) = (_mm256_mul_ps(ax0, eighth), _mm256_mul_ps(ay0, eighth), _mm256_mul_ps(az0, eighth));
        let (ax1, ay1, az1) = (_mm256_mul_ps(ax1, eighth), _mm256_mul_ps(ay1, eighth), _mm256_mul_ps(az1, eighth));
        // SAFETY: each array holds 16 floats; the stores write 8 at offsets 0 and 8.
        unsafe {
            _mm256_storeu_ps(x.as_mut_ptr(), ax0);
            _mm256_storeu_ps(x.as_mut_ptr().add(8), ax1);
            _mm256_storeu_ps(y.as_mut_ptr(), ay0);
            _mm256_storeu_ps(y.as_mut_ptr().add(8), ay1);
            _mm256_storeu_ps(z.as_mut_ptr(), az0);
            _mm256_storeu_ps(z.as_mut_ptr().add(8), az1);
        }
        (x, y, z)
    }
}
