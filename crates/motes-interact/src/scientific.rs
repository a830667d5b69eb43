//! Scientific runs as a library user makes them: given bodies (a lattice, an orbit, a cluster)
//! put into the one [`ParticleSystem`], in double precision under velocity Verlet, and read back
//! in id order. The system is the same one scene files build (`precision = "f64"`,
//! `integrator = "velocity-verlet"`): add the interactions ([`crate::in_system`]) and step it.

use glam::DVec3;
use motes::prelude::*;

/// Bodies by index: positions (m), velocities (m/s), masses (kg) and tags (the emitter index
/// the system files them under; a pair law's charges are per tag).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bodies {
    /// Positions, m.
    pub pos: Vec<DVec3>,
    /// Velocities, m/s.
    pub vel: Vec<DVec3>,
    /// Masses, kg.
    pub mass: Vec<f64>,
    /// Tags.
    pub tag: Vec<u32>,
}

impl Bodies {
    /// Bodies at `pos` moving at `vel`, of unit mass, tag 0.
    ///
    /// # Panics
    /// If the two differ in length.
    #[must_use]
    pub fn new(pos: Vec<DVec3>, vel: Vec<DVec3>) -> Self {
        assert_eq!(pos.len(), vel.len(), "one velocity per position");
        let n = pos.len();
        Bodies { pos, vel, mass: vec![1.0; n], tag: vec![0; n] }
    }

    /// How many.
    #[must_use]
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// A double-precision system of these bodies (immortal, ids 0..n in order, capacity n)
    /// integrated by velocity Verlet at step `dt` (s), with no forces yet.
    #[must_use]
    pub fn into_system(self, dt: f64) -> ParticleSystem {
        let n = self.len();
        let settings = Settings {
            dt,
            integrator: Integrator::VelocityVerlet,
            precision: Precision::F64,
            capacity: n,
            ..Default::default()
        };
        let mut sys = ParticleSystem::new(settings);
        for k in 0..n {
            let body = NewParticle { lifetime: f32::INFINITY, tag: self.tag[k], ..Default::default() };
            let added = sys.particles_mut().push_f64(body, self.pos[k], self.vel[k], self.mass[k], Some(k as u64));
            debug_assert!(added.is_some(), "capacity n holds n bodies");
        }
        sys
    }

    /// The system's living particles in id order (the store may have put them in another:
    /// pair laws sort it by cell), from its f64 state.
    #[must_use]
    pub fn of(sys: &ParticleSystem) -> Self {
        let p = sys.particles();
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by_key(|&k| p.ids()[k]);
        let mut b = Bodies::default();
        for k in order {
            let (x, v, m) = p.state64(k);
            b.pos.push(x);
            b.vel.push(v);
            b.mass.push(m);
            b.tag.push(p.tags()[k]);
        }
        b
    }
}
