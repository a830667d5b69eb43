//! `motes info`'s alive estimate against a run (issue 23): for every built-in scene, the
//! estimated peak over the first seconds is within 2× of the peak a run reaches.

/// The most particles alive after any step of the first `steps` steps.
fn run_peak(scene: &mut motes_scene::Scene, steps: u64) -> usize {
    let mut peak = scene.system.particles().len();
    for _ in 0..steps {
        scene.system.step().unwrap();
        peak = peak.max(scene.system.particles().len());
    }
    peak
}

#[test]
fn issue_23_the_alive_estimate_is_within_twice_a_run_for_every_builtin_scene() {
    let mut report = Vec::new();
    let mut bad = Vec::new();
    for (name, ..) in motes_scene::BUILTIN {
        let mut scene = motes_scene::load(name).unwrap();
        let sys = &scene.system;
        // Scenes whose particles all exist from the start (lattices, galaxies, cloth) need one
        // step; the others a few seconds (the million-particle burst: its first step).
        let fixed = sys.emitters.is_empty() && sys.fires.is_empty();
        let big = sys.settings.capacity > 200_000;
        let span = if fixed || big { scene.step_length() } else { scene.end_time().min(3.0) };
        let steps = motes_scene::steps_in(span, scene.step_length());
        let span = steps as f64 * scene.step_length();
        let est = motes_scene::estimate::alive(&scene, span);
        let peak = run_peak(&mut scene, steps) as f64;
        let ratio = if peak == 0.0 && est.peak == 0.0 { 1.0 } else { est.peak / peak.max(1.0) };
        report.push(format!("{name:<10} run {peak:>8.0}  estimate {:>8.0}  ratio {ratio:.2}", est.peak));
        if !(0.5..=2.0).contains(&ratio) {
            bad.push(name);
        }
    }
    let report = report.join("\n");
    eprintln!("{report}");
    assert!(bad.is_empty(), "estimates off by more than 2× for {bad:?}:\n{report}");
}
