//! Pairwise forces (issue 5): total momentum conserved to 1e-6 (relative) over 1000 steps for
//! each law; the Lennard-Jones melt's energy drift against Δt and against LAMMPS.

use glam::DVec3;
use motes::rng::Stream;
use motes_interact::lattice::{fcc, maxwell_boltzmann};
use motes_interact::{Domain, Md, PairForce, PairKind};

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

/// Momentum of a cloud whose net momentum is large (so the relative error is meaningful), over
/// 1000 velocity-Verlet steps, for every pairwise law, open and periodic.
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
            let domain = if periodic { Domain::periodic_cube(3.0) } else { Domain::open() };
            let mut md = Md::new(pos, vel, domain, vec![law], 1e-3, 0.3);
            let mut rng = Stream::new(4, 4);
            md.mass.iter_mut().for_each(|m| *m = 0.5 + rng.unit() as f64);
            md.charge.iter_mut().enumerate().for_each(|(i, q)| *q = if i % 2 == 0 { 1.0 } else { -0.7 });
            md.compute_forces();
            let p0 = md.momentum();
            let mut worst_force = 0.0f64;
            for _ in 0..1000 {
                md.step();
                worst_force = worst_force.max(md.force.iter().map(|f| f.length()).fold(0.0, f64::max));
            }
            let err = (md.momentum() - p0).length() / p0.length();
            assert!(worst_force > 1e-3, "law {k}: the force did something");
            assert!(err < 1e-6, "law {k} periodic {periodic}: momentum drifted by {err:e}");
        }
    }
}

fn melt(cells: usize, dt: f64, shift: bool) -> Md {
    let (pos, side) = fcc(cells, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    let lj = PairForce::lennard_jones(1.0, 1.0, 2.5, shift);
    Md::new(pos, vel, Domain::periodic_cube(side), vec![lj], dt, 0.3)
}

/// Largest |E(t) − E(0)| per atom over `time` reduced units.
fn energy_error(md: &mut Md, time: f64) -> f64 {
    let n = md.pos.len() as f64;
    let e0 = md.total_energy();
    let mut worst = 0.0f64;
    for _ in 0..(time / md.dt).round() as usize {
        md.step();
        worst = worst.max((md.total_energy() - e0).abs());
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

/// Pairs closer than `rc` (the list holds every one of them).
fn pairs_inside(md: &Md, rc: f64) -> usize {
    (0..md.pos.len())
        .map(|i| {
            md.list.of(i).iter().filter(|&&j| md.domain.delta(md.pos[i], md.pos[j as usize]).length() < rc).count()
        })
        .sum()
}

/// The LAMMPS melt benchmark itself: 32,000 atoms, plain cutoff, Δt = 0.005, against LAMMPS run
/// here twice. On its own benchmark (its own random velocities, so another trajectory of the
/// same problem) LAMMPS prints −4.6134, −4.6224 and −4.6202 per atom at steps 0, 100 and 1000:
/// ours agree within 5e-4. On the same start as ours (`examples/melt_data.rs` writes it for
/// LAMMPS's `read_data`; `benches/peers/in.lj-same-start`, its lists rebuilt as ours are) LAMMPS
/// prints −4.6134356, −4.6221933 and −4.6204127: ours agree in all seven printed digits (the
/// test allows 1e-5: a pair that sits on the cutoff at step 1000 in one run and not in the
/// other moves the total by 5e-7 per atom), so our drift over the 1000 steps is LAMMPS's. With the plain cutoff the force is the
/// gradient of the *shifted* potential, so that drift is nearly all pairs crossing the cutoff as
/// the crystal melts (N_inside·U(rc) changes); what the integrator conserves is
/// E − N_inside·U(rc), and its own error is checked to be a small part of the drift. Release.
#[test]
#[cfg_attr(debug_assertions, ignore = "32,000 atoms × 1000 steps: run with --release")]
fn issue_5_lj_melt_matches_lammps() {
    let mut md = melt(20, 0.005, false);
    let n = md.pos.len() as f64;
    assert_eq!(md.pos.len(), 32_000);
    let u_rc = 4.0 * (2.5f64.powi(-12) - 2.5f64.powi(-6));
    let conserved = |md: &Md| (md.total_energy() - pairs_inside(md, 2.5) as f64 * u_rc) / n;
    let e0 = md.total_energy() / n;
    let c0 = conserved(&md);
    let mut e100 = f64::NAN;
    for step in 1..=1000 {
        md.step();
        if step == 100 {
            e100 = md.total_energy() / n;
        }
    }
    let e1000 = md.total_energy() / n;
    let drift = (e1000 - e0).abs();
    let integration = (conserved(&md) - c0).abs();
    println!(
        "plain-cutoff E per atom: {e0:.7}, {e100:.7}, {e1000:.7} at steps 0, 100, 1000; drift {drift:.4e}, of it integration error {integration:.2e}"
    );
    for (step, ours, benchmark, same_start) in
        [(0, e0, -4.6134, -4.6134356), (100, e100, -4.6224, -4.6221933), (1000, e1000, -4.6202, -4.6204127)]
    {
        assert!((ours - benchmark).abs() < 5e-4, "step {step}: {ours} per atom, LAMMPS's benchmark {benchmark}");
        assert!((ours - same_start).abs() < 1e-5, "step {step}: {ours} per atom, LAMMPS from our start {same_start}");
    }
    let lammps_drift = (-4.6204127f64 - -4.6134356).abs();
    assert!(drift <= lammps_drift + 1e-5, "drift {drift} per atom over 1000 steps, LAMMPS's {lammps_drift}");
    assert!(integration < 0.01 * drift, "integration error {integration} of the drift {drift}");
    assert!(md.momentum().length() / n < 1e-10);
}

/// Reordering by cell permutes every column together without changing the physics: for each
/// id the same position, velocity, mass, charge and force, and the same potential; the order
/// really changed (the particles start shuffled, far from cell order), and the next steps
/// match a run that was not reordered.
#[test]
fn issue_5_reordering_by_cell_keeps_ids_and_forces() {
    let (pos, side) = fcc(5, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    // Shuffle the lattice so that store order is not cell order.
    let mut rng = Stream::new(31, 1);
    let mut order: Vec<usize> = (0..pos.len()).collect();
    for k in (1..order.len()).rev() {
        order.swap(k, (rng.unit() as f64 * (k + 1) as f64) as usize % (k + 1));
    }
    let pos: Vec<DVec3> = order.iter().map(|&k| pos[k]).collect();
    let vel: Vec<DVec3> = order.iter().map(|&k| vel[k]).collect();
    let coulomb = PairForce { cutoff: 2.5, ..PairForce::new(PairKind::Coulomb { k_e: 0.01, softening: 0.5 }) };
    let laws = vec![PairForce::lennard_jones(1.0, 1.0, 2.5, true), coulomb];
    let mut md = Md::new(pos, vel, Domain::periodic_cube(side), laws, 0.002, 0.3);
    md.mass.iter_mut().enumerate().for_each(|(i, m)| *m = 1.0 + 0.01 * (i % 7) as f64);
    md.charge.iter_mut().enumerate().for_each(|(i, q)| *q = (i % 5) as f64 - 2.0);
    md.compute_forces();
    for _ in 0..5 {
        md.step();
    }
    let mut plain = md.clone();
    type Row = (DVec3, DVec3, f64, f64, DVec3);
    let rows = |md: &Md| -> std::collections::HashMap<u64, Row> {
        (0..md.pos.len()).map(|k| (md.id[k], (md.pos[k], md.vel[k], md.mass[k], md.charge[k], md.force[k]))).collect()
    };
    let before = rows(&md);
    let ids_before = md.id.clone();
    let e = md.potential;
    md.reorder_by_cell();
    assert_ne!(md.id, ids_before, "the order changed");
    assert!((md.potential - e).abs() < 1e-9 * e.abs());
    for (id, now) in rows(&md) {
        let was = before[&id];
        assert_eq!(
            (now.0, now.1, now.2, now.3),
            (was.0, was.1, was.2, was.3),
            "particle {id}: its columns moved with it"
        );
        assert!((now.4 - was.4).length() < 1e-9, "particle {id}: force {} then {}", was.4, now.4);
    }
    for _ in 0..20 {
        md.step();
        plain.step();
    }
    let (a, b) = (rows(&md), rows(&plain));
    for (id, now) in a {
        assert!((now.0 - b[&id].0).length() < 1e-9, "particle {id} after 20 more steps");
    }
}

/// The melt's machinery as it runs at scale (sorting by cell, the sorted list build, eight
/// chunks of force buffers, the four-wide Lennard-Jones rows): the same bits on one thread and
/// on two, the fast build really taken, and LAMMPS's "every N" rebuilding exactly every N steps.
#[test]
fn issue_5_lj_at_scale_is_deterministic_and_takes_the_sorted_build() {
    let run = |every: Option<u32>| {
        let (pos, side) = fcc(8, 0.8442);
        let vel = maxwell_boltzmann(pos.len(), 1.44, 11);
        let lj = PairForce::lennard_jones(1.0, 1.0, 2.5, false);
        let mut md = Md::new(pos, vel, Domain::periodic_cube(side), vec![lj], 0.005, 0.3);
        md.list.every = every;
        let builds0 = md.list.builds;
        let mut sorted = true;
        for _ in 0..20 {
            md.step();
            sorted &= md.list.sorted_build;
        }
        (md, sorted, builds0)
    };
    let (a, sorted, _) = run(None);
    assert!(a.pos.len() >= 2048, "{} atoms: enough for the parallel path", a.pos.len());
    assert!(sorted, "the sorted build was taken at every rebuild");
    let (b, _, _) = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| run(None));
    let bits = |md: &Md| md.pos.iter().flat_map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b), "one thread and two give the same bits");
    assert_eq!(a.potential.to_bits(), b.potential.to_bits());
    let (c, _, builds0) = run(Some(5));
    assert_eq!(c.list.builds - builds0, 4, "20 steps, a rebuild every 5");
}
