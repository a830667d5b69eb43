//! Coulomb's law in scene files (issue 5): charges by emitter name, the force k·q₁·q₂/r² along
//! the line between the particles, attraction for unlike charges and repulsion for like ones,
//! momentum conserved.

fn scene(q_left: f64, q_right: f64) -> String {
    format!(
        r#"
[simulation]
dt = 0.001
integrator = "symplectic-euler"

[[emitter]]
name = "left"
shape = "point"
position = [-0.5, 0, 0]
speed = 0.0
lifetime = inf
bursts = [{{ count = 1 }}]

[[emitter]]
name = "right"
shape = "point"
position = [0.5, 0, 0]
speed = 0.0
lifetime = inf
bursts = [{{ count = 1 }}]

[[interaction]]
pair = {{ law = {{ coulomb = {{ k = 2.0 }} }}, cutoff = 5.0, charges = {{ left = {q_left}, right = {q_right} }} }}
"#
    )
}

/// The change of the left particle's x velocity over one step, after the births.
fn left_kick(q_left: f64, q_right: f64) -> (f32, f32) {
    let mut sys = motes_scene::load_str("coulomb.toml", &scene(q_left, q_right), None).unwrap().system;
    sys.step().unwrap();
    sys.step().unwrap();
    let left = |s: &motes::ParticleSystem| {
        let p = s.particles();
        let i = p.tags().iter().position(|&t| t == 0).unwrap();
        p.velocities()[i]
    };
    let before = left(&sys);
    sys.step().unwrap();
    let after = left(&sys);
    let total: motes::Vec3 = sys.particles().velocities().iter().sum();
    (after.x - before.x, total.length())
}

#[test]
fn issue_5_coulomb_charges_from_the_scene_attract_and_repel() {
    let h = 0.001f32;
    // |F| = k·|q₁q₂|/r² = 2·1·1.5/1² = 3 N on a unit mass, over one step.
    let (attract, p) = left_kick(1.0, -1.5);
    assert!((attract - 3.0 * h).abs() < 0.01 * 3.0 * h, "unlike charges pull the left one right: Δv = {attract}");
    assert!(p < 1e-6, "momentum {p}");
    let (repel, _) = left_kick(1.0, 1.5);
    assert!((repel + 3.0 * h).abs() < 0.01 * 3.0 * h, "like charges push it left: Δv = {repel}");
    let (none, _) = left_kick(0.0, 1.5);
    assert_eq!(none, 0.0, "an uncharged particle feels nothing");
}
