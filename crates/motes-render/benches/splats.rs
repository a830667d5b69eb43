//! 1M alpha-blended, depth-sorted splats of a few pixels at 1920×1080, with projection,
//! binning and the per-tile sort and blend timed apart, beside a naive baseline (serial sort, every splat blended straight
//! into the whole frame buffer, no tiles) in the same run.
//!
//! `cargo bench -p motes-render` (`MOTES_BENCH_SCALE=0.1` for a quick look).

use motes::prelude::*;
use motes_render::*;
use std::time::Instant;

fn main() {
    let scale: f64 = std::env::var("MOTES_BENCH_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let n = (1_000_000.0 * scale) as usize;
    let mut sys = ParticleSystem::new(Settings { capacity: n, ..Default::default() });
    let mut rng = motes::rng::Stream::new(9, 9);
    for _ in 0..n {
        let p = rng.unit_vector() * rng.unit().cbrt() * 2.0;
        let c = Vec4::new(0.3 + 0.7 * rng.unit(), 0.3 + 0.5 * rng.unit(), 1.0, 0.35);
        sys.add_particle(NewParticle {
            position: p + Vec3::new(0.0, 1.0, 0.0),
            color: c,
            size: std::env::var("MOTES_BENCH_SIZE").ok().and_then(|s| s.parse().ok()).unwrap_or(0.012),
            ..Default::default()
        });
    }
    let camera = Camera { eye: Vec3::new(0.0, 1.0, 6.0), target: Vec3::new(0.0, 1.0, 0.0), ..Default::default() };
    let s = RenderSettings { width: 1920, height: 1080, ..Default::default() };
    // Warm up (the renderer keeps its buffers), then the best of three.
    let mut renderer = Renderer::default();
    let _ = renderer.draw(sys.particles(), &camera, 0.0, &s);
    let mut best = (f64::INFINITY, Timings::default());
    for _ in 0..3 {
        let t = Instant::now();
        let tm = renderer.draw(sys.particles(), &camera, 0.0, &s);
        let secs = t.elapsed().as_secs_f64();
        if secs < best.0 {
            best = (secs, tm);
        }
    }
    let (secs, tm) = best;
    // The naive baseline: project, std serial sort, then blend each splat over its bounding box
    // into the full frame, one thread.
    let t = Instant::now();
    let view = camera.view(0.0, s.width, s.height);
    let mut splats: Vec<(f32, f32, f32, f32, Vec4)> = Vec::with_capacity(n);
    for i in 0..n {
        if let Some(c) = view.project(sys.particles().positions()[i]) {
            let col = sys.particles().colors()[i];
            let r = (0.5 * sys.particles().sizes()[i] * c.px_per_m).max(0.7);
            splats.push((c.depth, c.x, c.y, r, Vec4::new(col.x * col.w, col.y * col.w, col.z * col.w, col.w)));
        }
    }
    let t_sort = Instant::now();
    splats.sort_by(|a, b| b.0.total_cmp(&a.0));
    let naive_sort = t_sort.elapsed().as_secs_f64();
    let t_blend = Instant::now();
    let mut fb = vec![Vec4::new(0.01, 0.012, 0.02, 1.0); (s.width * s.height) as usize];
    for &(_, x, y, r, col) in &splats {
        let (x0, x1) = ((x - r).floor().max(0.0) as u32, ((x + r).ceil() as u32).min(s.width));
        let (y0, y1) = ((y - r).floor().max(0.0) as u32, ((y + r).ceil() as u32).min(s.height));
        for py in y0..y1 {
            for px in x0..x1 {
                let d2 = (px as f32 + 0.5 - x).powi(2) + (py as f32 + 0.5 - y).powi(2);
                if d2 < r * r {
                    let u = 1.0 - d2 / (r * r);
                    let src = col * (u * u);
                    let dst = &mut fb[(py * s.width + px) as usize];
                    *dst = src + *dst * (1.0 - src.w);
                }
            }
        }
    }
    let naive_blend = t_blend.elapsed().as_secs_f64();
    let naive = t.elapsed().as_secs_f64();
    std::hint::black_box(&fb);
    println!("threads: {}, {n} splats at 1920x1080", rayon::current_num_threads());
    println!(
        "motes-render: {:.1} frames/s ({:.1} ms: project {:.1}, bin {:.1}, depth sort and blend {:.1})",
        1.0 / secs,
        secs * 1e3,
        tm.project * 1e3,
        tm.bin * 1e3,
        tm.blend * 1e3
    );
    println!(
        "naive:        {:.1} frames/s ({:.1} ms: sort {:.1}, blend {:.1}); ratio {:.2}x; target 10 frames/s ({})",
        1.0 / naive,
        naive * 1e3,
        naive_sort * 1e3,
        naive_blend * 1e3,
        naive / secs,
        if 1.0 / secs >= 10.0 { "met" } else { "not met" }
    );
    // The same splats added (no depth order): what the per-tile sorts cost.
    let additive = RenderSettings { blend: motes_render::Blend::Additive, ..s.clone() };
    let mut best_add = (f64::INFINITY, Timings::default());
    for _ in 0..3 {
        let t = Instant::now();
        let tm = renderer.draw(sys.particles(), &camera, 0.0, &additive);
        let secs = t.elapsed().as_secs_f64();
        if secs < best_add.0 {
            best_add = (secs, tm);
        }
    }
    println!(
        "additive, unsorted: {:.1} frames/s ({:.1} ms: project {:.1}, bin {:.1}, blend {:.1})",
        1.0 / best_add.0,
        best_add.0 * 1e3,
        best_add.1.project * 1e3,
        best_add.1.bin * 1e3,
        best_add.1.blend * 1e3
    );
    // Bloom on the 1080p frame (issue 16's target: at most 10 ms), best of five, beside a copy
    // of the frame (the least a post-process costs).
    let bloom = Bloom::default();
    let mut scratch = BloomScratch::default();
    let mut img = renderer.image.clone();
    for p in img.pixels.iter_mut().step_by(97) {
        *p = Vec4::new(4.0, 3.0, 2.0, 1.0);
    }
    let (mut best_bloom, mut best_copy) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let mut frame = img.clone();
        let t = Instant::now();
        let copy = std::hint::black_box(img.pixels.clone());
        best_copy = best_copy.min(t.elapsed().as_secs_f64());
        drop(copy);
        let t = Instant::now();
        motes_render::apply_bloom(&mut frame, &bloom, &mut scratch);
        best_bloom = best_bloom.min(t.elapsed().as_secs_f64());
        std::hint::black_box(&frame);
    }
    println!(
        "bloom at 1920x1080: {:.1} ms (a frame copy {:.1} ms); target 10 ms ({})",
        best_bloom * 1e3,
        best_copy * 1e3,
        if best_bloom <= 0.010 { "met" } else { "not met" }
    );
}
