//! Flipbooks (issue 16): a sprite sheet's frame chosen by normalised age (cross-faded), by a
//! rate, or at random per particle; and the built-in sheets.

use motes::prelude::*;
use motes_render::*;

/// A 2 × 2 sheet of solid frames: red, green, blue, white (each 4 × 4 texels).
fn sheet() -> Texture {
    let colours =
        [Vec4::new(1.0, 0.0, 0.0, 1.0), Vec4::new(0.0, 1.0, 0.0, 1.0), Vec4::new(0.0, 0.0, 1.0, 1.0), Vec4::ONE];
    let texels = (0..64).map(|i| colours[((i / 8) / 4) * 2 + (i % 8) / 4]).collect();
    Texture { width: 8, height: 8, texels }
}

fn centre(by: FlipBy, t: f32, particle: NewParticle) -> Vec4 {
    let mut sys = ParticleSystem::new(Settings::default());
    sys.add_particle(particle);
    let s = RenderSettings {
        width: 32,
        height: 32,
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        style: Style::Sprite,
        texture: Some(std::sync::Arc::new(sheet())),
        flipbook: Some(Flipbook { rows: 2, cols: 2, by, blend: true }),
        ..Default::default()
    };
    let camera = Camera {
        projection: Projection::Orthographic { height: 2.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let img = render(sys.particles(), &camera, t, &s);
    pixel(&img, 16, 16)
}

fn near(a: Vec4, b: Vec4) -> bool {
    (a - b).abs().max_element() < 0.02
}

#[test]
fn issue_16_a_flipbook_at_three_ages() {
    let p = NewParticle { size: 1.5, lifetime: 3.0, ..Default::default() };
    // Birth: the first frame; half way: frames 1 and 2 cross-faded; death: the last.
    let (a, b, c) = (centre(FlipBy::Age, 0.0, p), centre(FlipBy::Age, 1.5, p), centre(FlipBy::Age, 3.0, p));
    assert!(near(a, Vec4::new(1.0, 0.0, 0.0, 1.0)), "{a}");
    assert!(near(b, Vec4::new(0.0, 0.5, 0.5, 1.0)), "{b}");
    assert!(near(c, Vec4::ONE), "{c}");
    // An immortal particle shows the first frame.
    let forever = NewParticle { lifetime: f32::INFINITY, ..p };
    assert!(near(centre(FlipBy::Age, 2.0, forever), Vec4::new(1.0, 0.0, 0.0, 1.0)));
}

#[test]
fn issue_16_a_flipbook_by_rate_loops_and_by_random_holds_one_frame() {
    let p = NewParticle { size: 1.5, lifetime: 100.0, ..Default::default() };
    // 2 frames per second: at 0.25 s half way from red to green; at 2.25 s the same (4 frames).
    let (a, b) = (centre(FlipBy::Rate(2.0), 0.25, p), centre(FlipBy::Rate(2.0), 2.25, p));
    assert!(near(a, Vec4::new(0.5, 0.5, 0.0, 1.0)), "{a}");
    assert!(near(a, b), "{a} {b}");
    // Random: one frame for the whole life, and over many particles every frame is used.
    let f = Flipbook { rows: 2, cols: 2, by: FlipBy::Random, blend: true };
    assert_eq!(f.position(0.0, 5.0, 17), f.position(4.0, 5.0, 17));
    let mut seen = [0u32; 4];
    for id in 0..400 {
        let k = f.position(0.0, 1.0, id);
        assert_eq!(k.fract(), 0.0);
        seen[k as usize] += 1;
    }
    assert!(seen.iter().all(|&n| n > 60), "{seen:?}");
}

#[test]
fn issue_16_the_built_in_sheets_are_4_by_4_frames_that_change() {
    for name in ["smoke-sheet", "flame-sheet"] {
        let t = Texture::builtin(name).unwrap();
        assert_eq!(Texture::builtin_sheet(name), Some((4, 4)));
        assert_eq!((t.width, t.height), (256, 256));
        // The frames differ: the first and the last frame are not the same picture.
        let texel = |fx: u32, fy: u32, i: u32| t.texels[((fy * 64 + i / 64) * 256 + fx * 64 + i % 64) as usize].w;
        let covered: f32 = (0..64 * 64).map(|i| texel(0, 0, i)).sum();
        let change: f32 = (0..64 * 64).map(|i| (texel(0, 0, i) - texel(3, 3, i)).abs()).sum::<f32>() / 4096.0;
        assert!(covered > 10.0 && change > 0.02, "{name}: covered {covered}, change {change}");
    }
}
