//! Initial states: lattices and Maxwell–Boltzmann velocities.

use glam::DVec3;
use motes::rng::Stream;

/// A face-centred cubic lattice of `cells`³ unit cells (4 atoms each) at number density `rho`,
/// filling the periodic cube of side `(4·cells³/rho)^(1/3)`. Returns the positions and the side.
#[must_use]
pub fn fcc(cells: usize, rho: f64) -> (Vec<DVec3>, f64) {
    let n = 4 * cells * cells * cells;
    let side = (n as f64 / rho).cbrt();
    let a = side / cells as f64;
    let basis = [DVec3::ZERO, DVec3::new(0.5, 0.5, 0.0), DVec3::new(0.5, 0.0, 0.5), DVec3::new(0.0, 0.5, 0.5)];
    let mut pos = Vec::with_capacity(n);
    for z in 0..cells {
        for y in 0..cells {
            for x in 0..cells {
                for b in basis {
                    pos.push((DVec3::new(x as f64, y as f64, z as f64) + b + DVec3::splat(0.25)) * a);
                }
            }
        }
    }
    (pos, side)
}

/// Velocities for unit masses drawn from the Maxwell–Boltzmann distribution, the total momentum
/// removed and the temperature (k_B = 1, 3(n − 1) degrees of freedom) scaled to exactly `t`.
#[must_use]
pub fn maxwell_boltzmann(n: usize, t: f64, seed: u64) -> Vec<DVec3> {
    let mut rng = Stream::new(seed, 0x1a77);
    let mut v: Vec<DVec3> =
        (0..n).map(|_| DVec3::new(rng.normal() as f64, rng.normal() as f64, rng.normal() as f64)).collect();
    let mean = v.iter().sum::<DVec3>() / n as f64;
    v.iter_mut().for_each(|x| *x -= mean);
    let ke: f64 = v.iter().map(|x| 0.5 * x.length_squared()).sum();
    // 2·KE/(3(n − 1)): the centre-of-mass motion's three degrees of freedom removed.
    let now = 2.0 * ke / (3.0 * (n.max(2) - 1) as f64);
    let k = (t / now).sqrt();
    v.iter_mut().for_each(|x| *x *= k);
    v
}

/// A Plummer sphere of `n` bodies (scale radius 1, radii capped at 20) with masses uniform in
/// [0.5, 1.5)/n, drawn from stream `seed`: a centrally concentrated cloud for gravity.
#[must_use]
pub fn plummer(n: usize, seed: u64) -> (Vec<DVec3>, Vec<f64>) {
    let mut rng = Stream::new(seed, 2);
    let pos = (0..n)
        .map(|_| {
            // Plummer radii r = (u^(−2/3) − 1)^(−1/2).
            let u = (rng.unit() as f64).max(1e-6);
            let r = (u.powf(-2.0 / 3.0) - 1.0).max(1e-6).powf(-0.5).min(20.0);
            rng.unit_vector().as_dvec3() * r
        })
        .collect();
    let mass = (0..n).map(|_| 1.0 / n as f64 * (0.5 + rng.unit() as f64)).collect();
    (pos, mass)
}
