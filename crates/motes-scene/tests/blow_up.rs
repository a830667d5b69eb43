//! A blow-up names what grew (issue 15): stiff explicit springs are reported as the forces
//! between particles, with the network described, not as "forces too strong".

#[test]
fn issue_15_a_spring_blow_up_names_the_spring_network() {
    let text = r#"
[simulation]
dt = 0.01
duration = 5
[[interaction]]
springs = { rope = { start = [0, 1, 0], end = [1, 1, 0], points = 10 }, stiffness = 100000, mass = 0.01 }
[[force]]
gravity = [0, -9.81, 0]
"#;
    let mut sys = motes_scene::load_str("stiff.toml", text, None).unwrap().system;
    let err = (0..500).find_map(|_| sys.step().err()).expect("stiff explicit springs blow up");
    assert!(err.cause.contains("forces between particles") && err.cause.contains("spring network"), "{}", err.cause);
    assert!(err.cause.contains("implicit = true"), "{}", err.cause);
}
