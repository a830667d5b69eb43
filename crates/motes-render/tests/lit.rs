//! Lit particles (issue 16): splats and sprites shaded as spheres by a directional light.

use motes::prelude::*;
use motes_render::*;

const N: u32 = 64;

fn frame(style: Style, light: Option<Light>) -> Image {
    let mut sys = ParticleSystem::new(Settings::default());
    sys.add_particle(NewParticle { size: 3.0, color: Vec4::new(1.0, 1.0, 1.0, 1.0), ..Default::default() });
    let s = RenderSettings {
        width: N,
        height: N,
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        style,
        light,
        ..Default::default()
    };
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    render(sys.particles(), &camera, 0.0, &s)
}

#[test]
fn issue_16_a_lit_splat_is_bright_toward_the_light_and_dim_away_from_it() {
    // Light from the upper right, facing the camera a little.
    let light = Light { direction: Vec3::new(1.0, 1.0, 0.5), ambient: 0.2 };
    for style in [Style::Splat, Style::Sprite] {
        let (plain, shaded) = (frame(style, None), frame(style, Some(light)));
        let at = |img: &Image, x: u32, y: u32| pixel(img, x, y).x;
        // Upper right (y down) against lower left, at the same distance from the centre.
        let (toward, away) = (at(&shaded, 42, 22), at(&shaded, 22, 42));
        assert!(toward > 2.0 * away, "{style:?}: {toward} {away}");
        // The side away from the light keeps its ambient share of the unlit colour.
        let ratio = away / at(&plain, 22, 42);
        assert!((ratio - 0.2).abs() < 0.06, "{style:?}: ambient share {ratio}");
        // Ambient 1 is the unlit particle.
        assert_eq!(frame(style, Some(Light { ambient: 1.0, ..light })).pixels, plain.pixels, "{style:?}");
    }
}
