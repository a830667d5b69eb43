//! Volumes (issue 16): particles splatted into a grid and ray marched. Beer–Lambert through a
//! puff of smoke, props ending the rays, black-body light cooling into smoke with no line at a
//! height, layers mixing a volume with splats, and the same bits whatever the thread count.

use motes::prelude::*;
use motes_render::*;

const W: u32 = 96;
const H: u32 = 96;

fn camera() -> Camera {
    Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 6.0),
        target: Vec3::ZERO,
        ..Default::default()
    }
}

fn store(particles: &[NewParticle]) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { capacity: 100_000, ..Default::default() });
    for p in particles {
        sys.add_particle(*p).unwrap();
    }
    sys
}

fn volume(light: VolumeLight, absorption: f32) -> RenderSettings {
    RenderSettings {
        width: W,
        height: H,
        background: Vec4::new(1.0, 1.0, 1.0, 1.0),
        style: Style::Volume,
        volume: Volume { absorption, resolution: 128, light, ..Volume::default() },
        ..Default::default()
    }
}

/// A black puff of smoke, alpha a and absorption k, in front of a white background: the light
/// through its centre is e^(−k·a) (the optical depth through a lone particle is k·a), and
/// beside it the background is untouched.
#[test]
fn issue_16_light_through_a_puff_falls_as_beer_lambert_says() {
    for (a, k) in [(0.5, 1.0), (0.8, 3.0), (0.3, 6.0)] {
        let sys = store(&[NewParticle { size: 2.0, color: Vec4::new(0.0, 0.0, 0.0, a), ..Default::default() }]);
        let img = render(sys.particles(), &camera(), 0.0, &volume(VolumeLight::Color, k));
        let centre = pixel(&img, W / 2, H / 2).x;
        let want = (-k * a).exp();
        assert!((centre - want).abs() < 0.02 * want.max(0.1), "a {a}, k {k}: {centre} against {want}");
        assert!((pixel(&img, 2, 2).x - 1.0).abs() < 1e-6, "the corner is background");
    }
}

/// Glowing gas without absorption adds its colour times alpha through its centre, as an
/// additive splat of the same alpha shows at its centre.
#[test]
fn issue_16_an_emissive_puff_adds_its_colour_times_alpha() {
    let color = Vec4::new(2.0, 1.0, 0.5, 0.4);
    let sys = store(&[NewParticle { size: 2.0, color, ..Default::default() }]);
    let s = RenderSettings { background: Vec4::new(0.0, 0.0, 0.0, 1.0), ..volume(VolumeLight::Color, 0.0) };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    let centre = pixel(&img, W / 2, H / 2).truncate();
    let want = color.truncate() * color.w;
    assert!((centre - want).abs().max_element() < 0.02, "{centre} against {want}");
}

/// An opaque prop ends the rays: a wall through the middle of the puff (facing the camera)
/// lets half the smoke's depth be seen in front of it, and none behind; in an orthographic and
/// in a perspective view (whose rays start on the near plane).
#[test]
fn issue_16_props_end_the_rays_at_their_depth() {
    let wall = Prop::new(
        Mesh::sphere(50.0, 64, 64).transformed(Mat4::from_translation(Vec3::new(0.0, 0.0, -50.0))),
        Vec4::new(1.0, 1.0, 1.0, 1.0),
    );
    let (a, k) = (0.9, 2.0);
    let sys = store(&[NewParticle { size: 2.0, color: Vec4::new(0.0, 0.0, 0.0, a), ..Default::default() }]);
    let s = volume(VolumeLight::Color, k);
    let perspective = Camera { projection: Projection::Perspective { fov_y_deg: 40.0 }, near: 0.5, ..camera() };
    for cam in [camera(), perspective] {
        let mut r = Renderer::default();
        let _ = r.draw_with_props(sys.particles(), &[], &cam, 0.0, &s);
        let whole = pixel(&r.image, W / 2, H / 2).x;
        let _ = r.draw_with_props(sys.particles(), std::slice::from_ref(&wall), &cam, 0.0, &s);
        let half = pixel(&r.image, W / 2, H / 2).x;
        let lit_wall = {
            let empty = store(&[]);
            let mut r = Renderer::default();
            let _ = r.draw_with_props(empty.particles(), std::slice::from_ref(&wall), &cam, 0.0, &s);
            pixel(&r.image, W / 2, H / 2).x
        };
        // Half the optical depth is in front of the wall: transmittance e^(−k·a/2) of the wall.
        let want = lit_wall * (-0.5 * k * a).exp();
        assert!((whole - (-k * a).exp()).abs() < 0.02, "{:?}: {whole}", cam.projection);
        assert!((half - want).abs() < 0.03 * want, "{:?}: {half} against {want}", cam.projection);
    }
}

/// A column of fire particles, hot at the bottom (young) and cooling upward (old), under
/// black-body light: glowing orange-yellow at the bottom, dark smoke at the top dimming the
/// light behind it, and in between no step from one row to the next larger than a twentieth
/// of the whole change (the splat renderer's smoke line would be one step).
#[test]
fn issue_16_black_body_fire_cools_into_smoke_without_a_line() {
    let mut ps = Vec::new();
    let mut rng = motes::rng::Stream::new(3, 4);
    let now = 10.0;
    for _ in 0..6000 {
        let y = -1.6 + 3.2 * rng.unit();
        let p = Vec3::new(0.5 * (rng.unit() - 0.5), y, 0.5 * (rng.unit() - 0.5));
        let age = (y + 1.6) / 3.2;
        ps.push(NewParticle {
            position: p,
            color: Vec4::new(1.0, 1.0, 1.0, 0.1),
            size: 0.4,
            birth: now - age,
            lifetime: 1.0,
            ..Default::default()
        });
    }
    let sys = store(&ps);
    let s = RenderSettings {
        background: Vec4::new(0.4, 0.4, 0.4, 1.0),
        ..volume(VolumeLight::Blackbody { hot: 2000.0, cold: 600.0, smoke: Vec3::splat(0.02) }, 2.0)
    };
    let img = render(sys.particles(), &camera(), now, &s);
    let rows: Vec<Vec3> = (0..H).map(|y| pixel(&img, W / 2, y).truncate()).collect();
    let (top, bottom) = (rows[(H / 2 - 34) as usize], rows[(H / 2 + 34) as usize]);
    assert!(bottom.x > 1.0 && bottom.x > bottom.y && bottom.y > 3.0 * bottom.z, "hot glows: {bottom}");
    assert!(top.max_element() < 0.3, "cool smoke hides the grey behind it: {top}");
    // In stops (the light spans a hundredfold, as the eye and a tone map see it).
    let span = (bottom.x / top.x).ln();
    let worst = rows[(H / 2 - 34) as usize..(H / 2 + 34) as usize]
        .windows(2)
        .map(|w| (w[1].x / w[0].x).ln().abs())
        .fold(0.0f32, f32::max);
    assert!(span > 4.0 && worst < 0.05 * span, "a step of {worst} in a change of {span}");
}

/// A volume layer beside a splat layer: the volume particles are not drawn as splats, the
/// splats are, and the medium in front of a splat dims it.
#[test]
fn issue_16_a_volume_layer_mixes_with_splats() {
    let smoke = NewParticle { size: 2.0, color: Vec4::new(0.0, 0.0, 0.0, 0.9), tag: 0, ..Default::default() };
    let spark = NewParticle {
        position: Vec3::new(0.0, 0.0, -2.0),
        size: 0.3,
        color: Vec4::new(1.0, 0.0, 0.0, 1.0),
        tag: 1,
        ..Default::default()
    };
    let beside = NewParticle { position: Vec3::new(1.6, 1.6, 0.0), ..spark };
    let sys = store(&[smoke, spark, beside]);
    let layer = |tag: u32, style: Style| Layer {
        scope: motes::Scope::of([tag]).unwrap(),
        style,
        blend: Blend::Alpha,
        size_scale: 1.0,
        texture: None,
        color_blend: 1.0,
        falloff: SplatFalloff::Quadratic,
        soft: 0.0,
        flipbook: None,
        transmit: Vec3::ZERO,
    };
    let s = RenderSettings {
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        style: Style::Splat,
        layers: vec![layer(0, Style::Volume), layer(1, Style::Splat)],
        volume: Volume { absorption: 2.0, ..Volume::default() },
        ..volume(VolumeLight::Color, 2.0)
    };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    let behind = pixel(&img, W / 2, H / 2).x;
    let (bx, by) = ((W as f32 * (0.5 + 1.6 / 4.0)) as u32, (H as f32 * (0.5 - 1.6 / 4.0)) as u32);
    let clear = pixel(&img, bx, by).x;
    assert!(clear > 0.9, "the splat beside the smoke: {clear}");
    let want = clear * (-2.0f32 * 0.9).exp();
    assert!((behind - want).abs() < 0.03, "the splat behind the smoke: {behind} against {want}");
}

/// The same frame, bit for bit, on one thread and on four.
#[test]
fn issue_16_a_volume_is_the_same_on_any_number_of_threads() {
    let mut rng = motes::rng::Stream::new(5, 6);
    let ps: Vec<NewParticle> = (0..3000)
        .map(|_| NewParticle {
            position: Vec3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5) * 3.0,
            color: Vec4::new(rng.unit(), 0.5, 0.2, 0.3),
            size: 0.2 + 0.3 * rng.unit(),
            ..Default::default()
        })
        .collect();
    let sys = store(&ps);
    let s = volume(VolumeLight::Color, 1.5);
    let draw = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(sys.particles(), &camera(), 0.0, &s))
    };
    let (one, four) = (draw(1), draw(4));
    assert!(
        one.pixels
            .iter()
            .zip(&four.pixels)
            .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits))
    );
}

/// Lit smoke (colour light and a `light`): a grey puff lit from +x through its own shadow is
/// bright on the side toward the light and dark on the far side, down to the ambient share; with
/// no light, the two sides are the same.
#[test]
fn issue_16_a_lit_volume_shadows_itself() {
    let sys = store(&[NewParticle { size: 3.0, color: Vec4::new(0.8, 0.8, 0.8, 1.0), ..Default::default() }]);
    let base = RenderSettings { background: Vec4::new(0.0, 0.0, 0.0, 1.0), ..volume(VolumeLight::Color, 4.0) };
    let lit = RenderSettings { light: Some(Light { direction: Vec3::X, ambient: 0.1 }), ..base.clone() };
    let (plain, shaded) =
        (render(sys.particles(), &camera(), 0.0, &base), render(sys.particles(), &camera(), 0.0, &lit));
    // Pixels whose centres are 0.98 m either side of the puff's centre.
    let (near, far) = ((W / 2 + 23, H / 2), (W / 2 - 24, H / 2));
    let side = |img: &Image, (x, y): (u32, u32)| pixel(img, x, y).x;
    assert!(
        (side(&plain, near) - side(&plain, far)).abs() < 0.03 * side(&plain, near),
        "{} {}",
        side(&plain, near),
        side(&plain, far)
    );
    assert!(side(&shaded, near) > 3.0 * side(&shaded, far), "{} {}", side(&shaded, near), side(&shaded, far));
    assert!(side(&shaded, far) >= 0.1 * side(&plain, far) - 1e-4, "the ambient share still lights the far side");
}

/// Coloured transparency: a puff with `transmit` (1, 0.5, 0) in front of white lets red through
/// untouched, green as e^(−k·a/2) and blue as e^(−k·a): the light behind turns orange.
#[test]
fn issue_16_a_tinted_volume_filters_the_light_behind_it() {
    let (a, k) = (0.8, 2.0);
    let sys = store(&[NewParticle { size: 2.0, color: Vec4::new(0.0, 0.0, 0.0, a), ..Default::default() }]);
    let s = RenderSettings {
        volume: Volume { absorption: k, transmit: Vec3::new(1.0, 0.5, 0.0), ..Volume::default() },
        ..volume(VolumeLight::Color, k)
    };
    let c = pixel(&render(sys.particles(), &camera(), 0.0, &s), W / 2, H / 2).truncate();
    let want = Vec3::new(1.0, (-0.5 * k * a).exp(), (-k * a).exp());
    assert!((c - want).abs().max_element() < 0.02, "{c} against {want}");
}

/// A tinted, glowing puff: through its centre each channel gathers the emission times
/// (1 − e^(−k·kₖ·a))/(k·kₖ), kₖ its share of the depth (1 − transmit), and a channel that is
/// not absorbed at all gathers the emission times a.
#[test]
fn issue_16_a_tinted_glowing_puff_gathers_each_channel_as_it_is_absorbed() {
    let (a, k) = (0.8f32, 2.0f32);
    let sys = store(&[NewParticle { size: 2.0, color: Vec4::new(1.0, 1.0, 1.0, a), ..Default::default() }]);
    let s = RenderSettings {
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        volume: Volume { absorption: k, transmit: Vec3::new(1.0, 0.5, 0.0), resolution: 160, ..Volume::default() },
        ..volume(VolumeLight::Color, k)
    };
    let c = pixel(&render(sys.particles(), &camera(), 0.0, &s), W / 2, H / 2).truncate();
    let gathered = |share: f32| if share == 0.0 { a } else { (1.0 - (-k * share * a).exp()) / (k * share) };
    let want = Vec3::new(gathered(0.0), gathered(0.5), gathered(1.0));
    assert!((c - want).abs().max_element() < 0.015, "{c} against {want}");
}

/// The medium is composited at its depth among the splats: a spark in front of a puff of black
/// smoke keeps its full colour, one behind it is dimmed by e^(−k·a).
#[test]
fn issue_16_splats_in_front_of_a_volume_are_not_dimmed_by_it() {
    let smoke = NewParticle { size: 2.4, color: Vec4::new(0.0, 0.0, 0.0, 0.9), tag: 0, ..Default::default() };
    let spark = |x: f32, z: f32| NewParticle {
        position: Vec3::new(x, 0.0, z),
        size: 0.3,
        color: Vec4::new(1.0, 0.0, 0.0, 1.0),
        tag: 1,
        ..Default::default()
    };
    let sys = store(&[smoke, spark(0.5, 2.0), spark(-0.5, -2.0)]);
    let layer = |tag: u32, style: Style| Layer {
        scope: motes::Scope::of([tag]).unwrap(),
        style,
        blend: Blend::Alpha,
        size_scale: 1.0,
        texture: None,
        color_blend: 1.0,
        falloff: SplatFalloff::Quadratic,
        soft: 0.0,
        flipbook: None,
        transmit: Vec3::ZERO,
    };
    let s = RenderSettings {
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        layers: vec![layer(0, Style::Volume), layer(1, Style::Splat)],
        style: Style::Splat,
        ..volume(VolumeLight::Color, 2.0)
    };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    let at = |x: f32| pixel(&img, (W as f32 * (0.5 + x / 4.0)) as u32, H / 2).x;
    let (front, behind) = (at(0.5), at(-0.5));
    // The pixel sees the spark's splat at 0.924 of its centre (it is 0.03 m off it), undimmed.
    assert!((front - 0.924).abs() < 0.01, "in front: {front}");
    assert!(behind < 0.5 * front && behind > 0.02, "behind: {behind}");
}
