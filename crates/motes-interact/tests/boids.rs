//! Boids (issue 19): a flock started in every direction aligns, keeps its birds apart and holds
//! together, with the same bits on one thread and many.

use motes::prelude::*;
use motes_interact::in_system::Boids;

fn flock(separation_weight: f64, parallel: bool) -> ParticleSystem {
    flock_of(400, separation_weight, parallel)
}

fn flock_of(n: usize, separation_weight: f64, parallel: bool) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 0.02, seed: 3, capacity: n, parallel, ..Default::default() });
    let mut rng = motes::rng::Stream::new(5, 5);
    let side = 10.0 * (n as f32 / 400.0).cbrt();
    for _ in 0..n {
        let x = Vec3::new(rng.unit(), rng.unit(), rng.unit()) * side;
        let v = rng.unit_vector() * 2.0;
        sys.add_particle(NewParticle { position: x, velocity: v, lifetime: f32::INFINITY, ..Default::default() });
    }
    sys.interactions.push(Box::new(Boids::new(3.0, 0.8, separation_weight, 1.5, 0.4)));
    sys.forces.push(ForceKind::SpeedLimit(SpeedLimit { max: 3.0, rate: 4.0 }).into());
    sys
}

/// |mean heading|: 1 when every bird flies the same way, about 1/√N at random.
fn polarization(sys: &ParticleSystem) -> f32 {
    let v = sys.particles().velocities();
    (v.iter().map(|v| v.normalize_or_zero()).sum::<Vec3>() / v.len() as f32).length()
}

fn nearest(sys: &ParticleSystem) -> f32 {
    let x = sys.particles().positions();
    let mut least = f32::INFINITY;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            least = least.min(x[i].distance(x[j]));
        }
    }
    least
}

fn spread(sys: &ParticleSystem) -> f32 {
    let x = sys.particles().positions();
    let c = x.iter().sum::<Vec3>() / x.len() as f32;
    x.iter().map(|p| p.distance(c)).fold(0.0, f32::max)
}

#[test]
fn issue_19_a_flock_aligns_keeps_apart_and_holds_together() {
    let mut sys = flock(20.0, false);
    let before = polarization(&sys);
    assert!(before < 0.2, "a random start: {before}");
    for _ in 0..1000 {
        sys.step().unwrap();
    }
    let (aligned, apart, size) = (polarization(&sys), nearest(&sys), spread(&sys));
    // Without separation the same flock crowds together.
    let mut crowd = flock(0.0, false);
    for _ in 0..1000 {
        crowd.step().unwrap();
    }
    let crowded = nearest(&crowd);
    eprintln!(
        "polarization {before:.3} → {aligned:.3}; nearest {apart:.3} m (without separation {crowded:.3} m); radius {size:.1} m"
    );
    assert!(aligned > 0.9, "the flock aligns: {aligned}");
    assert!(apart > 0.2 && apart > 3.0 * crowded, "birds keep apart: {apart} m (without separation {crowded} m)");
    assert!(size < 40.0, "the flock holds together: {size} m across");
}

#[test]
fn a_flock_has_the_same_bits_on_one_thread_and_many() {
    // The interaction uses rayon's pool whatever the settings say: one thread is a pool of one.
    let single = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let (mut one, mut many) = (flock_of(3000, 20.0, false), flock_of(3000, 20.0, true));
    for _ in 0..30 {
        single.install(|| one.step().unwrap());
        pool.install(|| many.step().unwrap());
    }
    assert_eq!(one.particles().positions(), many.particles().positions());
    assert_eq!(one.particles().velocities(), many.particles().velocities());
}
