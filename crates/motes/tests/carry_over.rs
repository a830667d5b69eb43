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

/// Emitters are matched by name: removing the first keeps the second's stream, counters and
/// particles (renumbered); the removed one's particles live on as nobody's.
#[test]
fn issue_7_carry_over_matches_emitters_by_name() {
    let two = || {
        let mut sys = fountain(-9.81, false);
        let mut b = sys.emitters[0].clone();
        b.name = "second".into();
        b.rate = 300.0.into();
        sys.emitters.push(b);
        sys
    };
    let mut sys = two();
    for _ in 0..50 {
        sys.step().unwrap();
    }
    let second: Vec<u64> =
        sys.particles().ids().iter().zip(sys.particles().tags()).filter(|(_, t)| **t == 1).map(|(i, _)| *i).collect();
    let emitted = sys.emitter_state(1).unwrap().emitted;
    let mut control = sys.clone();
    let mut only_second = two();
    only_second.emitters.remove(0);
    only_second.carry_over_from(sys);
    let p = only_second.particles();
    for id in &second {
        let i = p.index_of(motes::ParticleId(*id)).unwrap();
        assert_eq!(p.tags()[i], 0, "the second emitter's particles follow it to index 0");
    }
    let orphans = p.tags().iter().filter(|t| **t == motes::particles::NO_EMITTER).count();
    assert_eq!(orphans + second.len(), p.len());
    assert_eq!(only_second.emitter_state(0).unwrap().emitted, emitted);
    assert_eq!(only_second.emitter_state(0).unwrap().alive, second.len());
    // Its births go on from its own stream: the same births as in the unedited system.
    only_second.step().unwrap();
    control.step().unwrap();
    let born = |s: &ParticleSystem, tag: u32| {
        let p = s.particles();
        let mut v: Vec<[u32; 3]> = p
            .positions()
            .iter()
            .zip(p.tags())
            .zip(p.ids())
            .filter(|((_, t), id)| **t == tag && !second.contains(id))
            .map(|((x, _), _)| [x.x.to_bits(), x.y.to_bits(), x.z.to_bits()])
            .collect();
        v.sort_unstable();
        v
    };
    assert!(!born(&control, 1).is_empty());
    assert_eq!(born(&only_second, 0), born(&control, 1));
}

/// A capacity below the particles alive keeps them all; births wait until there is room.
#[test]
fn issue_7_carry_over_into_a_smaller_capacity_keeps_the_living() {
    let mut sys = fountain(-9.81, false);
    for _ in 0..120 {
        sys.step().unwrap();
    }
    let alive = sys.particles().len();
    assert!(alive > 400);
    let mut small = fountain(-9.81, false);
    small.settings.capacity = 100;
    small = {
        let mut s = ParticleSystem::new(small.settings.clone());
        s.emitters = small.emitters.clone();
        s.forces = small.forces.clone();
        s
    };
    small.carry_over_from(sys);
    assert_eq!(small.particles().len(), alive);
    for _ in 0..30 {
        small.step().unwrap();
        assert!(small.particles().len() <= alive);
    }
}
