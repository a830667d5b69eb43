//! Ribbons (issue 16): a strip through each particle's position history, facing the camera,
//! as wide as the particle at its head and tapering to `taper` of that at its tail, its alpha
//! falling along it; segments cut square so that they abut (no pixel blended twice at a joint);
//! with a texture, u along the ribbon and v across it.

use motes::prelude::*;
use motes_render::*;

const W: u32 = 200;
const H: u32 = 100;

fn camera() -> Camera {
    Camera {
        projection: Projection::Orthographic { height: 4.0 },
        eye: Vec3::new(0.0, 0.0, 5.0),
        target: Vec3::ZERO,
        ..Default::default()
    }
}

/// One particle that has flown along +x at 10 m/s for 16 steps of 10 ms (its history 16 long),
/// its head at x = 1.5 m: 1.6 m of history, 80 px at 50 px/m.
fn flown(size: f32) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, capacity: 10, ..Default::default() });
    sys.particles_mut().enable_history(16);
    sys.add_particle(NewParticle {
        position: Vec3::new(-0.1, 0.0, 0.0),
        velocity: Vec3::new(10.0, 0.0, 0.0),
        color: Vec4::new(1.0, 0.8, 0.3, 1.0),
        size,
        ..Default::default()
    })
    .unwrap();
    for _ in 0..16 {
        sys.step().unwrap();
    }
    sys
}

fn settings(style: Style) -> RenderSettings {
    RenderSettings { width: W, height: H, style, background: Vec4::ZERO, blend: Blend::Alpha, ..Default::default() }
}

/// Rows lit (alpha over 0.5 of the column's peak … any light) in column `x`.
fn lit_rows(img: &Image, x: u32) -> u32 {
    (0..H).filter(|&y| pixel(img, x, y).w > 0.05).count() as u32
}

#[test]
fn a_ribbon_is_a_continuous_strip_tapering_from_its_head_with_its_alpha_falling_along_it() {
    let sys = flown(0.4);
    let img = render(sys.particles(), &camera(), 0.0, &settings(Style::Ribbon { taper: 0.25 }));
    let head_x = (W as f32 / 2.0 + 1.5 * 25.0) as u32; // 25 px/m: 4 m over 100 rows
    let tail_x = head_x - (1.5 * 25.0) as u32;
    // Every column between the tail and the head is lit: no gaps between the segments.
    for x in tail_x + 2..head_x - 1 {
        assert!(lit_rows(&img, x) > 0, "column {x} is dark");
    }
    // It tapers: 0.4 m (10 px) wide at the head, about a quarter of that near the tail.
    let (near_head, near_tail) = (lit_rows(&img, head_x - 3), lit_rows(&img, tail_x + 4));
    assert!((8..=12).contains(&near_head), "{near_head} rows at the head");
    assert!(near_tail < near_head / 2 && near_tail >= 2, "{near_tail} rows near the tail, {near_head} at the head");
    // The alpha on the centre line falls monotonically from head to tail (no beads where
    // segments meet: overlapping capsules blend twice there).
    let centre: Vec<f32> = (tail_x + 2..head_x - 1).rev().map(|x| pixel(&img, x, H / 2).w).collect();
    for w in centre.windows(2) {
        assert!(w[1] <= w[0] + 1e-3, "alpha rises along the ribbon: {centre:?}");
    }
    assert!(centre[0] > 0.8 && *centre.last().unwrap() < 0.35, "{centre:?}");
}

#[test]
fn a_textured_ribbon_runs_u_along_it_and_v_across_it() {
    // A 2×2 texture: left column red, right column green (u), both rows the same (v).
    let (red, green) = (Vec4::new(1.0, 0.0, 0.0, 1.0), Vec4::new(0.0, 1.0, 0.0, 1.0));
    let tex = Texture { width: 2, height: 2, texels: vec![red, green, red, green] };
    let sys = flown(0.4);
    let s = RenderSettings { texture: Some(std::sync::Arc::new(tex)), ..settings(Style::Ribbon { taper: 1.0 }) };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    let head_x = (W as f32 / 2.0 + 1.5 * 25.0) as u32;
    let (near_head, near_tail) = (pixel(&img, head_x - 4, H / 2), pixel(&img, head_x - 34, H / 2));
    // u = 0 at the head (red), towards 1 at the tail (green).
    assert!(near_head.x > 2.0 * near_head.y, "{near_head}");
    assert!(near_tail.y > 2.0 * near_tail.x, "{near_tail}");
}

/// Around a bend the segments are mitred: the outer side of every joint is covered (a square
/// cut leaves a notch there) and the inner side is blended once (square cuts overlap there).
#[test]
fn ribbon_joints_are_mitred_with_no_notch_outside_and_no_double_blend_inside() {
    // Turning at 8 rad/s with steps of 0.1 s: 0.8 rad at every joint, on a circle of 1.25 m.
    let mut sys = ParticleSystem::new(Settings { dt: 0.1, capacity: 10, ..Default::default() });
    sys.particles_mut().enable_history(6);
    sys.add_particle(NewParticle {
        position: Vec3::new(0.0, -1.25, 0.0),
        velocity: Vec3::new(10.0, 0.0, 0.0),
        color: Vec4::new(1.0, 1.0, 1.0, 1.0),
        size: 0.4,
        ..Default::default()
    })
    .unwrap();
    sys.forces
        .push(ForceKind::Spiral(Spiral { axis: Vec3::Z, rate: 8.0, rate_variation: 0.0, axis_variation: 0.0 }).into());
    for _ in 0..6 {
        sys.step().unwrap();
    }
    let s = RenderSettings { blend: Blend::Additive, ..settings(Style::Ribbon { taper: 1.0 }) };
    let img = render(sys.particles(), &camera(), 0.0, &s);
    let px = |p: Vec3| (W as f32 / 2.0 + 25.0 * p.x, H as f32 / 2.0 - 25.0 * p.y);
    let at = |x: f32, y: f32| pixel(&img, x as u32, y as u32).x;
    let pts: Vec<Vec3> = sys.particles().history(0).collect();
    let half = 0.2 * 25.0;
    for k in 1..pts.len() - 1 {
        let (a, p, b) = (px(pts[k - 1]), px(pts[k]), px(pts[k + 1]));
        // The joint's outward normal in screen space: away from the two neighbours' midpoint.
        let mid = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
        let (nx, ny) = (p.0 - mid.0, p.1 - mid.1);
        let len = (nx * nx + ny * ny).sqrt();
        let (nx, ny) = (nx / len, ny / len);
        let outer = at(p.0 + 0.7 * half * nx, p.1 + 0.7 * half * ny);
        assert!(outer > 0.05, "a notch outside joint {k}: {outer}");
        // Inside: no brighter than the strip beside the joint, a segment's length away.
        let inner = at(p.0 - 0.7 * half * nx, p.1 - 0.7 * half * ny);
        let beside = [a, b].map(|q| at(0.5 * (q.0 + p.0) - 0.7 * half * nx, 0.5 * (q.1 + p.1) - 0.7 * half * ny));
        assert!(
            inner <= 1.15 * beside[0].max(beside[1]) + 0.02,
            "blended twice inside joint {k}: {inner} vs {beside:?}"
        );
    }
}

/// A particle with no history yet (a newborn) is still drawn, as its head.
#[test]
fn a_ribbon_without_history_draws_its_head() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, capacity: 10, ..Default::default() });
    sys.particles_mut().enable_history(8);
    sys.add_particle(NewParticle { color: Vec4::ONE, size: 0.4, ..Default::default() }).unwrap();
    let img = render(sys.particles(), &camera(), 0.0, &settings(Style::Ribbon { taper: 0.25 }));
    assert!(pixel(&img, W / 2, H / 2).w > 0.5);
}
