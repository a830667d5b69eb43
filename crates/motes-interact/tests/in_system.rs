//! Interactions inside an effects `ParticleSystem` (issue 5): a spring between two particles
//! oscillates at ω = √(k/μ); pairwise forces give the same bits on one thread and on two.

use glam::Vec3;
use motes::prelude::*;
use motes_interact::in_system::{PairInteraction, SpringInteraction};
use motes_interact::pair::{PairForce, PairKind};
use motes_interact::springs::{Air, Spring};

#[test]
fn issue_5_spring_in_a_particle_system_oscillates_at_its_frequency() {
    let (k, m, rest) = (50.0f64, 0.2f32, 1.0f64);
    let dt = 1e-4f32;
    let mut sys = ParticleSystem::new(Settings { dt, capacity: 4, parallel: false, ..Default::default() });
    let a = sys.add_particle(NewParticle {
        position: Vec3::new(-0.6, 0.0, 0.0),
        mass: m,
        lifetime: f32::INFINITY,
        ..Default::default()
    });
    let b = sys.add_particle(NewParticle {
        position: Vec3::new(0.6, 0.0, 0.0),
        mass: m,
        lifetime: f32::INFINITY,
        ..Default::default()
    });
    let spring = Spring { a: a.unwrap().0 as u32, b: b.unwrap().0 as u32, rest, ks: k, kd: 0.0 };
    sys.interactions.push(Box::new(SpringInteraction::new(vec![spring], vec![], vec![], Air::default(), None)));
    // Time between successive maxima of the separation: the period 2π√(μ/k), μ = m/2.
    let sep = |s: &ParticleSystem| (s.particles().positions()[1] - s.particles().positions()[0]).length();
    let (mut prev, mut rising, mut maxima) = (sep(&sys), false, Vec::new());
    for step in 0..40_000 {
        sys.step().unwrap();
        let now = sep(&sys);
        if rising && now < prev {
            maxima.push(step as f64 * dt as f64);
        }
        rising = now > prev;
        prev = now;
    }
    let period = (maxima[maxima.len() - 1] - maxima[0]) / (maxima.len() - 1) as f64;
    let want = std::f64::consts::TAU * (0.5 * m as f64 / k).sqrt();
    assert!((period - want).abs() < 1e-3 * want, "period {period}, √(μ/k) gives {want}");
    // Newton's third law: the centre of mass stays put.
    let c = (sys.particles().positions()[0] + sys.particles().positions()[1]) * 0.5;
    assert!(c.length() < 1e-5);
}

#[test]
fn issue_5_pairwise_forces_in_a_system_are_deterministic_across_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed: 4, capacity: 5000, ..Default::default() });
            sys.emitters.push(Emitter {
                shape: Shape::Box { half: Vec3::ONE, surface: false },
                bursts: vec![Burst { time: 0.0, count: 4000, interval: 1.0, cycles: 1 }],
                lifetime: Distribution::Constant(f32::INFINITY),
                ..Default::default()
            });
            let law = PairForce { cutoff: 0.2, ..PairForce::new(PairKind::InverseSquare { k: 1e-3, softening: 0.01 }) };
            sys.interactions.push(Box::new(PairInteraction::new(law, 0.05)));
            for _ in 0..50 {
                sys.step().unwrap();
            }
            sys.particles().positions().to_vec()
        })
    };
    assert_eq!(run(1), run(2));
}

/// Backward Euler inside a `ParticleSystem` is the standalone backward-Euler step: a stretched
/// cloth released without gravity (pinned at two corners), stepped by the system with
/// `implicit = true` under symplectic Euler (f32 state), follows `Implicit::step` on the same
/// `SpringNet` (f64) to within f32 rounding, at a stiffness where explicit stepping explodes.
#[test]
fn issue_5_implicit_springs_in_a_system_follow_backward_euler() {
    use glam::DVec3;
    use motes_interact::implicit::Implicit;
    use motes_interact::springs::SpringNet;
    let (h, ks) = (0.01f32, 2000.0);
    let mut net = SpringNet::cloth(DVec3::ZERO, 8, 8, 0.1, 0.5, ks, 0.5);
    // Stretched by 20 % along y: it will spring back and ring.
    for x in &mut net.pos {
        x.y *= 1.2;
    }
    let mut sys = ParticleSystem::new(Settings { dt: h, capacity: 65, parallel: false, ..Default::default() });
    // A bystander with the lowest id, not in the network: the network's solve leaves it alone.
    let bystander = sys.add_particle(NewParticle {
        position: Vec3::new(5.0, 5.0, 5.0),
        velocity: Vec3::new(1.0, 0.0, 0.0),
        mass: 1.0,
        lifetime: f32::INFINITY,
        ..Default::default()
    });
    let bystander = bystander.unwrap().0;
    let mut ids = Vec::new();
    for (x, m) in net.pos.iter().zip(&net.mass) {
        let id = sys.add_particle(NewParticle {
            position: x.as_vec3(),
            mass: *m as f32,
            lifetime: f32::INFINITY,
            ..Default::default()
        });
        ids.push(id.unwrap().0 as u32);
    }
    let springs = net.springs.iter().map(|s| Spring { a: ids[s.a as usize], b: ids[s.b as usize], ..*s }).collect();
    let pins =
        (0..net.pos.len()).filter(|&i| net.pinned[i]).map(|i| (u64::from(ids[i]), net.pos[i].as_vec3())).collect();
    let mut network = SpringInteraction::new(springs, vec![], pins, Air::default(), None);
    network.implicit = true;
    sys.interactions.push(Box::new(network));
    let mut solver = Implicit::default();
    let mut largest = 0.0f64;
    for step in 0..200 {
        sys.step().unwrap_or_else(|e| panic!("step {step}: {e}"));
        solver.step(&mut net, f64::from(h));
        let p = sys.particles();
        for (k, &id) in ids.iter().enumerate() {
            let i = p.ids().iter().position(|&q| q == u64::from(id)).unwrap();
            largest = largest.max((p.positions()[i].as_dvec3() - net.pos[k]).length());
        }
    }
    assert!(largest < 1e-5, "the system strays {largest} m from backward Euler");
    let p = sys.particles();
    let b = p.ids().iter().position(|&q| q == bystander).unwrap();
    assert_eq!(p.velocities()[b], Vec3::new(1.0, 0.0, 0.0), "the bystander feels nothing");
    // It moved (the comparison is not of two resting cloths): the bottom edge rose towards the
    // rest length below the pinned top (0.84 − 0.7 m), and it has rung down.
    let bottom = net.pos[4];
    assert!(bottom.y > 0.1, "the bottom edge sprang back up: {bottom}");
    assert!(net.vel.iter().all(|v| v.length() < 0.5), "it rings down");
    // The same cloth stepped explicitly (symplectic Euler, as the system would) explodes.
    let mut scratch = Vec::new();
    let mut explicit = SpringNet::cloth(DVec3::ZERO, 8, 8, 0.1, 0.5, ks, 0.5);
    explicit.pos.iter_mut().for_each(|x| x.y *= 1.2);
    let exploded = (0..200).any(|_| {
        explicit.step_symplectic_euler(f64::from(h), &mut scratch);
        explicit.pos.iter().any(|x| !x.is_finite() || x.length() > 10.0)
    });
    assert!(exploded, "explicit stepping was expected to explode at k = {ks} N/m, h = {h} s");
}
