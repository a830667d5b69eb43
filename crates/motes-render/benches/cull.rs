//! Culling (issue 18): a city of 200 chimneys, 2,500 smoke particles each, seen from a street
//! helicopter above one block, where a few are in view. One frame drawn three ways in the same run: every chimney
//! projected (no culling), the out-of-view ones culled by their bounds, and a scene that holds
//! only those in view (what culled chimneys should cost: nothing); and with fixed bounds, which
//! need no pass over the particles to find.
//!
//! `cargo bench -p motes-render --bench cull`.

use motes::prelude::*;
use motes_render::*;
use std::time::Instant;

fn city(keep: impl Fn(usize, usize) -> bool, fixed: bool) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { seed: 1, capacity: 600_000, ..Default::default() });
    for i in 0..20 {
        for j in 0..10 {
            if !keep(i, j) {
                continue;
            }
            sys.emitters.push(Emitter {
                shape: Shape::Sphere { radius: 1.5, surface: false },
                transform: AnimatedTransform::at(Vec3::new(i as f32 * 12.0, 8.0, -(j as f32) * 12.0)),
                bursts: vec![Burst { count: 2500, ..Default::default() }],
                lifetime: 100.0.into(),
                speed: 0.3.into(),
                size: 0.4.into(),
                color: ColorDistribution { mean: Vec4::new(0.6, 0.6, 0.62, 0.3).into(), range: Vec4::ZERO },
                bounds: if fixed {
                    motes::Bounds::Fixed { min: Vec3::splat(-3.0), max: Vec3::splat(3.0) }
                } else {
                    motes::Bounds::Computed
                },
                ..Default::default()
            });
        }
    }
    sys.step().unwrap();
    sys
}

fn best_of_five(mut f: impl FnMut()) -> f64 {
    f();
    (0..5)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    // Above one block, looking down at it: a few chimneys are in view.
    let camera = Camera {
        eye: Vec3::new(30.0, 45.0, -30.0),
        target: Vec3::new(30.0, 8.0, -30.0),
        up: Vec3::Z,
        projection: Projection::Perspective { fov_y_deg: 40.0 },
        ..Default::default()
    };
    let s = RenderSettings { width: 1280, height: 720, ..Default::default() };
    let all = city(|_, _| true, false);
    let all_fixed = city(|_, _| true, true);
    let mut r = Renderer::default();
    let mut bounds = Vec::new();
    let culled = r.cull(&all, &camera, 0.0, (s.width, s.height), &mut bounds);
    let seen: Vec<bool> = r.culled.iter().map(|c| !c).collect();
    let only_seen = city(|i, j| seen[i * 10 + j], false);
    println!(
        "threads: {}, {} particles in {} chimneys, {culled} culled",
        rayon::current_num_threads(),
        all.particles().len(),
        all.emitters.len()
    );
    let mut plain = Renderer::default();
    let t_all = best_of_five(|| {
        plain.draw(all.particles(), &camera, 0.0, &s);
    });
    let t_cull = best_of_five(|| {
        r.cull(&all, &camera, 0.0, (s.width, s.height), &mut bounds);
        r.draw(all.particles(), &camera, 0.0, &s);
    });
    let t_fixed = best_of_five(|| {
        r.cull(&all_fixed, &camera, 0.0, (s.width, s.height), &mut bounds);
        r.draw(all_fixed.particles(), &camera, 0.0, &s);
    });
    println!("culled by fixed bounds (no pass over the particles): {:.2} ms", t_fixed * 1e3);
    let t_bounds = best_of_five(|| {
        r.cull(&all, &camera, 0.0, (s.width, s.height), &mut bounds);
    });
    println!("(of which finding the bounds and culling: {:.2} ms)", t_bounds * 1e3);
    let mut alone = Renderer::default();
    let t_alone = best_of_five(|| {
        alone.draw(only_seen.particles(), &camera, 0.0, &s);
    });
    println!("every chimney drawn: {:.2} ms", t_all * 1e3);
    println!("culled by bounds:    {:.2} ms ({:.2}x faster)", t_cull * 1e3, t_all / t_cull);
    println!(
        "only the {} in view: {:.2} ms (culled / only-in-view time {:.2}x)",
        all.emitters.len() - culled,
        t_alone * 1e3,
        t_cull / t_alone
    );
}
