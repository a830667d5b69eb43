//! Glow and tone (issue 16): an emissive (HDR) particle blooms beyond its splat when `bloom` is
//! set and not otherwise; the filmic tone map rolls highlights off smoothly.

use motes::prelude::*;
use motes_render::*;

const W: u32 = 96;
const H: u32 = 64;

fn frame(bloom: Option<Bloom>) -> Image {
    let mut sys = ParticleSystem::new(Settings { capacity: 4, ..Default::default() });
    sys.add_particle(NewParticle { size: 0.2, color: Vec4::new(8.0, 6.0, 3.0, 1.0), ..Default::default() }).unwrap();
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let s = RenderSettings {
        width: W,
        height: H,
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        blend: Blend::Additive,
        bloom,
        ..Default::default()
    };
    render(sys.particles(), &camera, 0.0, &s)
}

/// The splat is 0.2 m wide in a 4 m view: about 5 px across. Twelve pixels from its centre the
/// frame is black without bloom and lit with it, less than near the splat; the glow is warm
/// like its source (red over blue).
#[test]
fn issue_16_an_emissive_particle_glows_beyond_its_splat() {
    let plain = frame(None);
    let glow = frame(Some(Bloom { threshold: 1.0, intensity: 0.8, radius: 0.1 }));
    let (cx, cy) = (W / 2, H / 2);
    let far = |img: &Image| pixel(img, cx + 12, cy);
    let near = |img: &Image| pixel(img, cx + 6, cy);
    assert_eq!(far(&plain).truncate(), Vec3::ZERO, "no light out there without bloom");
    let (f, n) = (far(&glow), near(&glow));
    assert!(f.x > 1e-3, "the glow reaches 12 px: {f}");
    assert!(n.x > f.x, "and falls off: {n} vs {f}");
    assert!(f.x > f.z, "warm, like its source: {f}");
}

/// The filmic curve: 0 at 0, rising, about 0.8 at 1, below 1 however bright.
#[test]
fn issue_16_the_filmic_tone_map_rolls_off_highlights() {
    let t = ToneMap::Filmic { exposure: 1.0 };
    let at = |x: f32| t.map(Vec3::splat(x)).x;
    assert_eq!(at(0.0), 0.0);
    let xs = [0.01, 0.1, 0.5, 1.0, 2.0, 8.0, 100.0];
    assert!(xs.windows(2).all(|w| at(w[0]) < at(w[1])), "monotonic");
    assert!((at(1.0) - 0.80).abs() < 0.02, "{}", at(1.0));
    assert!(at(100.0) < 1.04 && at(100.0) > 0.99, "{}", at(100.0));
}
