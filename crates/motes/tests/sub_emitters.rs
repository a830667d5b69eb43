//! Sub-emitters (issue 6's first mechanism): fireworks from rockets, sparks and crackles.

use motes::prelude::*;

const G: Vec3 = Vec3::new(0.0, -9.81, 0.0);

/// Rockets (emitter 0) die after 1 s and burst into sparks (emitter 1), some of which crackle
/// (emitter 2): three generations from one scene.
fn fireworks(seed: u64) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1.0 / 120.0, seed, capacity: 50_000, ..Default::default() });
    sys.emitters.push(Emitter {
        name: "rockets".into(),
        shape: Shape::Disk { radius: 2.0 },
        direction: Direction::Axis(Vec3::Y),
        spread: 0.1,
        speed: Distribution::uniform(20.0, 2.0),
        lifetime: Distribution::uniform(1.0, 0.2),
        bursts: vec![Burst { time: 0.0, count: 4, interval: 0.5, cycles: 3 }],
        ..Default::default()
    });
    sys.emitters.push(Emitter {
        name: "sparks".into(),
        shape: Shape::Point,
        speed: Distribution::uniform(6.0, 2.0),
        lifetime: Distribution::uniform(0.8, 0.3),
        ..Default::default()
    });
    sys.emitters.push(Emitter {
        name: "crackle".into(),
        shape: Shape::Point,
        speed: 2.0.into(),
        lifetime: 0.3.into(),
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.forces.push(ForceKind::LinearDrag(LinearDrag { b: 0.3 }).into());
    sys.sub_emitters.push(SubEmitter {
        parent: 0,
        child: 1,
        trigger: Trigger::Death,
        count: 60,
        inherit_velocity: 0.5,
        inherit_color: true,
        ..Default::default()
    });
    sys.sub_emitters.push(SubEmitter {
        parent: 1,
        child: 2,
        trigger: Trigger::Death,
        count: 5,
        probability: 0.25,
        ..Default::default()
    });
    sys
}

#[test]
fn issue_6_each_rocket_bursts_into_its_sparks_where_it_died() {
    let mut sys = fireworks(3);
    let mut rocket_deaths = std::collections::HashMap::new();
    let (mut sparks, mut crackles, mut spark_deaths) = (0usize, 0usize, 0usize);
    for _ in 0..600 {
        sys.step().unwrap();
        let ev = sys.events();
        for d in &ev.deaths {
            if d.tag == 0 {
                rocket_deaths.insert(d.id, d.position);
            }
            if d.tag == 1 {
                spark_deaths += 1;
            }
        }
        let born_sparks: Vec<_> = ev.births.iter().filter(|b| b.emitter == 1).collect();
        // Every spark starts where a rocket died this step: 60 per rocket.
        let died_now: Vec<Vec3> = ev.deaths.iter().filter(|d| d.tag == 0).map(|d| d.position).collect();
        assert_eq!(born_sparks.len(), 60 * died_now.len());
        for b in &born_sparks {
            assert!(
                died_now.iter().any(|p| (*p - b.position).length() < 1e-5),
                "a spark born away from any dying rocket"
            );
        }
        sparks += born_sparks.len();
        crackles += ev.births.iter().filter(|b| b.emitter == 2).count();
    }
    assert_eq!(rocket_deaths.len(), 12);
    assert_eq!(sparks, 12 * 60);
    // Each dead spark crackles with probability 1/4, 5 particles each: within 4 standard errors.
    let n = spark_deaths as f64;
    let expected = 5.0 * 0.25 * n;
    let sd = 5.0 * (n * 0.25 * 0.75).sqrt();
    assert!(spark_deaths > 600, "most sparks died within the run");
    assert!(((crackles as f64) - expected).abs() < 4.0 * sd, "crackles {crackles}, expected {expected:.0} ± {sd:.0}");
}

#[test]
fn issue_6_sub_emitters_are_deterministic_and_resume_from_snapshots() {
    let mut a = fireworks(9);
    let mut b = fireworks(9);
    for _ in 0..150 {
        a.step().unwrap();
        b.step().unwrap();
    }
    let snap = a.snapshot();
    let mut c = fireworks(9);
    c.restore(&snap).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        for _ in 0..150 {
            a.step().unwrap();
            c.step().unwrap();
        }
    });
    for _ in 0..150 {
        b.step().unwrap();
    }
    assert_eq!(a.particles().positions(), b.particles().positions());
    assert_eq!(a.particles().positions(), c.particles().positions());
    assert_eq!(a.particles().ids(), c.particles().ids());
}

/// Rain splashing: collisions of drops fire splash particles at the point of impact; periodic
/// triggers fire while a parent lives.
#[test]
fn issue_6_collision_and_periodic_triggers() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.005, seed: 4, capacity: 20_000, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Box { half: Vec3::new(1.0, 0.0, 1.0), surface: false },
        transform: AnimatedTransform::at(Vec3::new(0.0, 2.0, 0.0)),
        speed: 0.0.into(),
        lifetime: 10.0.into(),
        bursts: vec![Burst { count: 20, ..Default::default() }],
        ..Default::default()
    });
    sys.emitters.push(Emitter { speed: 1.0.into(), lifetime: 0.2.into(), ..Default::default() });
    sys.forces.push(ForceKind::Gravity(G).into());
    sys.colliders
        .push(Collider { kill: true, ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y }) });
    sys.sub_emitters.push(SubEmitter {
        parent: 0,
        child: 1,
        trigger: Trigger::Collision,
        count: 8,
        ..Default::default()
    });
    sys.sub_emitters.push(SubEmitter {
        parent: 0,
        child: 1,
        trigger: Trigger::Periodic { interval: 0.25 },
        count: 1,
        ..Default::default()
    });
    let (mut splashes, mut trail) = (0, 0);
    for _ in 0..200 {
        sys.step().unwrap();
        let ev = sys.events();
        let hits: Vec<Vec3> = ev.collisions.iter().filter(|c| c.tag == 0).map(|c| c.point).collect();
        for b in ev.births.iter().filter(|b| b.emitter == 1) {
            if hits.iter().any(|h| (*h - b.position).length() < 1e-5) {
                splashes += 1;
                assert!(b.position.y.abs() < 1e-4, "splashes start on the ground");
            } else {
                trail += 1;
            }
        }
    }
    assert_eq!(splashes, 20 * 8);
    // Drops fall 2 m in √(4/9.81) ≈ 0.64 s: two periodic firings (0.25 s, 0.5 s) each.
    assert_eq!(trail, 20 * 2);
}

/// A hierarchical system (Sims's Particle Dreams): a child system attached to each parent
/// particle follows its frame — moved with it and turned with its heading — like a scene graph.
#[test]
fn issue_6_attached_systems_follow_their_parent_frame() {
    let mut sys = ParticleSystem::new(Settings {
        dt: 0.005,
        seed: 2,
        capacity: 1000,
        integrator: Integrator::Rk4,
        ..Default::default()
    });
    // Emitter 0: one charged parent circling in a magnetic field (its heading turns).
    sys.emitters.push(Emitter {
        direction: Direction::Axis(Vec3::X),
        speed: 2.0.into(),
        lifetime: 100.0.into(),
        bursts: vec![Burst { count: 1, ..Default::default() }],
        ..Default::default()
    });
    // Emitter 1, attached: a burst of still children 0.5 m along the parent's local +X.
    sys.emitters.push(Emitter {
        attach: Some(0),
        transform: AnimatedTransform::at(Vec3::new(0.5, 0.0, 0.0)),
        speed: 0.0.into(),
        lifetime: 100.0.into(),
        bursts: vec![Burst { time: 0.1, count: 3, ..Default::default() }],
        ..Default::default()
    });
    // The field turns the moving parent; the children, at rest in its frame, feel no v×B.
    sys.forces.push(ForceKind::Lorentz(Lorentz { charge: 1.0, e: Vec3::ZERO, b: Vec3::new(0.0, 0.0, 1.0) }).into());
    let mut offsets = vec![];
    for _ in 0..600 {
        sys.step().unwrap();
        let p = sys.particles();
        let Some(parent) = (0..p.len()).find(|&i| p.tags()[i] == 0) else { continue };
        let (x, v) = (p.positions()[parent], p.velocities()[parent]);
        let heading = v.normalize();
        for i in (0..p.len()).filter(|&i| p.tags()[i] == 1) {
            assert_eq!(p.parent_of(i).map(|id| id.0), Some(p.ids()[parent]));
            let d = p.positions()[i] - x;
            offsets.push((d.length(), d.normalize().dot(heading)));
        }
    }
    assert!(offsets.len() > 1000);
    // Rigid: 0.5 m away, at a constant angle to the turning heading (local +X is ⟂ to +Y).
    for (dist, cos) in offsets {
        assert!((dist - 0.5).abs() < 1e-3, "child at {dist} m from its parent");
        assert!(cos.abs() < 1e-3, "child's bearing drifted: cos = {cos}");
    }
}
