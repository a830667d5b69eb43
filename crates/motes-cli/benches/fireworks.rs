//! Issue 6's performance check: the fireworks scene grown to 100,000 live particles or more
//! (rockets, sparks and crackle, with trails), simulated and rendered at 1280×720, frame by
//! frame at the scene's 30 frames/s, with the simulation and render times apart.
//!
//! `cargo bench -p motes-cli --bench fireworks`

use motes_render::{Blend, Camera, RenderSettings, Renderer, Style};
use std::time::Instant;

fn main() {
    // The built-in scene with more rockets, each bursting into `MOTES_BENCH_SPARKS` sparks
    // (default 3300, for about 100,000 live), and a larger store.
    let sparks: u32 = std::env::var("MOTES_BENCH_SPARKS").ok().and_then(|s| s.parse().ok()).unwrap_or(3300);
    let text = motes_scene::builtin("fireworks").expect("built-in");
    let text = text
        .replace("capacity = 20000", "capacity = 400000")
        .replace("count = 3, interval = 0.7", "count = 6, interval = 0.35")
        .replace("cycles = 5", "cycles = 12")
        .replace("count = 120", &format!("count = {sparks}"));
    let mut scene = motes_scene::load_str("bench:fireworks-100k", &text, None).expect("scene loads");
    let r = &scene.render;
    let camera = Camera { eye: r.eye, target: r.target, up: r.up, ..Default::default() };
    let s = RenderSettings {
        width: 1280,
        height: 720,
        background: r.background,
        style: Style::Trail,
        blend: Blend::Additive,
        size_scale: r.size_scale,
        ..Default::default()
    };
    let mut renderer = Renderer::default();
    let frame_dt = 1.0 / f64::from(scene.fps);
    // Run until the show is in full swing.
    while scene.system.particles().len() < 100_000.min(30 * sparks as usize) {
        scene.system.step().expect("no blow-up");
        assert!(scene.system.time() < 5.0, "the show never reached 100,000 live particles");
    }
    let (mut sim, mut draw, mut alive, mut frames) = (0.0f64, 0.0f64, 0usize, 0usize);
    let mut phases = motes_render::Timings::default();
    let end = scene.system.time() + 1.5;
    let mut next = scene.system.time() + frame_dt;
    while scene.system.time() < end {
        let t = Instant::now();
        while scene.system.time() + 1e-9 < next {
            scene.system.step().expect("no blow-up");
        }
        next += frame_dt;
        let t_sim = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let tm = renderer.draw(scene.system.particles(), &camera, scene.system.time() as f32, &s);
        phases.project += tm.project;
        phases.bin += tm.bin;
        phases.blend += tm.blend;
        let t_draw = t.elapsed().as_secs_f64();
        sim += t_sim;
        draw += t_draw;
        alive += scene.system.particles().len();
        frames += 1;
    }
    let n = frames as f64;
    println!(
        "fireworks, {:.0} live particles on average, 1280x720 trails, {} frames: simulation {:.1} ms/frame, render {:.1} ms/frame, {:.1} frames/s (target 10)",
        alive as f64 / n,
        frames,
        1e3 * sim / n,
        1e3 * draw / n,
        n / (sim + draw)
    );
    println!(
        "  render phases, ms/frame: project {:.1}, bin {:.1}, blend {:.1}",
        1e3 * phases.project / n,
        1e3 * phases.bin / n,
        1e3 * phases.blend / n
    );
}
