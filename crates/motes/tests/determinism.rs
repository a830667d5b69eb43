//! Determinism is a contract: the same scene and seed give the same bits of every column,
//! whatever the thread count, in debug and in release (CI runs this test in both).

mod common;
use common::Fnv;
use motes::prelude::*;
use std::hash::Hasher;

/// Every emitter shape and every force kind, colliders of every shape, kill rules and
/// over-life modifiers, trails: about 5 000 particles alive, so there are several tiles.
fn everything_scene() -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1.0 / 120.0, seed: 2026, capacity: 20_000, ..Default::default() });
    let shapes = [
        Shape::Point,
        Shape::Line { a: Vec3::new(-1.0, 0.0, 0.0), b: Vec3::new(1.0, 0.5, 0.0) },
        Shape::Box { half: Vec3::new(0.5, 0.2, 0.3), surface: false },
        Shape::Box { half: Vec3::new(0.5, 0.2, 0.3), surface: true },
        Shape::Sphere { radius: 0.4, surface: false },
        Shape::Sphere { radius: 0.4, surface: true },
        Shape::Disk { radius: 0.6 },
        Shape::Circle { radius: 0.6 },
        Shape::Cone { angle: 0.4 },
        Shape::GenesisRing { radius: 1.0, growth: 0.5 },
    ];
    for (k, shape) in shapes.into_iter().enumerate() {
        let x = k as f32 - 4.5;
        sys.emitters.push(Emitter {
            name: format!("e{k}"),
            shape,
            transform: AnimatedTransform {
                translation: Curve::keys([(0.0, Vec3::new(x, 1.0, 0.0)), (4.0, Vec3::new(x, 2.0, 1.0))]),
                rotation: Curve::keys([(0.0, Quat::IDENTITY), (4.0, Quat::from_rotation_z(0.5))]),
                scale: 1.0.into(),
                on: None,
            },
            direction: if k % 2 == 0 { Direction::Normal } else { Direction::Axis(Vec3::Y) },
            spread: 0.3,
            speed: if k % 3 == 0 { Distribution::normal(3.0, 0.5) } else { Distribution::uniform(3.0, 1.0) },
            lifetime: Distribution::Uniform { mean: Curve::keys([(0.0, 1.5), (4.0, 0.8)]), range: 0.3.into() },
            mass: Distribution::uniform(1.0, 0.5),
            size: Distribution::uniform(0.05, 0.02),
            rotation: Distribution::uniform(0.0, 3.0),
            spin: Distribution::normal(0.0, 2.0),
            color: ColorDistribution { mean: Vec4::new(1.0, 0.6, 0.2, 1.0).into(), range: Vec4::splat(0.1) },
            rate: Curve::keys([(0.0, 400.0), (2.0, 800.0)]),
            bursts: vec![Burst { time: 0.5, count: 50, interval: 1.0, cycles: 0 }],
            max_alive: Some(900),
            inherit_velocity: 0.5,
            ..Default::default()
        });
    }
    let forces = [
        ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)),
        ForceKind::Acceleration(Vec3::new(0.1, 0.0, 0.0)),
        ForceKind::LinearDrag(LinearDrag { b: 0.05 }),
        ForceKind::StokesDrag(StokesDrag { viscosity: 0.01, fluid_velocity: Vec3::new(1.0, 0.0, 0.5) }),
        ForceKind::QuadraticDrag(QuadraticDrag::default()),
        ForceKind::Lorentz(Lorentz { charge: 0.1, e: Vec3::new(0.0, 0.1, 0.0), b: Vec3::new(0.0, 0.0, 0.5) }),
        ForceKind::PointAttractor(PointAttractor {
            center: Vec3::new(0.0, 3.0, 0.0),
            strength: 2.0,
            softening: 0.1,
            radius: 3.0,
        }),
        ForceKind::AnchorSpring(AnchorSpring { anchor: Vec3::new(0.0, 2.0, 0.0), stiffness: 0.2, damping: 0.01 }),
        ForceKind::CurlNoise(CurlNoise {
            amplitude: 2.0,
            frequency: 0.8,
            scroll: Vec3::new(0.0, 0.3, 0.0),
            seed: 1,
            travel: None,
        }),
        ForceKind::Vortex(Vortex {
            center: Vec3::ZERO,
            axis: Vec3::Y,
            strength: 1.0,
            radius: 3.0,
            falloff: Falloff::Polynomial { d: 1.0 },
        }),
        ForceKind::Flow(FlowField { field: Field::Uniform { velocity: Vec3::new(0.0, 0.0, 0.3) }, strength: 0.05 }),
        ForceKind::Spiral(Spiral::default()),
    ];
    sys.forces = forces.into_iter().map(Force::from).collect();
    sys.forces.push(Force {
        kind: ForceKind::Acceleration(Vec3::new(0.0, 2.0, 0.0)),
        start: Some(1.0),
        end: Some(2.0),
        carrier: None,
        scope: Scope::All,
        frame: None,
        animate: Vec::new(),
    });
    // Layers (issue 14): a drag and a vortex on some emitters only.
    sys.forces.push(Force {
        scope: Scope::of([0, 2, 5]).unwrap(),
        ..Force::from(ForceKind::LinearDrag(LinearDrag { b: 0.8 }))
    });
    sys.forces.push(Force {
        scope: Scope::of([1, 6]).unwrap(),
        ..Force::from(ForceKind::Vortex(Vortex {
            center: Vec3::ZERO,
            axis: Vec3::Y,
            strength: 2.0,
            ..Default::default()
        }))
    });
    sys.colliders = vec![
        Collider {
            resilience: 0.5,
            friction: 0.1,
            ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
        },
        Collider::new(ColliderShape::Sphere { center: Vec3::new(1.0, 0.3, 0.0), radius: 0.3, container: false }),
        Collider::new(ColliderShape::Box {
            min: Vec3::new(-2.0, 0.0, -0.5),
            max: Vec3::new(-1.5, 0.4, 0.5),
            container: false,
        }),
        Collider::new(ColliderShape::Box { min: Vec3::splat(-8.0), max: Vec3::splat(8.0), container: true }),
        Collider {
            kill: true,
            ..Collider::new(ColliderShape::Sphere { center: Vec3::new(3.0, 0.5, 0.0), radius: 0.2, container: false })
        },
    ];
    // A collider only two emitters' particles meet.
    sys.colliders.push(Collider {
        scope: Scope::of([3, 4]).unwrap(),
        ..Collider::new(ColliderShape::Plane { point: Vec3::new(0.0, 0.5, 0.0), normal: Vec3::Y })
    });
    sys.kill_rules = vec![
        KillWhen::Leave(Region::Sphere { center: Vec3::ZERO, radius: 12.0 }).into(),
        KillWhen::DistanceFromSource { max: 6.0 }.into(),
        KillRule {
            scope: Scope::of([7]).unwrap(),
            ..KillWhen::Enter(Region::Sphere { center: Vec3::new(2.5, 1.5, 0.0), radius: 0.6 }).into()
        },
    ];
    let over_life = OverLife {
        color: Some(Curve::keys([(0.0, Vec4::ONE), (1.0, Vec4::new(0.2, 0.2, 0.2, 1.0))])),
        alpha: Some(Curve::keys([(0.0, 1.0), (1.0, 0.0)])),
        size: Some(Curve::keys([(0.0, 1.0), (1.0, 2.0)])),
    };
    for e in &mut sys.emitters {
        e.over_life = over_life.clone();
    }
    sys.particles_mut().enable_history(3);
    sys
}

fn hash_after(steps: usize, threads: usize) -> (u64, usize) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut sys = everything_scene();
        let mut events = Fnv::default();
        for _ in 0..steps {
            sys.step().expect("the scene is stable");
            for c in &sys.events().collisions {
                events.write_u64(c.id.0);
                events.write_u32(c.time.to_bits());
            }
            events.write_usize(sys.events().deaths.len());
        }
        let mut h = Fnv::default();
        sys.particles().hash_bits(&mut h);
        h.write_u64(events.finish());
        (h.finish(), sys.particles().len())
    })
}

/// Golden hash of every column after 500 steps. If a change alters results on purpose, update
/// it in the same commit and say why. (Last changed by issue 14: Coulomb friction on the
/// colliders with friction, and layers: a scoped drag, vortex, collider and kill rule.)
const GOLDEN: u64 = 0xf11b_b1b6_05ae_44fe;

#[test]
fn golden_hash_identical_at_one_and_two_threads() {
    let (h1, n) = hash_after(500, 1);
    let (h2, _) = hash_after(500, 2);
    assert!(n > 2_000, "the scene should keep several tiles busy, has {n} particles");
    assert_eq!(h1, h2, "results differ between 1 and 2 threads");
    assert_eq!(h1, GOLDEN, "golden hash changed: got {h1:#018x} with {n} particles");
}
