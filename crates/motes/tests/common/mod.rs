//! Helpers shared by the integration tests.
#![allow(dead_code)]

use motes::prelude::*;

/// A system with one particle at `x` moving at `v`, the given forces and integrator, serial.
pub fn single(x: Vec3, v: Vec3, mass: f32, dt: f32, integrator: Integrator, forces: Vec<ForceKind>) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings {
        dt: dt as f64,
        integrator,
        capacity: 16,
        parallel: false,
        ..Default::default()
    });
    sys.forces = forces.into_iter().map(Force::from).collect();
    sys.add_particle(NewParticle { position: x, velocity: v, mass, size: 0.1, ..Default::default() }).unwrap();
    sys
}

/// Steps `n` times, panicking on a blow-up.
pub fn run(sys: &mut ParticleSystem, n: usize) {
    for _ in 0..n {
        sys.step().expect("no blow-up");
    }
}

/// Least-squares slope of log(err) against log(dt).
pub fn slope(dts: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = dts.iter().map(|d| d.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

/// FNV-1a, 64 bits: a hasher whose output is fixed forever (unlike std's).
pub struct Fnv(pub u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl std::hash::Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}
