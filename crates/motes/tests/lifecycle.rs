//! Life and death: lifetimes, kill rules, over-life modifiers, trails.

use motes::prelude::*;
use motes::{DeathCause, Vec4};

fn system(dt: f32) -> ParticleSystem {
    ParticleSystem::new(Settings { dt: dt as f64, capacity: 1000, parallel: false, ..Default::default() })
}

/// A particle dies in the step in which its age passes its lifetime, and no live particle is
/// ever older than its lifetime after a step.
#[test]
fn particle_dies_in_the_step_its_age_passes_its_lifetime() {
    let mut sys = system(0.1);
    sys.add_particle(NewParticle { lifetime: 0.25, ..Default::default() });
    sys.add_particle(NewParticle { lifetime: 0.3, ..Default::default() });
    let mut deaths = vec![];
    for k in 1..=5 {
        sys.step().unwrap();
        for d in &sys.events().deaths {
            deaths.push((k, d.id.0, d.time, d.cause));
        }
        let now = sys.time() as f32;
        let p = sys.particles();
        assert!((0..p.len()).all(|i| p.age(i, now) <= p.lifetimes()[i] + 1e-6));
    }
    // Age passes 0.25 during step 3 ([0.2, 0.3]); age reaches 0.3 at the end of step 3 and
    // passes it during step 4.
    assert_eq!(deaths.len(), 2);
    assert_eq!((deaths[0].0, deaths[0].1, deaths[0].3), (3, 0, DeathCause::Age));
    assert!((deaths[0].2 - 0.25).abs() < 1e-6);
    assert_eq!((deaths[1].0, deaths[1].1), (4, 1));
}

/// Kill rules: entering a region, leaving one, and straying from the source.
#[test]
fn kill_rules_remove_particles() {
    let mut sys = system(0.01);
    sys.kill_rules.push(KillWhen::Enter(Region::Sphere { center: Vec3::new(5.0, 0.0, 0.0), radius: 1.0 }).into());
    sys.kill_rules.push(KillWhen::Leave(Region::Box { min: Vec3::splat(-10.0), max: Vec3::splat(10.0) }).into());
    sys.add_particle(NewParticle { position: Vec3::new(4.5, 0.0, 0.0), ..Default::default() });
    sys.add_particle(NewParticle { position: Vec3::new(11.0, 0.0, 0.0), ..Default::default() });
    sys.add_particle(NewParticle { position: Vec3::ZERO, ..Default::default() });
    sys.step().unwrap();
    let mut causes: Vec<_> = sys.events().deaths.iter().map(|d| (d.id.0, d.cause)).collect();
    causes.sort_by_key(|c| c.0);
    assert_eq!(causes, vec![(0, DeathCause::Rule(0)), (1, DeathCause::Rule(1))]);
    assert_eq!(sys.particles().ids(), &[2]);

    let mut sys = system(0.01);
    sys.kill_rules.push(KillWhen::DistanceFromSource { max: 1.0 }.into());
    sys.emitters.push(Emitter {
        speed: 10.0.into(),
        bursts: vec![Burst::default()],
        lifetime: 100.0.into(),
        ..Default::default()
    });
    for _ in 0..10 {
        sys.step().unwrap();
    }
    assert_eq!(sys.particles().len(), 10, "0.1 m out after 0.1 s at 10 m/s... ");
    for _ in 0..2 {
        sys.step().unwrap();
    }
    // At 10 m/s they pass 1 m after 0.1 s of flight.
    assert_eq!(sys.particles().len(), 0);
}

/// Over-life modifiers: colour ramp times birth colour, alpha and size curves over normalised age.
#[test]
fn over_life_ramps_follow_normalised_age() {
    let mut sys = system(0.1);
    sys.over_life = OverLife {
        color: Some(Curve::keys([(0.0, Vec4::new(1.0, 1.0, 1.0, 1.0)), (1.0, Vec4::new(0.0, 0.5, 1.0, 1.0))])),
        alpha: Some(Curve::keys([(0.0, 1.0), (1.0, 0.0)])),
        size: Some(Curve::keys([(0.0, 1.0), (1.0, 3.0)])),
    };
    sys.add_particle(NewParticle {
        lifetime: 1.0,
        color: Vec4::new(0.5, 1.0, 1.0, 1.0),
        size: 0.2,
        ..Default::default()
    });
    for _ in 0..5 {
        sys.step().unwrap();
    }
    let (c, s) = (sys.particles().colors()[0], sys.particles().sizes()[0]);
    // Age 0.5: ramp (0.5, 0.75, 1, 1) × birth colour, alpha 0.5, size 0.2 × 2.
    assert!((c - Vec4::new(0.25, 0.75, 1.0, 0.5)).length() < 1e-5, "colour {c}");
    assert!((s - 0.4).abs() < 1e-6, "size {s}");
    assert_eq!(sys.particles().base_sizes().unwrap()[0], 0.2);
}

/// Trails: the position history keeps the last K positions, newest first.
#[test]
fn position_history_for_trails() {
    let mut sys = system(0.1);
    sys.particles_mut().enable_history(4);
    sys.add_particle(NewParticle { velocity: Vec3::X, ..Default::default() });
    for _ in 0..6 {
        sys.step().unwrap();
    }
    let xs: Vec<f32> = sys.particles().history(0).map(|p| p.x).collect();
    let expected = [0.6f32, 0.5, 0.4, 0.3];
    assert!(xs.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-5), "{xs:?}");
}

/// A blow-up stops the run with a message that names the likely cause.
#[test]
fn blow_up_names_the_stiff_force() {
    let mut sys = system(0.5);
    sys.settings.integrator = Integrator::Euler;
    sys.forces.push(ForceKind::LinearDrag(LinearDrag { b: 50.0 }).into());
    sys.add_particle(NewParticle { velocity: Vec3::X, mass: 1.0, ..Default::default() });
    let err = (0..200).find_map(|_| sys.step().err()).expect("explicit Euler with b·Δt/m = 25 must blow up");
    let msg = err.to_string();
    assert!(msg.contains("linear drag") && msg.contains("stability limit"), "{msg}");

    let mut sys = system(0.2);
    sys.settings.integrator = Integrator::Euler;
    sys.forces.push(ForceKind::AnchorSpring(AnchorSpring { stiffness: 1.0, ..Default::default() }).into());
    sys.add_particle(NewParticle { position: Vec3::X, ..Default::default() });
    let err = (0..100_000).find_map(|_| sys.step().err()).expect("explicit Euler on an oscillator must blow up");
    assert!(err.to_string().contains("explicit Euler"), "{err}");
}
