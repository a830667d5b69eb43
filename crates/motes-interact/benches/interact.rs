//! Interacting-particle throughput (issue 5), each beside a baseline in the same run:
//! - the Lennard-Jones melt (32,000 atoms, LAMMPS's benchmark) as the scene file runs it (f64,
//!   velocity Verlet, in the one `ParticleSystem`) on all threads and on one, with the thermo;
//! - direct n-body gravity, f32, N = 16,384: the vector kernel against the f64 reference loop;
//! - Barnes–Hut, N = 50,000, θ = 0.5, particle-steps/s (tree build included), against direct;
//! - a 100 × 100 cloth, backward Euler in a system: time per step;
//! - leaf venation (20,000 walkers to the stem) and a tree's growth under a light grid: walkers
//!   per second of growth to the end, walker-steps/s, on all threads and on one.
//!
//! `cargo bench -p motes-interact` (`MOTES_BENCH_SCALE=0.25` for a quick look);
//! `scripts/peers` runs each beside its peer code (LAMMPS, gcc's C loop, REBOUND).

use glam::DVec3;
use motes::prelude::*;
use motes_interact::barnes_hut::Octree;
use motes_interact::gravity::{Bodies32, Rsqrt, accelerations_f32, accelerations_f32_with, accelerations_f64};
use motes_interact::in_system::{PairInteraction, SpringInteraction};
use motes_interact::lattice::{fcc, maxwell_boltzmann, plummer};
use motes_interact::scientific::Bodies;
use motes_interact::springs::SpringNet;
use motes_interact::{Domain, PairForce};
use std::time::Instant;

fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = (f64::INFINITY, None);
    for _ in 0..runs {
        let t = Instant::now();
        let out = f();
        let s = t.elapsed().as_secs_f64();
        if s < best.0 {
            best = (s, Some(out));
        }
    }
    (best.0, best.1.expect("one run"))
}

/// The melt as the scene file `lj-melt` builds it: a double-precision `ParticleSystem` under
/// velocity Verlet, one Lennard-Jones pair law on a Verlet list (the store sorted by cell
/// before rebuilds), the energy summed in every force pass. `every`: LAMMPS's
/// `neigh_modify every N check no` (its benchmark uses 20); `None` rebuilds exactly when some
/// atom has moved more than skin/2 (`check yes`, motes' default). `thermo`: the diagnostics
/// (temperature, energies, pressure from the virial) every that many steps, as `lj-melt` logs
/// every 10.
fn lj_melt(steps: usize, every: Option<u32>, thermo: Option<usize>) -> f64 {
    let (pos, side) = fcc(20, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    let n = pos.len();
    let mut sys = Bodies::new(pos, vel).into_system(0.005);
    let mut lj = PairInteraction::new(PairForce::lennard_jones(1.0, 1.0, 2.5, false), 0.3);
    lj.domain = Domain::periodic_cube(side);
    lj.set_rebuild_every(every);
    sys.interactions.push(Box::new(lj));
    // The first step builds the list in lattice order: not timed.
    sys.step().expect("a melt does not blow up");
    let list = |s: &ParticleSystem| {
        let pair: &PairInteraction = s.interactions[0].as_any().and_then(|a| a.downcast_ref()).expect("the pair law");
        (pair.list().builds, pair.list().pairs())
    };
    let (builds, _) = list(&sys);
    let mut pressure = 0.0;
    let t = Instant::now();
    for step in 1..=steps {
        sys.step().expect("a melt does not blow up");
        if thermo.is_some_and(|k| step % k == 0) {
            pressure = sys.diagnostics().pressure().unwrap_or(f64::NAN);
        }
    }
    let rate = (n * steps) as f64 / t.elapsed().as_secs_f64();
    let (now, pairs) = list(&sys);
    println!(
        "  {} threads: {rate:.3e} atom-steps/s, {pairs} pairs in the list, {} rebuilds in {steps} steps{}",
        rayon::current_num_threads(),
        now - builds,
        thermo.map_or(String::new(), |k| format!(", thermo every {k} (last pressure {pressure:.4})"))
    );
    rate
}

fn main() {
    let scale: f64 = std::env::var("MOTES_BENCH_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let threads = rayon::current_num_threads();
    // MOTES_BENCH_ONLY=lj|direct|tree|cloth|venation runs one of them.
    let only = std::env::var("MOTES_BENCH_ONLY").unwrap_or_default();
    let run = |name: &str| only.is_empty() || only == name;

    if run("lj") {
        let steps = ((200.0 * scale) as usize).max(10);
        println!(
            "lj melt, 32000 atoms, rc 2.5σ, skin 0.3σ, Δt 0.005, f64, velocity Verlet, lists rebuilt when an atom moved skin/2:"
        );
        let all = lj_melt(steps, None, None);
        let one =
            rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| lj_melt(steps, None, None));
        println!(
            "  {:.2}× from threads; issue 5 quotes LAMMPS OpenMP 5.07e6 on 2 threads, 2.4e6 on 1 (target 5.1e6); scripts/peers runs LAMMPS beside this",
            all / one
        );
        println!("with the scene file's thermo (temp, pe, ke, etotal, press every 10 steps):");
        let thermo = lj_melt(steps, None, Some(10));
        println!("  {:.2}× the rate without", thermo / all);
        println!("the same with LAMMPS's benchmark settings (lists every 20 steps, no check):");
        let all20 = lj_melt(steps, Some(20), None);
        println!("  {:.2}× the checked lists' rate", all20 / all);
    }
    if run("direct") {
        let n = 16_384;
        let (pos, mass) = plummer(n, 5);
        let b = Bodies32::from_f64(&pos, &mass);
        let (mut ax, mut ay, mut az) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
        let (t32, ()) = best_of(3, || accelerations_f32(&b, 1.0, 1e-3, &mut ax, &mut ay, &mut az));
        let pool1 = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let (t32_one, ()) =
            pool1.install(|| best_of(2, || accelerations_f32(&b, 1.0, 1e-3, &mut ax, &mut ay, &mut az)));
        let (t_est, ()) = best_of(3, || {
            accelerations_f32_with(&b, 1.0, 1e-3, Rsqrt::Estimate, &mut ax, &mut ay, &mut az);
        });
        let mut acc = vec![DVec3::ZERO; n];
        let (t64, ()) = best_of(1, || accelerations_f64(&pos, &mass, 1.0, 1e-3, &mut acc));
        let inter = (n * n) as f64;
        // The estimate's error against the f64 reference, as a fraction of |a|.
        let worst = (0..n)
            .map(|i| {
                let d = DVec3::new(ax[i] as f64, ay[i] as f64, az[i] as f64) - acc[i];
                d.length() / acc[i].length()
            })
            .fold(0.0, f64::max);
        println!(
            "direct gravity, N = {n}, {threads} threads: f32 kernel {:.3e} interactions/s ({:.3e} on 1 thread), f64 reference loop {:.3e} ({:.1}×); issue 5 quotes a vectorised C kernel at 6.4e9, REBOUND 3.1e8 (target 5e9); scripts/peers runs both beside this",
            inter / t32,
            inter / t32_one,
            inter / t64,
            t64 / t32
        );
        println!(
            "  with the 12-bit reciprocal square root unrefined: {:.3e} interactions/s ({:.2}× the refined), largest relative force error {worst:.1e}",
            inter / t_est,
            t32 / t_est
        );
    }
    if run("tree") {
        let n = ((50_000.0 * scale) as usize).max(5000);
        let (pos, mass) = plummer(n, 5);
        let mut tree = Octree::default();
        let mut acc = vec![DVec3::ZERO; n];
        let (tbh, ()) = best_of(3, || {
            tree.build(&pos, &mass);
            tree.accelerations(1.0, 0.5, 1e-3, &mut acc);
        });
        let (tbuild, ()) = best_of(3, || tree.build(&pos, &mass));
        println!("  tree build {:.1} ms, forces {:.1} ms", 1e3 * tbuild, 1e3 * (tbh - tbuild));
        let tree_acc = acc.clone();
        let (tdirect, ()) = best_of(1, || accelerations_f64(&pos, &mass, 1.0, 1e-3, &mut acc));
        let mut errs: Vec<f64> = tree_acc.iter().zip(&acc).map(|(a, b)| (*a - *b).length() / b.length()).collect();
        errs.sort_by(f64::total_cmp);
        println!(
            "  force error against direct summation: median {:.1e}, max {:.1e} (issue 5: below 1e-2 and 5e-2)",
            errs[errs.len() / 2],
            errs[errs.len() - 1]
        );
        println!(
            "barnes-hut, N = {n}, θ = 0.5, {threads} threads: {:.3e} particle-steps/s (build + forces), f64 direct {:.3e} ({:.1}×); issue 5 quotes REBOUND's tree at 1.0e5 (target 1e6); scripts/peers runs it beside this",
            n as f64 / tbh,
            n as f64 / tdirect,
            tdirect / tbh
        );
    }
    if run("cloth") {
        // A 100 × 100 cloth pinned at its top corners, backward Euler in a double-precision
        // system under symplectic Euler, gravity a force of the system.
        let net = SpringNet::cloth(DVec3::ZERO, 100, 100, 0.01, 1.0, 5000.0, 0.5);
        let settings =
            Settings { dt: 1.0 / 60.0, precision: Precision::F64, capacity: net.pos.len(), ..Default::default() };
        let mut sys = ParticleSystem::new(settings);
        sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
        let (mut cloth, _) = SpringInteraction::join(&mut sys, &net, NewParticle::default()).expect("room");
        cloth.implicit = true;
        cloth.tolerance = Some(1e-3);
        sys.interactions.push(Box::new(cloth));
        let steps = ((20.0 * scale) as usize).max(3);
        let t = Instant::now();
        for _ in 0..steps {
            sys.step().expect("backward Euler does not blow up");
        }
        println!(
            "cloth 100×100 ({} springs), backward Euler at h = 1/60 s, k = 5000 N/m, CG to 1e-3: {:.1} ms per step",
            net.springs.len(),
            1e3 * t.elapsed().as_secs_f64() / steps as f64,
        );
    }
    if run("venation") {
        let n = ((20_000.0 * scale) as usize).max(2000);
        let all = venation(n, false);
        let pool1 = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let one = pool1.install(|| venation(n, false));
        println!(
            "leaf venation, {n} walkers on a 1 m × 1.6 m leaf, merge 5 mm: {:.3e} walkers/s grown to the stem ({:.3e} walker-steps/s; {} steps), {threads} threads {:.2}× one",
            n as f64 / all.0,
            all.1 / all.0,
            all.2,
            one.0 / all.0
        );
        let tree = venation(n, true);
        println!(
            "tree, {n} walkers in a crown under a 14³ light grid of 96 rays per node: light {:.1} ms, growth {:.3e} walkers/s ({:.3e} walker-steps/s; {} steps)",
            1e3 * tree.3,
            n as f64 / tree.0,
            tree.1 / tree.0,
            tree.2
        );
    }
}

/// Grows a leaf (or, with `tree`, a crown under a light grid with a wall) of `n` walkers to
/// the end: (seconds of growth, walker-steps, steps, seconds computing the light).
fn venation(n: usize, tree: bool) -> (f64, f64, usize, f64) {
    use motes_interact::in_system::{Venation, VenationRules};
    use motes_interact::light_grid::{LightGrid, Occluder, Shell, crown_points, sky};
    let mut light_secs = 0.0;
    let (seeds, rules) = if tree {
        let (centre, radii) = (DVec3::new(0.0, 3.2, 0.0), DVec3::new(1.8, 1.4, 1.8));
        let t = Instant::now();
        let shell = Shell { centre, radii, thickness: 0.3, density: 2.5 };
        let wall = Occluder { min: DVec3::new(2.05, 0.0, -4.0), max: DVec3::new(2.35, 7.0, 4.0) };
        let grid = LightGrid::compute(centre - radii, centre + radii, [14, 14, 14], &shell, &[wall], &sky(96));
        light_secs = t.elapsed().as_secs_f64();
        let seeds = crown_points(centre, radii, n, Some(&grid), 5).expect("light in the crown");
        (
            seeds,
            VenationRules {
                alpha: 0.35,
                beta_distance: 0.4,
                speed: 0.5,
                merge: 0.01,
                stem_radius: 0.01,
                ..Default::default()
            },
        )
    } else {
        let pts: Vec<glam::DVec2> = (0..40)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 40.0;
                glam::DVec2::new(0.5 * a.sin(), 0.8 - 0.8 * a.cos())
            })
            .collect();
        let o = motes::Outline::new(&pts).expect("an oval");
        let mut rng = motes::rng::Stream::new(3, 0);
        let seeds = (0..n).map(|_| o.inside([rng.unit64(), rng.unit64(), rng.unit64()]).extend(0.0)).collect();
        (
            seeds,
            VenationRules { speed: 0.29, merge: 0.005, stem_radius: 0.005, beta_distance: 0.12, ..Default::default() },
        )
    };
    let mut v = Venation::new(seeds, DVec3::ZERO, rules, 0.001);
    let h = if tree { 0.02 } else { 1.0 / 60.0 };
    let t = Instant::now();
    let (mut walker_steps, mut steps) = (n as f64, 0);
    loop {
        let left = v.grow(h);
        steps += 1;
        if left == 0 || steps > 100_000 {
            break;
        }
        walker_steps += left as f64;
    }
    (t.elapsed().as_secs_f64(), walker_steps, steps, light_secs)
}
