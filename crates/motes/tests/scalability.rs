//! Scalability (issue 18): bounds, a particle budget shed by priority, level of detail by
//! distance, and emitters simulated only while visible.

use motes::prelude::*;
use motes::{Aabb, Bounds, DeathCause, Frustum, Lod, Simulate};

fn system(seed: u64) -> ParticleSystem {
    ParticleSystem::new(Settings { dt: 0.01, seed, capacity: 50_000, parallel: false, ..Default::default() })
}

fn spray(at: Vec3, rate: f32) -> Emitter {
    Emitter {
        shape: Shape::Sphere { radius: 0.2, surface: false },
        transform: AnimatedTransform::at(at),
        speed: 0.5.into(),
        lifetime: 1.0.into(),
        rate: rate.into(),
        ..Default::default()
    }
}

fn count(sys: &ParticleSystem, tag: u32) -> usize {
    sys.particles().tags().iter().filter(|t| **t == tag).count()
}

/// A camera at `eye` looking at `target` (60° high, 16:9).
fn view(eye: Vec3, target: Vec3) -> Frustum {
    let v = glam::camera::rh::view::look_at_mat4(eye, target, Vec3::Y);
    let p = glam::camera::rh::proj::opengl::perspective(60f32.to_radians(), 16.0 / 9.0, 0.05, 1e4);
    Frustum::from_clip(p * v, eye)
}

#[test]
fn issue_18_the_budget_sheds_the_lowest_priority_emitter_first() {
    let build = |budget| {
        let mut sys = system(4);
        sys.settings.budget = budget;
        sys.emitters.push(Emitter { priority: 0, ..spray(Vec3::ZERO, 3000.0) }); // scenery
        sys.emitters.push(Emitter { priority: 5, ..spray(Vec3::X, 3000.0) }); // the hero effect
        sys.emitters.push(Emitter { priority: 2, ..spray(Vec3::Y, 3000.0) });
        sys
    };
    let (mut free, mut capped) = (build(None), build(Some(5000)));
    // Three lifetimes: the gap in the hero's births while the budget first filled has died out.
    for _ in 0..300 {
        free.step().unwrap();
        capped.step().unwrap();
        assert!(capped.particles().len() <= 5000);
    }
    // The hero keeps every birth it would have had; the middle one most of the rest; the
    // scenery what is left, nearly nothing.
    assert_eq!(count(&capped, 1), count(&free, 1));
    let (hero, middle, scenery) = (count(&capped, 1), count(&capped, 2), count(&capped, 0));
    assert!(hero > 2800 && middle > 1500 && scenery < 300, "hero {hero}, middle {middle}, scenery {scenery}");
    assert!(hero + middle + scenery > 4900);
}

#[test]
fn level_of_detail_thins_far_emitters_and_keeps_their_light() {
    let mut sys = system(5);
    let lod = Some(Lod { distance: 10.0, min_fraction: 0.01 });
    sys.emitters.push(Emitter { lod, ..spray(Vec3::new(0.0, 0.0, -5.0), 4000.0) });
    sys.emitters.push(Emitter { lod, ..spray(Vec3::new(0.0, 0.0, -40.0), 4000.0) });
    sys.view = Some(view(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)));
    for _ in 0..100 {
        sys.step().unwrap();
    }
    let (near, far) = (count(&sys, 0) as f32, count(&sys, 1) as f32);
    // 40 m is four times the full-detail distance: a sixteenth of the births, each four
    // times as wide.
    assert!((far / near - 1.0 / 16.0).abs() < 0.02, "far/near = {}", far / near);
    let p = sys.particles();
    let mean_size = |tag| {
        let s: Vec<f32> = p.tags().iter().zip(p.sizes()).filter(|(t, _)| **t == tag).map(|(_, s)| *s).collect();
        s.iter().sum::<f32>() / s.len() as f32
    };
    assert!((mean_size(1) / mean_size(0) - 4.0).abs() < 1e-3);
    let light = |tag| count(&sys, tag) as f32 * mean_size(tag).powi(2);
    assert!((light(1) / light(0) - 1.0).abs() < 0.3, "light far/near {}", light(1) / light(0));
}

#[test]
fn issue_18_an_emitter_simulated_when_visible_pauses_out_of_view_and_resumes_as_it_was() {
    let mut sys = system(6);
    sys.emitters.push(Emitter { simulate: Simulate::WhenVisible, ..spray(Vec3::new(0.0, 0.0, -10.0), 2000.0) });
    sys.emitters.push(spray(Vec3::new(0.0, 0.0, 10.0), 2000.0)); // always simulated, behind us
    let (ahead, behind) = (view(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)), view(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)));
    sys.view = Some(ahead);
    for _ in 0..50 {
        sys.step().unwrap();
    }
    let before: Vec<(u64, Vec3, f32)> = {
        let p = sys.particles();
        let now = sys.time() as f32;
        (0..p.len())
            .filter(|&i| p.tags()[i] == 0)
            .map(|i| (p.ids()[i], p.positions()[i], now - p.births()[i]))
            .collect()
    };
    assert!(before.len() > 500);
    // Look away for a second: the emitter pauses; the other one runs on.
    sys.view = Some(behind);
    for _ in 0..100 {
        sys.step().unwrap();
        assert_eq!(count(&sys, 0), 0, "a paused emitter's particles are out of the store");
    }
    assert_eq!(sys.parked(), before.len());
    assert!(count(&sys, 1) > 1500);
    // Look back: the particles resume with the positions and ages they had.
    sys.view = Some(ahead);
    sys.step().unwrap();
    let p = sys.particles();
    let now = sys.time() as f32;
    let mut back = 0;
    for (id, x, age) in &before {
        let Some(i) = p.index_of(motes::ParticleId(*id)) else { continue };
        back += 1;
        // One step of motion and of age since they were parked.
        assert!((p.positions()[i] - *x).length() < 0.02, "moved {}", (p.positions()[i] - *x).length());
        let age_now = now - p.births()[i];
        assert!((age_now - age - 0.01).abs() < 1e-3, "age {age} came back as {age_now}");
    }
    assert!(back as f32 > 0.95 * before.len() as f32, "{back} of {} came back", before.len());
    assert_eq!(sys.parked(), 0);
    // Without a view, nothing is culled.
    sys.view = Some(behind);
    sys.step().unwrap();
    sys.view = None;
    sys.step().unwrap();
    assert_eq!(sys.parked(), 0);
    assert!(count(&sys, 0) > 0);
}

#[test]
fn a_checkpoint_holds_the_parked_particles_and_resumes_bit_for_bit() {
    let build = || {
        let mut sys =
            ParticleSystem::new(Settings { dt: 0.01, seed: 7, capacity: 3000, parallel: false, ..Default::default() });
        sys.emitters.push(Emitter { simulate: Simulate::WhenVisible, ..spray(Vec3::new(0.0, 0.0, -10.0), 2000.0) });
        // Another emitter fills the places the parked ones leave: they must still fit back.
        sys.emitters.push(Emitter { lifetime: 100.0.into(), ..spray(Vec3::new(0.0, 0.0, 10.0), 4000.0) });
        sys
    };
    let (ahead, behind) = (view(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)), view(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)));
    let look = |k: usize| if (k / 20).is_multiple_of(2) { ahead } else { behind };
    let mut sys = build();
    let mut saved = None;
    for k in 0..120 {
        sys.view = Some(look(k));
        sys.step().unwrap();
        assert!(sys.particles().len() + sys.parked() <= 3000, "the parked keep their places");
        if k == 30 {
            assert!(sys.parked() > 300);
            saved = Some(sys.snapshot());
        }
    }
    let mut resumed = build();
    resumed.restore(&saved.unwrap()).unwrap();
    assert!(resumed.parked() > 300);
    for k in 31..120 {
        resumed.view = Some(look(k));
        resumed.step().unwrap();
    }
    let hash = |s: &ParticleSystem| {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        s.particles().hash_bits(&mut h);
        std::hash::Hasher::finish(&h)
    };
    assert_eq!(hash(&resumed), hash(&sys));
    assert_eq!(resumed.parked(), sys.parked());
}

#[test]
fn a_live_edit_keeps_the_parked_particles() {
    let mut sys = system(9);
    sys.emitters.push(Emitter { simulate: Simulate::WhenVisible, ..spray(Vec3::new(0.0, 0.0, -10.0), 2000.0) });
    sys.view = Some(view(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)));
    for _ in 0..30 {
        sys.step().unwrap();
    }
    sys.view = Some(view(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)));
    sys.step().unwrap();
    let parked = sys.parked();
    assert!(parked > 300);
    let mut edited = system(9);
    edited.emitters = sys.emitters.clone();
    edited.emitters[0].size = 0.2.into();
    edited.carry_over_from(sys);
    assert_eq!(edited.particles().len() + edited.parked(), parked);
}

#[test]
fn a_paused_emitter_asks_the_budget_for_nothing_and_shed_particles_fire_no_burst() {
    let mut sys = system(10);
    sys.settings.budget = Some(1500);
    // The hero is out of view: it must not make the scenery shed for births it cannot make.
    sys.emitters.push(Emitter {
        priority: 5,
        simulate: Simulate::WhenVisible,
        ..spray(Vec3::new(0.0, 0.0, 10.0), 5000.0)
    });
    sys.emitters.push(Emitter { lifetime: 100.0.into(), ..spray(Vec3::new(0.0, 0.0, -10.0), 1000.0) });
    sys.emitters.push(Emitter { rate: 0.0.into(), ..spray(Vec3::ZERO, 0.0) });
    sys.sub_emitters.push(SubEmitter { parent: 1, child: 2, trigger: Trigger::Death, count: 5, ..Default::default() });
    sys.view = Some(view(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0)));
    for _ in 0..200 {
        sys.step().unwrap();
        assert!(sys.events().deaths.iter().all(|d| d.cause != DeathCause::Budget), "nothing shed for a paused hero");
    }
    assert_eq!(count(&sys, 1), 1500, "the scenery fills the budget");
    // In view, the hero takes the scenery's places; the shed scenery makes no bursts.
    sys.view = Some(view(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)));
    for _ in 0..20 {
        sys.step().unwrap();
    }
    assert!(count(&sys, 0) > 500 && count(&sys, 2) == 0, "hero {}, bursts {}", count(&sys, 0), count(&sys, 2));
}

#[test]
fn emitter_bounds_hold_their_particles_and_fixed_bounds_follow_the_pose() {
    let mut sys = system(8);
    sys.emitters.push(spray(Vec3::new(3.0, 0.0, 0.0), 2000.0));
    sys.emitters.push(Emitter {
        bounds: Bounds::Fixed { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) },
        ..spray(Vec3::new(-3.0, 0.0, 0.0), 2000.0)
    });
    for _ in 0..30 {
        sys.step().unwrap();
    }
    let mut b = Vec::new();
    sys.emitter_bounds(&mut b);
    let p = sys.particles();
    for ((x, s), t) in p.positions().iter().zip(p.sizes()).zip(p.tags()).filter(|(_, t)| **t == 0) {
        let bb: Aabb = b[*t as usize];
        assert!((x - s * 0.5).cmpge(bb.min).all() && (x + s * 0.5).cmple(bb.max).all());
    }
    assert_eq!(b[1], Aabb { min: Vec3::new(-4.0, -1.0, -1.0), max: Vec3::new(-2.0, 1.0, 1.0) });
}
