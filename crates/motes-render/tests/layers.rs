//! Render layers (issue 14): each emitter's particles in their layer's style, blend and
//! texture, every layer merged into one back-to-front order.

use motes::prelude::*;
use motes_render::*;

const W: u32 = 64;
const H: u32 = 48;

fn camera() -> Camera {
    Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    }
}

fn store(ps: &[NewParticle]) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { capacity: 16, ..Default::default() });
    for p in ps {
        sys.add_particle(*p).unwrap();
    }
    sys
}

fn settings(layers: Vec<Layer>) -> RenderSettings {
    RenderSettings { width: W, height: H, background: Vec4::new(0.0, 0.0, 0.0, 1.0), layers, ..Default::default() }
}

fn centre(img: &Image) -> Vec4 {
    pixel(img, W / 2, H / 2)
}

/// An opaque red splat (tag 0, the settings' alpha blend) and a green one (tag 1, an additive
/// layer) on the same spot: whichever is nearer is drawn last. Red in front covers the green;
/// green in front adds its light to the red. The same two as plain alpha splats are only ever
/// the nearer one's colour.
#[test]
fn issue_14_alpha_and_additive_layers_merge_in_one_depth_order() {
    let red = |z: f32| NewParticle {
        position: Vec3::new(0.0, 0.0, z),
        color: Vec4::new(1.0, 0.0, 0.0, 1.0),
        size: 1.0,
        tag: 0,
        ..Default::default()
    };
    let green = |z: f32| NewParticle { color: Vec4::new(0.0, 1.0, 0.0, 1.0), tag: 1, ..red(z) };
    let additive = Layer {
        scope: Scope::of([1]).unwrap(),
        style: Style::Splat,
        blend: Blend::Additive,
        size_scale: 1.0,
        texture: None,
        color_blend: 1.0,
        falloff: SplatFalloff::default(),
        soft: 0.0,
        flipbook: None,
        transmit: Vec3::ZERO,
    };
    let s = settings(vec![additive]);
    // Red nearer (z = 1 is nearer the eye at z = 5): red covers.
    let img = render(store(&[green(0.0), red(1.0)]).particles(), &camera(), 0.0, &s);
    let c = centre(&img);
    assert!(c.x > 0.95 && c.y < 0.05, "red in front covers the green: {c}");
    // Green nearer and additive: red below, green added on top.
    let img = render(store(&[red(0.0), green(1.0)]).particles(), &camera(), 0.0, &s);
    let c = centre(&img);
    assert!(c.x > 0.95 && c.y > 0.95, "the additive green adds to the red behind it: {c}");
    // Without the layer both are alpha: the nearer green simply covers the red.
    let img = render(store(&[red(0.0), green(1.0)]).particles(), &camera(), 0.0, &settings(vec![]));
    let c = centre(&img);
    assert!(c.x < 0.05 && c.y > 0.95, "plain alpha: the nearer green covers: {c}");
}

/// A layer's style and size are its own: the same particle covers a 1-pixel point in a points
/// layer, a disc in the settings' splats, and a bigger disc with the layer's size scale; a
/// sprite layer's built-in texture shapes it.
#[test]
fn issue_14_layers_draw_their_particles_in_their_own_style() {
    let p = |tag: u32| NewParticle { position: Vec3::ZERO, color: Vec4::ONE, size: 1.0, tag, ..Default::default() };
    let lit = |img: &Image| img.pixels.iter().filter(|c| c.x > 0.01).count();
    let layer = |style: Style, size_scale: f32, texture: Option<Texture>| Layer {
        scope: Scope::of([1]).unwrap(),
        style,
        blend: Blend::Alpha,
        size_scale,
        texture: texture.map(std::sync::Arc::new),
        color_blend: 1.0,
        falloff: SplatFalloff::default(),
        soft: 0.0,
        flipbook: None,
        transmit: Vec3::ZERO,
    };
    let base = lit(&render(store(&[p(1)]).particles(), &camera(), 0.0, &settings(vec![])));
    let point = lit(&render(
        store(&[p(1)]).particles(),
        &camera(),
        0.0,
        &settings(vec![layer(Style::Point { pixels: 1.0 }, 1.0, None)]),
    ));
    let big = lit(&render(store(&[p(1)]).particles(), &camera(), 0.0, &settings(vec![layer(Style::Splat, 2.0, None)])));
    // A particle of another tag keeps the settings' look.
    let other = lit(&render(
        store(&[p(0)]).particles(),
        &camera(),
        0.0,
        &settings(vec![layer(Style::Point { pixels: 1.0 }, 1.0, None)]),
    ));
    assert!(point <= 4, "a one-pixel point: {point} pixels lit");
    assert!(base > 50, "a splat 12 pixels across: {base} lit");
    assert!(big > 3 * base, "twice the size: {big} against {base}");
    assert_eq!(other, base, "outside the layer's scope, the settings' style");
    let puff = Texture::builtin("puff").expect("a built-in texture");
    let sprite =
        render(store(&[p(1)]).particles(), &camera(), 0.0, &settings(vec![layer(Style::Sprite, 1.0, Some(puff))]));
    // The puff is soft: bright in the middle, dim towards the corners of the square.
    let (mid, edge) = (centre(&sprite).x, pixel(&sprite, W / 2 + 5, H / 2 + 5).x);
    assert!(mid > 0.2 && edge < 0.5 * mid, "a soft puff: centre {mid}, near the corner {edge}");
    assert!(Texture::BUILTIN.iter().all(|n| Texture::builtin(n).is_some()));
    assert!(Texture::builtin("nonesuch").is_none());
}

/// Xcode's colour blend factor: 0 draws the texture's own colours, 1 multiplies by the
/// particle's colour, between them a mix; the alpha fades it either way.
#[test]
fn issue_18_the_colour_blend_factor_mixes_the_texture_with_the_particle_colour() {
    let mut sys = ParticleSystem::new(Settings::default());
    sys.add_particle(NewParticle {
        position: Vec3::ZERO,
        color: Vec4::new(1.0, 0.0, 0.0, 1.0),
        size: 2.0,
        ..Default::default()
    });
    let white = Texture::builtin("puff").unwrap();
    let centre = |f: f32| {
        let s = RenderSettings {
            width: 64,
            height: 64,
            style: Style::Sprite,
            texture: Some(std::sync::Arc::new(white.clone())),
            color_blend: f,
            background: Vec4::new(0.0, 0.0, 0.0, 1.0),
            ..Default::default()
        };
        let img = render(sys.particles(), &camera(), 0.0, &s);
        img.pixels[(32 * 64 + 32) as usize]
    };
    let (texture, half, tinted) = (centre(0.0), centre(0.5), centre(1.0));
    // The puff is white: at 0 its centre is grey-white, at 1 red, at 0.5 between.
    assert!(texture.x > 0.1 && (texture.y - texture.x).abs() < 1e-4, "{texture}");
    assert!(tinted.x > 0.1 && tinted.y < 1e-4, "{tinted}");
    assert!((half.y - 0.5 * texture.y).abs() < 1e-3 && (half.x - texture.x).abs() < 1e-3, "{half}");
}

/// With `[render]`'s blend opaque and a layer beside it, the particles in no layer are still
/// drawn opaque (their own colour, not blended over what is behind), the layer's as it says.
#[test]
fn opaque_settings_stay_opaque_beside_layers() {
    let mut sys = ParticleSystem::new(Settings::default());
    let half = Vec4::new(1.0, 0.0, 0.0, 0.5);
    sys.add_particle(NewParticle {
        position: Vec3::new(-1.0, 0.0, 0.0),
        size: 0.8,
        color: half,
        tag: 0,
        ..Default::default()
    })
    .unwrap();
    sys.add_particle(NewParticle {
        position: Vec3::new(1.0, 0.0, 0.0),
        size: 0.8,
        color: half,
        tag: 1,
        ..Default::default()
    })
    .unwrap();
    let camera = Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let layer = Layer {
        scope: motes::Scope::of([1]).unwrap(),
        style: Style::Splat,
        blend: Blend::Alpha,
        size_scale: 1.0,
        texture: None,
        color_blend: 1.0,
        falloff: SplatFalloff::Hard,
        soft: 0.0,
        flipbook: None,
        transmit: Vec3::ZERO,
    };
    let s = RenderSettings {
        width: 96,
        height: 64,
        background: Vec4::ONE,
        blend: Blend::Opaque,
        falloff: SplatFalloff::Hard,
        layers: vec![layer],
        ..Default::default()
    };
    let img = render(sys.particles(), &camera, 0.0, &s);
    let at = |x: f32| pixel(&img, (96.0 * (0.5 + x / 6.0)) as u32, 32).truncate();
    assert_eq!(at(-1.0), Vec3::new(1.0, 0.0, 0.0), "opaque: the colour itself");
    assert_eq!(at(1.0), Vec3::new(1.0, 0.5, 0.5), "the alpha layer over white");
}
