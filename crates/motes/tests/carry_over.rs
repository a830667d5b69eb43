//! Live editing: a running system carried into a rebuilt configuration (issue 7).

mod common;
use common::Fnv;
use motes::prelude::*;
use std::hash::Hasher;

fn fountain(gravity: f32, trail: bool) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1.0 / 120.0, seed: 7, capacity: 5_000, ..Default::default() });
    sys.emitters.push(Emitter {
        name: "jet".into(),
        shape: Shape::Cone { angle: 0.3 },
        direction: Direction::Axis(Vec3::Y),
        speed: Distribution::uniform(5.0, 1.0),
        lifetime: Distribution::uniform(1.5, 0.3),
        rate: 600.0.into(),
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, gravity, 0.0)).into());
    if trail {
        sys.particles_mut().enable_history(4);
    }
    sys
}

fn hash(sys: &ParticleSystem) -> u64 {
    let mut h = Fnv::default();
    sys.particles().hash_bits(&mut h);
    h.finish()
}

/// Carrying over into the same configuration changes nothing: the run goes on bit for bit.
#[test]
fn issue_7_carry_over_into_the_same_scene_is_invisible() {
    let mut straight = fountain(-9.81, false);
    let mut edited = fountain(-9.81, false);
    for _ in 0..100 {
        straight.step().unwrap();
        edited.step().unwrap();
    }
    let mut rebuilt = fountain(-9.81, false);
    rebuilt.carry_over_from(edited);
    assert_eq!(rebuilt.time(), straight.time());
    for _ in 0..100 {
        straight.step().unwrap();
        rebuilt.step().unwrap();
    }
    assert_eq!(hash(&rebuilt), hash(&straight));
    assert!(straight.particles().len() > 500);
}

/// An edit applies from the next step on: the same particles, now falling under the new gravity.
#[test]
fn issue_7_carry_over_applies_the_edit_to_the_live_particles() {
    let mut sys = fountain(-9.81, false);
    for _ in 0..60 {
        sys.step().unwrap();
    }
    let ids: Vec<u64> = sys.particles().ids().to_vec();
    let vy: Vec<f32> = sys.particles().velocities().iter().map(|v| v.y).collect();
    let mut moon = fountain(-1.62, true);
    moon.emitters[0].rate = 0.0.into();
    moon.carry_over_from(sys);
    assert_eq!(moon.particles().ids(), &ids[..]);
    assert_eq!(moon.particles().history_len(), Some(4));
    moon.step().unwrap();
    let p = moon.particles();
    let h = moon.substep_dt();
    let mut checked = 0;
    for (k, id) in ids.iter().enumerate() {
        let Some(i) = p.index_of(motes::ParticleId(*id)) else { continue };
        assert!((p.velocities()[i].y - (vy[k] - 1.62 * h)).abs() < 1e-4, "particle {id}");
        checked += 1;
    }
    assert!(checked > 100);
    assert_eq!(moon.emitter_state(0).unwrap().alive, p.len());
}

/// Another time step keeps the clock in seconds.
#[test]
fn issue_7_carry_over_keeps_the_time_in_seconds() {
    let mut sys = fountain(-9.81, false);
    for _ in 0..120 {
        sys.step().unwrap();
    }
    let mut finer = fountain(-9.81, false);
    finer.settings.dt = 1.0 / 240.0;
    finer.carry_over_from(sys);
    assert!((finer.time() - 1.0).abs() < 1e-6);
}
