//! Implicit springs in scene files (issue 5): a stiff cloth at a time step where explicit
//! forces blow up (the loader warns, the system stops with a blow-up) runs bounded with
//! `implicit = true` and hangs from its pinned corners under gravity.

use motes::prelude::*;
use motes_interact::in_system::SpringInteraction;

fn scene(implicit: bool) -> String {
    scene_with(implicit, "symplectic-euler")
}

fn scene_with(implicit: bool, integrator: &str) -> String {
    format!(
        r#"
[simulation]
dt = 0.01
capacity = 400
integrator = "{integrator}"

[[interaction]]
springs = {{ cloth = {{ origin = [0, 0, 0], width = 12, height = 12, spacing = 0.1 }}, stiffness = 2000, damping = 0.5, mass = 0.5, implicit = {implicit} }}

[[force]]
gravity = [0, -9.81, 0]
"#
    )
}

#[test]
fn issue_5_implicit_springs_in_a_scene_run_where_explicit_ones_blow_up() {
    let explicit = motes_scene::load_str("cloth.toml", &scene(false), None).unwrap();
    assert!(
        explicit
            .warnings
            .iter()
            .any(|w| w.message.contains("too stiff") && w.help.as_deref().unwrap_or("").contains("implicit = true")),
        "the loader warns and suggests the implicit step: {:?}",
        explicit.warnings
    );
    let mut sys = explicit.system;
    let blew = (0..500).find_map(|_| sys.step().err());
    let blow_up = blew.expect("explicit springs at k = 2000 N/m, h = 10 ms blow up");
    assert!(!blow_up.cause.is_empty());

    let implicit = motes_scene::load_str("cloth.toml", &scene(true), None).unwrap();
    assert!(implicit.warnings.is_empty(), "{:?}", implicit.warnings);
    let mut sys = implicit.system;
    for step in 0..300 {
        sys.step().unwrap_or_else(|e| panic!("step {step}: {e}"));
    }
    let p = sys.particles();
    assert!(p.positions().iter().all(|x| x.is_finite() && x.length() < 5.0));
    // The top corners (pinned) have not moved, and the cloth hangs where the same cloth in a
    // double-precision system built in code (backward Euler, gravity inside the solve) comes
    // to rest: the same static equilibrium, f_springs + m·g = 0.
    for corner in [glam::Vec3::new(0.0, 1.1, 0.0), glam::Vec3::new(1.1, 1.1, 0.0)] {
        assert!(p.positions().contains(&corner), "the pinned corner {corner} stays");
    }
    let net = motes_interact::springs::SpringNet::cloth(glam::DVec3::ZERO, 12, 12, 0.1, 0.5, 2000.0, 0.5);
    let mut reference = ParticleSystem::new(Settings {
        dt: 0.01,
        precision: Precision::F64,
        capacity: net.pos.len(),
        ..Default::default()
    });
    reference.forces.push(ForceKind::Gravity(glam::Vec3::new(0.0, -9.81, 0.0)).into());
    let (mut cloth, _) = SpringInteraction::join(&mut reference, &net, NewParticle::default()).unwrap();
    cloth.implicit = true;
    reference.interactions.push(Box::new(cloth));
    for _ in 0..300 {
        reference.step().unwrap();
    }
    let alone = motes_interact::scientific::Bodies::of(&reference);
    let sag = alone.pos.iter().map(|x| x.y).fold(f64::INFINITY, f64::min);
    assert!(sag < -1e-3, "the standalone cloth sags: {sag}");
    // The scene's particles are the network's, born in its order: id k is its particle k.
    let mut far = 0.0f64;
    for (x, &id) in p.positions().iter().zip(p.ids()) {
        far = far.max((x.as_dvec3() - alone.pos[id as usize]).length());
    }
    assert!(far < 1e-4, "every particle within 0.1 mm of its place in the standalone cloth at rest: {far} m");
    let fastest = p.velocities().iter().map(|v| v.length()).fold(0.0f32, f32::max);
    assert!(fastest < 0.2, "it has come to rest: {fastest} m/s");
}

/// Under explicit Euler the network's positions move with the velocity from before the solve:
/// the loader says so and points at the default integrator.
#[test]
fn issue_5_implicit_springs_under_explicit_euler_get_a_warning() {
    let loaded = motes_scene::load_str("cloth.toml", &scene_with(true, "euler"), None).unwrap();
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.message.contains("explicit Euler")
                && w.help.as_deref().unwrap_or("").contains("symplectic-euler")),
        "{:?}",
        loaded.warnings
    );
}

/// A tearing cloth (explicit springs, pinned at its top corners, pulled by gravity past its
/// tear strain), checkpointed mid-run and resumed, is bit-identical to the uninterrupted run,
/// torn springs and all (issue 13: interactions keep their own state in checkpoints).
#[test]
fn tearing_cloth_resumes_bit_for_bit() {
    let text = r#"
[simulation]
dt = 0.002
capacity = 400

[[interaction]]
springs = { cloth = { origin = [0, 0, 0], width = 10, height = 10, spacing = 0.1 }, stiffness = 400, damping = 0.2, mass = 0.5, tear_strain = 0.08 }

[[force]]
gravity = [0, -30, 0]
"#;
    let load = || motes_scene::load_str("tear.toml", text, None).unwrap();
    let springs = |s: &motes_scene::Scene| s.system.interactions[0].describe();
    let mut a = load();
    let before = springs(&a);
    for _ in 0..150 {
        a.system.step().unwrap();
    }
    assert_ne!(springs(&a), before, "the cloth has torn before the checkpoint: {}", springs(&a));
    let snap = a.system.snapshot();
    for _ in 0..150 {
        a.system.step().unwrap();
    }
    let mut b = load();
    b.system.restore(&snap).unwrap();
    for _ in 0..150 {
        b.system.step().unwrap();
    }
    assert_eq!(springs(&a), springs(&b));
    assert!(a.system.particles().positions() == b.system.particles().positions(), "positions differ after the resume");
}

/// The built-in curtain (implicit springs, each solve warm-started from the last) made to tear
/// where the ball presses it: checkpointed mid-run and resumed, it is bit-identical to the
/// uninterrupted run, torn springs, warm starts and all (issue 14); and so after a live edit
/// round trip as the viewer's worker makes one (the scene rebuilt from an edit that leaves the
/// interactions as they were, which keeps them, and the running state carried over).
#[test]
fn issue_14_tearing_curtain_resumes_and_survives_a_live_edit_bit_for_bit() {
    let text =
        motes_scene::builtin("curtain").unwrap().replace("implicit = true,", "implicit = true, tear_strain = 0.02,");
    let load = |t: &str| motes_scene::load_str("curtain.toml", t, None).unwrap().system;
    let springs = |s: &ParticleSystem| s.interactions[0].describe();
    let bits = |s: &ParticleSystem| {
        let p = s.particles();
        (p.positions().to_vec(), p.velocities().to_vec(), p.ids().to_vec())
    };
    let mut a = load(&text);
    let before = springs(&a);
    for _ in 0..240 {
        a.step().unwrap();
    }
    assert_ne!(springs(&a), before, "the curtain has torn before the checkpoint: {}", springs(&a));
    let snap = a.snapshot();
    let mut edited = a.clone();
    for _ in 0..120 {
        a.step().unwrap();
    }
    let mut b = load(&text);
    b.restore(&snap).unwrap();
    for _ in 0..120 {
        b.step().unwrap();
    }
    assert_eq!(springs(&a), springs(&b));
    assert!(bits(&a) == bits(&b), "the resumed run differs from the uninterrupted one");
    // The live edit: a new background, the same interactions (kept), the state carried over.
    let mut next = load(&text.replace("background = \"#1a1c22\"", "background = \"#202020\""));
    next.interactions = std::mem::take(&mut edited.interactions);
    next.carry_over_from(edited);
    for _ in 0..120 {
        next.step().unwrap();
    }
    assert_eq!(springs(&a), springs(&next));
    assert!(bits(&a) == bits(&next), "the run after a live edit differs from the uninterrupted one");
}
