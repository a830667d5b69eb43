//! Interactions inside an effects `ParticleSystem` (issue 5): a spring between two particles
//! oscillates at ω = √(k/μ); pairwise forces give the same bits on one thread and on two.

use glam::Vec3;
use motes::prelude::*;
use motes::{Interaction, SubStep};
use motes_interact::in_system::{PairInteraction, SpringInteraction};
use motes_interact::pair::{PairForce, PairKind};
use motes_interact::springs::{Air, Spring};

#[test]
fn issue_5_spring_in_a_particle_system_oscillates_at_its_frequency() {
    let (k, m, rest) = (50.0f64, 0.2f32, 1.0f64);
    let dt = 1e-4f32;
    let mut sys = ParticleSystem::new(Settings { dt: dt as f64, capacity: 4, parallel: false, ..Default::default() });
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

/// Backward Euler inside a `ParticleSystem` (issue 5): a stretched cloth released without
/// gravity (pinned at two corners), stepped by a single-precision system with `implicit = true`
/// under symplectic Euler, takes at every step the backward-Euler step of its own state —
/// v′ = v + Δv with Δv from [`Implicit::solve`] on that state, x′ = x + h·v′ — to f32 rounding,
/// at a stiffness where explicit stepping explodes; a bystander outside the network feels
/// nothing.
#[test]
fn issue_5_implicit_springs_in_a_system_take_backward_euler_steps() {
    use glam::DVec3;
    use motes_interact::implicit::Implicit;
    use motes_interact::springs::SpringNet;
    let (h, ks) = (0.01f32, 2000.0);
    let mut net = SpringNet::cloth(DVec3::ZERO, 8, 8, 0.1, 0.5, ks, 0.5);
    // Stretched by 20 % along y: it will spring back and ring.
    for x in &mut net.pos {
        x.y *= 1.2;
    }
    let cloth = |sys: &mut ParticleSystem, implicit: bool| {
        let (mut network, ids) = SpringInteraction::join(sys, &net, NewParticle::default()).unwrap();
        network.implicit = implicit;
        sys.interactions.push(Box::new(network));
        ids
    };
    let mut sys = ParticleSystem::new(Settings { dt: h as f64, capacity: 65, parallel: false, ..Default::default() });
    // A bystander with the lowest id, not in the network: the network's solve leaves it alone.
    let bystander = sys.add_particle(NewParticle {
        position: Vec3::new(5.0, 5.0, 5.0),
        velocity: Vec3::new(1.0, 0.0, 0.0),
        mass: 1.0,
        ..Default::default()
    });
    let bystander = bystander.unwrap().0;
    let ids = cloth(&mut sys, true);
    // The network's state as the system holds it, in the network's order.
    let state = |sys: &ParticleSystem, net: &mut SpringNet| {
        let p = sys.particles();
        for (k, &id) in ids.iter().enumerate() {
            let i = p.ids().iter().position(|&q| q == id).unwrap();
            net.pos[k] = p.positions()[i].as_dvec3();
            net.vel[k] = p.velocities()[i].as_dvec3();
        }
    };
    let mut solver = Implicit::default();
    let (mut now, mut next) = (net.clone(), net.clone());
    let mut largest = 0.0f64;
    for step in 0..200 {
        state(&sys, &mut now);
        let dv = solver.solve(&now, f64::from(h)).to_vec();
        sys.step().unwrap_or_else(|e| panic!("step {step}: {e}"));
        state(&sys, &mut next);
        for (k, dv) in dv.iter().enumerate() {
            let v = if now.pinned[k] { DVec3::ZERO } else { now.vel[k] + *dv };
            let x = if now.pinned[k] { now.pos[k] } else { now.pos[k] + v * f64::from(h) };
            largest = largest.max((next.pos[k] - x).length() / f64::from(h)).max((next.vel[k] - v).length());
        }
    }
    eprintln!("largest departure from a backward-Euler step: {largest:.2e} m/s");
    assert!(largest < 2e-5, "a step strays {largest} m/s from backward Euler's");
    let p = sys.particles();
    let b = p.ids().iter().position(|&q| q == bystander).unwrap();
    assert_eq!(p.velocities()[b], Vec3::new(1.0, 0.0, 0.0), "the bystander feels nothing");
    // It moved (the comparison is not of resting cloths): the bottom edge rose towards the
    // rest length below the pinned top (0.84 − 0.7 m), and it has rung down.
    assert!(next.pos[4].y > 0.1, "the bottom edge sprang back up: {}", next.pos[4]);
    assert!(next.vel.iter().all(|v| v.length() < 0.5), "it rings down");
    // The same cloth stepped explicitly (symplectic Euler) explodes: the system stops it.
    let mut explicit =
        ParticleSystem::new(Settings { dt: h as f64, capacity: 64, parallel: false, ..Default::default() });
    cloth(&mut explicit, false);
    let exploded = (0..200).any(|_| {
        explicit.step().is_err() || explicit.particles().positions().iter().any(|x| !x.is_finite() || x.length() > 10.0)
    });
    assert!(exploded, "explicit stepping was expected to explode at k = {ks} N/m, h = {h} s");
}

/// A system of `n` particles in a box under a short-range repulsion, with trails and random
/// sizes and masses, stepped `steps` times; `reorder` as given.
fn repelled_box(n: u32, steps: usize, reorder: bool) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed: 9, capacity: n as usize, ..Default::default() });
    sys.particles_mut().enable_history(4);
    sys.emitters.push(Emitter {
        shape: Shape::Box { half: Vec3::ONE, surface: false },
        bursts: vec![Burst { time: 0.0, count: n, interval: 1.0, cycles: 1 }],
        lifetime: Distribution::Constant(f32::INFINITY),
        speed: Distribution::uniform(0.5, 0.5),
        size: Distribution::uniform(0.05, 0.02),
        mass: Distribution::uniform(1.0, 0.5),
        ..Default::default()
    });
    let law = PairForce { cutoff: 0.2, ..PairForce::new(PairKind::InverseSquare { k: 1e-3, softening: 0.01 }) };
    let mut pair = PairInteraction::new(law, 0.02);
    pair.reorder = reorder;
    sys.interactions.push(Box::new(pair));
    for _ in 0..steps {
        sys.step().unwrap();
    }
    sys
}

/// The store is put in cell order before each rebuild of the neighbour list, every column
/// moved together (issue 5): by id, each particle has the same mass, size, birth and, to f32
/// rounding of a different summation order, the same position, velocity and trail as in a run
/// that never reorders; ids are never reused or lost; the order really changed.
#[test]
fn issue_5_reordering_the_store_by_cell_keeps_every_particle_whole() {
    let (a, b) = (repelled_box(3000, 40, true), repelled_box(3000, 40, false));
    let (pa, pb) = (a.particles(), b.particles());
    assert_eq!(pa.len(), pb.len());
    assert!(pb.ids().windows(2).all(|w| w[0] < w[1]), "without reordering the store stays in id order");
    assert!(!pa.ids().windows(2).all(|w| w[0] < w[1]), "with it, the store is in cell order");
    let at: std::collections::HashMap<u64, usize> = pb.ids().iter().enumerate().map(|(k, &id)| (id, k)).collect();
    for (i, id) in pa.ids().iter().enumerate() {
        let j = at[id];
        assert_eq!((pa.masses()[i], pa.sizes()[i], pa.births()[i]), (pb.masses()[j], pb.sizes()[j], pb.births()[j]));
        assert!((pa.positions()[i] - pb.positions()[j]).length() < 1e-5, "particle {id}");
        assert!((pa.velocities()[i] - pb.velocities()[j]).length() < 1e-4, "particle {id}");
        for (x, y) in pa.history(i).zip(pb.history(j)) {
            assert!((x - y).length() < 1e-5, "particle {id}: its trail moved with it");
        }
    }
}

/// An interaction that counts its evaluations, around a real one.
#[derive(Clone, Debug)]
struct Counted<I: Interaction + Clone + 'static> {
    inner: I,
    calls: std::sync::Arc<std::sync::atomic::AtomicUsize>,
}

impl<I: Interaction + Clone + 'static> Interaction for Counted<I> {
    fn forces(&mut self, p: &motes::Particles, step: &SubStep, force: &mut [Vec3]) -> Option<f64> {
        self.calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.inner.forces(p, step, force)
    }
    fn reads_velocity(&self) -> bool {
        self.inner.reads_velocity()
    }
    fn constrain(&mut self, pos: &mut [Vec3], vel: &mut [Vec3], ids: &[u64]) -> bool {
        self.inner.constrain(pos, vel, ids)
    }
    fn clone_box(&self) -> Box<dyn Interaction> {
        Box::new(self.clone())
    }
}

/// A periodic Lennard-Jones fcc crystal (4³ cells, 256 atoms, reduced units) at T = 1.44, and
/// its pair law (rc 2.5, shifted to zero there, skin 0.3), to be pushed by the caller.
fn lj_box(integrator: Integrator) -> (ParticleSystem, PairInteraction) {
    lj_box_in(integrator, Precision::F32)
}

fn lj_box_in(integrator: Integrator, precision: Precision) -> (ParticleSystem, PairInteraction) {
    use motes_interact::lattice::{fcc, maxwell_boltzmann};
    let (pos, side) = fcc(4, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 12345);
    let mut sys =
        ParticleSystem::new(Settings { dt: 0.005, integrator, precision, capacity: pos.len(), ..Default::default() });
    for (x, v) in pos.iter().zip(&vel) {
        sys.particles_mut().push_f64(NewParticle::default(), *x, *v, 1.0, None);
    }
    let mut pair = PairInteraction::new(PairForce::lennard_jones(1.0, 1.0, 2.5, true), 0.3);
    pair.domain = motes_interact::cells::Domain::periodic_cube(side);
    (sys, pair)
}

/// Total energy per atom after `steps` steps, less that at the start.
fn lj_drift(integrator: Integrator, steps: usize) -> f64 {
    let (mut sys, pair) = lj_box(integrator);
    sys.interactions.push(Box::new(pair));
    let e0 = sys.diagnostics().total();
    for _ in 0..steps {
        sys.step().unwrap();
    }
    (sys.diagnostics().total() - e0) / sys.particles().len() as f64
}

/// Velocity Verlet with forces between particles is kick–drift–kick with one force
/// evaluation per step (issue 13): the forces at a step's end are the next step's first, and
/// periodic wraps do not change them. Over 400 steps of a periodic LJ melt its total energy
/// stays within 2e-4 per atom of the start (2.6e-5 measured), where Heun, not symplectic, drifts
/// a thousand times further.
#[test]
fn issue_13_velocity_verlet_evaluates_interactions_once_per_step() {
    let calls = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let (mut sys, pair) = lj_box(Integrator::VelocityVerlet);
    sys.interactions.push(Box::new(Counted { inner: pair, calls: calls.clone() }));
    let steps = 200;
    for _ in 0..steps {
        sys.step().unwrap();
    }
    let n = calls.load(std::sync::atomic::Ordering::Relaxed);
    assert_eq!(n, steps + 1, "one evaluation per step, plus the first step's start");
    let (vv, heun) = (lj_drift(Integrator::VelocityVerlet, 400), lj_drift(Integrator::Heun, 400));
    eprintln!("energy drift per atom over 400 steps: velocity Verlet {vv:.3e}, Heun {heun:.3e}");
    assert!(vv.abs() < 2e-4, "energy drift {vv} per atom under velocity Verlet");
    assert!(heun.abs() > 100.0 * vv.abs(), "Heun {heun} drifts far more than velocity Verlet {vv}");
}

/// A velocity-Verlet run with interactions, checkpointed mid-run and resumed, is bit-identical
/// to the uninterrupted run: the kept end-of-step forces travel in the checkpoint.
#[test]
fn issue_13_velocity_verlet_resumes_bit_for_bit() {
    let system = || {
        let (mut sys, pair) = lj_box(Integrator::VelocityVerlet);
        sys.interactions.push(Box::new(pair));
        sys
    };
    let mut a = system();
    for _ in 0..30 {
        a.step().unwrap();
    }
    let snap = a.snapshot();
    for _ in 0..30 {
        a.step().unwrap();
    }
    let mut b = system();
    b.restore(&snap).unwrap();
    for _ in 0..30 {
        b.step().unwrap();
    }
    assert_eq!(a.particles().positions(), b.particles().positions());
    assert_eq!(a.particles().velocities(), b.particles().velocities());
}

/// A double-precision run (issue 13) is bit-identical whatever the thread count, and resumes
/// bit for bit from a checkpoint, which holds the f64 state and the kept forces; its f32 view is
/// the rounding of the f64 state.
#[test]
fn issue_13_f64_runs_are_deterministic_and_resume_bit_for_bit() {
    let system = || {
        let (mut sys, pair) = lj_box_in(Integrator::VelocityVerlet, Precision::F64);
        sys.interactions.push(Box::new(pair));
        sys
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| {
            let mut sys = system();
            for _ in 0..40 {
                sys.step().unwrap();
            }
            sys.particles().positions64().unwrap().to_vec()
        })
    };
    assert!(run(1) == run(2), "one thread and two differ");
    let mut a = system();
    for _ in 0..25 {
        a.step().unwrap();
    }
    let snap = a.snapshot();
    for _ in 0..25 {
        a.step().unwrap();
    }
    let mut b = system();
    b.restore(&snap).unwrap();
    for _ in 0..25 {
        b.step().unwrap();
    }
    let (pa, pb) = (a.particles(), b.particles());
    assert!(pa.positions64() == pb.positions64(), "positions differ after the resume");
    assert!(pa.velocities64() == pb.velocities64(), "velocities differ after the resume");
    assert!(pa.positions().iter().zip(pa.positions64().unwrap()).all(|(x, y)| *x == y.as_vec3()));
}

/// LAMMPS's `every N check no` (issue 13) counts steps, not force evaluations or diagnostics,
/// and its count travels in checkpoints: a run that logs diagnostics every step and is
/// resumed mid-run is bit-identical to one that does neither.
#[test]
fn issue_13_rebuild_every_counts_steps_and_resumes_bit_for_bit() {
    let system = || {
        let (mut sys, mut pair) = lj_box_in(Integrator::VelocityVerlet, Precision::F64);
        pair.set_rebuild_every(Some(5));
        sys.interactions.push(Box::new(pair));
        sys
    };
    let mut plain = system();
    for _ in 0..40 {
        plain.step().unwrap();
    }
    let mut logged = system();
    for _ in 0..20 {
        logged.step().unwrap();
        let _ = logged.diagnostics();
    }
    let snap = logged.snapshot();
    let mut resumed = system();
    resumed.restore(&snap).unwrap();
    for _ in 0..20 {
        resumed.step().unwrap();
        let _ = resumed.diagnostics();
    }
    assert!(
        plain.particles().positions64() == resumed.particles().positions64(),
        "diagnostics or the resume changed the rebuild schedule"
    );
}
