//! What a scientist logs: kinetic energy, total momentum, angular momentum (about the origin),
//! centre of mass. Sums in index order, in f64.

use glam::DVec3;

/// Σ ½·m·|v|².
#[must_use]
pub fn kinetic_energy(vel: &[DVec3], mass: &[f64]) -> f64 {
    vel.iter().zip(mass).map(|(v, m)| 0.5 * m * v.length_squared()).sum()
}

/// Σ m·v.
#[must_use]
pub fn momentum(vel: &[DVec3], mass: &[f64]) -> DVec3 {
    vel.iter().zip(mass).map(|(v, m)| *v * *m).sum()
}

/// Σ m·(x × v), about the origin.
#[must_use]
pub fn angular_momentum(pos: &[DVec3], vel: &[DVec3], mass: &[f64]) -> DVec3 {
    pos.iter().zip(vel).zip(mass).map(|((x, v), m)| x.cross(*v) * *m).sum()
}

/// Σ m·x / Σ m.
#[must_use]
pub fn centre_of_mass(pos: &[DVec3], mass: &[f64]) -> DVec3 {
    let total: f64 = mass.iter().sum();
    pos.iter().zip(mass).map(|(x, m)| *x * *m).sum::<DVec3>() / total
}

/// The temperature (k_B = 1) of `n` particles with kinetic energy `ke`: 2·KE/(3(n − 1)), the
/// centre-of-mass motion's three degrees of freedom removed.
#[must_use]
pub fn temperature(ke: f64, n: usize) -> f64 {
    2.0 * ke / (3.0 * (n.max(2) - 1) as f64)
}
