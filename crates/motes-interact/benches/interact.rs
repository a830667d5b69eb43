//! Interacting-particle throughput (issue 5), each beside a baseline in the same run:
//! the Lennard-Jones melt (32,000 atoms, LAMMPS's benchmark) on all threads and on one.
//!
//! `cargo bench -p motes-interact` (`MOTES_BENCH_SCALE=0.25` for a quick look).

use motes_interact::lattice::{fcc, maxwell_boltzmann};
use motes_interact::{Domain, Md, PairForce};
use std::time::Instant;

fn lj_melt(steps: usize) -> f64 {
    let (pos, side) = fcc(20, 0.8442);
    let vel = maxwell_boltzmann(pos.len(), 1.44, 87287);
    let lj = PairForce::lennard_jones(1.0, 1.0, 2.5, false);
    let mut md = Md::new(pos, vel, Domain::periodic_cube(side), vec![lj], 0.005, 0.3);
    let tb = Instant::now();
    for _ in 0..5 {
        md.list.build(&md.pos, &md.domain);
    }
    let build_ms = tb.elapsed().as_secs_f64() * 200.0;
    let tb = Instant::now();
    for _ in 0..5 {
        md.compute_forces();
    }
    let force_ms = tb.elapsed().as_secs_f64() * 200.0;
    let t = Instant::now();
    for _ in 0..steps {
        md.step();
    }
    let rate = (md.pos.len() * steps) as f64 / t.elapsed().as_secs_f64();
    println!(
        "  {} threads: list build {build_ms:.1} ms, force pass {force_ms:.1} ms ({} pairs), {} builds in {steps} steps",
        rayon::current_num_threads(),
        md.list.pairs(),
        md.list.builds - 6
    );
    rate
}

fn main() {
    let scale: f64 = std::env::var("MOTES_BENCH_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let steps = ((200.0 * scale) as usize).max(10);
    let threads = rayon::current_num_threads();
    let all = lj_melt(steps);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| lj_melt(steps));
    println!(
        "lj melt, 32000 atoms, {steps} steps: {all:.3e} atom-steps/s on {threads} threads, {one:.3e} on 1 ({:.2}×); LAMMPS OpenMP 5.07e6 on 2 threads (target 5.1e6)",
        all / one
    );
}
