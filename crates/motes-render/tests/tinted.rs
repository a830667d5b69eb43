//! Coloured transparency of alpha-blended particles (issue 16): a particle passes `transmit`
//! of each channel of the light behind it where it is opaque, so an opaque black disc over
//! white shows the transmit colour, and plain alpha (black transmit) is unchanged, bit for bit.

use motes::prelude::*;
use motes_render::*;

fn frame(color: Vec4, transmit: Vec3) -> Image {
    let mut sys = ParticleSystem::new(Settings::default());
    sys.add_particle(NewParticle { size: 2.0, color, ..Default::default() }).unwrap();
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let s = RenderSettings {
        width: 64,
        height: 64,
        background: Vec4::ONE,
        falloff: SplatFalloff::Hard,
        transmit,
        ..Default::default()
    };
    render(sys.particles(), &camera, 0.0, &s)
}

#[test]
fn issue_16_an_opaque_tinted_disc_passes_its_transmit_colour() {
    let img = frame(Vec4::new(0.0, 0.0, 0.0, 1.0), Vec3::new(1.0, 0.5, 0.0));
    let c = pixel(&img, 32, 32);
    assert!((c.truncate() - Vec3::new(1.0, 0.5, 0.0)).abs().max_element() < 1e-6, "{c}");
    // Half alpha: half the light is held back per channel, times (1 − transmit).
    let half = pixel(&frame(Vec4::new(0.0, 0.0, 0.0, 0.5), Vec3::new(1.0, 0.5, 0.0)), 32, 32);
    assert!((half.truncate() - Vec3::new(1.0, 0.75, 0.5)).abs().max_element() < 1e-6, "{half}");
    assert_eq!(pixel(&img, 1, 1), Vec4::ONE, "the background beside it");
}

#[test]
fn issue_16_black_transmit_is_plain_alpha_and_a_faint_tint_is_near_it() {
    let color = Vec4::new(0.3, 0.6, 0.9, 0.7);
    let plain = pixel(&frame(color, Vec3::ZERO), 32, 32);
    assert_eq!(plain, Vec4::new(0.3 * 0.7 + 0.3, 0.6 * 0.7 + 0.3, 0.9 * 0.7 + 0.3, 1.0));
    // A faint tint takes the tinted loop and lands within its share of plain alpha.
    let faint = pixel(&frame(color, Vec3::splat(1e-3)), 32, 32);
    let diff = (faint - plain).abs().max_element();
    assert!(diff > 0.0 && diff < 1e-3, "{diff}");
}

/// A layer's own transmit beside `[render]`'s: particles of the layer pass its colour, the
/// others `[render]`'s; an additive layer ignores transmit (added light hides nothing).
#[test]
fn issue_16_layers_have_their_own_transmit_and_additive_ignores_it() {
    let mut sys = ParticleSystem::new(Settings::default());
    let black = Vec4::new(0.0, 0.0, 0.0, 1.0);
    for (x, tag) in [(-1.2, 0u32), (0.0, 1), (1.2, 2)] {
        sys.add_particle(NewParticle {
            position: Vec3::new(x, 0.0, 0.0),
            size: 0.8,
            color: black,
            tag,
            ..Default::default()
        })
        .unwrap();
    }
    let layer = |tag: u32, blend: Blend, transmit: Vec3| Layer {
        scope: motes::Scope::of([tag]).unwrap(),
        style: Style::Splat,
        blend,
        size_scale: 1.0,
        texture: None,
        color_blend: 1.0,
        falloff: SplatFalloff::Hard,
        soft: 0.0,
        flipbook: None,
        transmit,
    };
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let s = RenderSettings {
        width: 96,
        height: 64,
        background: Vec4::ONE,
        falloff: SplatFalloff::Hard,
        transmit: Vec3::new(0.0, 0.0, 1.0),
        layers: vec![
            layer(0, Blend::Alpha, Vec3::new(1.0, 0.0, 0.0)),
            layer(2, Blend::Additive, Vec3::new(0.0, 1.0, 0.0)),
        ],
        ..Default::default()
    };
    let img = render(sys.particles(), &camera, 0.0, &s);
    let at = |x: f32| pixel(&img, (96.0 * (0.5 + x / 6.0)) as u32, 32).truncate();
    assert_eq!(at(-1.2), Vec3::new(1.0, 0.0, 0.0), "the layer's transmit");
    assert_eq!(at(0.0), Vec3::new(0.0, 0.0, 1.0), "[render]'s, for a particle in no layer");
    assert_eq!(at(1.2), Vec3::ONE, "an additive black particle adds nothing");
}
