//! Pairwise forces (issue 5) in the one `ParticleSystem` (issue 13), double precision under
//! velocity Verlet: total momentum conserved to 1e-6 (relative) over 1000 steps for each law;
//! the Lennard-Jones melt's energy error against Δt; reordering by cell; determinism at scale.
//! (The melt against LAMMPS, through the scene file: `motes-scene/tests/lammps_melt.rs`.)

use glam::DVec3;
use motes::ParticleSystem;
use motes::rng::Stream;
use motes_interact::in_system::PairInteraction;
use motes_interact::lattice::{fcc, maxwell_boltzmann};
use motes_interact::scientific::Bodies;
use motes_interact::{Domain, PairForce, PairKind};

/// A jittered 6×6×6 grid of spacing 0.5 in [0, 3)³ (no two particles closer than 0.3) with
/// random velocities.
fn jittered_grid(speed: f64, seed: u64) -> (Vec<DVec3>, Vec<DVec3>) {
    let mut rng = Stream::new(seed, 3);
    let mut v3 = |s: f64| DVec3::new(rng.signed() as f64, rng.signed() as f64, rng.signed() as f64) * s;
    let mut pos = Vec::new();
    for z in 0..6 {
        for y in 0..6 {
            for x in 0..6 {
                pos.push((DVec3::new(x as f64, y as f64, z as f64) + DVec3::splat(0.5)) * 0.5 + v3(0.05));
            }
        }
    }
    let vel: Vec<DVec3> = (0..pos.len()).map(|_| v3(speed)).collect();
    (pos, vel)
}

/// `law` between every two particles, in `domain`, on a list with a 0.3 skin.
fn pair(law: PairForce, domain: Domain) -> Box<PairInteraction> {
    let mut pair = PairInteraction::new(law, 0.3);
    pair.domain = domain;
    Box::new(pair)
}

/// The pair law of a system with one.
fn pair_of(sys: &ParticleSystem) -> &PairInteraction {
    sys.interactions[0].as_any().and_then(|a| a.downcast_ref()).expect("a pair law")
}

/// Momentum of a cloud whose net momentum is large (so the relative error is meaningful), over
/// 1000 velocity-Verlet steps, for every pairwise law, open and periodic; masses and charges
/// differ from particle to particle (charges by tag).
#[test]
fn issue_5_total_momentum_is_conserved_by_every_pairwise_force() {
    let laws = [
        PairForce { cutoff: 1.5, ..PairForce::new(PairKind::InverseSquare { k: 0.02, softening: 0.1 }) },
        PairForce::new(PairKind::Coulomb { k_e: 0.05, softening: 0.1 }),
        PairForce::new(PairKind::Gravity { g: 0.05, softening: 0.1 }),
        PairForce::lennard_jones(1.0, 0.5, 1.25, true),
        PairForce { cutoff: 1.5, ..PairForce::new(PairKind::Mie { epsilon: 0.1, sigma: 0.5, c: 1.0, m: 9.0, n: 5.0 }) },
    ];
    for (k, law) in laws.into_iter().enumerate() {
        for periodic in [false, true] {
            if periodic && !law.cutoff.is_finite() {
                continue;
            }
            let (pos, mut vel) = jittered_grid(0.3, 10 + k as u64);
            vel.iter_mut().for_each(|v| *v += DVec3::new(1.0, 0.5, -0.25));
            let mut bodies = Bodies::new(pos, vel);
            let mut rng = Stream::new(4, 4);
            bodies.mass.iter_mut().for_each(|m| *m = 0.5 + rng.unit() as f64);
            bodies.tag.iter_mut().enumerate().for_each(|(i, t)| *t = (i % 2) as u32);
            let v0 = bodies.vel.clone();
            let mut sys = bodies.into_system(1e-3);
            let domain = if periodic { Domain::periodic_cube(3.0) } else { Domain::open() };
            let mut law = pair(law, domain);
            law.charges = vec![1.0, -0.7];
            sys.interactions.push(law);
            let p0 = sys.momentum();
            for _ in 0..1000 {
                sys.step().unwrap();
            }
            let err = (sys.momentum() - p0).length() / p0.length();
            let kicked = Bodies::of(&sys).vel.iter().zip(&v0).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max);
            assert!(kicked > 1e-3, "law {k}: the force did something ({kicked} m/s at most)");
            assert!(err < 1e-6, "law {k} periodic {periodic}: momentum drifted by {err:e}");
        }
    }
}

/// The benchmark's melt: an fcc crystal of `cells`³ unit cells at density 0.8442, T = 1.44, in its
/// periodic box, LJ cut at 2.5σ (`shift`: the energy shifted to 0 there), steps of `dt`.
fn melt(cells: usize, dt: f64, shift: bool) -> ParticleSystem {
    let (pos, side) = fcc(cells, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    let mut sys = Bodies::new(pos, vel).into_system(dt);
    sys.interactions.push(pair(PairForce::lennard_jones(1.0, 1.0, 2.5, shift), Domain::periodic_cube(side)));
    sys
}

/// Largest |E(t) − E(0)| per atom over `time` reduced units.
fn energy_error(sys: &mut ParticleSystem, time: f64) -> f64 {
    let n = sys.particles().len() as f64;
    let e0 = sys.diagnostics().total();
    let mut worst = 0.0f64;
    for _ in 0..(time / sys.settings.dt).round() as usize {
        sys.step().unwrap();
        worst = worst.max((sys.diagnostics().total() - e0).abs());
    }
    worst / n
}

/// With the energy-shifted potential, velocity Verlet's energy error falls at least 2.5× when
/// Δt is halved (second order: 4×), on a 256-atom melt.
#[test]
fn issue_5_lj_melt_energy_error_falls_with_the_step() {
    let coarse = energy_error(&mut melt(4, 0.005, true), 2.0);
    let fine = energy_error(&mut melt(4, 0.0025, true), 2.0);
    assert!(coarse / fine >= 2.5, "error {coarse:e} at Δt = 0.005, {fine:e} at 0.0025");
}

/// The same on the benchmark itself, 32,000 atoms over 5 reduced time units (1000 steps at
/// Δt = 0.005, 2000 at 0.0025), the crystal melting on the way. Run in release.
#[test]
#[cfg_attr(debug_assertions, ignore = "32,000 atoms × 3000 steps: run with --release")]
fn issue_5_lj_melt_energy_error_falls_with_the_step_at_32000_atoms() {
    let coarse = energy_error(&mut melt(20, 0.005, true), 5.0);
    let fine = energy_error(&mut melt(20, 0.0025, true), 5.0);
    println!("shifted LJ, 32,000 atoms: largest |E − E0| per atom {coarse:.3e} at Δt = 0.005, {fine:.3e} at 0.0025");
    assert!(coarse / fine >= 2.5, "error {coarse:e} at Δt = 0.005, {fine:e} at 0.0025");
}

/// Reordering by cell (the pair law asks the system to, before its list rebuilds) moves every
/// column together without changing the physics: a run that reorders and one that does not
/// keep, id for id, the same positions to rounding over 60 steps of a 4,000-atom melt whose
/// store starts shuffled, and the store's order really changed. Two laws (Lennard-Jones and a
/// cut Coulomb law with charges by tag), each on its own list.
#[test]
fn issue_5_reordering_by_cell_keeps_ids_and_physics() {
    let (pos, side) = fcc(10, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    // Shuffle the lattice so that store order is not cell order.
    let mut rng = Stream::new(31, 1);
    let mut order: Vec<usize> = (0..pos.len()).collect();
    for k in (1..order.len()).rev() {
        order.swap(k, (rng.unit() as f64 * (k + 1) as f64) as usize % (k + 1));
    }
    let mut bodies = Bodies::new(order.iter().map(|&k| pos[k]).collect(), order.iter().map(|&k| vel[k]).collect());
    bodies.mass.iter_mut().enumerate().for_each(|(i, m)| *m = 1.0 + 0.01 * (i % 7) as f64);
    bodies.tag.iter_mut().enumerate().for_each(|(i, t)| *t = (i % 5) as u32);
    let run = |reorder: bool| {
        let mut sys = bodies.clone().into_system(0.002);
        let coulomb = PairForce { cutoff: 2.5, ..PairForce::new(PairKind::Coulomb { k_e: 0.01, softening: 0.5 }) };
        for law in [PairForce::lennard_jones(1.0, 1.0, 2.5, true), coulomb] {
            let mut law = pair(law, Domain::periodic_cube(side));
            law.charges = vec![-2.0, -1.0, 0.0, 1.0, 2.0];
            law.reorder = reorder;
            sys.interactions.push(law);
        }
        for _ in 0..60 {
            sys.step().unwrap();
        }
        sys
    };
    let (sorted, plain) = (run(true), run(false));
    let ids = |s: &ParticleSystem| s.particles().ids().to_vec();
    assert_eq!(ids(&plain), (0..pos.len() as u64).collect::<Vec<_>>(), "not reordered: ids in store order");
    assert_ne!(ids(&sorted), ids(&plain), "reordered");
    let (a, b) = (Bodies::of(&sorted), Bodies::of(&plain));
    assert_eq!((&a.mass, &a.tag), (&b.mass, &b.tag), "masses and tags moved with their particles");
    let far =
        a.pos.iter().zip(&b.pos).map(|(x, y)| Domain::periodic_cube(side).delta(*x, *y).length()).fold(0.0, f64::max);
    assert!(far < 1e-9, "the same trajectories to rounding: {far}");
    let (ea, eb) = (sorted.clone().diagnostics().total(), plain.clone().diagnostics().total());
    assert!((ea - eb).abs() < 1e-9 * ea.abs(), "energies {ea} and {eb}");
}

/// The melt's machinery as it runs at scale (sorting by cell, the sorted list build, eight
/// chunks of force buffers, the four-wide Lennard-Jones rows): the same bits on one thread and
/// on two, the fast build really taken, and LAMMPS's "every N" rebuilding exactly every N steps.
#[test]
fn issue_5_lj_at_scale_is_deterministic_and_takes_the_sorted_build() {
    let run = |every: Option<u32>| {
        let (pos, side) = fcc(8, 0.8442);
        let vel = maxwell_boltzmann(pos.len(), 1.44, 11);
        let mut sys = Bodies::new(pos, vel).into_system(0.005);
        let mut law = pair(PairForce::lennard_jones(1.0, 1.0, 2.5, false), Domain::periodic_cube(side));
        law.set_rebuild_every(every);
        sys.interactions.push(law);
        sys.step().unwrap();
        let builds0 = pair_of(&sys).list().builds;
        let mut sorted = true;
        for _ in 0..20 {
            let before = pair_of(&sys).list().builds;
            sys.step().unwrap();
            let list = pair_of(&sys).list();
            if list.builds != before {
                sorted &= list.sorted_build;
            }
        }
        let builds = pair_of(&sys).list().builds - builds0;
        (sys, sorted, builds)
    };
    let (mut a, sorted, _) = run(None);
    assert!(a.particles().len() >= 2048, "{} atoms: enough for the parallel path", a.particles().len());
    assert!(sorted, "the sorted build was taken at every rebuild after the first");
    let (mut b, _, _) = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| run(None));
    let bits = |s: &ParticleSystem| {
        s.particles().positions64().unwrap().iter().flat_map(|p| p.to_array().map(f64::to_bits)).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b), "one thread and two give the same bits");
    assert_eq!(a.diagnostics().total().to_bits(), b.diagnostics().total().to_bits());
    let (_, _, builds) = run(Some(5));
    assert_eq!(builds, 4, "20 steps, a rebuild every 5");
}
