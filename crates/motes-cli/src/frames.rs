//! Stepping a scene frame by frame, with the options of the command line applied.

use crate::cli::SimArgs;
use crate::error::CliError;
use motes::StepStats;
use motes_scene::Scene;
use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A frame's worth of steps, summed.
#[derive(Default, Clone, Copy, Debug)]
pub struct FrameStats {
    pub index: usize,
    pub time: f64,
    pub alive: usize,
    pub born: usize,
    pub died: usize,
    pub collisions: usize,
    pub steps: u64,
    pub particle_steps: f64,
}

/// Steps per output frame, 1/(fps·dt).
fn steps_per_frame(dt: f64, fps: f64) -> f64 {
    1.0 / (fps * dt)
}

/// `x` rounded down, or to the nearest whole number when within 1e-6 of it (so that 1/30 s of
/// 1/240 s steps is 8 steps whatever the rounding of either).
fn whole_below(x: f64) -> f64 {
    let r = x.round();
    if (x - r).abs() <= 1e-6 * x.abs().max(1.0) { r } else { x.floor() }
}

/// Output frames of a run of `steps` steps of `dt` at `fps`: one per 1/fps (one per step when
/// steps are longer than frames), the last one ending with the last step, a part frame if
/// the steps end between two; at least one, and every frame at least one step.
pub fn frame_count(steps: u64, dt: f64, fps: f64) -> usize {
    let c = steps_per_frame(dt, fps);
    let n = if c < 1.0 {
        steps as f64
    } else {
        let f = steps as f64 / c;
        let r = f.round();
        if (f - r).abs() <= 1e-6 * f.max(1.0) { r } else { f.ceil() }
    };
    n.clamp(1.0, steps.max(1) as f64) as usize
}

/// The step count at the end of frame `k` of `frames`: the last step at or before (k + 1)/fps,
/// and the run's last step for the last frame. Strictly increasing in `k`.
pub fn frame_end(k: usize, frames: usize, steps: u64, dt: f64, fps: f64) -> u64 {
    let c = steps_per_frame(dt, fps);
    if k + 1 >= frames {
        return steps;
    }
    if c < 1.0 {
        return (k as u64 + 1).min(steps);
    }
    (whole_below((k + 1) as f64 * c) as u64).min(steps)
}

/// Loads the scene and applies the overrides; prints its warnings.
pub fn load(args: &SimArgs, quiet: bool) -> Result<Scene, CliError> {
    let limits = limits(args);
    let mut scene = motes_scene::load_with_limits(&args.scene, &limits)?;
    if !quiet {
        for w in scene.warnings_plain() {
            eprintln!("{w}");
        }
    }
    if let Some(d) = args.duration {
        if !(d > 0.0 && d.is_finite()) {
            return Err(CliError::Usage(format!("--duration must be a positive number of seconds, got {d}")));
        }
        scene.set_duration(d as f64);
    }
    if let Some(n) = args.steps {
        if args.duration.is_some() {
            return Err(CliError::Usage("give --duration or --steps, not both".into()));
        }
        if n == 0 {
            return Err(CliError::Usage("--steps must be at least 1".into()));
        }
        scene.set_steps(n);
    }
    if let Some(f) = args.fps {
        if !(f > 0.0 && f.is_finite()) {
            return Err(CliError::Usage(format!("--fps must be positive, got {f}")));
        }
        if f as f64 > 1.0 / scene.step_length() * (1.0 + 1e-6) {
            return Err(CliError::Usage(format!(
                "--fps {f} asks for more frames than there are steps ({:.4} per second): give at most that, or a scene with a smaller dt",
                1.0 / scene.step_length()
            )));
        }
        scene.fps = f;
    }
    if let Some(s) = args.seed {
        scene.system.settings.seed = s;
    }
    within_limits(&scene)?;
    Ok(scene)
}

/// The limits of the command line over the defaults.
pub fn limits(args: &SimArgs) -> motes_scene::Limits {
    let d = motes_scene::Limits::default();
    motes_scene::Limits {
        max_memory: args.max_memory.map_or(d.max_memory, |m| m.saturating_mul(1 << 20)),
        max_steps: args.max_steps.unwrap_or(d.max_steps),
        hard_memory: args.max_memory.is_some(),
        hard_steps: args.max_steps.is_some(),
    }
}

/// The run's sub-steps (after --duration, --steps, --frame or --time) within the limit.
/// The limit is the one in force for the scene (its `[limits]` over the defaults, or the
/// command line's), as loading found it.
pub fn within_limits(scene: &Scene) -> Result<(), CliError> {
    let substeps = scene.steps.checked_mul(scene.system.settings.substeps.max(1) as u64);
    let max = scene.budget.max_steps;
    match substeps {
        Some(n) if n <= max => Ok(()),
        _ => Err(CliError::Usage(format!(
            "the run asks for {} sub-steps, above the limit of {max:.3e}: shorten it, or allow it with --max-steps N",
            substeps.map_or("more than 1.8e19".into(), |n| format!("{:.3e}", n as f64)),
            max = max as f64
        ))),
    }
}

/// The thread pool the run uses.
pub fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(CliError::Usage("--threads must be at least 1".into()));
        }
        if n > 1024 {
            return Err(CliError::Usage(format!(
                "--threads {n} is more than 1024; results do not depend on it, so give at most the cores you have"
            )));
        }
        b = b.num_threads(n);
    }
    b.build().map_err(|e| CliError::Run(format!("cannot start the thread pool: {e}")))
}

/// Ctrl-C, SIGTERM or SIGHUP set this; the frame loop finishes the current step and stops
/// (writing its final checkpoint and logs). A second one ends the process at once with exit
/// code 130, after removing the temporary files being written: no partial file is left.
pub fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        let f = flag.clone();
        let _ = ctrlc::set_handler(move || {
            if f.swap(true, Ordering::SeqCst) {
                motes_io::remove_pending();
                eprintln!("motes: interrupted again: stopped at once; no partial file is left");
                std::process::exit(130);
            }
        });
        flag
    })
    .clone()
}

/// Steps `scene` frame by frame, calling `on_step` after each step (with the steps done since
/// time 0) and `on_frame` after each frame. Returns the frames done and whether the run was
/// interrupted.
pub fn run_frames(
    scene: &mut Scene,
    first_frame: usize,
    quiet: bool,
    interrupted: &AtomicBool,
    mut on_step: impl FnMut(u64, &mut motes::ParticleSystem) -> Result<(), CliError>,
    mut on_frame: impl FnMut(&FrameStats, &mut Scene) -> Result<(), CliError>,
) -> Result<(usize, bool), CliError> {
    let dt = scene.step_length();
    let steps = scene.steps;
    let frames = frame_count(steps, dt, scene.fps as f64);
    let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(frames as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} frames  {elapsed} elapsed, ETA {eta}  {msg}")
                .expect("a valid template"),
        );
        b
    });
    let mut steps_done: u64 = scene.system.substeps_done() / scene.system.settings.substeps.max(1) as u64;
    // What the scene camera sees, for levels of detail and simulate-when-visible emitters.
    let view = motes_view::scene_view::SceneView::of(&scene.system, &scene.render);
    if let Some(b) = &bar {
        b.set_position(first_frame.min(frames) as u64);
    }
    for k in first_frame..frames {
        let sys = &mut scene.system;
        let target = frame_end(k, frames, steps, dt, scene.fps as f64);
        let mut fs = FrameStats { index: k, ..Default::default() };
        while steps_done < target {
            // Looked at before every step, so a long frame stops within one step.
            if interrupted.load(Ordering::SeqCst) {
                if let Some(b) = &bar {
                    b.abandon();
                }
                return Ok((k, true));
            }
            if let Some(v) = &view {
                sys.view = Some(v.at(sys.time() as f32));
            }
            let st: StepStats = sys.step().map_err(|e| CliError::Run(e.to_string()))?;
            fs.born += st.born;
            fs.died += st.died;
            fs.collisions += st.collisions;
            fs.particle_steps += st.alive as f64;
            fs.steps += 1;
            steps_done += 1;
            on_step(steps_done, sys)?;
        }
        fs.time = sys.time();
        fs.alive = sys.particles().len();
        on_frame(&fs, scene)?;
        if let Some(b) = &bar {
            b.set_message(format!("{} alive", fs.alive));
            b.inc(1);
        }
        if interrupted.load(Ordering::SeqCst) {
            if let Some(b) = &bar {
                b.abandon();
            }
            return Ok((k + 1, true));
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok((frames, false))
}
