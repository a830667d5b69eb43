//! What a scientist logs of a running system: kinetic and potential energy, total momentum and
//! angular momentum, all summed in f64 at the particles' present state.

use crate::system::ParticleSystem;
use glam::DVec3;

/// Boltzmann's constant, J/K (exact since 2019), for temperatures in SI units.
pub const BOLTZMANN: f64 = 1.380649e-23;

/// One sample of a system's conserved quantities (SI units, or reduced units throughout in a
/// scene written in them; f64 sums over the state, which is f64 itself in an f64 system).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Simulation time, seconds.
    pub time: f64,
    /// Living particles.
    pub alive: usize,
    /// Σ ½·m·|v|², joules.
    pub kinetic: f64,
    /// Potential energy, joules: that of the conservative fields active now (uniform gravity
    /// and accelerations, −Σ m·g·x, zero at the origin; point attractors; anchor springs; not
    /// those carried by a parent particle), plus every interaction's at the present positions
    /// (see [`crate::Interaction::potential`]). Drag, noise, vortices, flows and spirals have
    /// no potential and add nothing.
    pub potential: f64,
    /// Σ m·v, kg·m/s.
    pub momentum: DVec3,
    /// Σ m·x × v about the origin, kg·m²/s.
    pub angular_momentum: DVec3,
    /// Degrees of freedom for the temperature: 3N − 3 when the system conserves momentum
    /// (its centre of mass carries none of the heat, as LAMMPS counts), 3N otherwise.
    pub dof: usize,
    /// The pair virial Σ r_ij·F_ij over the interactions that report one, J; `None` if none
    /// does.
    pub virial: Option<f64>,
    /// The volume of the periodic box an interaction works in, m³; `None` in open space.
    pub volume: Option<f64>,
}

impl Diagnostics {
    /// Kinetic plus potential energy, joules.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }

    /// Temperature 2·KE/(dof·k_B), in kelvin for `k_b` = [`BOLTZMANN`] or in reduced units for
    /// `k_b` = 1; 0 without degrees of freedom.
    #[must_use]
    pub fn temperature(&self, k_b: f64) -> f64 {
        if self.dof == 0 { 0.0 } else { 2.0 * self.kinetic / (self.dof as f64 * k_b) }
    }

    /// Pressure from the virial in a periodic box, as LAMMPS computes it: (dof·k_B·T +
    /// Σ r·F)/(3V) = (2·KE + W)/(3V), Pa (or reduced); `None` in open space or without a
    /// virial.
    #[must_use]
    pub fn pressure(&self) -> Option<f64> {
        Some((2.0 * self.kinetic + self.virial?) / (3.0 * self.volume?))
    }
}

impl ParticleSystem {
    /// Total angular momentum Σ m·x × v about the origin, kg·m²/s (f64 sum).
    #[must_use]
    pub fn angular_momentum(&self) -> DVec3 {
        let p = self.particles();
        (0..p.len())
            .map(|i| {
                let (x, v, m) = p.state64(i);
                x.cross(v) * m
            })
            .sum()
    }

    /// Potential energy of the conservative fields active now, joules: −Σ m·g·x for uniform
    /// gravity and accelerations, Σ m·φ(x) for point attractors (φ = −k/√(r² + ε²), constant
    /// beyond their radius), Σ ½k|x − anchor|² for anchor springs, each over the particles of its
    /// scope. Fields carried by a parent particle (moving sources) are left out.
    fn field_potential(&self) -> f64 {
        let t = self.time() as f32;
        let p = self.particles();
        // Position and mass of each particle of `scope`, in f64.
        let tags = p.tags();
        let xm_in = |scope: crate::Scope| {
            (0..p.len()).filter(move |&i| scope.contains(tags[i])).map(|i| p.state64(i)).map(|(x, _, m)| (x, m))
        };
        let mut u = 0.0;
        for f in self.forces.iter().filter(|f| f.active_at(t) && f.carrier.is_none()) {
            if f.kind.potential(glam::DVec3::ZERO, 0.0).is_some() {
                u += xm_in(f.scope).map(|(x, m)| f.kind.potential(x, m).unwrap_or(0.0)).sum::<f64>();
            }
        }
        u
    }

    /// Potential energy as the last step left it, cheaply: the uniform fields at the present
    /// positions plus what the interactions reported with their forces at the step's start
    /// ([`ParticleSystem::interaction_energy`]). For plots drawn every step; [`Self::diagnostics`]
    /// evaluates the interactions at the present positions instead.
    #[must_use]
    pub fn potential_energy(&self) -> f64 {
        self.field_potential() + self.interaction_energy()
    }

    /// The conserved quantities now. Each interaction's potential is evaluated at the present
    /// positions ([`crate::Interaction::potential`]; about the cost of one more force
    /// evaluation for pairwise laws), so sample every few steps in a large system.
    pub fn diagnostics(&mut self) -> Diagnostics {
        let mut potential = self.field_potential();
        for (k, i) in self.interactions.iter_mut().enumerate() {
            // An interaction without the method: what it reported with its last forces.
            potential += i
                .potential(&self.state.particles)
                .unwrap_or_else(|| self.interaction_energies.get(k).copied().unwrap_or(0.0));
        }
        let mut virial = None;
        let mut volume = None;
        for i in &mut self.interactions {
            if let Some(w) = i.virial(&self.state.particles) {
                *virial.get_or_insert(0.0) += w;
            }
            volume = volume.or(i.periodic_volume());
        }
        let n = self.particles().len();
        let dof = if self.conserves_momentum() { (3 * n).saturating_sub(3) } else { 3 * n };
        Diagnostics {
            time: self.time(),
            alive: n,
            kinetic: self.kinetic_energy(),
            potential,
            momentum: self.momentum(),
            angular_momentum: self.angular_momentum(),
            dof,
            virial,
            volume,
        }
    }

    /// True when nothing but forces between particles that conserve momentum acts: no fields,
    /// colliders, kill rules, emitters or fires, and every interaction momentum-conserving
    /// ([`crate::Interaction::conserves_momentum`]).
    #[must_use]
    pub fn conserves_momentum(&self) -> bool {
        self.forces.is_empty()
            && self.colliders.is_empty()
            && self.kill_rules.is_empty()
            && self.emitters.is_empty()
            && self.sub_emitters.is_empty()
            && self.fires.is_empty()
            && self.interactions.iter().all(|i| i.conserves_momentum())
    }
}
