//! The f64 state of a double-precision system: positions, velocities and masses in f64
//! columns beside the f32 ones, moved with them by every add, removal and reorder.
//!
//! The f64 columns are the state; the f32 columns are its view for the renderer and the
//! per-particle effect stages, refreshed from it after the integrator runs. A stage or a caller
//! that writes an f32 position or velocity (a collider's response, a pin, a tool) is heard:
//! wherever an f32 value is no longer the rounding of its f64 one, the f64 value takes it
//! ([`Particles::adopt_f32_edits`]).

use super::{NewParticle, ParticleId, Particles};
use glam::DVec3;

/// The f64 state handed to the step's stages: positions and velocities to change, masses and
/// ids to read.
pub(crate) type State64<'a> = (&'a mut [DVec3], &'a mut [DVec3], &'a [f64], &'a [u64]);

/// Positions (m), velocities (m/s) and masses (kg) in f64, one entry per particle.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Precise {
    pub pos: Vec<DVec3>,
    pub vel: Vec<DVec3>,
    pub mass: Vec<f64>,
}

impl Precise {
    pub(super) fn with_capacity(n: usize) -> Self {
        Precise { pos: Vec::with_capacity(n), vel: Vec::with_capacity(n), mass: Vec::with_capacity(n) }
    }

    pub(super) fn swap_remove(&mut self, i: usize) {
        self.pos.swap_remove(i);
        self.vel.swap_remove(i);
        self.mass.swap_remove(i);
    }

    pub(super) fn clear(&mut self) {
        self.pos.clear();
        self.vel.clear();
        self.mass.clear();
    }

    pub(super) fn permute(&mut self, order: &[u32]) {
        fn gather<T: Copy>(c: &mut Vec<T>, order: &[u32]) {
            let mut out = Vec::with_capacity(c.capacity());
            out.extend(order.iter().map(|&k| c[k as usize]));
            *c = out;
        }
        gather(&mut self.pos, order);
        gather(&mut self.vel, order);
        gather(&mut self.mass, order);
    }
}

impl Particles {
    /// Keeps positions, velocities and masses in f64 from now on (a double-precision system):
    /// the f64 columns start as the f32 ones widened. Idempotent.
    pub fn enable_f64(&mut self) {
        if self.precise.is_none() {
            let mut p = Precise::with_capacity(self.capacity);
            p.pos.extend(self.pos.iter().map(|x| x.as_dvec3()));
            p.vel.extend(self.vel.iter().map(|v| v.as_dvec3()));
            p.mass.extend(self.mass.iter().map(|&m| m as f64));
            self.precise = Some(p);
        }
    }

    /// Stops keeping the state in f64 (the f32 columns, as they are, become the state).
    pub fn disable_f64(&mut self) {
        self.precise = None;
    }

    /// True when the store keeps its state in f64.
    #[must_use]
    pub fn is_f64(&self) -> bool {
        self.precise.is_some()
    }

    /// Positions in f64, metres, when the store keeps them.
    #[must_use]
    pub fn positions64(&self) -> Option<&[DVec3]> {
        self.precise.as_ref().map(|p| &p.pos[..])
    }

    /// Velocities in f64, m/s, when the store keeps them.
    #[must_use]
    pub fn velocities64(&self) -> Option<&[DVec3]> {
        self.precise.as_ref().map(|p| &p.vel[..])
    }

    /// Masses in f64, kg, when the store keeps them.
    #[must_use]
    pub fn masses64(&self) -> Option<&[f64]> {
        self.precise.as_ref().map(|p| &p.mass[..])
    }

    /// Position (m), velocity (m/s) and mass (kg) of the particle at `index` in f64: the
    /// state itself in an f64 store, the f32 columns widened otherwise.
    #[must_use]
    pub fn state64(&self, index: usize) -> (DVec3, DVec3, f64) {
        match &self.precise {
            Some(p) => (p.pos[index], p.vel[index], p.mass[index]),
            None => (self.pos[index].as_dvec3(), self.vel[index].as_dvec3(), self.mass[index] as f64),
        }
    }

    /// Adds a particle whose position, velocity and mass are given in f64 (an initial state
    /// read in double precision; the f32 columns get their rounding), with the id `id` if
    /// given. `None` when the store is full.
    pub fn push_f64(
        &mut self,
        p: NewParticle,
        position: DVec3,
        velocity: DVec3,
        mass: f64,
        id: Option<u64>,
    ) -> Option<ParticleId> {
        let p = NewParticle { position: position.as_vec3(), velocity: velocity.as_vec3(), mass: mass as f32, ..p };
        let added = match id {
            Some(id) => self.push_with_id(p, id),
            None => self.push(p),
        }?;
        if let Some(q) = &mut self.precise {
            *q.pos.last_mut().expect("just pushed") = position;
            *q.vel.last_mut().expect("just pushed") = velocity;
            *q.mass.last_mut().expect("just pushed") = mass;
        }
        Some(added)
    }

    /// The f64 state for the step's own stages (positions, velocities, masses), with the ids.
    pub(crate) fn state64_mut(&mut self) -> Option<State64<'_>> {
        let p = self.precise.as_mut()?;
        Some((&mut p.pos, &mut p.vel, &p.mass, &self.id))
    }

    /// The f32 force column, for the f64 integration to leave the forces of its last evaluation
    /// in (what exports show).
    pub(crate) fn force_column_mut(&mut self) -> &mut [glam::Vec3] {
        &mut self.force
    }

    /// The f32 view refreshed from the f64 state (positions and velocities rounded).
    pub(crate) fn refresh_f32(&mut self) {
        if let Some(p) = &self.precise {
            narrow(&mut self.pos, &p.pos);
            narrow(&mut self.vel, &p.vel);
        }
    }

    /// Takes into the f64 state every f32 position, velocity or mass that is no longer the
    /// rounding of its f64 value: someone wrote it (a collider, a pin, a parent's motion, a
    /// tool through [`Particles::columns_mut`]).
    pub fn adopt_f32_edits(&mut self) {
        if let Some(p) = &mut self.precise {
            for (y, x) in p.pos.iter_mut().zip(&self.pos) {
                if y.as_vec3() != *x {
                    *y = x.as_dvec3();
                }
            }
            for (w, v) in p.vel.iter_mut().zip(&self.vel) {
                if w.as_vec3() != *v {
                    *w = v.as_dvec3();
                }
            }
            for (m, n) in p.mass.iter_mut().zip(&self.mass) {
                if *m as f32 != *n {
                    *m = *n as f64;
                }
            }
        }
    }
}

/// `to[i] = from[i]` rounded to f32, in blocks on the thread pool for large stores (each
/// element alone: the same bits).
fn narrow(to: &mut [glam::Vec3], from: &[DVec3]) {
    #[cfg(feature = "parallel")]
    const BLOCK: usize = 16_384;
    #[cfg(feature = "parallel")]
    if to.len() > BLOCK {
        use rayon::prelude::*;
        to.par_chunks_mut(BLOCK).zip(from.par_chunks(BLOCK)).for_each(|(t, f)| narrow_serial(t, f));
        return;
    }
    narrow_serial(to, from);
}

fn narrow_serial(to: &mut [glam::Vec3], from: &[DVec3]) {
    for (x, y) in to.iter_mut().zip(from) {
        *x = y.as_vec3();
    }
}
