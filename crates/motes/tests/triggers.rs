//! Trigger volumes (issue 19, the bus of lecture 001): an observer or particles entering a
//! region fire kills (and so death sub-emitters), start and stop emitters and switch forces, at
//! exactly the step they enter, and a resumed run fires the same way.

use motes::kill::Region;
use motes::prelude::*;
use motes::trigger::{Action, TriggerVolume, Watch};
use motes::{DeathCause, Shape};

/// A ball of 300 immortal particles at the origin, debris on their deaths, and a trigger
/// sphere of radius 1 around it watching the observer.
fn sphere_scene() -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 4, ..Default::default() });
    sys.emitters.push(Emitter {
        name: "face".into(),
        shape: Shape::Sphere { radius: 0.5, surface: true },
        speed: 0.0.into(),
        lifetime: f32::INFINITY.into(),
        bursts: vec![Burst { count: 300, ..Default::default() }],
        ..Default::default()
    });
    sys.emitters.push(Emitter { name: "debris".into(), speed: 3.0.into(), lifetime: 1.0.into(), ..Default::default() });
    sys.sub_emitters.push(SubEmitter { parent: 0, child: 1, count: 2, ..Default::default() });
    sys.triggers.push(TriggerVolume {
        name: "face".into(),
        region: Region::Sphere { center: Vec3::ZERO, radius: 1.0 },
        watch: Watch::Observer,
        actions: vec![Action::Kill(Scope::of([0]).unwrap())],
        once: true,
    });
    sys
}

/// The walker at x = −5 + 2t reaches the sphere's radius (x = −1) at t = 2 s: the face's
/// particles all die on the step that ends there, killed by the trigger, each bursting into
/// two pieces of debris; before, nothing.
#[test]
fn issue_19_the_sphere_explodes_exactly_when_the_walker_reaches_it() {
    let mut sys = sphere_scene();
    let mut fired_at = None;
    for _ in 0..300 {
        sys.observer = Some(Vec3::new(-5.0 + 2.0 * sys.time() as f32, 0.0, 0.0));
        sys.step().unwrap();
        let deaths = &sys.events().deaths;
        if !deaths.is_empty() {
            assert!(fired_at.is_none(), "it fires once");
            assert_eq!(deaths.len(), 300);
            assert!(deaths.iter().all(|d| d.cause == DeathCause::Trigger(0)));
            assert_eq!(sys.events().births.len(), 600, "two pieces of debris per particle");
            fired_at = Some(sys.time());
        }
    }
    // The observer is set before the step from the step's start: the step starting at 2.0 s
    // is the first to see x = −1.
    let t = fired_at.expect("the trigger fired");
    assert!((t - 2.01).abs() < 1e-6, "fired at {t}");
    assert_eq!(sys.trigger_states()[0].fired.len(), 1);
}

/// Without an observer of its own, the trigger watches the view's eye (the scene camera).
#[test]
fn a_trigger_watches_the_views_eye_when_no_observer_is_set() {
    let mut sys = sphere_scene();
    sys.step().unwrap();
    let eye = Vec3::new(0.0, 0.5, 0.0);
    sys.view = Some(motes::Frustum::from_clip(glam::Mat4::IDENTITY, eye));
    sys.step().unwrap();
    assert_eq!(sys.events().deaths.len(), 300);
}

/// Particles entering a box start an emitter (its burst at emitter time 0 fires then) and
/// switch a force on; another trigger stops the first emitter's rate later. A checkpoint taken
/// before the firing and one after resume to the same bits.
#[test]
fn issue_19_particles_entering_a_box_start_an_emitter_and_switch_a_force_on() {
    let build = || {
        let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 8, ..Default::default() });
        // A stone dropped from 2 m falls into the box below 0.5 m at t = √(3/9.81) ≈ 0.553 s.
        sys.emitters.push(Emitter {
            name: "stone".into(),
            transform: AnimatedTransform::at(Vec3::new(0.0, 2.0, 0.0)),
            speed: 0.0.into(),
            lifetime: 10.0.into(),
            bursts: vec![Burst { count: 1, ..Default::default() }],
            ..Default::default()
        });
        sys.emitters.push(Emitter {
            name: "splash".into(),
            speed: 1.0.into(),
            lifetime: 5.0.into(),
            rate: 100.0.into(),
            bursts: vec![Burst { count: 50, ..Default::default() }],
            ..Default::default()
        });
        sys.forces
            .push(Force { scope: Scope::of([0]).unwrap(), ..ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into() });
        sys.forces
            .push(Force { scope: Scope::of([1]).unwrap(), ..ForceKind::Acceleration(Vec3::new(0.0, 5.0, 0.0)).into() });
        let watch = Watch::Particles(Scope::of([0]).unwrap());
        sys.triggers.push(TriggerVolume {
            name: "pool".into(),
            region: Region::Box { min: Vec3::splat(-1.0), max: Vec3::new(1.0, 0.5, 1.0) },
            watch,
            actions: vec![Action::Start(1), Action::ForceOn(1)],
            once: true,
        });
        sys.triggers.push(TriggerVolume {
            name: "deep".into(),
            region: Region::Box { min: Vec3::splat(-1.0), max: Vec3::new(1.0, -0.5, 1.0) },
            watch,
            actions: vec![Action::Stop(1)],
            once: true,
        });
        sys.hold_triggered();
        sys
    };
    let mut sys = build();
    let mut first_splash = None;
    let mut early = None;
    for step in 0..100 {
        if step == 30 {
            early = Some(sys.snapshot());
        }
        sys.step().unwrap();
        if first_splash.is_none() && sys.events().births.iter().any(|b| b.emitter == 1) {
            first_splash = Some(sys.time());
        }
    }
    let t_fire = (3.0f64 / 9.81).sqrt();
    let started = first_splash.expect("the splash starts");
    // Fired at the end of the step the stone enters; the burst comes on the next step.
    assert!(started > t_fire && started < t_fire + 0.021, "splash at {started}, entry at {t_fire}");
    let fired = sys.trigger_states()[0].fired[0] as f64;
    assert!((fired - t_fire).abs() < 0.011, "fired at {fired}");
    assert_eq!(sys.emitters[1].start, sys.trigger_states()[0].fired[0]);
    assert_eq!(sys.forces[1].start, Some(sys.trigger_states()[0].fired[0]));
    // The deep trigger stopped the rate at √(5/9.81) s: no births after it.
    let stopped = sys.trigger_states()[1].fired[0];
    assert!(sys.emitters[1].duration.is_some_and(|d| (sys.emitters[1].start + d - stopped).abs() < 1e-6));
    let late = sys.snapshot();
    for _ in 100..130 {
        sys.step().unwrap();
    }
    let bits = |s: &ParticleSystem| {
        s.particles().positions().iter().map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>()
    };
    // Resumed before and after the firings, and into a system that has already run past
    // them, the run is the straight one, bit for bit.
    for (bytes, from, used) in
        [(early.clone().unwrap(), 30, false), (late.clone(), 100, false), (early.unwrap(), 30, true)]
    {
        let mut again = build();
        if used {
            for _ in 0..120 {
                again.step().unwrap();
            }
        }
        again.restore(&bytes).unwrap();
        for _ in from..130 {
            again.step().unwrap();
        }
        assert_eq!(bits(&again), bits(&sys), "resumed from step {from} (into a used system: {used})");
        assert_eq!(
            (again.emitters[1].start, again.emitters[1].duration),
            (sys.emitters[1].start, sys.emitters[1].duration)
        );
        assert_eq!(again.forces[1].start, sys.forces[1].start);
    }
}

/// A force switched off by one trigger and on again by another acts again, and an emitter
/// stopped and started again gets its configured duration back.
#[test]
fn triggers_toggle_forces_and_emitters_back_on() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 2, ..Default::default() });
    sys.emitters.push(Emitter { name: "hum".into(), rate: 100.0.into(), duration: Some(0.5), ..Default::default() });
    sys.forces.push(ForceKind::Acceleration(Vec3::X).into());
    let at = |x: f32| Region::Sphere { center: Vec3::new(x, 0.0, 0.0), radius: 0.1 };
    let trigger = |x: f32, actions: Vec<Action>| TriggerVolume {
        name: "t".into(),
        region: at(x),
        watch: Watch::Observer,
        actions,
        once: true,
    };
    sys.triggers.push(trigger(1.0, vec![Action::ForceOff(0), Action::Stop(0)]));
    sys.triggers.push(trigger(2.0, vec![Action::ForceOn(0), Action::Start(0)]));
    sys.hold_triggered();
    let mut born_late = 0;
    for k in 0..300 {
        // The observer walks from x = 0 to 3 m over 3 s.
        sys.observer = Some(Vec3::new(k as f32 * 0.01, 0.0, 0.0));
        sys.step().unwrap();
        if sys.time() > 2.05 {
            born_late += sys.events().births.len();
        }
    }
    let (off, on) = (sys.trigger_states()[0].fired[0], sys.trigger_states()[1].fired[0]);
    assert!(off < on);
    assert_eq!((sys.forces[0].start, sys.forces[0].end), (Some(on), None), "on again for ever");
    assert_eq!((sys.emitters[0].start, sys.emitters[0].duration), (on, Some(0.5)), "its configured duration again");
    assert!(born_late > 20 && born_late < 60, "about 0.5 s × 100/s after the restart: {born_late}");
}
