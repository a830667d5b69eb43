//! Eases and animated force parameters from scene files (issue 19): `animate = { … }` on a
//! `[[force]]`, `ease` on keys and curves, and the errors that point at the line.

use motes::animate::Track;
use motes::{Curve, Ease, ForceKind};

const VORTEX: &str = r#"
[simulation]
dt = 0.01
[[emitter]]
name = "smoke"
rate = 100
lifetime = 3
[[force]]
vortex = { center = [0, 0, 0], axis = [0, 1, 0], strength = 3.0, radius = 2.0 }
animate.strength = { keys = [[0, 0], [2, 6], [4, 0]], ease = "smooth" }
animate.axis = { keys = [[0, [0, 1, 0]], [2, [1, 1, 0]], [4, [0, 1, 1]]], ease = "spline" }
"#;

fn error(text: &str) -> (String, String) {
    let Err(err) = motes_scene::load_str("anim.toml", text, None) else { panic!("an error for\n{text}") };
    (format!("{err:?}"), err.to_string())
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

/// The vortex's strength and axis follow their curves: at t = 2 s the strength is its key's 6
/// and the axis (1, 1, 0)/√2; the strength's slope is zero there (slow-in/slow-out).
#[test]
fn issue_19_a_vortex_with_animated_strength_and_axis_follows_its_keys() {
    let mut sys = motes_scene::load_str("anim.toml", VORTEX, None).unwrap().system;
    let f = &sys.forces[0];
    assert_eq!(f.animate.len(), 2);
    let strength = f.animate.iter().find(|a| a.param == "strength").unwrap();
    let Track::Number(Curve::Keys(keys)) = &strength.track else { panic!("{strength:?}") };
    assert!(keys.iter().all(|k| k.ease == Ease::Smooth) && keys.len() == 3);
    for _ in 0..200 {
        sys.step().unwrap();
    }
    let ForceKind::Vortex(v) = &sys.forces[0].kind else { panic!() };
    // The last step started at 1.99 s: within the curve's flat top.
    assert!((v.strength - 6.0).abs() < 1e-2, "{}", v.strength);
    assert!((v.axis - glam::Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-2, "{}", v.axis);
    assert!(sys.particles().positions().iter().all(|p| p.is_finite()));
}

/// A bare-valued kind names its one parameter by its own key.
#[test]
fn issue_19_gravity_and_linear_drag_animate_by_their_own_key() {
    let text = r#"
[[force]]
gravity = [0, -9.81, 0]
animate.gravity = [[0, [0, 0, 0]], [1, [0, -9.81, 0]]]
[[force]]
linear_drag = 0.1
animate.linear_drag = [[0, 0.1], [5, 2.0]]
"#;
    let sys = motes_scene::load_str("anim.toml", text, None).unwrap().system;
    assert_eq!(sys.forces[0].animate[0].param, "value");
    assert_eq!(sys.forces[1].animate[0].param, "b");
}

/// Eases on position keys, rotation keys, gust keys and `{ keys, ease }` curves.
#[test]
fn issue_19_keys_and_curves_take_an_ease() {
    let text = r#"
[[emitter]]
rate = 10
position = [{ t = 0, value = [0, 0, 0], ease = "smooth" }, { t = 2, value = [4, 0, 0] }]
rotation = [{ t = 0, axis = [0, 1, 0], angle_deg = 0, ease = "hold" }, { t = 1, axis = [0, 1, 0], angle_deg = 90 }]
scale = { keys = [[0, 1], [2, 3]], ease = "spline" }
[[force]]
gust = { keys = [{ t = 0, wind = [0, 0, 0], ease = "smooth" }, { t = 1, wind = [6, 0, 0] }], drag = 0.5 }
"#;
    let sys = motes_scene::load_str("anim.toml", text, None).unwrap().system;
    let tr = &sys.emitters[0].transform;
    let Curve::Keys(k) = &tr.translation else { panic!() };
    assert_eq!((k[0].ease, k[1].ease), (Ease::Smooth, Ease::Linear));
    // Half way along a smooth segment: half way along the path, at 1.5× the mean speed.
    assert!((tr.pose(1.0).translation.x - 2.0).abs() < 1e-6);
    assert!((tr.pose(1.0).velocity.x - 3.0).abs() < 1e-5 && tr.pose(0.0).velocity.x == 0.0);
    let Curve::Keys(r) = &tr.rotation else { panic!() };
    assert_eq!(r[0].ease, Ease::Hold);
    let Curve::Keys(s) = &tr.scale else { panic!() };
    assert_eq!(s[0].ease, Ease::Spline);
    let ForceKind::Gust(g) = &sys.forces[0].kind else { panic!() };
    assert!((g.wind.eval(0.5).x - 3.0).abs() < 1e-6 && g.wind.slope(0.0) == Some(glam::Vec3::ZERO));
}

/// Mistakes in `animate` and `ease` are errors at their line, saying what was expected.
#[test]
fn issue_19_animation_mistakes_are_errors_at_the_line() {
    let strength = r#"animate.strength = { keys = [[0, 0], [2, 6], [4, 0]], ease = "smooth" }"#;
    let axis = r#"animate.axis = { keys = [[0, [0, 1, 0]], [2, [1, 1, 0]], [4, [0, 1, 1]]], ease = "spline" }"#;
    let cases: [(&str, &str, &[&str]); 7] = [
        (
            "animate.strength =",
            "animate.strenght =",
            &["no parameter `strenght`", "can animate center, axis, strength, radius"],
        ),
        (strength, "animate.strength = [[0, [1, 0, 0]]]", &["animate.strength is a number"]),
        (axis, "animate.axis = [[0, 1.0]]", &["animate.axis is a vector"]),
        (axis, "animate.axis = [[0, [0, 0, 0]]]", &["a direction: nonzero"]),
        (strength, "animate.strength = [[1, 1], [0, 2]]", &["key times must increase"]),
        (strength, "animate.radius = [[0, 1], [1, -1]]", &["animate.radius must be greater than 0, found -1"]),
        ("ease = \"spline\"", "ease = \"splin\"", &["unknown ease", "did you mean \\\"spline\\\""]),
    ];
    for (find, replace, expect) in cases {
        assert!(VORTEX.contains(find));
        let text = VORTEX.replace(find, replace);
        let (msg, shown) = error(&text);
        for e in expect {
            assert!(msg.contains(e), "{replace}: {msg}");
        }
        let line = line_of(&text, replace);
        assert!(
            shown.contains(&format!("anim.toml:{line}:")) || msg.contains(&format!("line: {line}")),
            "{replace}: {shown}"
        );
    }
}

/// A formula force's own `params` follow curves too: `vec3(0, -k, 0)` with k keyed linearly
/// from 0 to 2 over a second is an acceleration −2t, so a particle dropped at rest reaches
/// v = −t² = −1 m/s at t = 1 (to the integrator's error, within a step's change), where the
/// same force with k held at 1 gives −1 m/s only from a constant pull.
#[test]
fn issue_19_a_formula_forces_params_animate_by_name() {
    let text = |animate: &str| {
        format!(
            r#"
[simulation]
dt = 0.001
[[emitter]]
shape = "point"
speed = 0
lifetime = 10
bursts = [{{ count = 1 }}]
[[force]]
formula = {{ acceleration = "vec3(0, -k, 0)", params = {{ k = 1.0 }} }}
{animate}
"#
        )
    };
    let run = |t: &str| {
        let mut sys = motes_scene::load_str("formula.toml", t, None).unwrap().system;
        for _ in 0..1000 {
            sys.step().unwrap();
        }
        sys.particles().velocities()[0].y
    };
    let keyed = run(&text("animate.k = [[0, 0], [1, 2]]"));
    assert!((keyed + 1.0).abs() < 2.0 * 2.0 * 0.001, "{keyed}");
    // Without the curve the parameter holds its value: −k·t = −1 as well, but through a
    // constant pull; halfway the two differ (−0.25 against −0.5).
    let mut sys = motes_scene::load_str("formula.toml", &text("animate.k = [[0, 0], [1, 2]]"), None).unwrap().system;
    for _ in 0..500 {
        sys.step().unwrap();
    }
    assert!((sys.particles().velocities()[0].y + 0.25).abs() < 4e-3);
    assert!((run(&text("")) + 1.0).abs() < 2e-3);
    // Only the animated param is compiled live; another stays folded.
    let two = text("animate.k = [[0, 0], [1, 2]]").replace("params = { k = 1.0 }", "params = { k = 1.0, j = 3.0 }");
    let sys = motes_scene::load_str("formula.toml", &two, None).unwrap().system;
    let ForceKind::Formula(f) = &sys.forces[0].kind else { panic!() };
    assert_eq!(f.value.live_params().collect::<Vec<_>>(), ["k"]);
    // An unknown name lists the formula's own parameters among those it can animate.
    let (_, msg) = error(&text("animate.q = [[0, 0], [1, 2]]"));
    assert!(msg.contains("no parameter `q`"), "{msg}");
}
