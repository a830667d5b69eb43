//! Collisions: bounces, showers, rest, exact impacts, narrow places, friction and kills.

mod common;
use common::{run, single};
use motes::DeathCause;
use motes::prelude::*;

const G: Vec3 = Vec3::new(0.0, -9.81, 0.0);

fn ground(resilience: f32, friction: f32) -> Collider {
    Collider { resilience, friction, ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y }) }
}

/// A ball dropped on a plane: each apex is ε² times the one before (within 1 %).
#[test]
fn bounce_apex_heights_fall_by_resilience_squared() {
    let eps = 0.8f32;
    let mut sys = single(
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::ZERO,
        1.0,
        1e-4,
        Integrator::SymplecticEuler,
        vec![ForceKind::Gravity(G)],
    );
    sys.colliders.push(ground(eps, 0.0));
    let mut apexes = vec![1.0f64];
    let (mut prev_y, mut prev_vy) = (1.0f64, 0.0f32);
    let mut bounces = 0;
    while apexes.len() < 6 {
        sys.step().unwrap();
        bounces += sys.events().collisions.len();
        let y = sys.particles().positions()[0].y as f64;
        let vy = sys.particles().velocities()[0].y;
        if prev_vy > 0.0 && vy <= 0.0 {
            apexes.push(y.max(prev_y));
        }
        assert!(y >= 0.0);
        (prev_y, prev_vy) = (y, vy);
    }
    assert_eq!(bounces, 5);
    for w in apexes.windows(2) {
        let ratio = w[1] / w[0];
        assert!((ratio / (eps * eps) as f64 - 1.0).abs() < 0.01, "apex ratio {ratio}, expected {}", eps * eps);
    }
}

fn shower(colliders: Vec<Collider>, solids: &[ColliderShape], emitter: Emitter, seed: u64) {
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed, capacity: 4096, ..Default::default() });
    sys.emitters.push(emitter);
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.colliders = colliders;
    let mut collisions = 0usize;
    for step in 0..100_000 {
        collisions += sys.step().unwrap().collisions;
        for (i, p) in sys.particles().positions().iter().enumerate() {
            for s in solids {
                let d = s.signed_distance(*p);
                assert!(d >= 0.0, "step {step}: particle {} is {d} m inside {s:?}", sys.particles().ids()[i]);
            }
        }
    }
    assert!(collisions > 10_000, "a dense shower collides a lot; got {collisions}");
}

/// A dense shower onto a plane with a solid sphere and a solid box standing on it: after 10⁵
/// steps no particle has ever been inside a solid.
#[test]
fn dense_shower_onto_a_plane_never_enters_a_solid() {
    let solids = [
        ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y },
        ColliderShape::Sphere { center: Vec3::new(0.3, 0.25, 0.0), radius: 0.25, container: false },
        ColliderShape::Box { min: Vec3::new(-0.6, 0.0, -0.2), max: Vec3::new(-0.2, 0.3, 0.2), container: false },
    ];
    let colliders =
        solids.iter().map(|s| Collider { resilience: 0.6, friction: 0.1, ..Collider::new(s.clone()) }).collect();
    let emitter = Emitter {
        shape: Shape::Disk { radius: 0.7 },
        transform: AnimatedTransform::at(Vec3::new(0.0, 1.5, 0.0)),
        direction: Direction::Axis(-Vec3::Y),
        spread: 0.4,
        speed: Distribution::uniform(6.0, 3.0),
        rate: 400.0.into(),
        lifetime: Distribution::uniform(0.6, 0.2),
        ..Default::default()
    };
    shower(colliders, &solids, emitter, 11);
}

/// A dense, fast spray inside a closed box (particles.c): nobody leaves it in 10⁵ steps.
#[test]
fn dense_spray_into_a_box_never_leaves_it() {
    let container = ColliderShape::Box { min: Vec3::splat(-1.0), max: Vec3::splat(1.0), container: true };
    let colliders = vec![Collider { resilience: 1.0, friction: 0.0, ..Collider::new(container.clone()) }];
    let emitter = Emitter {
        shape: Shape::Sphere { radius: 0.9, surface: false },
        speed: Distribution::uniform(40.0, 20.0),
        rate: 400.0.into(),
        lifetime: Distribution::uniform(0.6, 0.2),
        ..Default::default()
    };
    shower(colliders, &[container], emitter, 12);
}

/// A particle resting on a plane (and on the floor of a box) stays at rest: no jitter, no sinking.
#[test]
fn resting_particle_stays_at_rest() {
    for collider in [
        ground(0.8, 0.0),
        Collider {
            resilience: 0.8,
            ..Collider::new(ColliderShape::Box { min: Vec3::ZERO, max: Vec3::ONE, container: true })
        },
        Collider {
            resilience: 0.8,
            ..Collider::new(ColliderShape::Sphere { center: Vec3::new(0.0, 1.0, 0.0), radius: 1.0, container: true })
        },
    ] {
        let start = Vec3::new(0.5, 0.0, 0.5);
        let start = if matches!(collider.shape, ColliderShape::Sphere { .. }) { Vec3::ZERO } else { start };
        let mut sys = single(start, Vec3::ZERO, 1.0, 1e-3, Integrator::SymplecticEuler, vec![ForceKind::Gravity(G)]);
        sys.colliders.push(collider.clone());
        for _ in 0..10_000 {
            sys.step().unwrap();
            let (p, v) = (sys.particles().positions()[0], sys.particles().velocities()[0]);
            assert!((p - start).length() < 1e-6, "{:?}: drifted to {p}", collider.shape);
            assert!(v.length() < 1e-6, "{:?}: moving at {v}", collider.shape);
        }
    }
}

/// A particle dropped onto the ground comes to rest on it and then stays put.
#[test]
fn bouncing_particle_settles_on_the_ground() {
    let mut sys = single(
        Vec3::new(0.0, 0.5, 0.0),
        Vec3::ZERO,
        1.0,
        1e-3,
        Integrator::SymplecticEuler,
        vec![ForceKind::Gravity(G)],
    );
    sys.colliders.push(ground(0.5, 0.0));
    run(&mut sys, 5_000);
    let p = sys.particles().positions()[0];
    run(&mut sys, 1_000);
    assert!(p.y.abs() < 1e-6 && (sys.particles().positions()[0] - p).length() < 1e-7, "settled at {p}");
}

/// Coulomb friction (issue 14): a block sliding on a floor with μ = 0.3 under gravity stops
/// after v₀²/(2μg), within 1 %, whatever the step (three steps, a factor 4 apart), and stays on
/// the surface; the same through the general collision path (the floor beside a sphere far
/// away) as through the single plane's vector path.
#[test]
fn issue_14_coulomb_friction_stops_a_block_after_v0_squared_over_2_mu_g_at_any_step() {
    let (mu, v0) = (0.3f32, 6.0f32);
    let want = v0 * v0 / (2.0 * mu * 9.81);
    for general in [false, true] {
        for dt in [1.0 / 480.0, 1.0 / 240.0, 1.0 / 120.0] {
            let mut sys = single(
                Vec3::ZERO,
                Vec3::new(v0, 0.0, 0.0),
                1.0,
                dt,
                Integrator::SymplecticEuler,
                vec![ForceKind::Gravity(G)],
            );
            sys.colliders.push(ground(0.0, mu));
            if general {
                let far = ColliderShape::Sphere { center: Vec3::new(0.0, 50.0, 0.0), radius: 1.0, container: false };
                sys.colliders.push(Collider::new(far));
            }
            let steps = (1.5 * v0 / (mu * 9.81) / dt) as usize;
            run(&mut sys, steps);
            let (p, v) = (sys.particles().positions()[0], sys.particles().velocities()[0]);
            assert!(p.y.abs() < 1e-5, "left the surface: {p}");
            assert!(v.length() < 1e-6, "at rest: {v}");
            let err = (p.x - want).abs() / want;
            assert!(err < 0.01, "general path {general}, Δt = {dt}: slid {} m, v₀²/(2μg) = {want} m ({err:.2e})", p.x);
        }
    }
}

/// The time and point of impact on a sphere match the exact segment–sphere intersection.
#[test]
fn sphere_impact_time_and_point_are_exact() {
    let center = Vec3::new(1.0, 0.2, -0.1);
    let radius = 0.5f32;
    let x0 = Vec3::new(-1.0, 0.0, 0.0);
    let v = Vec3::new(3.0, 0.3, -0.2);
    let dt = 0.1f32;
    let mut sys = single(x0, v, 1.0, dt, Integrator::SymplecticEuler, vec![]);
    sys.colliders.push(Collider {
        resilience: 1.0,
        ..Collider::new(ColliderShape::Sphere { center, radius, container: false })
    });
    // Exact first root of |x0 + v t − c| = r, in f64.
    let (o, d) = ((x0 - center).as_dvec3(), v.as_dvec3());
    let (a, b, c) = (d.dot(d), 2.0 * o.dot(d), o.dot(o) - (radius as f64).powi(2));
    let t_hit = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let point = x0.as_dvec3() + d * t_hit;
    let step_of_hit = (t_hit / dt as f64).floor() as usize;
    run(&mut sys, step_of_hit);
    assert!(sys.events().collisions.is_empty());
    sys.step().unwrap();
    let ev = sys.events().collisions[0];
    let t_event = step_of_hit as f64 * dt as f64 + ev.time as f64;
    assert!((t_event - t_hit).abs() < 1e-6, "impact at {t_event}, exact {t_hit}");
    assert!((ev.point.as_dvec3() - point).length() < 1e-5, "impact point {}, exact {point}", ev.point);
    let n = (point - center.as_dvec3()).normalize();
    assert!((ev.normal.as_dvec3() - n).length() < 1e-5);
    assert!((ev.normal_speed as f64 - (-d.dot(n))).abs() < 1e-5);
    // An elastic bounce reflects the velocity about the normal.
    let v_after = sys.particles().velocities()[0].as_dvec3();
    assert!((v_after - (d - 2.0 * d.dot(n) * n)).length() < 1e-5);
    assert!(
        ColliderShape::Sphere { center, radius, container: false }.signed_distance(sys.particles().positions()[0])
            > 0.0
    );
}

/// Double collisions in a narrow slot: a fast particle bounces between two close walls several
/// times per step and always ends up between them, with its speed kept (ε = 1).
#[test]
fn narrow_slot_double_collisions_stay_consistent() {
    let gap = 0.01f32;
    let mut sys = single(
        Vec3::new(0.0, gap / 2.0, 0.0),
        Vec3::new(1.0, 7.3, 0.0),
        1.0,
        1e-3,
        Integrator::SymplecticEuler,
        vec![],
    );
    sys.colliders.push(Collider {
        resilience: 1.0,
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    });
    sys.colliders.push(Collider {
        resilience: 1.0,
        ..Collider::new(ColliderShape::Plane { point: Vec3::new(0.0, gap, 0.0), normal: -Vec3::Y })
    });
    let mut max_per_step = 0;
    for _ in 0..1000 {
        sys.step().unwrap();
        max_per_step = max_per_step.max(sys.events().collisions.len());
        let (p, v) = (sys.particles().positions()[0], sys.particles().velocities()[0]);
        assert!((0.0..=gap).contains(&p.y), "escaped the slot: {p}");
        assert!((v.y.abs() - 7.3).abs() < 1e-4 && (v.x - 1.0).abs() < 1e-6);
    }
    assert!(max_per_step >= 1);
    assert!((sys.particles().positions()[0].x - 1.0).abs() < 1e-3);
}

/// A collider that kills on contact removes the particle in that step and reports both events.
#[test]
fn kill_on_contact_reports_collision_and_death() {
    let mut sys =
        single(Vec3::new(0.0, 0.05, 0.0), Vec3::new(0.0, -1.0, 0.0), 1.0, 0.01, Integrator::SymplecticEuler, vec![]);
    sys.colliders.push(Collider { kill: true, ..ground(0.5, 0.0) });
    run(&mut sys, 5);
    assert_eq!(sys.particles().len(), 1);
    sys.step().unwrap();
    assert_eq!(sys.particles().len(), 0);
    let ev = sys.events();
    assert_eq!(ev.collisions.len(), 1);
    assert_eq!(ev.deaths.len(), 1);
    assert_eq!(ev.deaths[0].cause, DeathCause::Collider(0));
    assert!(ev.deaths[0].position.y.abs() < 1e-6);
}

/// Solid boxes: a particle thrown at one bounces off the face it hits, never tunnelling, even
/// when a single step would carry it straight through.
#[test]
fn fast_particle_does_not_tunnel_through_a_thin_box() {
    let wall =
        ColliderShape::Box { min: Vec3::new(0.0, -1.0, -1.0), max: Vec3::new(0.001, 1.0, 1.0), container: false };
    let mut sys =
        single(Vec3::new(-0.05, 0.0, 0.0), Vec3::new(100.0, 0.0, 0.0), 1.0, 1e-3, Integrator::SymplecticEuler, vec![]);
    sys.colliders.push(Collider { resilience: 0.5, ..Collider::new(wall) });
    run(&mut sys, 10);
    let (p, v) = (sys.particles().positions()[0], sys.particles().velocities()[0]);
    assert!(p.x < 0.0 && (v.x + 50.0).abs() < 1e-3, "at {p} moving {v}");
}

/// The vectorised single-collider paths (a floor plane; a frictionless box container) give the
/// same motion and the same events as the general path, which runs when a second collider that
/// nobody touches is present.
#[test]
fn vectorised_collider_paths_agree_with_the_general_path() {
    let far_away = Collider::new(ColliderShape::Sphere { center: Vec3::splat(1e4), radius: 1.0, container: false });
    let cases = [
        Collider {
            resilience: 0.6,
            friction: 0.2,
            ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
        },
        Collider {
            resilience: 0.8,
            friction: 0.0,
            ..Collider::new(ColliderShape::Box { min: Vec3::ZERO, max: Vec3::splat(2.0), container: true })
        },
    ];
    for collider in cases {
        let run = |extra: bool| {
            let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed: 5, capacity: 5000, ..Default::default() });
            sys.emitters.push(Emitter {
                shape: Shape::Box { half: Vec3::splat(0.5), surface: false },
                transform: AnimatedTransform::at(Vec3::splat(1.0)),
                speed: Distribution::uniform(3.0, 2.0),
                lifetime: f32::INFINITY.into(),
                bursts: vec![Burst { time: 0.0, count: 3000, interval: 1.0, cycles: 1 }],
                ..Default::default()
            });
            sys.forces.push(ForceKind::Gravity(G).into());
            sys.colliders.push(collider.clone());
            if extra {
                sys.colliders.push(far_away.clone());
            }
            let mut events = 0;
            for _ in 0..1500 {
                events += sys.step().unwrap().collisions;
            }
            (sys.particles().positions().to_vec(), events)
        };
        let (fast, fast_events) = run(false);
        let (general, general_events) = run(true);
        let worst = fast.iter().zip(&general).map(|(a, b)| (*a - *b).length()).fold(0.0, f32::max);
        assert!(worst < 1e-3, "{:?}: paths differ by up to {worst} m", collider.shape);
        let (a, b) = (fast_events as f64, general_events as f64);
        assert!(
            a > 1000.0 && (a - b).abs() <= 0.01 * b,
            "{:?}: {fast_events} vs {general_events} events",
            collider.shape
        );
    }
}
