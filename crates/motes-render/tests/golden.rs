//! Golden images (160×120, with a tolerance) and the lecture's two-transparent-objects test.
//!
//! A failing comparison writes the actual image and a difference image to
//! `target/golden-failures/`. `MOTES_BLESS=1 cargo test -p motes-render` rewrites the goldens.

use motes::prelude::*;
use motes_render::*;
use std::path::PathBuf;

const W: u32 = 160;
const H: u32 = 120;

fn camera() -> Camera {
    Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    }
}

fn settings() -> RenderSettings {
    RenderSettings { width: W, height: H, background: Vec4::new(0.02, 0.02, 0.03, 1.0), ..Default::default() }
}

fn store(ps: &[NewParticle]) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { capacity: 10_000, ..Default::default() });
    for p in ps {
        sys.add_particle(*p).unwrap();
    }
    sys
}

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Compares with the golden image `name`: mean difference ≤ 0.5/255 per channel and no pixel
/// channel off by more than 8/255.
fn check(name: &str, img: &Image, tone: ToneMap) {
    let rgba = img.to_srgb8(tone);
    let path = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("MOTES_BLESS").is_some() {
        std::fs::write(&path, encode_png(img.width, img.height, &rgba).unwrap()).unwrap();
        return;
    }
    let bytes = std::fs::read(&path)
        .unwrap_or_else(|_| panic!("no golden {}; run with MOTES_BLESS=1 to create it", path.display()));
    let (w, h, golden) = decode_png(&bytes).unwrap();
    assert_eq!((w, h), (img.width, img.height), "{name}: size differs");
    let (mean, worst) = difference(&rgba, &golden);
    if mean > 0.5 || worst > 8 {
        let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-failures");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join(format!("{name}.actual.png")), encode_png(w, h, &rgba).unwrap()).unwrap();
        let diff: Vec<u8> = rgba
            .iter()
            .zip(&golden)
            .enumerate()
            .map(|(i, (a, b))| if i % 4 == 3 { 255 } else { a.abs_diff(*b).saturating_mul(8) })
            .collect();
        std::fs::write(out.join(format!("{name}.diff.png")), encode_png(w, h, &diff).unwrap()).unwrap();
        panic!("{name}: differs from the golden (mean {mean:.3}, worst {worst}); see {}", out.display());
    }
}

fn sprite(x: f32, z: f32, color: Vec4, size: f32) -> NewParticle {
    NewParticle { position: Vec3::new(x, 0.0, z), color, size, ..Default::default() }
}

/// Lecture 000: two transparent sprites, A in front of B. Whatever order they sit in the store,
/// the sorted draw gives the same image: A over B.
#[test]
fn two_transparent_sprites_in_both_orders() {
    let a = sprite(-0.3, 1.0, Vec4::new(1.0, 0.1, 0.1, 0.6), 1.6);
    let b = sprite(0.3, -1.0, Vec4::new(0.1, 0.2, 1.0, 0.6), 1.6);
    let ab = render(store(&[a, b]).particles(), &camera(), 0.0, &settings());
    let ba = render(store(&[b, a]).particles(), &camera(), 0.0, &settings());
    assert_eq!(ab.pixels, ba.pixels, "the sorted draw must not depend on store order");
    check("two_sprites", &ab, ToneMap::Clamp);
    // At the centre of the overlap both cover fully: C = αA·CA + (1 − αA)(αB·CB + (1 − αB)·CS).
    let p = pixel(&ab, W / 2, H / 2);
    let cs = Vec3::new(0.02, 0.02, 0.03);
    let (ca, cb) = (Vec3::new(1.0, 0.1, 0.1), Vec3::new(0.1, 0.2, 1.0));
    // The pixel centre (W/2 + ½, H/2 + ½) in metres (30 px/m), and each sprite's falloff there.
    let q = glam::Vec2::new(0.5 / 30.0, -0.5 / 30.0);
    let cov = |cx: f32| {
        let u = 1.0 - (q - glam::Vec2::new(cx, 0.0)).length_squared() / (0.8f32 * 0.8);
        u * u
    };
    let (aa, ab_) = (0.6 * cov(-0.3), 0.6 * cov(0.3));
    let expected = ca * aa + (cb * ab_ + cs * (1.0 - ab_)) * (1.0 - aa);
    assert!((p.truncate() - expected).length() < 1e-4, "overlap {p} vs formula {expected}");
}

/// Without sorting, drawing the far sprite last puts B over A: visibly different, as the notes
/// show (formula 2 instead of formula 1).
#[test]
fn unsorted_draw_differs_visibly_from_sorted() {
    let a = sprite(-0.3, 1.0, Vec4::new(1.0, 0.1, 0.1, 0.6), 1.6);
    let b = sprite(0.3, -1.0, Vec4::new(0.1, 0.2, 1.0, 0.6), 1.6);
    let sys = store(&[a, b]); // A first, so unsorted draws B over A.
    let sorted = render(sys.particles(), &camera(), 0.0, &settings());
    let unsorted = render(sys.particles(), &camera(), 0.0, &RenderSettings { sort: false, ..settings() });
    let (s8, u8_) = (sorted.to_srgb8(ToneMap::Clamp), unsorted.to_srgb8(ToneMap::Clamp));
    let (_, worst) = difference(&s8, &u8_);
    // The whole overlap changes colour: hundreds of pixels by more than 4/255.
    let changed = s8
        .chunks(4)
        .zip(u8_.chunks(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 4))
        .count();
    assert!(worst > 24 && changed > 300, "unsorted should look different: {changed} pixels changed, worst {worst}");
    let (ps, pu) = (pixel(&sorted, W / 2, H / 2), pixel(&unsorted, W / 2, H / 2));
    assert!(ps.x > pu.x && ps.z < pu.z, "sorted shows red in front ({ps}), unsorted blue ({pu})");
}

/// Additive glow: a cluster of orange sparks adds up to a hot core, tone-mapped.
#[test]
fn additive_glow() {
    let mut rng = motes::rng::Stream::new(1, 1);
    let ps: Vec<NewParticle> = (0..80)
        .map(|_| {
            let d = rng.unit_vector() * rng.unit() * 0.8;
            sprite(d.x, d.z, Vec4::new(1.0, 0.45, 0.1, 0.5), 0.5)
        })
        .collect();
    let s = RenderSettings { blend: Blend::Additive, tone: ToneMap::Exponential { exposure: 1.0 }, ..settings() };
    let img = render(store(&ps).particles(), &camera(), 0.0, &s);
    check("additive_glow", &img, s.tone);
    assert!(pixel(&img, W / 2, H / 2).x > 2.0, "the core adds up beyond 1 before tone mapping");
}

/// Sparks stretched along their velocity (squash and stretch).
#[test]
fn stretched_sparks() {
    let ps: Vec<NewParticle> = (0..12)
        .map(|k| {
            let a = k as f32 / 12.0 * std::f32::consts::TAU;
            let dir = Vec3::new(a.cos(), a.sin(), 0.0);
            NewParticle {
                position: dir * 1.2,
                velocity: dir * 6.0,
                color: Vec4::new(1.0, 0.8, 0.4, 1.0),
                size: 0.08,
                ..Default::default()
            }
        })
        .collect();
    let s = RenderSettings { style: Style::Stretched { factor: 0.1 }, blend: Blend::Additive, ..settings() };
    let img = render(store(&ps).particles(), &camera(), 0.0, &s);
    check("stretched_sparks", &img, s.tone);
    // The streak reaches back towards the centre: lit at 0.8 of the radius along a ray.
    let (x, y) = ((W as f32 / 2.0 + 0.8 * 30.0) as u32, H / 2);
    assert!(pixel(&img, x, y).x > 0.3);
}

/// Trails through the position history, fading with age.
#[test]
fn trails() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.02, capacity: 100, ..Default::default() });
    sys.particles_mut().enable_history(12);
    for k in 0..5 {
        let y = -1.2 + 0.6 * k as f32;
        sys.add_particle(NewParticle {
            position: Vec3::new(-1.8, y, 0.0),
            velocity: Vec3::new(6.0, 3.0, 0.0),
            color: Vec4::new(0.3, 0.9, 1.0, 1.0),
            size: 0.12,
            ..Default::default()
        })
        .unwrap();
    }
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -30.0, 0.0)).into());
    for _ in 0..12 {
        sys.step().unwrap();
    }
    let s = RenderSettings { style: Style::Trail, ..settings() };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    check("trails", &img, s.tone);
}

/// Ribbons through the same histories: strips tapering to a quarter, their alpha falling.
#[test]
fn ribbons() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.02, capacity: 100, ..Default::default() });
    sys.particles_mut().enable_history(12);
    for k in 0..5 {
        let y = -1.2 + 0.6 * k as f32;
        sys.add_particle(NewParticle {
            position: Vec3::new(-1.8, y, 0.0),
            velocity: Vec3::new(6.0, 3.0, 0.0),
            color: Vec4::new(0.3, 0.9, 1.0, 1.0),
            size: 0.12,
            ..Default::default()
        })
        .unwrap();
    }
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -30.0, 0.0)).into());
    for _ in 0..12 {
        sys.step().unwrap();
    }
    let s = RenderSettings { style: Style::Ribbon { taper: 0.25 }, ..settings() };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    check("ribbons", &img, s.tone);
}

fn blobs() -> ParticleSystem {
    let colors = [Vec4::new(1.0, 0.3, 0.2, 1.0), Vec4::new(0.3, 0.8, 0.3, 1.0), Vec4::new(0.2, 0.4, 1.0, 1.0)];
    let ps: Vec<NewParticle> = (0..6)
        .map(|k| {
            let a = k as f32 / 6.0 * std::f32::consts::TAU;
            NewParticle {
                position: Vec3::new(0.7 * a.cos(), 0.5 * a.sin(), 0.3 * (2.0 * a).sin()),
                color: colors[k % 3],
                size: 0.75,
                ..Default::default()
            }
        })
        .collect();
    store(&ps)
}

fn blob_camera() -> Camera {
    Camera { eye: Vec3::new(0.0, 0.4, 4.0), target: Vec3::ZERO, ..Default::default() }
}

/// Metaballs by root finding: a shaded implicit surface; where blobs merge the surface is one.
#[test]
fn metaballs_surface() {
    let s = RenderSettings { style: Style::Metaballs(BlobMode::Surface { threshold: 0.3 }), ..settings() };
    let img = render(blobs().particles(), &blob_camera(), 0.0, &s);
    check("metaballs_surface", &img, s.tone);
    // The centre of the ring is empty, the ring itself is covered.
    let bg = Vec4::new(0.02, 0.02, 0.03, 1.0);
    assert!((pixel(&img, W / 2, H / 2) - bg).length() < 1e-3, "the hole in the ring");
    assert!(pixel(&img, W / 2 + 26, H / 2).w > 0.99);
}

/// Metaballs by accumulating density along each ray as opacity.
#[test]
fn metaballs_density() {
    let s = RenderSettings { style: Style::Metaballs(BlobMode::Density { density: 4.0 }), ..settings() };
    let img = render(blobs().particles(), &blob_camera(), 0.0, &s);
    check("metaballs_density", &img, s.tone);
    // Opacity grows with the path length through the field: soft edges of partial coverage,
    // which the hard-edged surface mode does not have.
    // Over a transparent background the alpha channel shows the accumulated opacity.
    let clear = |style| RenderSettings { style, background: Vec4::ZERO, ..settings() };
    let partial = |im: &Image| im.pixels.iter().filter(|p| p.w > 0.05 && p.w < 0.95).count();
    let density =
        render(blobs().particles(), &blob_camera(), 0.0, &clear(Style::Metaballs(BlobMode::Density { density: 4.0 })));
    let surface = render(
        blobs().particles(),
        &blob_camera(),
        0.0,
        &clear(Style::Metaballs(BlobMode::Surface { threshold: 0.3 })),
    );
    assert!(
        partial(&density) > 20 * partial(&surface).max(1),
        "density {} vs surface {}",
        partial(&density),
        partial(&surface)
    );
    assert!(density.pixels.iter().any(|p| p.w > 0.9));
}

/// A smiley face, drawn procedurally into a texture (so the test needs no image file).
fn smiley() -> Texture {
    let n = 32u32;
    let mut rgba = vec![0u8; (n * n * 4) as usize];
    for y in 0..n {
        for x in 0..n {
            let (u, v) = ((x as f32 + 0.5) / n as f32 * 2.0 - 1.0, (y as f32 + 0.5) / n as f32 * 2.0 - 1.0);
            let r = (u * u + v * v).sqrt();
            let eye = ((u - 0.35).powi(2) + (v + 0.3).powi(2)).sqrt() < 0.12
                || ((u + 0.35).powi(2) + (v + 0.3).powi(2)).sqrt() < 0.12;
            let mouth = (r - 0.55).abs() < 0.08 && v > 0.15;
            let px = &mut rgba[((y * n + x) * 4) as usize..][..4];
            if r < 0.9 {
                px.copy_from_slice(if eye || mouth { &[40, 20, 0, 255] } else { &[255, 210, 40, 255] });
            }
        }
    }
    Texture::from_srgb8(n, n, &rgba)
}

/// Textured sprites (a smiley face) turned by each particle's rotation and tinted by its colour.
#[test]
fn textured_sprites_with_rotation() {
    let ps: Vec<NewParticle> = (0..3)
        .map(|k| NewParticle {
            position: Vec3::new(-1.3 + 1.3 * k as f32, 0.0, 0.0),
            size: 1.0,
            rotation: k as f32 * std::f32::consts::FRAC_PI_4,
            color: [Vec4::ONE, Vec4::new(1.0, 0.6, 0.6, 1.0), Vec4::new(0.6, 0.8, 1.0, 0.7)][k],
            ..Default::default()
        })
        .collect();
    let s = RenderSettings { style: Style::Sprite, texture: Some(std::sync::Arc::new(smiley())), ..settings() };
    let img = render(store(&ps).particles(), &camera(), 0.0, &s);
    check("textured_sprites", &img, s.tone);
    // The unturned face's left eye is dark, its cheek yellow.
    let (cx, cy) = (W as f32 / 2.0 - 1.3 * 30.0, H as f32 / 2.0);
    let eye = pixel(&img, (cx - 0.35 * 15.0) as u32, (cy - 0.3 * 15.0) as u32);
    let cheek = pixel(&img, (cx + 0.6 * 15.0) as u32, (cy - 0.1 * 15.0) as u32);
    assert!(eye.x < 0.1 && cheek.x > 0.5 && cheek.y > 0.4, "eye {eye}, cheek {cheek}");
}

fn checker() -> Texture {
    let n = 64u32;
    let rgba: Vec<u8> = (0..n * n)
        .flat_map(|k| {
            let (x, y) = (k % n, k / n);
            if (x / 8 + y / 8) % 2 == 0 { [230, 80, 40, 255] } else { [240, 230, 210, 255] }
        })
        .collect();
    Texture::from_srgb8(n, n, &rgba)
}

/// The generic sphere of lecture 001 (its (u, v) texture-mapped with a checker board), smooth
/// shaded through the z-buffer rasteriser.
#[test]
fn textured_sphere_mesh_with_smooth_shading() {
    let mesh = Mesh::sphere(1.4, 24, 16);
    let prop = Prop { mesh, color: Vec4::ONE, texture: Some(std::sync::Arc::new(checker())) };
    let cam = Camera { eye: Vec3::new(0.0, 1.2, 4.5), target: Vec3::ZERO, ..Default::default() };
    let mut r = Renderer::default();
    r.draw_with_props(store(&[]).particles(), &[prop], &cam, 0.0, &settings());
    check("textured_sphere", &r.image, ToneMap::Clamp);
    // Lit from the upper left: the upper-left limb is brighter than the lower-right.
    let (ul, lr) = (pixel(&r.image, W / 2 - 18, H / 2 - 18), pixel(&r.image, W / 2 + 18, H / 2 + 18));
    assert!(ul.truncate().length() > lr.truncate().length());
}

/// Particles are depth-tested against props: a particle behind a mesh is hidden, one in front
/// is drawn (a fountain behind its basin stone).
#[test]
fn particles_are_hidden_behind_props() {
    let stone = Prop::new(
        Mesh::tapered_cylinder(0.6, 0.8, 1.0, 24).transformed(glam::Mat4::from_translation(Vec3::new(0.0, -0.4, 0.0))),
        Vec4::new(0.5, 0.5, 0.5, 1.0),
    );
    let behind = sprite(0.0, -2.0, Vec4::new(1.0, 0.0, 0.0, 1.0), 0.4);
    let in_front = sprite(0.0, 2.0, Vec4::new(0.0, 1.0, 0.0, 1.0), 0.4);
    let mut r = Renderer::default();
    for (p, visible) in [(behind, false), (in_front, true)] {
        r.draw_with_props(store(&[p]).particles(), std::slice::from_ref(&stone), &camera(), 0.0, &settings());
        let c = pixel(&r.image, W / 2, H / 2);
        let shows = if visible { c.y > 0.5 } else { (c.x - c.y).abs() < 1e-3 };
        assert!(shows, "particle visible={visible}: centre pixel {c}");
    }
}

/// Regressions from review (issue 4): a camera looking straight down still draws; a zero-size
/// image is empty, not a panic; additive light over a transparent background keeps its alpha.
#[test]
fn issue_4_degenerate_cameras_sizes_and_additive_alpha() {
    let sys = store(&[sprite(0.0, 0.0, Vec4::new(1.0, 0.5, 0.2, 1.0), 1.0)]);
    let down = Camera { eye: Vec3::new(0.0, 10.0, 0.0), target: Vec3::ZERO, ..Default::default() };
    let img = render(sys.particles(), &down, 0.0, &settings());
    assert!(pixel(&img, W / 2, H / 2).x > 0.5, "looking straight down along up");
    let same = Camera { eye: Vec3::ZERO, target: Vec3::ZERO, ..Default::default() };
    let img = render(sys.particles(), &same, 0.0, &settings());
    assert!(img.pixels.iter().all(|p| p.is_finite()));
    let empty = render(sys.particles(), &camera(), 0.0, &RenderSettings { width: 0, height: 0, ..settings() });
    assert!(empty.pixels.is_empty());
    let clear = RenderSettings { blend: Blend::Additive, background: Vec4::ZERO, ..settings() };
    let img = render(sys.particles(), &camera(), 0.0, &clear);
    let c = pixel(&img, W / 2, H / 2);
    assert!(c.w > 0.9 && c.x > 0.9, "additive light over transparency: {c}");
}

/// Orthographic props interpolate depth linearly: a particle in front of a tilted plane is not
/// hidden by it.
#[test]
fn issue_4_orthographic_props_depth() {
    // A big square from z = −4 (left) to z = +2 (right), seen orthographically along −Z.
    let mesh = Mesh {
        positions: vec![
            Vec3::new(-3.0, -3.0, -4.0),
            Vec3::new(3.0, -3.0, 2.0),
            Vec3::new(3.0, 3.0, 2.0),
            Vec3::new(-3.0, 3.0, -4.0),
        ],
        normals: vec![Vec3::Z; 4],
        uvs: vec![glam::Vec2::ZERO; 4],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    };
    // At x = 0 the plane is at z = −1; a particle at z = −0.5 is in front of it.
    let sys = store(&[sprite(0.0, -0.5, Vec4::new(0.0, 1.0, 0.0, 1.0), 0.3)]);
    let mut r = Renderer::default();
    r.draw_with_props(sys.particles(), &[Prop::new(mesh, Vec4::new(0.5, 0.0, 0.0, 1.0))], &camera(), 0.0, &settings());
    assert!(pixel(&r.image, W / 2, H / 2).y > 0.5, "the particle in front is hidden");
}

/// A volume: a leaning column of fire particles cooling upward under black-body light (glow
/// at its foot, dim smoke at its top), filmic tone map.
#[test]
fn volume() {
    let mut rng = motes::rng::Stream::new(7, 8);
    let mut ps = Vec::new();
    for _ in 0..3000 {
        let y = -1.5 + 3.0 * rng.unit();
        ps.push(NewParticle {
            position: Vec3::new(-0.6 + 0.4 * (rng.unit() - 0.5) + 0.15 * y, y, 0.4 * (rng.unit() - 0.5)),
            color: Vec4::new(1.0, 1.0, 1.0, 0.12),
            size: 0.35,
            birth: 1.0 - (y + 1.5) / 3.0,
            lifetime: 1.0,
            ..Default::default()
        });
    }
    let sys = store(&ps);
    let s = RenderSettings {
        style: Style::Volume,
        tone: ToneMap::Filmic { exposure: 1.2 },
        volume: Volume {
            resolution: 64,
            absorption: 2.0,
            light: VolumeLight::Blackbody { hot: 2100.0, cold: 600.0, smoke: Vec3::splat(0.05) },
            ..Volume::default()
        },
        ..settings()
    };
    let img = render(sys.particles(), &camera(), 1.0, &s);
    check("volume", &img, s.tone);
}
