//! `motes bench [SCENE...]`: each scene simulated and drawn for a fixed wall time after a
//! warm-up, and a table of particle-steps per second and frames per second, headed by the
//! machine's description, that can be compared between machines.

use crate::cli::BenchArgs;
use crate::error::CliError;
use crate::profile_report::RenderTotals;
use std::io::Write;
use std::time::Instant;

/// The scenes benchmarked when none is named: a spread of what the engine does.
pub const DEFAULT_SCENES: [&str; 6] = ["fountain", "fireworks", "fire", "smoke", "galaxy", "lj-melt"];

/// One scene's figures.
struct Row {
    scene: String,
    alive: f64,
    steps_per_s: f64,
    particle_steps_per_s: f64,
    render_fps: f64,
    fps: f64,
}

pub fn bench(a: &BenchArgs) -> Result<(), CliError> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 3600.0) {
        return Err(CliError::Usage(format!("--seconds must be above 0 and at most 3600, got {}", a.seconds)));
    }
    let scenes: Vec<String> =
        if a.scenes.is_empty() { DEFAULT_SCENES.iter().map(|s| s.to_string()).collect() } else { a.scenes.clone() };
    let pool = crate::frames::pool(a.threads)?;
    let mut out = std::io::stdout();
    let _ = writeln!(out, "{}", machine(pool.current_num_threads()));
    let _ = writeln!(
        out,
        "{:<12} {:>10} {:>10} {:>16} {:>12} {:>10}",
        "scene", "alive", "steps/s", "particle-steps/s", "render fps", "fps"
    );
    for name in &scenes {
        // A scene that will not load is an error; one that blows up gets its row and the
        // others still run.
        match pool.install(|| one(name, a)) {
            Ok(row) => {
                let _ = writeln!(
                    out,
                    "{:<12} {:>10.0} {:>10.1} {:>16.3e} {:>12.1} {:>10.1}",
                    row.scene, row.alive, row.steps_per_s, row.particle_steps_per_s, row.render_fps, row.fps
                );
            }
            Err(CliError::Run(e)) => {
                let _ = writeln!(out, "{name:<12} stopped: {e}");
            }
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

/// The machine in one line: CPU, threads, the SIMD level the kernels use, OS.
fn machine(threads: usize) -> String {
    // The model name is Linux's (x86 and most ARM boards); elsewhere it is not known here.
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name") || l.starts_with("Model"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "CPU model not known".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!(
        "machine: {cpu}, {cores} threads available ({threads} used), SIMD {}, {} {}; motes {} ({} build)",
        motes::simd_level(),
        std::env::consts::OS,
        std::env::consts::ARCH,
        env!("CARGO_PKG_VERSION"),
        if cfg!(debug_assertions) { "debug" } else { "release" }
    )
}

/// Warms `name` up (a third of its duration, at most `seconds` of wall time), then steps and
/// draws it frame by frame for `seconds` of wall time, replaying from the warm state when the
/// scene ends.
fn one(name: &str, a: &BenchArgs) -> Result<Row, CliError> {
    let mut scene = motes_scene::load(name)?;
    let (camera, s) = crate::render::settings_with(&scene.render, a.size.as_deref(), None)?;
    let mut props = crate::render::props(&scene)?;
    let mut renderer = motes_render::Renderer::default();
    // As `motes render` runs it: trails get a history, and the view is set before each step
    // (levels of detail, emitters that simulate when seen).
    crate::render::give_history(&mut scene, &s);
    let view = motes_view::scene_view::SceneView::of(&scene.system, &scene.render);
    let step = |scene: &mut motes_scene::Scene| {
        if let Some(v) = &view {
            scene.system.view = Some(v.at(scene.system.time() as f32));
        }
        scene.system.step().map_err(|e| CliError::Run(e.to_string()))
    };
    let warm_until = scene.end_time() / 3.0;
    let clock = Instant::now();
    while scene.system.time() < warm_until && clock.elapsed().as_secs_f64() < a.seconds {
        step(&mut scene)?;
    }
    // The timed window replays the scene from here when it reaches its end, so a short show
    // is not measured as an empty sky.
    let start = scene.system.snapshot();
    let frame_dt = 1.0 / f64::from(scene.fps);
    let (mut sim, mut draw, mut steps, mut particle_steps, mut frames, mut alive) = (0.0, 0.0, 0u64, 0.0, 0u64, 0.0);
    let mut totals = RenderTotals::default();
    let clock = Instant::now();
    let mut next = scene.system.time() + frame_dt;
    while clock.elapsed().as_secs_f64() < a.seconds || frames == 0 {
        if scene.system.time() >= scene.end_time() {
            scene.system.restore(&start).map_err(|e| CliError::Run(e.to_string()))?;
            next = scene.system.time() + frame_dt;
        }
        let t = Instant::now();
        // At least one step a frame (a scene whose frames are shorter than its steps).
        loop {
            let st = step(&mut scene)?;
            steps += 1;
            particle_steps += st.alive as f64;
            if scene.system.time() + 1e-9 >= next {
                break;
            }
        }
        next += frame_dt;
        sim += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let props = props.at(scene.system.time() as f32);
        std::hint::black_box(crate::render::frame_timed(&mut renderer, &scene, props, &camera, &s, &mut totals));
        draw += t.elapsed().as_secs_f64();
        alive += scene.system.particles().len() as f64;
        frames += 1;
    }
    let n = frames as f64;
    Ok(Row {
        scene: name.to_string(),
        alive: alive / n,
        steps_per_s: steps as f64 / sim.max(1e-12),
        particle_steps_per_s: particle_steps / sim.max(1e-12),
        render_fps: n / draw.max(1e-12),
        fps: n / (sim + draw).max(1e-12),
    })
}
