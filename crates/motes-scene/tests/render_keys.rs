//! `[render]` and `[[layer]]` keys of issue 16's soft sprites: `falloff` and `soft`, checked,
//! with a layer taking `[render]`'s unless it sets its own.

#[test]
fn issue_16_falloff_and_soft_load_and_layers_inherit_them() {
    let text = "[[emitter]]\nname = \"smoke\"\nrate = 1\n\n[[emitter]]\nname = \"sparks\"\nrate = 1\n\n[render]\nfalloff = \"gaussian\"\nsoft = 0.3\n\n[[layer]]\nemitters = [\"sparks\"]\nfalloff = \"hard\"\n\n[[layer]]\nemitters = [\"smoke\"]\nsoft = 0\n";
    let s = motes_scene::load_str("t.toml", text, None).unwrap();
    let r = &s.render;
    assert_eq!((r.falloff, r.soft), (motes_scene::SplatFalloff::Gaussian, 0.3));
    assert_eq!((r.layers[0].falloff, r.layers[0].soft), (motes_scene::SplatFalloff::Hard, 0.3));
    assert_eq!((r.layers[1].falloff, r.layers[1].soft), (motes_scene::SplatFalloff::Gaussian, 0.0));
}

#[test]
fn issue_16_a_misspelt_falloff_or_a_negative_soft_depth_is_an_error_at_its_place() {
    let err = motes_scene::load_str("t.toml", "[render]\nfalloff = \"gausian\"\n", None).unwrap_err();
    let e = err.to_string();
    assert!(e.contains("t.toml:2:") && e.contains("unknown falloff"), "{e}");
    let help = err.findings[0].help.clone().unwrap_or_default();
    assert!(help.contains("did you mean \"gaussian\""), "{help}");
    let e = motes_scene::load_str("t.toml", "[render]\nsoft = -1\n", None).unwrap_err().to_string();
    assert!(e.contains("t.toml:2:") && e.contains("soft must not be negative"), "{e}");
}

#[test]
fn issue_16_flipbooks_load_and_wrong_ones_are_errors_at_their_place() {
    let text = "[[emitter]]\nname = \"smoke\"\nrate = 1\n\n[render]\nstyle = \"sprites\"\ntexture = \"builtin:smoke-sheet\"\nflipbook = { rows = 4, cols = 4, by = \"rate\", fps = 12 }\n\n[[layer]]\nemitters = [\"smoke\"]\nflipbook = { rows = 2, cols = 3, by = \"random\", blend = false }\n";
    let s = motes_scene::load_str("t.toml", text, None).unwrap();
    let f = s.render.flipbook.unwrap();
    assert_eq!((f.rows, f.cols, f.by, f.blend), (4, 4, motes_scene::FlipByConfig::Rate(12.0), true));
    let l = s.render.layers[0].flipbook.unwrap();
    assert_eq!((l.rows, l.cols, l.by, l.blend), (2, 3, motes_scene::FlipByConfig::Random, false));
    for (bad, says) in [
        ("flipbook = { rows = 0 }", "1 to 64 rows"),
        ("flipbook = { by = \"rate\" }", "needs its fps"),
        ("flipbook = { fps = 3 }", "fps is for a flipbook by rate"),
        ("flipbook = { by = \"time\" }", "unknown flipbook order"),
    ] {
        let e = motes_scene::load_str("t.toml", &format!("[render]\n{bad}\n"), None).unwrap_err().to_string();
        assert!(e.contains("t.toml:2:") && e.contains(says), "{bad}: {e}");
    }
}

#[test]
fn issue_16_motion_blur_loads_and_a_negative_shutter_is_an_error() {
    let s = motes_scene::load_str("t.toml", "[render]\nmotion_blur = 0.02\n", None).unwrap();
    assert_eq!(s.render.motion_blur, 0.02);
    let e = motes_scene::load_str("t.toml", "[render]\nmotion_blur = -1\n", None).unwrap_err().to_string();
    assert!(e.contains("t.toml:2:") && e.contains("motion_blur must not be negative"), "{e}");
}

#[test]
fn issue_16_a_light_loads_normalised_and_a_zero_or_too_bright_one_is_an_error() {
    let s =
        motes_scene::load_str("t.toml", "[render]\nlight = { direction = [0, 2, 0], ambient = 0.5 }\n", None).unwrap();
    let l = s.render.light.unwrap();
    assert_eq!((l.direction, l.ambient), (glam::Vec3::Y, 0.5));
    for (bad, says) in
        [("light = { direction = [0, 0, 0] }", "the light direction is zero"), ("light = { ambient = 2 }", "at most 1")]
    {
        let e = motes_scene::load_str("t.toml", &format!("[render]\n{bad}\n"), None).unwrap_err().to_string();
        assert!(e.contains("t.toml:2:") && e.contains(says), "{bad}: {e}");
    }
}

#[test]
fn issue_16_a_volume_table_loads_every_key() {
    let text = "[render]\nstyle = \"volume\"\nvolume = { light = \"blackbody\", resolution = 64, absorption = 2.5, emission = 1.5, hot = 2400, cold = 900, smoke = \"#000000\", step = 0.5, transmit = \"#ffffff\" }\n";
    let v = motes_scene::load_str("t.toml", text, None).unwrap().render.volume;
    assert_eq!((v.resolution, v.absorption, v.emission, v.step), (64, 2.5, 1.5, 0.5));
    assert_eq!(v.blackbody, Some((2400.0, 900.0, motes::prelude::Vec3::ZERO)));
    assert_eq!(v.transmit, motes::prelude::Vec3::ONE);
    let plain = motes_scene::load_str("t.toml", "[render]\nstyle = \"volume\"\n", None).unwrap().render.volume;
    assert_eq!((plain.blackbody, plain.resolution), (None, 128));
}

#[test]
fn issue_16_transmit_loads_for_render_and_layers_and_is_checked() {
    let text = "[[emitter]]\nname = \"glass\"\nrate = 1\n\n[[emitter]]\nname = \"smoke\"\nrate = 1\n\n[render]\ntransmit = [1, 0.5, 0, 1]\n\n[[layer]]\nemitters = [\"smoke\"]\ntransmit = [0, 0, 0, 1]\n\n[[layer]]\nemitters = [\"glass\"]\n";
    let r = motes_scene::load_str("t.toml", text, None).unwrap().render;
    let v = motes::prelude::Vec3::new(1.0, 0.5, 0.0);
    assert_eq!((r.transmit, r.layers[0].transmit, r.layers[1].transmit), (v, motes::prelude::Vec3::ZERO, v));
    let e = motes_scene::load_str("t.toml", "[render]\ntransmit = [2, 0, 0, 1]\n", None).unwrap_err().to_string();
    assert!(e.contains("t.toml:2:") && e.contains("transmit is a share of each channel"), "{e}");
}
