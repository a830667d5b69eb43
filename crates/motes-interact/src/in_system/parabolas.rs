//! Lecture 001's `fountain.cpp`: drops on closed-form parabolas x(τ) = x₀ + v·τ + ½·a·τ²,
//! each recycled to the nozzle when it falls below the basin. Nothing is integrated: every
//! drop's position and velocity are a function of the simulation time alone, set after every
//! step, so any instant can be had without simulating up to it ([`Parabolas::state_at`]) and
//! the fountain beside it, simulated, can be compared drop for drop in kind.

use glam::{DVec3, Vec3};
use motes::interaction::{Interaction, SubStep};
use motes::particles::{NewParticle, Particles};
use motes::rng::hash_unit;

/// Drops on closed-form parabolas.
#[derive(Clone, Debug, PartialEq)]
pub struct Parabolas {
    /// The nozzle, metres.
    pub origin: Vec3,
    /// Launch speed: mean and half-range (uniform), m/s.
    pub speed: (f32, f32),
    /// Half-angle of the launch cone about +Y, radians.
    pub spread: f32,
    /// The acceleration a, m/s² (gravity, (0, −9.81, 0)).
    pub accel: Vec3,
    /// The basin's height: a drop below it starts again at the nozzle, metres.
    pub basin: f32,
    /// Seed of the drops' launch directions, speeds and phases.
    pub seed: u64,
    /// The id of the first drop; the others follow it.
    first: u64,
    /// How many drops.
    count: u64,
    /// The drops' tag: only particles of it are set (another emitter's particles that came to
    /// hold a drop's id after a live edit are left alone).
    tag: u32,
    /// Each drop's launch velocity (m/s), period (s) and phase (s), computed once.
    launches: Vec<(Vec3, f32, f32)>,
    /// (store index, drop) of the drops at the last force evaluation (this sub-step's order).
    members: Vec<(u32, u32)>,
    /// The time the next constraint sets, seconds.
    t: f32,
}

impl Parabolas {
    /// `count` drops from `origin`, their launch speeds uniform in `speed.0 ± speed.1`, within
    /// `spread` radians of +Y, under `accel`; a drop falling below `basin` starts again.
    #[must_use]
    pub fn new(origin: Vec3, count: u64, speed: (f32, f32), spread: f32, accel: Vec3, basin: f32, seed: u64) -> Self {
        let mut p = Parabolas {
            origin,
            speed,
            spread,
            accel,
            basin,
            seed,
            first: 0,
            count,
            tag: u32::MAX,
            launches: Vec::new(),
            members: Vec::new(),
            t: 0.0,
        };
        p.launches = (0..count).map(|k| p.launch(k)).collect();
        p
    }

    /// Drop `k`'s launch velocity (m/s), the time it takes to come back down to the basin (its
    /// period, s) and its phase (s).
    fn launch(&self, k: u64) -> (Vec3, f32, f32) {
        let u = |salt: u64| hash_unit(k, self.seed.wrapping_mul(0x9E37_79B9).wrapping_add(salt));
        let theta = self.spread * u(1).sqrt();
        let phi = std::f32::consts::TAU * u(2);
        let speed = self.speed.0 + self.speed.1 * (2.0 * u(3) - 1.0);
        let v = speed * Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
        // y₀ + v_y·τ + ½·a_y·τ² = basin: the later root (a_y < 0).
        let (a, drop) = (self.accel.y, self.origin.y - self.basin);
        let period = if a < 0.0 { (-v.y - (v.y * v.y - 2.0 * a * drop).max(0.0).sqrt()) / a } else { f32::INFINITY };
        let period = period.max(1e-3);
        let phase = hash_unit(k, self.seed.wrapping_add(4)) * if period.is_finite() { period } else { 1.0 };
        (v, period, phase)
    }

    /// Drop `k`'s position and velocity at time `t` (s): its age in its cycle is
    /// (t + φ_k) mod T_k, with φ_k a phase fixed per drop. Computed from `t` alone.
    #[must_use]
    pub fn state_at(&self, k: u64, t: f32) -> (Vec3, Vec3) {
        let (v, period, phase) = self.launches.get(k as usize).copied().unwrap_or_else(|| self.launch(k));
        let tau = if period.is_finite() { (t + phase).rem_euclid(period) } else { t + phase };
        (self.origin + v * tau + 0.5 * self.accel * tau * tau, v + self.accel * tau)
    }

    /// Adds the drops to `sys` as immortal particles like `particle`, at their places at time
    /// 0; `None`, with nothing added, if the system has not the room.
    pub fn add_to(&mut self, sys: &mut motes::ParticleSystem, particle: NewParticle) -> Option<()> {
        if sys.particles().len() as u64 + self.count > sys.particles().capacity() as u64 {
            return None;
        }
        self.tag = particle.tag;
        for k in 0..self.count {
            let (position, velocity) = self.state_at(k, 0.0);
            let id = sys.add_particle(NewParticle { position, velocity, lifetime: f32::INFINITY, ..particle })?;
            if k == 0 {
                self.first = id.0;
            }
        }
        Some(())
    }
}

impl Interaction for Parabolas {
    /// No force: the drops' motion is set, not integrated. Notes where the drops are.
    fn forces(&mut self, p: &Particles, _step: &SubStep, _force: &mut [Vec3]) -> Option<f64> {
        super::members_by_id(p, (self.first, self.count), self.tag, |_| true, &mut self.members);
        None
    }

    fn reads_velocity(&self) -> bool {
        false
    }

    fn reads_f32_view(&self) -> bool {
        false
    }

    fn end_of_substep(&mut self, t1: f32) {
        self.t = t1;
    }

    /// Every drop where its parabola puts it at the step's end.
    fn constrain(&mut self, pos: &mut [Vec3], vel: &mut [Vec3], _ids: &[u64]) -> bool {
        let mut moved = false;
        for &(i, k) in &self.members {
            let (i, (x, v)) = (i as usize, self.state_at(u64::from(k), self.t));
            if i < pos.len() && (pos[i] != x || vel[i] != v) {
                (pos[i], vel[i]) = (x, v);
                moved = true;
            }
        }
        moved
    }

    /// The same in an f64 store: the closed form (computed in f32) widened.
    fn constrain64(&mut self, pos: &mut [DVec3], vel: &mut [DVec3], _ids: &[u64]) -> Option<bool> {
        let mut moved = false;
        for &(i, k) in &self.members {
            let (i, (x, v)) = (i as usize, self.state_at(u64::from(k), self.t));
            let (x, v) = (x.as_dvec3(), v.as_dvec3());
            if i < pos.len() && (pos[i] != x || vel[i] != v) {
                (pos[i], vel[i]) = (x, v);
                moved = true;
            }
        }
        Some(moved)
    }

    /// The drops' ids: a checkpoint resumes only into a fountain with the same drops.
    fn save_state(&self) -> Vec<u8> {
        [self.first.to_le_bytes(), self.count.to_le_bytes()].concat()
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        if bytes == self.save_state().as_slice() {
            Ok(())
        } else {
            Err("the checkpoint's closed-form fountain has other drops than the scene's (its drops or what comes before it changed)".into())
        }
    }

    fn describe(&self) -> String {
        format!(
            "closed-form parabolas (fountain.cpp): {} drops from {} at {} ± {} m/s within {:.0}° of +Y, recycled below y = {} m; set from the time after every step, nothing integrated",
            self.count,
            self.origin,
            self.speed.0,
            self.speed.1,
            self.spread.to_degrees(),
            self.basin
        )
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }

    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}
