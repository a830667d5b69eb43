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
