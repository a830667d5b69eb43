//! Soft sprites and soft particles (issue 16): the falloff profiles of a splat, and particles
//! fading into the props behind them instead of cutting a hard line into the ground.

use motes::prelude::*;

use motes_render::*;

const W: u32 = 96;
const H: u32 = 96;

fn camera() -> Camera {
    Camera {
        projection: Projection::Perspective { fov_y_deg: 40.0 },
        eye: Vec3::new(0.0, 1.2, 5.0),
        target: Vec3::new(0.0, 0.0, 0.0),
        ..Default::default()
    }
}

/// A floor: the top of a sphere so large that near the origin it is the plane y = 0.
fn floor() -> Prop {
    let mesh = Mesh::sphere(100.0, 96, 96).transformed(Mat4::from_translation(Vec3::new(0.0, -100.0, 0.0)));
    Prop::new(mesh, Vec4::new(0.2, 0.2, 0.2, 1.0))
}

fn store(particles: &[NewParticle]) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings::default());
    for p in particles {
        sys.add_particle(*p);
    }
    sys
}

/// The particle's own light at each pixel: the frame with it minus the frame without.
fn light(soft: f32, falloff: SplatFalloff) -> Vec<f32> {
    let s = RenderSettings {
        width: W,
        height: H,
        background: Vec4::new(0.0, 0.0, 0.0, 1.0),
        blend: Blend::Additive,
        soft,
        falloff,
        ..Default::default()
    };
    let puff = NewParticle {
        position: Vec3::new(0.0, 0.1, 0.0),
        size: 1.2,
        color: Vec4::new(1.0, 1.0, 1.0, 1.0),
        ..Default::default()
    };
    let props = [floor()];
    let mut r = Renderer::default();
    r.draw_with_props(store(&[puff]).particles(), &props, &camera(), 0.0, &s);
    let with: Vec<f32> = r.image.pixels.iter().map(|p| p.x).collect();
    r.draw_with_props(store(&[]).particles(), &props, &camera(), 0.0, &s);
    with.iter().zip(&r.image.pixels).map(|(a, b)| a - b.x).collect()
}

#[test]
fn issue_16_soft_particles_fade_into_the_prop_behind_them() {
    let (hard, soft) = (light(0.0, SplatFalloff::Quadratic), light(1.5, SplatFalloff::Quadratic));
    let x = W / 2;
    let column = |img: &[f32]| (0..H).map(|y| img[(y * W + x) as usize]).collect::<Vec<_>>();
    let (h, s) = (column(&hard), column(&soft));
    // The contact line: the last lit row going down the centre column of the hard frame.
    let contact = (0..H as usize).rev().find(|&y| h[y] > 1e-3).expect("the splat is drawn");
    assert!(h[contact] > 0.1, "hard: the splat is bright right down to the floor ({})", h[contact]);
    assert!(s[contact] < 0.25 * h[contact], "soft: faded at the contact, {} against {}", s[contact], h[contact]);
    // Below it the floor hides the particle in both.
    assert!(h[contact + 1..].iter().chain(&s[contact + 1..]).all(|&v| v.abs() < 1e-4));
    // Higher up, where the floor is far behind (or the sky is), the soft frame is as the hard.
    let top = (0..contact).find(|&y| h[y] > 1e-3).unwrap();
    let high = top + (contact - top) / 5;
    assert!((s[high] - h[high]).abs() <= 0.05 * h[high] + 1e-4, "{} against {}", s[high], h[high]);
    // The fade is gradual: over 1.5 m of depth behind a grazing view, several rows, none
    // jumping by more than a fifth of the full light.
    let faded = (top..=contact).filter(|&y| s[y] < 0.9 * h[y]).count();
    assert!(faded >= 5, "{faded} rows fade");
    let jumps = (high..contact).map(|y| (s[y + 1] / h[y + 1] - s[y] / h[y]).abs()).fold(0.0, f32::max);
    assert!(jumps < 0.2, "{jumps}");
}

#[test]
fn issue_16_falloff_profiles_run_from_one_at_the_centre_to_zero_at_the_rim() {
    for f in [SplatFalloff::Quadratic, SplatFalloff::Gaussian, SplatFalloff::Smooth, SplatFalloff::Linear] {
        assert!((f.weight(1.0) - 1.0).abs() < 1e-6, "{f:?} at the centre");
        assert!(f.weight(1e-7).abs() < 1e-3, "{f:?} at the rim: {}", f.weight(1e-7));
        let samples: Vec<f32> = (0..=100).map(|k| f.weight(k as f32 / 100.0)).collect();
        assert!(samples.windows(2).all(|w| w[1] >= w[0] - 1e-6), "{f:?} falls monotonically to the rim");
    }
    assert_eq!(SplatFalloff::Hard.weight(0.01), 1.0);
    // Half way out (d = r/2, u = 3/4): the Gaussian e^(−4.5/4) rescaled, the linear ½.
    let g = ((-4.5f32 / 4.0).exp() - (-4.5f32).exp()) / (1.0 - (-4.5f32).exp());
    assert!((SplatFalloff::Gaussian.weight(0.75) - g).abs() < 1e-5);
    assert!((SplatFalloff::Linear.weight(0.75) - 0.5).abs() < 1e-6);
    assert!((SplatFalloff::Smooth.weight(0.75) - 0.5).abs() < 1e-6);
    // In a frame: a softer profile puts less light in the splat's outer ring than a hard dot.
    let total = |f: SplatFalloff| light(0.0, f).iter().sum::<f32>();
    let (hard, quad, gauss) =
        (total(SplatFalloff::Hard), total(SplatFalloff::Quadratic), total(SplatFalloff::Gaussian));
    assert!(hard > quad && quad > 0.0 && gauss > 0.0 && hard > gauss, "{hard} {quad} {gauss}");
}
