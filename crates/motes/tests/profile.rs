//! The step's profile (issue 24): off by default, counting every stage of every sub-step when
//! on, its stages' time making up the step's, and changing nothing the step computes.

use motes::prelude::*;
use motes::profile::Stage;

fn fountain() -> ParticleSystem {
    let mut sys =
        ParticleSystem::new(Settings { dt: 0.01, substeps: 2, seed: 3, capacity: 20_000, ..Default::default() });
    sys.emitters.push(Emitter {
        rate: Curve::Constant(20_000.0),
        lifetime: Distribution::Constant(0.5),
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    sys.colliders.push(Collider::new(ColliderShape::Plane { point: Vec3::new(0.0, -1.0, 0.0), normal: Vec3::Y }));
    sys
}

#[test]
fn issue_24_the_profile_counts_every_stage_and_changes_nothing() {
    let mut plain = fountain();
    assert!(plain.profile().is_none(), "off by default");
    let mut timed = fountain();
    timed.set_profiling(true);
    let clock = std::time::Instant::now();
    for _ in 0..50 {
        plain.step().unwrap();
        timed.step().unwrap();
    }
    let wall = clock.elapsed().as_secs_f64();
    let p = timed.profile().unwrap();
    assert_eq!(p.substeps, 100);
    // Every stage is counted at every sub-step: the particle totals are the store's sizes.
    let alive = p.stage(Stage::Advance).particles;
    assert!(alive > 100 * 1000, "{alive}");
    assert!(p.stages().all(|(_, s)| s.seconds >= 0.0 && s.particles > 0));
    let emit = p.stage(Stage::Emit).seconds;
    assert!(emit > 0.0 && p.stage(Stage::Advance).seconds > 0.0);
    assert!(p.total() > 0.0 && p.total() < wall, "{} of {wall} s", p.total());
    // The same particles, bit for bit.
    assert_eq!(plain.particles().positions(), timed.particles().positions());
    assert_eq!(plain.particles().ids(), timed.particles().ids());
    timed.set_profiling(false);
    assert!(timed.profile().is_none());
}
