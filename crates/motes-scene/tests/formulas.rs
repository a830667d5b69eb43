//! Formulas in scene files (issue 18): spawn and update tables, params, the formula force, and
//! mistakes reported at the line and column inside the formula.

use motes::{Attribute, ForceKind, Meaning};

fn load(text: &str) -> Result<motes_scene::Scene, motes_scene::SceneError> {
    motes_scene::load_str("formulas.toml", text, None)
}

#[test]
fn issue_18_spawn_update_params_and_formula_forces_load_from_a_scene() {
    let text = r#"
[[emitter]]
rate = 500
lifetime = 2
params = { wobble = 0.3 }
[emitter.spawn]
size = "0.1 + 0.05 * rand"
velocity = "vec3(rand(1) - 0.5, 3, rand(2) - 0.5)"
[emitter.update]
size = "base_size * (1 + wobble * sin(6.28 * age))"
color.a = "1 - age / lifetime"
color.rgb = "mix(vec3(1, 0.8, 0.2), vec3(0.6, 0.1, 0), life)"

[[force]]
formula = { acceleration = "vec3(-pos.z, 0, pos.x) * k", params = { k = 0.5 } }
[[force]]
formula = { velocity = '''vec3(0, 1, 0) * 0.2''', strength = 0.5 }
"#;
    let scene = load(text).unwrap_or_else(|e| panic!("{}", e.plain()));
    let f = &scene.system.emitters[0].formulas;
    let attrs = |l: &[motes::Formula]| l.iter().map(|f| f.attribute).collect::<Vec<_>>();
    assert_eq!(attrs(&f.spawn), [Attribute::Velocity, Attribute::Size]);
    assert_eq!(attrs(&f.update), [Attribute::Size, Attribute::Rgb, Attribute::Alpha]);
    match &scene.system.forces[0].kind {
        ForceKind::Formula(f) => assert_eq!(f.meaning, Meaning::Acceleration),
        k => panic!("{k:?}"),
    }
    match &scene.system.forces[1].kind {
        ForceKind::Formula(f) => assert_eq!((f.meaning, f.strength), (Meaning::Velocity, 0.5)),
        k => panic!("{k:?}"),
    }
    let mut sys = scene.system;
    for _ in 0..60 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    assert!(p.len() > 100);
    for ((c, born), life) in p.colors().iter().zip(p.births()).zip(p.lifetimes()) {
        let age = sys.time() as f32 - born;
        assert!((c.w - (1.0 - age / life)).abs() < 1e-5, "alpha {} at age {age}", c.w);
    }
}

/// `(line, column, message, help)` of the first error.
fn first_error(text: &str) -> (usize, usize, String, Option<String>) {
    let e = load(text).expect_err("an error");
    let f = e.first();
    let (line, col) = motes_scene::diagnostic::line_col(text, f.span.clone().expect("a place").start);
    (line, col, f.message.clone(), f.help.clone())
}

#[test]
fn issue_18_formula_errors_point_at_the_column_inside_the_formula() {
    let text = "[[emitter]]\nrate = 10\n[emitter.update]\nsize = \"0.1 + 0.05 * sin(6.28 * agee)\"\n";
    let (line, col, msg, help) = first_error(text);
    assert_eq!((line, col), (4, 33), "{msg}");
    assert_eq!(msg, "unknown name `agee`");
    assert_eq!(help.as_deref(), Some("did you mean `age`?"));

    // In a dotted key, a multi-line string and a force.
    let text = "[[emitter]]\n[emitter.update]\ncolor.a = \"1 - age / lifetim\"\n";
    let (line, col, msg, help) = first_error(text);
    assert_eq!(
        (line, col, msg.as_str(), help.as_deref()),
        (3, 22, "unknown name `lifetim`", Some("did you mean `lifetime`?"))
    );
    let text = "[[emitter]]\n[emitter.spawn]\nvelocity = '''\nvec3(1, 2) + vel'''\n";
    let (line, col, msg, _) = first_error(text);
    assert_eq!((line, col, msg.as_str()), (4, 5, "vec3 needs 3 numbers, these make 2"));
    let text = "[[force]]\nformula = { force = \"vel * age\" }\n";
    let (line, col, msg, help) = first_error(text);
    assert_eq!((line, col, msg.as_str()), (2, 28, "`age` is not known here"));
    assert!(help.unwrap().contains("a force sees"));

    // Wrong type, a param that hides a name, an attribute fixed at birth.
    let text = "[[emitter]]\n[emitter.update]\nvelocity = \"age\"\n";
    assert_eq!(first_error(text).2, "this formula is a number, but a vec3 is wanted here");
    let text = "[[emitter]]\nparams = { age = 1 }\n";
    assert_eq!(first_error(text).2, "a parameter named `age` would hide the particle's `age`");
    let text = "[[emitter]]\n[emitter.update]\nlifetime = \"2\"\n";
    assert_eq!(first_error(text).2, "`lifetime` can only be set at birth");
    let text = "[[force]]\nformula = { force = \"vel\", acceleration = \"vel\" }\n";
    assert_eq!(first_error(text).2, "a formula force needs exactly one of force, acceleration or velocity");
}

#[test]
fn issue_18_size_speed_grows_each_particle_at_its_own_speed_on_top_of_the_ramp() {
    let text = "[simulation]\ndt = 0.01\n[[emitter]]\nrate = 2000\nlifetime = 5\nsize = 0.1\nspeed = 0\nsize_speed = { mean = 0.1, range = 0.05 }\n";
    let mut sys = load(text).unwrap_or_else(|e| panic!("{}", e.plain())).system;
    for _ in 0..100 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    let now = sys.time() as f32;
    let mut rates = Vec::new();
    for (s, b) in p.sizes().iter().zip(p.births()) {
        let age = now - b;
        if age > 0.5 {
            rates.push((s - 0.1) / age);
        }
    }
    assert!(rates.len() > 500);
    assert!(
        rates.iter().all(|r| (0.05 - 1e-4..=0.15 + 1e-4).contains(r)),
        "{:?}",
        rates.iter().fold((1f32, 0f32), |a, r| (a.0.min(*r), a.1.max(*r)))
    );
    let mean = rates.iter().sum::<f32>() / rates.len() as f32;
    assert!((mean - 0.1).abs() < 0.005, "mean speed {mean}");
    let both = "[[emitter]]\nrate = 1\nsize_speed = 0.1\n[emitter.update]\nsize = \"0.2\"\n";
    assert_eq!(
        load(both).unwrap_err().first().message,
        "the size is set twice, by size_speed and by an update formula"
    );
}
