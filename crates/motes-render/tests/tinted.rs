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
fn issue_16_black_transmit_is_plain_alpha_bit_for_bit() {
    let color = Vec4::new(0.3, 0.6, 0.9, 0.7);
    let (a, b) = (frame(color, Vec3::ZERO), frame(color, Vec3::splat(1e-30)));
    assert_eq!(pixel(&a, 32, 32), Vec4::new(0.3 * 0.7 + 0.3, 0.6 * 0.7 + 0.3, 0.9 * 0.7 + 0.3, 1.0));
    let diff = (pixel(&a, 32, 32) - pixel(&b, 32, 32)).abs().max_element();
    assert!(diff < 1e-6, "{diff}");
}
