//! Local simulation space (issue 18): a local-space system on a circling, turning emitter keeps
//! its shape in the emitter's frame (it is the stationary emitter's system carried along); a
//! world-space one is left behind. Forces in an emitter's frame turn with it.

use motes::Space;
use motes::prelude::*;

/// An emitter spraying along +X, keyed around a circle of radius 3 m once every 2 s while
/// turning to face along its path (or fixed at the origin, when `still`).
fn sprayer(space: Space, still: bool) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings {
        dt: 1.0 / 120.0,
        seed: 9,
        capacity: 50_000,
        parallel: false,
        ..Default::default()
    });
    let transform = if still {
        AnimatedTransform::default()
    } else {
        let keys = 64;
        let at = |i: usize| i as f32 / keys as f32 * 4.0;
        let angle = |t: f32| t * std::f32::consts::PI;
        AnimatedTransform {
            translation: Curve::keys((0..=keys).map(|i| {
                let a = angle(at(i));
                (at(i), Vec3::new(3.0 * a.cos(), 0.0, 3.0 * a.sin()))
            })),
            rotation: Curve::keys((0..=keys).map(|i| (at(i), Quat::from_rotation_y(-angle(at(i)))))),
            ..Default::default()
        }
    };
    sys.emitters.push(Emitter {
        shape: Shape::Sphere { radius: 0.1, surface: false },
        transform,
        direction: Direction::Axis(Vec3::X),
        spread: 0.0, // a cone is drawn in a basis of its turned axis: not the same draw turned
        speed: Distribution::uniform(2.0, 0.5),
        lifetime: 1.0.into(),
        rate: 2000.0.into(),
        space,
        ..Default::default()
    });
    sys
}

/// Each particle's position in the emitter's frame at the system's time.
fn in_frame(sys: &ParticleSystem) -> Vec<(u64, Vec3)> {
    let pose = sys.emitters[0].transform.pose(sys.time() as f32);
    let p = sys.particles();
    p.ids().iter().zip(p.positions()).map(|(id, x)| (*id, pose.rotation.inverse() * (*x - pose.translation))).collect()
}

#[test]
fn issue_18_a_local_space_system_keeps_its_shape_in_its_circling_emitters_frame() {
    let (mut still, mut local, mut world) =
        (sprayer(Space::World, true), sprayer(Space::Local, false), sprayer(Space::World, false));
    for _ in 0..150 {
        still.step().unwrap();
        local.step().unwrap();
        world.step().unwrap();
    }
    let reference = in_frame(&still);
    assert!(reference.len() > 1000);
    let (local, world) = (in_frame(&local), in_frame(&world));
    assert_eq!(local.len(), reference.len());
    let worst = |other: &[(u64, Vec3)]| {
        reference
            .iter()
            .zip(other)
            .map(|((a, x), (b, y))| {
                assert_eq!(a, b);
                (*x - *y).length()
            })
            .fold(0.0f32, f32::max)
    };
    // The local-space spray is the stationary one, carried along (to rounding).
    let local_err = worst(&local);
    assert!(local_err < 1e-4, "a local-space particle strays {local_err} m from the stationary emitter's");
    // The world-space spray is left behind on the circle: metres off in the emitter's frame.
    let world_err = worst(&world);
    assert!(world_err > 1.0, "a world-space particle is only {world_err} m off");
}

#[test]
fn a_force_in_an_emitters_frame_turns_with_it() {
    // An emitter turned a quarter turn about Z: its local -Y is the world's +X.
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 1, parallel: false, ..Default::default() });
    sys.emitters.push(Emitter {
        transform: AnimatedTransform {
            rotation: Curve::Constant(Quat::from_rotation_z(std::f32::consts::FRAC_PI_2)),
            ..Default::default()
        },
        speed: 0.0.into(),
        lifetime: 10.0.into(),
        bursts: vec![Burst { count: 10, ..Default::default() }],
        ..Default::default()
    });
    sys.forces.push(Force { frame: Some(0), ..ForceKind::Gravity(Vec3::new(0.0, -2.0, 0.0)).into() });
    for _ in 0..100 {
        sys.step().unwrap();
    }
    for v in sys.particles().velocities() {
        assert!((v.x - 2.0 * (sys.time() as f32)).abs() < 1e-3 && v.y.abs() < 1e-4, "{v}");
    }
    // A kind that has no frame to take acts in the world.
    assert!(!ForceKind::LinearDrag(LinearDrag { b: 1.0 }).can_be_placed());
    assert!(ForceKind::Vortex(Vortex::default()).can_be_placed());
}
