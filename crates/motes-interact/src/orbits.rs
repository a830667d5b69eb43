//! Orbits from Keplerian elements: the position and velocity of a body on its two-body orbit,
//! for setting up planets and moons (a solar system) around their parents.

use glam::DVec3;

/// Keplerian elements of one orbit. Angles in radians; the reference plane is the xz plane with
/// +y its north (the scene's up), the reference direction +x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elements {
    /// Semi-major axis, metres (or the scene's length unit).
    pub a: f64,
    /// Eccentricity, in [0, 1).
    pub e: f64,
    /// Inclination to the reference plane.
    pub i: f64,
    /// Longitude of the ascending node Ω.
    pub node: f64,
    /// Argument of periapsis ω.
    pub peri: f64,
    /// Mean anomaly M at time 0.
    pub mean_anomaly: f64,
}

/// The eccentric anomaly E of mean anomaly `m` on an orbit of eccentricity `e` (Kepler's
/// equation M = E − e·sin E, by Newton's method from E = M, or π for e > 0.8).
#[must_use]
pub fn eccentric_anomaly(m: f64, e: f64) -> f64 {
    let m = m.rem_euclid(std::f64::consts::TAU);
    let mut big_e = if e > 0.8 { std::f64::consts::PI } else { m };
    for _ in 0..50 {
        let f = big_e - e * big_e.sin() - m;
        let step = f / (1.0 - e * big_e.cos());
        big_e -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    big_e
}

/// Position and velocity relative to the parent, for gravitational parameter `mu` = G·(M + m).
#[must_use]
pub fn state(mu: f64, el: &Elements) -> (DVec3, DVec3) {
    let (a, e) = (el.a, el.e);
    let big_e = eccentric_anomaly(el.mean_anomaly, e);
    let (s, c) = big_e.sin_cos();
    let root = (1.0 - e * e).sqrt();
    // √(μ/a)/a, not √(μ/a³): a³ overflows or underflows long before the result does.
    let n = (mu / a).sqrt() / a;
    let denom = 1.0 - e * c;
    // In the orbit's plane: periapsis along p, q ninety degrees ahead.
    let (px, qx) = (a * (c - e), a * root * s);
    let (pv, qv) = (-a * n * s / denom, a * n * root * c / denom);
    // Perifocal to the reference frame (z north): Rz(Ω)·Rx(i)·Rz(ω).
    let (so, co) = el.node.sin_cos();
    let (si, ci) = el.i.sin_cos();
    let (sw, cw) = el.peri.sin_cos();
    let p = DVec3::new(co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si);
    let q = DVec3::new(-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si);
    let (x, v) = (p * px + q * qx, p * pv + q * qv);
    // Reference z (north) onto the scene's +y: a quarter turn about x.
    let up = |w: DVec3| DVec3::new(w.x, w.z, -w.y);
    (up(x), up(v))
}

/// Kepler's third law: the period of an orbit of semi-major axis `a` for `mu` = G·(M + m).
#[must_use]
pub fn period(mu: f64, a: f64) -> f64 {
    std::f64::consts::TAU * (a * a * a / mu).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_from_elements_has_the_orbits_energy_angular_momentum_and_plane() {
        let mu = 39.478_417_6; // 4π², AU³/yr² for the Sun
        for &(a, e, i, node, peri, m) in
            &[(1.0, 0.0167, 0.0, 0.0, 1.8, 0.3), (5.2, 0.048, 0.023, 1.75, 4.78, 2.0), (2.7, 0.6, 0.5, 3.0, 0.7, 5.5)]
        {
            let el = Elements { a, e, i, node, peri, mean_anomaly: m };
            let (x, v) = state(mu, &el);
            let energy = 0.5 * v.length_squared() - mu / x.length();
            assert!((energy + mu / (2.0 * a)).abs() < 1e-12 * mu, "vis-viva");
            let h = x.cross(v);
            assert!((h.length() - (mu * a * (1.0 - e * e)).sqrt()).abs() < 1e-12 * h.length());
            // The normal is tilted from +y by the inclination.
            assert!((h.normalize().y - i.cos()).abs() < 1e-12);
        }
        // Kepler's equation holds.
        for &(m, e) in &[(0.1, 0.9), (3.0, 0.5), (6.0, 0.01)] {
            let big_e = eccentric_anomaly(m, e);
            assert!((big_e - e * big_e.sin() - m).abs() < 1e-13);
        }
    }
}
