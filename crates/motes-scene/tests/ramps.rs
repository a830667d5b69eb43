//! Over-life ramps with stops at ages (issue 23, the editor's movable stops): `[[t, value]]`
//! stops load at their ages, plain stops spread evenly, and mixed or unordered stops are errors
//! at the key's place.

fn emitter(extra: &str) -> String {
    format!("[[emitter]]\nrate = 10\n{extra}\n")
}

#[test]
fn issue_23_ramp_stops_at_ages_load_where_they_are_put() {
    let s = motes_scene::load_str(
        "t",
        &emitter("color_over_life = [[0, \"#ffffff\"], [0.2, \"#ff8800\"], [1, \"#33000000\"]]\nalpha_over_life = [[0, 0], [0.1, 1], [1, 0]]\nsize_over_life = [1, 2, 3]"),
        None,
    )
    .unwrap();
    let o = &s.system.emitters[0].over_life;
    let Some(motes::Curve::Keys(c)) = &o.color else { panic!() };
    assert_eq!(c.iter().map(|k| k.t).collect::<Vec<_>>(), [0.0, 0.2, 1.0]);
    let alpha = o.alpha.as_ref().unwrap();
    assert!((alpha.eval(0.05) - 0.5).abs() < 1e-6);
    assert!((alpha.eval(0.55) - 0.5).abs() < 1e-6);
    let Some(motes::Curve::Keys(z)) = &o.size else { panic!() };
    assert_eq!(z.iter().map(|k| k.t).collect::<Vec<_>>(), [0.0, 0.5, 1.0]);
}

#[test]
fn issue_23_mixed_or_unordered_ramp_stops_are_errors() {
    for (stops, says) in [
        ("alpha_over_life = [1, [0.5, 0.2], 0]", "mixes plain stops"),
        ("alpha_over_life = [[0, 1], [0.7, 0.5], [0.4, 0]]", "increasing"),
        ("alpha_over_life = [[0, 1], [1.5, 0]]", "from 0 to 1"),
        ("color_over_life = [[0, \"#fff\", 3]]", "ramp stop"),
    ] {
        let e = motes_scene::load_str("t.toml", &emitter(stops), None).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(says), "{stops}: {text}");
        assert!(text.contains("t.toml:3:"), "{stops}: located: {text}");
    }
}
