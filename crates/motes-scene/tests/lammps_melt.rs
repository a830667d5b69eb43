//! Issue 13: the LAMMPS melt from the built-in scene file (`lj-melt`: 32,000 atoms, f64,
//! velocity Verlet) against LAMMPS run from the same start (`benches/peers/in.lj-same-start`
//! in motes-interact; its thermo: total energy per atom −4.6134356, −4.6221933 and −4.6204127
//! at steps 0, 100 and 1000; potential −6.7733681, temperature 1.44 and pressure −5.0197073 at
//! step 0). Release only (32 million atom-steps); `scripts/check` runs it.

#[test]
#[cfg_attr(debug_assertions, ignore = "32,000 atoms × 1000 steps: run with --release")]
fn issue_13_lj_melt_scene_matches_lammps_thermo() {
    let mut scene = motes_scene::load("lj-melt").expect("the built-in melt loads");
    let sys = &mut scene.system;
    assert_eq!(sys.settings.precision, motes::Precision::F64);
    let n = sys.particles().len() as f64;
    assert_eq!(n, 32_000.0);
    let mut rows = Vec::new();
    let e0 = sys.diagnostics();
    rows.push((0, e0.total() / n));
    assert!((e0.potential / n - -6.7733681).abs() < 1e-6 * 6.78, "step 0: potential {} per atom", e0.potential / n);
    let t0 = e0.temperature(1.0);
    assert_eq!(e0.dof, 3 * 32_000 - 3, "momentum is conserved: 3N − 3 degrees of freedom");
    assert!((t0 - 1.44).abs() < 1e-9, "step 0: temperature {t0}");
    let p0 = e0.pressure().expect("a periodic box and a pair virial");
    assert!((p0 - -5.0197073).abs() <= 1e-6 * 5.02 + 5e-8, "step 0: pressure {p0}, LAMMPS −5.0197073");
    for step in 1..=1000 {
        sys.step().unwrap();
        if step == 100 || step == 1000 {
            rows.push((step, sys.diagnostics().total() / n));
        }
    }
    for ((step, ours), (tolerance, lammps)) in
        rows.iter().zip([(1e-6, -4.6134356), (1e-6, -4.6221933), (1e-5, -4.6204127)])
    {
        eprintln!("step {step}: total {ours:.7} per atom, LAMMPS {lammps}");
        // LAMMPS prints 8 significant digits: allow half a unit of the last on top.
        assert!(
            (ours - lammps).abs() <= tolerance * lammps.abs() + 5e-8,
            "step {step}: {ours} per atom, LAMMPS from the same start {lammps}"
        );
    }
    // Drift over the 1000 steps: LAMMPS's own, to its printed digits.
    let drift = rows[2].1 - rows[0].1;
    let lammps_drift = -4.6204127f64 - -4.6134356;
    assert!((drift - lammps_drift).abs() < 1e-5, "drift {drift} per atom, LAMMPS's {lammps_drift}");
}
