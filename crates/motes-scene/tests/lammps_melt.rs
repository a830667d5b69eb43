//! Issue 13: the LAMMPS melt from the built-in scene file (`lj-melt`: 32,000 atoms, f64,
//! velocity Verlet) against LAMMPS run from the same start. The reference is
//! `crates/motes-interact/benches/peers/lammps-same-start.thermo`, LAMMPS's thermo output for
//! `in.lj-same-start` on the state `examples/melt_data.rs` writes, made with Debian's LAMMPS:
//! `cargo run --release -p motes-interact --example melt_data -- melt.data`, then
//! `mpirun -np 2 lmp -in in.lj-same-start` in that folder, its thermo table kept. Release only
//! (32 million atom-steps); `scripts/check` runs it.

/// LAMMPS's thermo rows: step → (temp, pe, ke, etotal, press).
fn lammps() -> Vec<(u64, [f64; 5])> {
    let text = include_str!("../../motes-interact/benches/peers/lammps-same-start.thermo");
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (v[0] as u64, [v[1], v[2], v[3], v[4], v[5]])
        })
        .collect()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "32,000 atoms × 1000 steps: run with --release")]
fn issue_13_lj_melt_scene_matches_lammps_thermo() {
    let reference = lammps();
    assert_eq!(reference.len(), 11, "LAMMPS's rows at steps 0, 100, …, 1000");
    let mut scene = motes_scene::load("lj-melt").expect("the built-in melt loads");
    let sys = &mut scene.system;
    assert_eq!(sys.settings.precision, motes::Precision::F64);
    let n = sys.particles().len() as f64;
    assert_eq!(n, 32_000.0);
    let mut done = 0;
    let mut worst_early = 0.0f64;
    let mut worst_late = 0.0f64;
    for (step, want) in reference {
        while done < step {
            sys.step().unwrap();
            done += 1;
        }
        let d = sys.diagnostics();
        assert_eq!(d.dof, 3 * 32_000 - 3, "momentum is conserved: 3N − 3 degrees of freedom");
        let ours = [d.temperature(1.0), d.potential / n, d.kinetic / n, d.total() / n, d.pressure().unwrap()];
        eprintln!("step {step}: ours {ours:.7?}, LAMMPS {want:?}");
        for (k, (a, b)) in ours.iter().zip(want).enumerate() {
            // LAMMPS prints 7 decimals: half a unit of the last is its own rounding.
            let err = ((a - b).abs() - 5e-8).max(0.0) / b.abs();
            if step <= 100 {
                worst_early = worst_early.max(err);
                assert!(err <= 1e-6, "step {step}, column {k}: {a} against LAMMPS's {b}");
            } else {
                worst_late = worst_late.max(err);
                assert!(err <= 1e-3, "step {step}, column {k}: {a} against LAMMPS's {b}");
            }
        }
    }
    eprintln!(
        "largest relative difference beyond LAMMPS's rounding: {worst_early:.1e} at steps 0 and 100, {worst_late:.1e} later"
    );
}
