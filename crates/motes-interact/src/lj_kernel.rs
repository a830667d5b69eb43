//! The Lennard-Jones force rows of a half neighbour list: the hot loop of a melt.
//!
//! Each row `i` takes its neighbours four at a time, one pair per lane of four f64 lanes:
//! positions gathered and transposed into x, y and z vectors, the minimum image, distances,
//! the 12-6 law and the mask of pairs inside the cutoff side by side, then the four forces
//! transposed back and subtracted from the neighbours (Newton's third law) while the row keeps
//! its own four lane sums. With AVX2 (checked at run time) the lanes are one register each;
//! elsewhere [`rows_portable`] does the same operations lane by lane, in the same order and
//! without fused multiply-adds, so both give the same bits.

use crate::pair_sum::PairSums;
use crate::verlet_list::VerletList;
use glam::DVec3;

/// Lanes per batch of pairs.
const W: usize = 4;

/// The 12-6 Lennard-Jones law written out for the force loop: [`crate::PairForce::eval`]'s law,
/// arranged for the rows (s⁶·(1 − 2s⁶)/r² and 4ε·s⁶·(s⁶ − 1), the shift computed once), so its
/// last bits may differ from `eval`'s.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LjConstants {
    sigma2: f64,
    epsilon: f64,
    rc2: f64,
    shift: f64,
}

impl LjConstants {
    /// ε, σ, the cutoff and whether the energy is shifted to zero there.
    pub(crate) fn new(epsilon: f64, sigma: f64, cutoff: f64, shift: bool) -> Self {
        let mut k = LjConstants { sigma2: sigma * sigma, epsilon, rc2: cutoff * cutoff, shift: 0.0 };
        if shift && cutoff.is_finite() {
            let s6 = (k.sigma2 / k.rc2).powi(3);
            k.shift = 4.0 * epsilon * s6 * (s6 - 1.0);
        }
        k
    }
}

/// What every row reads.
#[derive(Clone, Copy)]
pub(crate) struct Rows<'a> {
    /// Positions.
    pub pos: &'a [DVec3],
    /// The half list.
    pub list: &'a VerletList,
    /// The law.
    pub lj: &'a LjConstants,
    /// The periodic box's size, or `None` in open space.
    pub periodic: Option<DVec3>,
    /// Sum the potential energy and the virial too (else the rows return zeros).
    pub energy: bool,
}

/// The rows `lo..hi`, forces added into `buf` (which starts at particle `lo`); returns their
/// potential energy and virial.
pub(crate) fn rows(r: &Rows<'_>, lo: usize, hi: usize, buf: &mut [DVec3]) -> PairSums {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 is present (checked just above).
        return unsafe {
            match (r.periodic, r.energy) {
                (Some(_), true) => avx2::rows::<true, true>(r, lo, hi, buf),
                (Some(_), false) => avx2::rows::<true, false>(r, lo, hi, buf),
                (None, true) => avx2::rows::<false, true>(r, lo, hi, buf),
                (None, false) => avx2::rows::<false, false>(r, lo, hi, buf),
            }
        };
    }
    rows_portable(r, lo, hi, buf)
}

/// [`rows`] lane by lane, for machines without AVX2 (and to check the vector path against).
pub(crate) fn rows_portable(r: &Rows<'_>, lo: usize, hi: usize, buf: &mut [DVec3]) -> PairSums {
    let Rows { pos, list, lj, periodic, energy: with_energy } = *r;
    // The minimum image in a periodic box, d − L·round(d/L) (ties to even, as the vector
    // rounding); none in open space.
    let (l, inv_l) = match periodic {
        Some(l) => (l, 1.0 / l),
        None => (DVec3::ZERO, DVec3::ZERO),
    };
    let wrap = periodic.is_some();
    let image = |d: f64, l: f64, inv_l: f64| if wrap { d - (d * inv_l).round_ties_even() * l } else { d };
    let (e24, e4) = (24.0 * lj.epsilon, 4.0 * lj.epsilon);
    let (mut energy, mut virial) = ([0.0f64; W], [0.0f64; W]);
    for i in lo..hi {
        let xi = pos[i];
        let (mut fx, mut fy, mut fz) = ([0.0f64; W], [0.0f64; W], [0.0f64; W]);
        for js in list.of(i).chunks(W) {
            for t in 0..W {
                // Lanes past the row's end repeat its last neighbour, masked out.
                let used = t < js.len();
                let xj = pos[js[t.min(js.len() - 1)] as usize];
                let dx = image(xj.x - xi.x, l.x, inv_l.x);
                let dy = image(xj.y - xi.y, l.y, inv_l.y);
                let dz = image(xj.z - xi.z, l.z, inv_l.z);
                let r2 = (dx * dx + dy * dy) + dz * dz;
                // Two atoms on one spot: no direction, no force, no NaN.
                let apart = r2 > 0.0;
                let inv_r2 = 1.0 / if apart { r2 } else { 1.0 };
                let s2 = lj.sigma2 * inv_r2;
                let s6 = (s2 * s2) * s2;
                let inside = used && apart && r2 < lj.rc2;
                let s = if inside { ((e24 * s6) * (1.0 - (s6 + s6))) * inv_r2 } else { 0.0 };
                if with_energy {
                    energy[t] += if inside { ((e4 * s6) * (s6 - 1.0)) - lj.shift } else { 0.0 };
                    // r_ij·F_ij = −s·r² (s is 0 outside).
                    virial[t] += s * r2;
                }
                let (gx, gy, gz) = (dx * s, dy * s, dz * s);
                fx[t] += gx;
                fy[t] += gy;
                fz[t] += gz;
                if used {
                    let b = &mut buf[js[t] as usize - lo];
                    b.x -= gx;
                    b.y -= gy;
                    b.z -= gz;
                }
            }
        }
        let b = &mut buf[i - lo];
        b.x += (fx[0] + fx[1]) + (fx[2] + fx[3]);
        b.y += (fy[0] + fy[1]) + (fy[2] + fy[3]);
        b.z += (fz[0] + fz[1]) + (fz[2] + fz[3]);
    }
    PairSums {
        potential: (energy[0] + energy[1]) + (energy[2] + energy[3]),
        virial: -((virial[0] + virial[1]) + (virial[2] + virial[3])),
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{PairSums, Rows, W};
    use glam::DVec3;
    use std::arch::x86_64::*;

    /// x and y of a position as one 128-bit value, and z alone (zero above).
    ///
    /// # Safety
    /// AVX2 must be available. (The reads stay inside `p`: DVec3 is three f64, x, y, z.)
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn xy_z(p: &DVec3) -> (__m128d, __m128d) {
        let a = std::ptr::from_ref(p).cast::<f64>();
        // SAFETY: a points at three f64.
        unsafe { (_mm_loadu_pd(a), _mm_load_sd(a.add(2))) }
    }

    /// [`super::rows`] with each lane of four in one AVX2 register.
    ///
    /// # Safety
    /// AVX2 must be available; `buf` must cover the particles `lo..` that the rows reach (as
    /// the caller's spans do).
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn rows<const PERIODIC: bool, const ENERGY: bool>(
        r: &Rows<'_>,
        lo: usize,
        hi: usize,
        buf: &mut [DVec3],
    ) -> PairSums {
        let Rows { pos, list, lj, periodic, .. } = *r;
        let l = periodic.unwrap_or(DVec3::ZERO);
        let (lx, ly, lz) = (_mm256_set1_pd(l.x), _mm256_set1_pd(l.y), _mm256_set1_pd(l.z));
        let (ix, iy, iz) = (_mm256_set1_pd(1.0 / l.x), _mm256_set1_pd(1.0 / l.y), _mm256_set1_pd(1.0 / l.z));
        // As the portable path: d − L·round(d/L), multiplied and subtracted apart (no FMA).
        let image = |d: __m256d, l: __m256d, inv_l: __m256d| {
            let k = _mm256_round_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(_mm256_mul_pd(d, inv_l));
            _mm256_sub_pd(d, _mm256_mul_pd(k, l))
        };
        // The lanes a batch of `len` pairs uses (all four but in a row's last batch).
        let used_lanes = |len: usize| {
            const MASKS: [[i64; 4]; 5] = [[0, 0, 0, 0], [-1, 0, 0, 0], [-1, -1, 0, 0], [-1, -1, -1, 0], [-1; 4]];
            // SAFETY: each mask is four i64.
            _mm256_castsi256_pd(unsafe { _mm256_loadu_si256(MASKS[len].as_ptr().cast()) })
        };
        let one = _mm256_set1_pd(1.0);
        let zero = _mm256_setzero_pd();
        let (sigma2, rc2, shift) = (_mm256_set1_pd(lj.sigma2), _mm256_set1_pd(lj.rc2), _mm256_set1_pd(lj.shift));
        let (e24, e4) = (_mm256_set1_pd(24.0 * lj.epsilon), _mm256_set1_pd(4.0 * lj.epsilon));
        // The rows reach particles lo..lo + buf.len() only (checked once per row below), and
        // every listed neighbour is a position: the loads and stores inside are unchecked.
        assert_eq!(list.len(), pos.len(), "the list is of these positions");
        assert!(hi <= pos.len() && (lo == hi || hi - lo <= buf.len()), "the buffer covers the rows");
        // One batch of one to four pairs of row i (at xi): the forces on i and the masked
        // energies, lane by lane.
        let batch = |xi: (__m256d, __m256d, __m256d), js: &[u32]| {
            let last = js.len() - 1;
            // SAFETY: listed neighbours are indices of positions (asserted list length).
            let at = |t: usize| unsafe { pos.get_unchecked(*js.get_unchecked(t.min(last)) as usize) };
            // SAFETY: AVX2 is present; the references are to live positions.
            let ((a0, c0), (a1, c1), (a2, c2), (a3, c3)) =
                unsafe { (xy_z(at(0)), xy_z(at(1)), xy_z(at(2)), xy_z(at(3))) };
            // [x0 y0 | x2 y2] and [x1 y1 | x3 y3] unpack into [x0 x1 x2 x3], [y0 y1 y2 y3].
            let t02 = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(a0), a2);
            let t13 = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(a1), a3);
            let z02 = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(c0), c2);
            let z13 = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(c1), c3);
            let mut dx = _mm256_sub_pd(_mm256_unpacklo_pd(t02, t13), xi.0);
            let mut dy = _mm256_sub_pd(_mm256_unpackhi_pd(t02, t13), xi.1);
            let mut dz = _mm256_sub_pd(_mm256_unpacklo_pd(z02, z13), xi.2);
            if PERIODIC {
                dx = image(dx, lx, ix);
                dy = image(dy, ly, iy);
                dz = image(dz, lz, iz);
            }
            let r2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
            let apart = _mm256_cmp_pd::<_CMP_GT_OQ>(r2, zero);
            let inv_r2 = _mm256_div_pd(one, _mm256_blendv_pd(one, r2, apart));
            let s2 = _mm256_mul_pd(sigma2, inv_r2);
            let s6 = _mm256_mul_pd(_mm256_mul_pd(s2, s2), s2);
            let used = used_lanes(js.len());
            let inside = _mm256_and_pd(_mm256_and_pd(used, apart), _mm256_cmp_pd::<_CMP_LT_OQ>(r2, rc2));
            let s =
                _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(e24, s6), _mm256_sub_pd(one, _mm256_add_pd(s6, s6))), inv_r2);
            let s = _mm256_and_pd(inside, s);
            let (u, w) = if ENERGY {
                let u = _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(e4, s6), _mm256_sub_pd(s6, one)), shift);
                (_mm256_and_pd(inside, u), _mm256_mul_pd(s, r2))
            } else {
                (zero, zero)
            };
            (_mm256_mul_pd(dx, s), _mm256_mul_pd(dy, s), _mm256_mul_pd(dz, s), (u, w))
        };
        // Subtracts a batch's forces from its neighbours (Newton's third law).
        let scatter = |buf: &mut [DVec3], js: &[u32], (gx, gy, gz): (__m256d, __m256d, __m256d)| {
            // Back to rows: [gx0 gy0 | gx2 gy2], [gx1 gy1 | gx3 gy3], [gz0 · | gz2 ·], [gz1 · | gz3 ·].
            let (p02, p13) = (_mm256_unpacklo_pd(gx, gy), _mm256_unpackhi_pd(gx, gy));
            let (q02, q13) = (_mm256_unpacklo_pd(gz, zero), _mm256_unpackhi_pd(gz, zero));
            let lanes = [
                (_mm256_castpd256_pd128(p02), _mm256_castpd256_pd128(q02)),
                (_mm256_castpd256_pd128(p13), _mm256_castpd256_pd128(q13)),
                (_mm256_extractf128_pd::<1>(p02), _mm256_extractf128_pd::<1>(q02)),
                (_mm256_extractf128_pd::<1>(p13), _mm256_extractf128_pd::<1>(q13)),
            ];
            for (&j, &(gxy, gz)) in js.iter().zip(&lanes) {
                // SAFETY: lo ≤ i < j ≤ the row's last neighbour < lo + buf.len() (checked per
                // row); the pointer is to the three f64 (x, y, z) of that DVec3.
                unsafe {
                    let a = std::ptr::from_mut(buf.get_unchecked_mut(j as usize - lo)).cast::<f64>();
                    _mm_storeu_pd(a, _mm_sub_pd(_mm_loadu_pd(a), gxy));
                    *a.add(2) -= _mm_cvtsd_f64(gz);
                }
            }
        };
        type Sums = (__m256d, __m256d, __m256d, (__m256d, __m256d));
        let add = |(a, b, c, (d, e)): Sums, (x, y, z, (w, v)): Sums| {
            (_mm256_add_pd(a, x), _mm256_add_pd(b, y), _mm256_add_pd(c, z), (_mm256_add_pd(d, w), _mm256_add_pd(e, v)))
        };
        let mut energy = (zero, zero);
        for i in lo..hi {
            let row = list.of(i);
            if let Some(&top) = row.last() {
                assert!((top as usize) < lo + buf.len(), "the buffer covers the row's neighbours");
                // Rows ascend from above i (both builds), so every neighbour is in lo..=top.
                debug_assert!(row[0] as usize > i && row.windows(2).all(|w| w[0] < w[1]));
            }
            let xi = pos[i];
            let xi = (_mm256_set1_pd(xi.x), _mm256_set1_pd(xi.y), _mm256_set1_pd(xi.z));
            let mut sums = (zero, zero, zero, energy);
            // Two batches side by side: their dependency chains (the division above all)
            // overlap, which the out-of-order window alone does not manage.
            let mut pairs = row.chunks_exact(2 * W);
            for js in &mut pairs {
                let (ja, jb) = js.split_at(W);
                let (a, b) = (batch(xi, ja), batch(xi, jb));
                sums = add(add(sums, a), b);
                scatter(buf, ja, (a.0, a.1, a.2));
                scatter(buf, jb, (b.0, b.1, b.2));
            }
            for js in pairs.remainder().chunks(W) {
                let a = batch(xi, js);
                sums = add(sums, a);
                scatter(buf, js, (a.0, a.1, a.2));
            }
            energy = sums.3;
            let sum = |v: __m256d| {
                let mut a = [0.0f64; W];
                // SAFETY: a holds four f64.
                unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
                (a[0] + a[1]) + (a[2] + a[3])
            };
            let b = &mut buf[i - lo];
            b.x += sum(sums.0);
            b.y += sum(sums.1);
            b.z += sum(sums.2);
        }
        let (mut e, mut w) = ([0.0f64; W], [0.0f64; W]);
        // SAFETY: e and w hold four f64 each.
        unsafe {
            _mm256_storeu_pd(e.as_mut_ptr(), energy.0);
            _mm256_storeu_pd(w.as_mut_ptr(), energy.1);
        }
        PairSums { potential: (e[0] + e[1]) + (e[2] + e[3]), virial: -((w[0] + w[1]) + (w[2] + w[3])) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Domain;
    use crate::lattice::fcc;

    /// The vector rows and the portable rows give the same bits, periodic and not, whole and
    /// from the middle on; skipping the energy leaves the forces' bits alone. (On a machine
    /// without AVX2 both are the portable rows.)
    #[test]
    fn vector_and_portable_rows_agree_bit_for_bit() {
        let (mut pos, side) = fcc(5, 0.8442);
        // Jitter the lattice so that every pair is at a different distance; put two atoms on
        // one spot (no force between them, no NaN).
        for (k, p) in pos.iter_mut().enumerate() {
            let h = (k as f64 * 0.618_033_988_75).fract() - 0.5;
            *p += DVec3::new(0.1 * h, -0.07 * h, 0.05 * h * h);
        }
        pos[7] = pos[3];
        for periodic in [true, false] {
            let domain = if periodic { Domain::periodic_cube(side) } else { Domain::open() };
            let mut list = VerletList::new(2.5, 0.3);
            list.build(&pos, &domain);
            let lj = LjConstants::new(1.0, 1.0, 2.5, true);
            let r = Rows { pos: &pos, list: &list, lj: &lj, periodic: periodic.then(|| domain.size()), energy: true };
            let (mut a, mut b) = (vec![DVec3::ZERO; pos.len()], vec![DVec3::ZERO; pos.len()]);
            let ea = rows(&r, 0, pos.len(), &mut a);
            let eb = rows_portable(&r, 0, pos.len(), &mut b);
            assert_eq!(ea.potential.to_bits(), eb.potential.to_bits(), "energy, periodic {periodic}");
            assert_eq!(ea.virial.to_bits(), eb.virial.to_bits(), "virial, periodic {periodic}");
            assert!(ea.potential.is_finite() && ea.virial.is_finite() && a.iter().all(|f| f.is_finite()));
            for (fa, fb) in a.iter().zip(&b) {
                assert_eq!(fa.to_array().map(f64::to_bits), fb.to_array().map(f64::to_bits));
            }
            // Rows from the middle on, into a buffer that starts there (as the chunks do).
            let lo = pos.len() / 3;
            let (mut c, mut d) = (vec![DVec3::ZERO; pos.len() - lo], vec![DVec3::ZERO; pos.len() - lo]);
            let (ec, ed) = (rows(&r, lo, pos.len(), &mut c), rows_portable(&r, lo, pos.len(), &mut d));
            assert_eq!(ec, ed);
            assert!(c.iter().zip(&d).all(|(x, y)| x.to_array().map(f64::to_bits) == y.to_array().map(f64::to_bits)));
            // Without the energy, the same forces.
            let mut c = vec![DVec3::ZERO; pos.len()];
            assert_eq!(rows(&Rows { energy: false, ..r }, 0, pos.len(), &mut c), PairSums::default());
            assert!(a.iter().zip(&c).all(|(x, y)| x.to_array().map(f64::to_bits) == y.to_array().map(f64::to_bits)));
            // The virial is Σ r·F = Σ 24ε·s⁶·(2s⁶ − 1) over the pairs inside the cutoff.
            let mut w = 0.0;
            for i in 0..pos.len() {
                for &j in list.of(i) {
                    let r2 = domain.delta(pos[i], pos[j as usize]).length_squared();
                    if r2 > 0.0 && r2 < 2.5 * 2.5 {
                        let s6 = r2.powi(-3);
                        w += 24.0 * s6 * (2.0 * s6 - 1.0);
                    }
                }
            }
            assert!((ea.virial - w).abs() < 1e-12 * w.abs(), "virial {} against {w}", ea.virial);
            let total: DVec3 = a.iter().sum();
            assert!(total.length() < 1e-9, "Newton's third law: {total}");
        }
    }
}
