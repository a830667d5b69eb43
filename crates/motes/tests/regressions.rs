//! Regressions found in review of issue 2's core (each named after the issue it guards).

use motes::DeathCause;
use motes::prelude::*;

const G: Vec3 = Vec3::new(0.0, -9.81, 0.0);

/// Kill-on-contact lists from earlier, bigger steps must not be applied again when the
/// population shrinks to fewer tiles.
#[test]
fn issue_2_kill_lists_of_earlier_steps_are_not_replayed() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 1, capacity: 5000, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Box { half: Vec3::new(1.0, 2.0, 1.0), surface: false },
        transform: AnimatedTransform::at(Vec3::new(0.0, 2.5, 0.0)),
        speed: 0.0.into(),
        lifetime: f32::INFINITY.into(),
        bursts: vec![Burst { time: 0.0, count: 3000, interval: 1.0, cycles: 1 }],
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.colliders
        .push(Collider { kill: true, ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y }) });
    let mut dead = std::collections::HashSet::new();
    for _ in 0..300 {
        sys.step().unwrap();
        for d in &sys.events().deaths {
            assert_eq!(d.cause, DeathCause::Collider(0));
            assert!(dead.insert(d.id), "particle {} died twice", d.id.0);
        }
    }
    assert_eq!(dead.len(), 3000);
    assert_eq!(sys.particles().len(), 0);
}

/// A particle beyond the corner of a box container is put back inside it (the projection works
/// axis by axis), not pushed further out.
#[test]
fn issue_2_box_container_corner_projection() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, capacity: 10, ..Default::default() });
    let container = ColliderShape::Box { min: Vec3::splat(-1.0), max: Vec3::splat(1.0), container: true };
    sys.colliders.push(Collider { friction: 0.5, ..Collider::new(container.clone()) });
    sys.add_particle(NewParticle {
        position: Vec3::new(2.0, 2.0, 0.0),
        velocity: Vec3::new(1.0, 1.0, 0.0),
        ..Default::default()
    });
    sys.step().unwrap();
    let p = sys.particles().positions()[0];
    assert!(container.signed_distance(p) >= 0.0, "still outside at {p}");
    sys.step().unwrap();
    assert!(container.signed_distance(sys.particles().positions()[0]) >= 0.0);
}

/// A newborn whose lifetime ends within its birth step dies in that step: born and dead in the
/// same events, never stepped, never alive after the step.
#[test]
fn issue_2_newborns_do_not_outlive_a_lifetime_shorter_than_the_rest_of_the_step() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 2, capacity: 1000, ..Default::default() });
    sys.emitters.push(Emitter {
        rate: 5000.0.into(),
        lifetime: Distribution::normal(0.002, 0.004),
        ..Default::default()
    });
    for _ in 0..20 {
        sys.step().unwrap();
        let now = sys.time() as f32;
        let p = sys.particles();
        assert!((0..p.len()).all(|i| p.age(i, now) <= p.lifetimes()[i]), "a particle outlived its lifetime");
        for d in &sys.events().deaths {
            let born_now = sys.events().births.iter().any(|b| b.id == d.id);
            if born_now {
                assert!(d.time <= now);
            }
        }
    }
    let s = sys.emitter_state(0).unwrap();
    assert_eq!(s.alive, sys.particles().len());
}

/// With sub-steps, collision times count from the start of the call to `step`.
#[test]
fn issue_2_collision_times_with_substeps() {
    // Falling from rest at height h0 hits y = 0 at t = √(2·h0/g); with RK4 the path is exact.
    let h0 = 0.05f32;
    let mut sys = ParticleSystem::new(Settings {
        dt: 0.2,
        substeps: 4,
        integrator: Integrator::Rk4,
        capacity: 4,
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.colliders.push(Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y }));
    sys.add_particle(NewParticle { position: Vec3::new(0.0, h0, 0.0), ..Default::default() });
    sys.step().unwrap();
    let t_hit = (2.0 * h0 / 9.81).sqrt();
    let ev = sys.events().collisions[0];
    // t_hit ≈ 0.101 s lies in the third sub-step [0.1, 0.15); the path inside a sub-step is
    // approximated by its chord, so allow a little slack.
    assert!((ev.time - t_hit).abs() < 2e-3, "event at {} s, impact at {t_hit} s", ev.time);
}

/// The vectorised box response treats a particle already moving back inside as the general
/// path does: put on the wall, velocity kept.
#[test]
fn issue_2_box_fast_path_keeps_inward_velocity() {
    let run = |extra: bool, integrator: Integrator| {
        let mut sys = ParticleSystem::new(Settings { dt: 0.05, integrator, capacity: 10, ..Default::default() });
        sys.forces.push(ForceKind::Acceleration(Vec3::new(-200.0, 0.0, 0.0)).into());
        sys.colliders.push(Collider {
            resilience: 0.5,
            ..Collider::new(ColliderShape::Box { min: Vec3::splat(-10.0), max: Vec3::splat(1.0), container: true })
        });
        if extra {
            sys.colliders.push(Collider::new(ColliderShape::Sphere {
                center: Vec3::splat(100.0),
                radius: 1.0,
                container: false,
            }));
        }
        // Moving out fast but decelerated: Heun's end point can overshoot the wall while the
        // end velocity already points back in.
        sys.add_particle(NewParticle {
            position: Vec3::new(0.9, 0.0, 0.0),
            velocity: Vec3::new(6.0, 0.0, 0.0),
            ..Default::default()
        });
        for _ in 0..3 {
            sys.step().unwrap();
        }
        (sys.particles().positions()[0], sys.particles().velocities()[0])
    };
    for integ in [Integrator::Heun, Integrator::Rk4, Integrator::VelocityVerlet] {
        let (pf, vf) = run(false, integ);
        let (pg, vg) = run(true, integ);
        assert!((pf - pg).length() < 1e-4 && (vf - vg).length() < 1e-4, "{integ:?}: fast {pf} {vf}, general {pg} {vg}");
    }
}

/// Sliding along the top of a solid box is not an entry through its side faces: without
/// friction the particle keeps its speed (the waterfall's ledge).
#[test]
fn issue_6_sliding_on_a_solid_box_keeps_its_speed() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.004, capacity: 4, parallel: false, ..Default::default() });
    sys.forces.push(ForceKind::Gravity(G).into());
    let ledge = ColliderShape::Box { min: Vec3::new(-2.0, 0.0, -1.0), max: Vec3::new(0.0, 2.0, 1.0), container: false };
    sys.colliders.push(Collider { resilience: 0.1, friction: 0.0, ..Collider::new(ledge) });
    sys.add_particle(NewParticle {
        position: Vec3::new(-1.8, 2.06, 0.0),
        velocity: Vec3::new(1.8, 0.0, 0.0),
        ..Default::default()
    });
    for _ in 0..200 {
        sys.step().unwrap();
    }
    let (p, v) = (sys.particles().positions()[0], sys.particles().velocities()[0]);
    assert!((v.x - 1.8).abs() < 1e-4, "slowed to {v}");
    assert!(p.y >= 2.0 && p.x > -1.0, "at {p}");
}
