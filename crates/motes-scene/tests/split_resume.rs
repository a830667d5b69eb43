//! Exact resume for every scene (issue 15): each file in `scenes/` is run for some steps
//! straight, and again split at a step drawn from a seeded stream — a snapshot there restored
//! into a freshly loaded system, which takes the rest — and the two final states must be the
//! same bytes. Implicit springs, neighbour lists, fires, sub-emitters and emitters' streams are
//! all in the state, so this holds for each scene whatever it uses.

use motes::ParticleSystem;

fn load(path: &std::path::Path) -> ParticleSystem {
    motes_scene::load_file(path).unwrap_or_else(|e| panic!("{}: {}", path.display(), e.plain())).system
}

#[test]
fn issue_15_every_scene_resumes_bit_for_bit_from_a_snapshot_at_a_random_step() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 20, "{} scenes", paths.len());
    let mut rng = motes::rng::Stream::new(15, 0);
    let mut failures = vec![];
    for path in &paths {
        let mut straight = load(path);
        // Big scenes get fewer steps in a debug build; every scene gets at least 6.
        let n = straight.particles().len().max(straight.settings.capacity.min(20_000));
        let steps = if n > 10_000 { 6 } else { 24 };
        let split = 1 + (rng.next_u32() as usize) % (steps - 1);
        let mut first = load(path);
        for _ in 0..split {
            first.step().unwrap();
        }
        let snap = first.snapshot();
        let mut resumed = load(path);
        resumed.restore(&snap).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        for _ in split..steps {
            resumed.step().unwrap();
        }
        for _ in 0..steps {
            straight.step().unwrap();
        }
        if straight.snapshot() != resumed.snapshot() {
            failures.push(format!("{} (split at step {split} of {steps})", path.display()));
        }
    }
    assert!(failures.is_empty(), "resumed runs differ: {failures:?}");
}
