//! Layers from scene files (issue 14): forces, colliders and kill rules that name the emitters
//! they act on (`emitters = [...]`), in the built-in scenes that use them, and the errors for
//! names that are not emitters.

use motes::ParticleSystem;

fn builtin(name: &str) -> String {
    motes_scene::builtin(name).expect("a built-in scene").to_string()
}

fn system(name: &str, text: &str) -> ParticleSystem {
    let scene = motes_scene::load_str(name, text, None).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    scene.system
}

fn run(sys: &mut ParticleSystem, steps: usize) {
    for _ in 0..steps {
        sys.step().expect("no blow-up");
    }
}

/// Fireworks: the drag is the sparks' layer. The rockets (emitter 0) fly exactly as in the same
/// scene with no drag at all, bit for bit; the sparks do not.
#[test]
fn issue_14_fireworks_drag_slows_the_sparks_and_not_the_rockets() {
    let layered = builtin("fireworks");
    assert!(layered.contains("emitters = [\"sparks\", \"crackle\"]"));
    let without_drag = layered.replace("linear_drag = 0.4", "linear_drag = 0.0");
    let (mut a, mut b) = (system("fireworks.toml", &layered), system("no-drag.toml", &without_drag));
    // 1.6 s: the first launch has burst into sparks, the second (at 0.7 s) is still climbing.
    run(&mut a, 320);
    run(&mut b, 320);
    let state = |s: &ParticleSystem, tag: u32| {
        let p = s.particles();
        let mut rows: Vec<(u64, [u32; 6])> = (0..p.len())
            .filter(|&i| p.tags()[i] == tag)
            .map(|i| {
                let (x, v) = (p.positions()[i], p.velocities()[i]);
                (p.ids()[i], [x.x, x.y, x.z, v.x, v.y, v.z].map(f32::to_bits))
            })
            .collect();
        rows.sort_unstable();
        rows
    };
    let rockets = state(&a, 0);
    assert!(!rockets.is_empty(), "rockets in flight");
    assert_eq!(rockets, state(&b, 0), "the rockets do not feel the sparks' drag");
    let sparks = state(&a, 1);
    assert!(!sparks.is_empty(), "sparks out");
    // The sparks' speeds are lower with their drag than without it.
    let speed = |s: &ParticleSystem| {
        let p = s.particles();
        (0..p.len()).filter(|&i| p.tags()[i] == 1).map(|i| p.velocities()[i].x.abs()).sum::<f32>()
    };
    assert!(speed(&a) < 0.95 * speed(&b), "the drag slows the sparks: {} against {}", speed(&a), speed(&b));
}

/// Rain: the dome roof is the rain's and the splashes' layer (they die on it), not the mist's,
/// which drifts through it; the rain's gravity is not the mist's.
#[test]
fn issue_14_rain_stops_on_the_roof_and_the_mist_passes_through() {
    let mut sys = system("rain.toml", &builtin("rain"));
    run(&mut sys, 1000); // 4 s
    let p = sys.particles();
    let (centre, radius) = (glam::Vec3::new(0.0, 0.6, 0.0), 1.2f32);
    let inside = |i: usize| (p.positions()[i] - centre).length() < radius - 1e-3;
    let names: Vec<&str> = sys.emitters.iter().map(|e| e.name.as_str()).collect();
    let tag = |name: &str| names.iter().position(|n| *n == name).unwrap() as u32;
    let (clouds, splash, mist) = (tag("clouds"), tag("splash"), tag("mist"));
    let count =
        |t: u32, inside_only: bool| (0..p.len()).filter(|&i| p.tags()[i] == t && (!inside_only || inside(i))).count();
    eprintln!(
        "alive: rain {}, splashes {}, mist {} ({} inside the roof)",
        count(clouds, false),
        count(splash, false),
        count(mist, false),
        count(mist, true)
    );
    assert!(count(clouds, false) > 300 && count(mist, false) > 100, "rain and mist in the air");
    assert_eq!(count(clouds, true), 0, "no raindrop inside the roof");
    assert_eq!(count(splash, true), 0, "no splash inside the roof");
    assert!(count(mist, true) > 5, "the mist drifts through the roof: {} inside", count(mist, true));
    // Rain hit the roof: collisions with its collider (the prop's, the second) happened.
    let mut roof_hits = 0;
    for _ in 0..50 {
        sys.step().unwrap();
        roof_hits += sys.events().collisions.iter().filter(|c| c.collider == 1).count();
    }
    assert!(roof_hits > 0, "rain lands on the roof");
    // The mist falls slowly (its own 0.15 m/s² against drag), not at the rain's 9.81.
    let p = sys.particles();
    let fastest_mist =
        (0..p.len()).filter(|&i| p.tags()[i] == mist).map(|i| p.velocities()[i].y.abs()).fold(0.0, f32::max);
    assert!(fastest_mist < 2.0, "mist falling at {fastest_mist} m/s");
}

/// A layer naming an emitter that is not in the scene is an error at the name, with the list
/// and a suggestion; an empty list is an error too.
#[test]
fn issue_14_unknown_and_empty_layers_are_errors_at_the_name() {
    let text = builtin("fireworks").replace("emitters = [\"sparks\", \"crackle\"]", "emitters = [\"sparkz\"]");
    let Err(err) = motes_scene::load_str("fireworks.toml", &text, None) else { panic!("an error") };
    let msg = format!("{err:?}");
    assert!(msg.contains("sparkz") && msg.contains("did you mean \\\"sparks\\\""), "{msg}");
    let line = text.lines().position(|l| l.contains("sparkz")).unwrap() + 1;
    let shown = err.to_string();
    assert!(shown.contains(&format!("fireworks.toml:{line}:")) || msg.contains(&format!("line: {line}")), "{shown}");
    let empty = builtin("fireworks").replace("emitters = [\"sparks\", \"crackle\"]", "emitters = []");
    let Err(err) = motes_scene::load_str("fireworks.toml", &empty, None) else { panic!("an error") };
    assert!(format!("{err:?}").contains("empty emitters list"), "{err:?}");
}

/// A pair law scoped to one emitter (`emitters = ["a"]` on `[[interaction]]`): its particles
/// repel one another, the other emitter's particles, as close together, neither feel it nor
/// push the first ones; with the law on every particle they all move. A checkpoint taken
/// mid-run resumes bit for bit (the mask is rebuilt in the restored order).
#[test]
fn issue_14_a_scoped_pair_law_acts_only_among_its_emitters_particles() {
    let scene = |scope: &str| {
        format!(
            r#"
[simulation]
dt = 0.001
[[emitter]]
name = "a"
shape = {{ box = {{ half = [0.05, 0.05, 0.05] }} }}
bursts = [{{ time = 0, count = 40 }}]
speed = 0
lifetime = 100
[[emitter]]
name = "b"
shape = {{ box = {{ half = [0.05, 0.05, 0.05] }} }}
bursts = [{{ time = 0, count = 40 }}]
speed = 0
lifetime = 100
[[interaction]]
pair = {{ law = {{ inverse_square = {{ k = 0.001, softening = 0.01 }} }}, cutoff = 0.5, skin = 0.05 {scope} }}
"#
        )
    };
    let spread = |s: &ParticleSystem, tag: u32| {
        let p = s.particles();
        (0..p.len()).filter(|&i| p.tags()[i] == tag).map(|i| p.velocities()[i].length()).fold(0.0f32, f32::max)
    };
    let mut scoped = system("scoped.toml", &scene(r#", emitters = ["a"]"#));
    let mut whole = system("whole.toml", &scene(""));
    run(&mut scoped, 50);
    run(&mut whole, 50);
    assert!(spread(&scoped, 0) > 0.01, "the scope's particles repel: {}", spread(&scoped, 0));
    assert_eq!(spread(&scoped, 1), 0.0, "the others feel nothing");
    assert!(spread(&whole, 1) > 0.01, "unscoped, every particle feels it");
    // Resume: a checkpoint at step 20 and 30 more steps equal 50 straight steps.
    let mut a = system("scoped.toml", &scene(r#", emitters = ["a"]"#));
    run(&mut a, 20);
    let snap = a.snapshot();
    let mut b = system("scoped.toml", &scene(r#", emitters = ["a"]"#));
    b.restore(&snap).expect("restores");
    run(&mut b, 30);
    assert_eq!(b.snapshot(), scoped.snapshot());
}
