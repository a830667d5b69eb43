//! Layers through the `motes` binary (issue 14): `[[layer]]` tables and built-in textures as a
//! user reaches them, `motes render` on a scene file.

mod common;
use common::{motes, temp_dir};

/// The scene checker's list of built-in textures is the renderer's.
#[test]
fn issue_14_the_checker_knows_the_renderers_builtin_textures() {
    assert_eq!(motes_scene::BUILTIN_TEXTURES, motes_render::Texture::BUILTIN);
}

/// `motes render` draws the campfire's two layers their own ways: the additive spark streaks
/// (warm, bright) over the alpha puff-sprite smoke (grey), and the same file with its
/// `[[layer]]` tables taken out draws another picture (every particle a plain splat).
#[test]
fn issue_14_render_draws_each_layer_its_own_way() {
    let d = temp_dir("layers");
    let text = motes_scene::builtin("campfire").unwrap();
    let plain: String = text.split("[[layer]]").next().unwrap().to_string() + &text[text.find("[render]").unwrap()..];
    std::fs::write(d.join("campfire.toml"), text).unwrap();
    std::fs::write(d.join("plain.toml"), plain).unwrap();
    let render = |name: &str| {
        let out = d.join(format!("{name}.png"));
        let scene = d.join(format!("{name}.toml"));
        let run = motes(&[
            "render",
            scene.to_str().unwrap(),
            "--time",
            "3",
            "--size",
            "160x90",
            "-q",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let (w, h, rgba) = motes_render::decode_png(&std::fs::read(out).unwrap()).unwrap();
        assert_eq!((w, h), (160, 90));
        rgba
    };
    let (layered, plain) = (render("campfire"), render("plain"));
    let pixels = |img: &[u8]| img.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>();
    let warm = pixels(&layered).iter().filter(|p| p[0] > 150 && u16::from(p[0]) > u16::from(p[2]) + 60).count();
    let grey =
        pixels(&layered).iter().filter(|p| p[0] > 40 && p[0].abs_diff(p[1]) < 12 && p[1].abs_diff(p[2]) < 16).count();
    assert!(warm > 10, "spark streaks drawn: {warm} warm pixels");
    assert!(grey > 500, "smoke puffs drawn: {grey} grey pixels");
    let (mean, _) = motes_render::difference(&layered, &plain);
    assert!(mean > 1.0, "the layers change the picture: mean difference {mean}");
}
