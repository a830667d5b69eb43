//! Pairwise forces, all obeying Newton's third law: what one particle of a pair feels, the other
//! feels reversed.
//!
//! For a pair (i, j) with d = x_j − x_i and r = |d|, every kind gives the potential U(r) and the
//! scalar s = U′(r)/r, so that F_i = s·d and F_j = −s·d.

/// The law of a pairwise force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PairKind {
    /// particles.c's repulsion (lecture 001): F_i = −k·d/(r² + ε²)^{3/2}, U = k/√(r² + ε²).
    /// k > 0 repels, k < 0 attracts. k in N·m², softening ε in metres.
    InverseSquare {
        /// Strength k.
        k: f64,
        /// Softening length ε.
        softening: f64,
    },
    /// Coulomb's law between charged particles: the inverse square with k = k_e·q_i·q_j (like
    /// charges repel). k_e in N·m²/C² (1 in reduced units).
    Coulomb {
        /// Coulomb's constant k_e.
        k_e: f64,
        /// Softening length.
        softening: f64,
    },
    /// Newton's gravitation: the inverse square with k = −G·m_i·m_j.
    Gravity {
        /// The gravitational constant G.
        g: f64,
        /// Softening length.
        softening: f64,
    },
    /// The standard 12-6 Lennard-Jones potential U = 4ε((σ/r)¹² − (σ/r)⁶).
    LennardJones {
        /// Well depth ε.
        epsilon: f64,
        /// Zero crossing σ.
        sigma: f64,
    },
    /// Lecture 000's general form: the force on particle 1 is ε·(c·(σ/d)^m − (σ/d)^n) along
    /// (x₁ − x₂)/d (positive repels); m, n > 1.
    Mie {
        /// Scale ε.
        epsilon: f64,
        /// Length σ.
        sigma: f64,
        /// Weight c of the repulsive term.
        c: f64,
        /// Exponent m of the repulsive term.
        m: f64,
        /// Exponent n of the attractive term.
        n: f64,
    },
}

/// A pairwise force with a cutoff (∞: every pair) and an optional energy shift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairForce {
    /// The law.
    pub kind: PairKind,
    /// No force beyond this distance. Default ∞.
    pub cutoff: f64,
    /// Shift the potential so that U(cutoff) = 0 (the force is unchanged). Default false.
    pub shift: bool,
}

impl std::fmt::Display for PairKind {
    /// The law in words with its parameters: `Coulomb, k_e = 0.02, softening 0.03`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            PairKind::InverseSquare { k, softening } => write!(f, "inverse square, k = {k}, softening {softening}"),
            PairKind::Coulomb { k_e, softening } => write!(f, "Coulomb, k_e = {k_e}, softening {softening}"),
            PairKind::Gravity { g, softening } => write!(f, "gravity, G = {g}, softening {softening}"),
            PairKind::LennardJones { epsilon, sigma } => write!(f, "Lennard-Jones 12-6, ε = {epsilon}, σ = {sigma}"),
            PairKind::Mie { epsilon, sigma, c, m, n } => {
                write!(f, "the general form ε·(c·(σ/d)^{m} − (σ/d)^{n}), ε = {epsilon}, σ = {sigma}, c = {c}")
            }
        }
    }
}

impl PairForce {
    /// `kind` with no cutoff and no shift.
    #[must_use]
    pub fn new(kind: PairKind) -> Self {
        PairForce { kind, cutoff: f64::INFINITY, shift: false }
    }

    /// The 12-6 Lennard-Jones force with cutoff `rc` (in units of σ times σ), shifted or not.
    #[must_use]
    pub fn lennard_jones(epsilon: f64, sigma: f64, rc: f64, shift: bool) -> Self {
        PairForce { kind: PairKind::LennardJones { epsilon, sigma }, cutoff: rc, shift }
    }

    /// Whether this law reads the particles' charges or masses.
    #[must_use]
    pub fn weight(&self) -> Weight {
        match self.kind {
            PairKind::Coulomb { .. } => Weight::Charge,
            PairKind::Gravity { .. } => Weight::Mass,
            _ => Weight::None,
        }
    }

    /// (s, U) at squared distance `r2` for particles whose weights multiply to `w` (charges
    /// q_i·q_j, masses m_i·m_j, or 1), zero beyond the cutoff.
    #[inline]
    #[must_use]
    pub fn eval(&self, r2: f64, w: f64) -> (f64, f64) {
        if r2 >= self.cutoff * self.cutoff {
            return (0.0, 0.0);
        }
        let (s, u) = raw(&self.kind, r2, w);
        if self.shift && self.cutoff.is_finite() {
            (s, u - raw(&self.kind, self.cutoff * self.cutoff, w).1)
        } else {
            (s, u)
        }
    }
}

/// What a pair law multiplies by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weight {
    /// Nothing.
    None,
    /// q_i·q_j.
    Charge,
    /// m_i·m_j.
    Mass,
}

#[inline]
fn raw(kind: &PairKind, r2: f64, w: f64) -> (f64, f64) {
    match *kind {
        PairKind::InverseSquare { k, softening } => inverse_square(k * w, r2 + softening * softening),
        PairKind::Coulomb { k_e, softening } => inverse_square(k_e * w, r2 + softening * softening),
        PairKind::Gravity { g, softening } => inverse_square(-g * w, r2 + softening * softening),
        PairKind::LennardJones { epsilon, sigma } => {
            let inv2 = sigma * sigma / r2;
            let s6 = inv2 * inv2 * inv2;
            let s12 = s6 * s6;
            (24.0 * epsilon * (s6 - 2.0 * s12) / r2, 4.0 * epsilon * (s12 - s6))
        }
        PairKind::Mie { epsilon, sigma, c, m, n } => {
            let r = r2.sqrt();
            let (am, an) = ((sigma / r).powf(m), (sigma / r).powf(n));
            let f = epsilon * (c * am - an);
            let u = epsilon * r * (c * am / (m - 1.0) - an / (n - 1.0));
            (-f / r, u)
        }
    }
}

#[inline]
fn inverse_square(k: f64, soft2: f64) -> (f64, f64) {
    let inv = 1.0 / soft2.sqrt();
    (-k * inv * inv * inv, k * inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// s = U′(r)/r for every law, against a central difference of U.
    #[test]
    fn forces_are_minus_the_gradient_of_the_potentials() {
        let kinds = [
            PairKind::InverseSquare { k: 0.7, softening: 0.1 },
            PairKind::Coulomb { k_e: 1.3, softening: 0.0 },
            PairKind::Gravity { g: 2.0, softening: 0.05 },
            PairKind::LennardJones { epsilon: 1.0, sigma: 1.0 },
            PairKind::Mie { epsilon: 0.5, sigma: 1.1, c: 2.0, m: 9.0, n: 5.0 },
        ];
        for kind in kinds {
            let f = PairForce::new(kind);
            for r in [0.9, 1.1, 1.5, 2.3] {
                let (s, _) = f.eval(r * r, 1.5);
                let h = 1e-6;
                let du = (f.eval((r + h) * (r + h), 1.5).1 - f.eval((r - h) * (r - h), 1.5).1) / (2.0 * h);
                assert!((s * r - du).abs() < 1e-6 * du.abs().max(1.0), "{kind:?} at {r}: {} vs {du}", s * r);
            }
        }
    }

    #[test]
    fn lennard_jones_minimum_and_shift() {
        let lj = PairForce::lennard_jones(1.0, 1.0, 2.5, true);
        let rmin = 2f64.powf(1.0 / 6.0);
        assert!(lj.eval(rmin * rmin, 1.0).0.abs() < 1e-12, "no force at the minimum 2^(1/6) σ");
        let (_, u) = lj.eval(2.499_999 * 2.499_999, 1.0);
        assert!(u.abs() < 1e-6, "shifted energy vanishes at the cutoff: {u}");
        assert_eq!(lj.eval(2.6 * 2.6, 1.0), (0.0, 0.0));
    }
}
