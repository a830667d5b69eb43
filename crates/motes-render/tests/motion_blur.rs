//! Motion blur (issue 16): a moving splat is smeared back along its velocity over the shutter,
//! its light conserved; a particle at rest is unchanged.

use motes::prelude::*;
use motes_render::*;

const W: u32 = 128;
const H: u32 = 64;

fn frame(velocity: Vec3, shutter: f32) -> Image {
    let mut sys = ParticleSystem::new(Settings::default());
    sys.add_particle(NewParticle { velocity, size: 0.25, color: Vec4::new(1.0, 1.0, 1.0, 1.0), ..Default::default() });
    let s = RenderSettings {
        width: W,
        height: H,
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        blend: Blend::Additive,
        motion_blur: shutter,
        ..Default::default()
    };
    // 4 m tall over 64 px: 16 px per metre.
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    render(sys.particles(), &camera, 0.0, &s)
}

fn light(img: &Image) -> f32 {
    img.pixels.iter().map(|p| p.x).sum()
}

/// The lit columns of the image's middle row.
fn extent(img: &Image) -> (u32, u32) {
    let lit: Vec<u32> = (0..W).filter(|&x| pixel(img, x, H / 2).x > 1e-4).collect();
    (*lit.first().unwrap(), *lit.last().unwrap())
}

#[test]
fn issue_16_motion_blur_smears_a_moving_splat_over_the_shutter_and_keeps_its_light() {
    let sharp = frame(Vec3::new(20.0, 0.0, 0.0), 0.0);
    let blurred = frame(Vec3::new(20.0, 0.0, 0.0), 0.05);
    // 20 m/s × 0.05 s = 1 m = 16 px, behind the particle (to the left).
    let (a, b) = (extent(&sharp), extent(&blurred));
    assert!((b.1 as i32 - a.1 as i32).abs() <= 1, "the head stays where the particle is: {a:?} {b:?}");
    let grown = (a.0 as i32 - b.0 as i32) as f32;
    assert!((grown - 16.0).abs() <= 1.5, "the streak is 16 px longer, found {grown}");
    // The light is spread, not added: the same total within 5 %, and a fainter peak.
    let (l0, l1) = (light(&sharp), light(&blurred));
    assert!((l1 / l0 - 1.0).abs() < 0.05, "{l0} {l1}");
    let peak = |img: &Image| img.pixels.iter().map(|p| p.x).fold(0.0, f32::max);
    assert!(peak(&blurred) < 0.5 * peak(&sharp));
    // At rest, motion blur changes nothing.
    assert_eq!(frame(Vec3::ZERO, 0.05).pixels, frame(Vec3::ZERO, 0.0).pixels);
}
