//! Local simulation space from scene files (issue 18): `space = "local"` on emitters, `frame`
//! on forces, colliders and props, and the mistakes a person can make with them.

use motes::{Space, Vec3};

fn load(text: &str) -> Result<motes_scene::Scene, motes_scene::SceneError> {
    motes_scene::load_str("space.toml", text, None)
}

const MOVING: &str = r#"
[[emitter]]
name = "jet"
space = "local"
rate = 200
position = [{ t = 0, value = [0, 0, 0] }, { t = 10, value = [10, 0, 0] }]
rotation = [{ t = 0, axis = [0, 1, 0], angle_deg = 0 }, { t = 10, axis = [0, 1, 0], angle_deg = 90 }]
"#;

#[test]
fn issue_18_space_and_frames_load_from_a_scene() {
    let text = format!(
        "{MOVING}\n[[force]]\nframe = \"jet\"\nacceleration = [-5, 0, 0]\n\
         [[collider]]\nframe = \"jet\"\nsphere = {{ center = [2, 0, 0], radius = 0.5 }}\n\
         [[prop]]\nmesh = {{ file = \"builtin:jet\" }}\nframe = \"jet\"\n"
    );
    let scene = load(&text).unwrap_or_else(|e| panic!("{}", e.plain()));
    let sys = &scene.system;
    assert_eq!(sys.emitters[0].space, Space::Local);
    assert_eq!(sys.forces[0].frame, Some(0));
    // The collider and the prop ride with the emitter: at t = 10 the frame is at (10, 0, 0),
    // turned a quarter about +Y, so local (2, 0, 0) is world (10, 0, −2).
    let motion = sys.colliders[0].motion.as_ref().expect("a moving collider");
    let at = motion.pose(10.0).point(Vec3::new(2.0, 0.0, 0.0));
    assert!((at - Vec3::new(10.0, 0.0, -2.0)).length() < 1e-4, "{at}");
    let prop = scene.props[0].pose(10.0);
    assert!((prop.translation - Vec3::new(10.0, 0.0, 0.0)).length() < 1e-4);
}

fn first_error(text: &str) -> String {
    let e = load(text).expect_err("an error");
    e.first().message.clone()
}

#[test]
fn space_and_frame_mistakes_are_errors() {
    assert_eq!(first_error("[[emitter]]\nrate = 1\nspace = \"emitter\"\n"), "unknown space \"emitter\"");
    let drag = format!("{MOVING}\n[[force]]\nframe = \"jet\"\nlinear_drag = 0.5\n");
    assert_eq!(first_error(&drag), "a linear drag cannot act in an emitter's frame");
    let unknown = format!("{MOVING}\n[[force]]\nframe = \"jets\"\ngravity = [0, -9.81, 0]\n");
    assert_eq!(first_error(&unknown), "the frame \"jets\" is not the name of an emitter");
    let attached = format!("{MOVING}\n[[emitter]]\nname = \"child\"\nrate = 1\nattach = \"jet\"\nspace = \"local\"\n");
    assert_eq!(
        first_error(&attached),
        "an attached emitter already lives in its parent's frame; it cannot also be local"
    );
}

#[test]
fn issue_18_budget_priority_lod_bounds_and_simulate_load_from_a_scene() {
    let text = r#"
[simulation]
particle_budget = 5000

[[emitter]]
name = "hero"
rate = 100
priority = 5
simulate = "when_visible"
lod = { distance = 20, min_fraction = 0.1 }
bounds = { min = [-1, 0, -1], max = [1, 4, 1] }
"#;
    let scene = load(text).unwrap_or_else(|e| panic!("{}", e.plain()));
    let (sys, e) = (&scene.system, &scene.system.emitters[0]);
    assert_eq!(sys.settings.budget, Some(5000));
    assert_eq!(e.priority, 5);
    assert_eq!(e.simulate, motes::Simulate::WhenVisible);
    assert_eq!(e.lod, Some(motes::Lod { distance: 20.0, min_fraction: 0.1 }));
    assert_eq!(e.bounds, motes::Bounds::Fixed { min: Vec3::new(-1.0, 0.0, -1.0), max: Vec3::new(1.0, 4.0, 1.0) });
    for (bad, message) in [
        ("simulate = \"sometimes\"", "unknown simulate \"sometimes\""),
        ("lod = { distance = -1 }", "the level-of-detail distance must be positive"),
        ("lod = { distance = 5, min_fraction = 2 }", "min_fraction must be in (0, 1], found 2"),
        ("bounds = { min = [1, 1, 1], max = [0, 0, 0] }", "the bounds' min must not be above their max"),
    ] {
        let text = format!("[[emitter]]\nrate = 1\n{bad}\n");
        let e = load(&text).expect_err(bad);
        assert!(e.first().message.starts_with(message), "{bad}: {}", e.first().message);
    }
    let e = load("[simulation]\nparticle_budget = 0\n[[emitter]]\nrate = 1\n").expect_err("zero budget");
    assert_eq!(e.first().message, "a particle budget of 0 lets nothing be born");
}

#[test]
fn issue_18_copies_make_a_grid_of_emitters_and_props_that_layers_name_together() {
    let text = r#"
[[emitter]]
name = "chimney"
rate = 10
position = [1, 2, 3]
copies = { count = [4, 1, 3], spacing = [10, 0, -5] }

[[force]]
emitters = ["chimney"]
linear_drag = 0.5

[[prop]]
mesh = { file = "builtin:house" }
copies = { count = [2, 1, 1], spacing = [7, 0, 0] }
"#;
    let scene = load(text).unwrap_or_else(|e| panic!("{}", e.plain()));
    let sys = &scene.system;
    assert_eq!(sys.emitters.len(), 12);
    assert_eq!(sys.emitters[5].name, "chimney:5");
    // x fastest: copy 5 is x = 1, z = 1.
    assert_eq!(sys.emitters[5].transform.pose(0.0).translation, Vec3::new(11.0, 2.0, -2.0));
    assert!((0..12).all(|k| sys.forces[0].scope.contains(k)));
    assert_eq!(scene.props.len(), 2);
    assert_eq!(scene.props[1].pose(0.0).translation, Vec3::new(7.0, 0.0, 0.0));
    // One emitter named by copies is ambiguous; too many copies are refused.
    let attached = format!("{text}\n[[emitter]]\nname = \"spark\"\nrate = 1\nattach = \"chimney\"\n");
    assert_eq!(
        load(&attached).unwrap_err().first().message,
        "\"chimney\" names 12 copies, and the parent system is one emitter"
    );
    let huge = "[[emitter]]\nrate = 1\ncopies = { count = [1000, 1000, 1000], spacing = [1, 1, 1] }\n";
    assert_eq!(load(huge).unwrap_err().first().message, "copies would make more than 10000 tables");
    let zero = "[[emitter]]\nrate = 1\ncopies = { count = [0, 1, 1], spacing = [1, 1, 1] }\n";
    assert_eq!(load(zero).unwrap_err().first().message, "copies need a count of at least 1 along each axis");
}

#[test]
fn attached_emitters_refuse_frames_bounds_views_and_levels_of_detail() {
    let base =
        "[[emitter]]\nname = \"rocket\"\nrate = 1\n[[emitter]]\nname = \"trail\"\nrate = 1\nattach = \"rocket\"\n";
    for (extra, message) in [
        ("simulate = \"when_visible\"\n", "an attached emitter cannot have `simulate`"),
        ("lod = { distance = 5 }\n", "an attached emitter cannot have `lod`"),
        ("bounds = { min = [0, 0, 0], max = [1, 1, 1] }\n", "an attached emitter cannot have `bounds`"),
        ("[[force]]\nframe = \"trail\"\ngravity = [0, -1, 0]\n", "a force cannot act in an attached emitter's frame"),
        (
            "[[prop]]\nmesh = { file = \"builtin:cube\" }\nframe = \"trail\"\n",
            "an attached emitter has no frame of its own to ride in",
        ),
    ] {
        let e = load(&format!("{base}{extra}")).expect_err(extra);
        assert_eq!(e.first().message, message, "{extra}");
    }
}
