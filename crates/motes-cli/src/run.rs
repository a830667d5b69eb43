//! `motes run`, `motes validate`, `motes info`.

use crate::checkpoint;
use crate::cli::RunArgs;
use crate::diagnostics_log::DiagnosticsLog;
use crate::error::CliError;
use crate::frames::{self, FrameStats};
use std::io::Write;
use std::time::Instant;

pub fn run(a: &RunArgs) -> Result<(), CliError> {
    let mut scene = frames::load(&a.sim, a.quiet)?;
    let pool = frames::pool(a.sim.threads)?;
    let interrupted = frames::interrupt_flag();
    if a.checkpoint_every == Some(0) {
        return Err(CliError::Usage("--checkpoint-every must be at least 1".into()));
    }
    let ckp_path = a.checkpoint.clone().unwrap_or_else(|| {
        let stem =
            std::path::Path::new(&a.sim.scene).file_stem().map_or("scene".into(), |s| s.to_string_lossy().to_string());
        std::path::PathBuf::from(format!("{stem}.checkpoint"))
    });
    let first = match &a.resume {
        Some(path) => {
            let done = checkpoint::resume(path, &mut scene)?;
            if !a.quiet {
                eprintln!("resuming {} from frame {done} (t = {:.4} s)", a.sim.scene, scene.system.time());
            }
            done as usize
        }
        None => 0,
    };
    if a.diagnostics_every == Some(0) {
        return Err(CliError::Usage("--diagnostics-every must be at least 1".into()));
    }
    check_network_outputs(&a.network, &scene)?;
    let scene_log = scene.diagnostics.clone();
    let log_path = a.diagnostics.clone().or_else(|| scene_log.as_ref().and_then(|d| d.file.clone()));
    let mut log = match log_path {
        Some(path) if !a.no_diagnostics => {
            let every = a.diagnostics_every.or(scene_log.as_ref().map(|d| d.every)).unwrap_or(1);
            let style = crate::diagnostics_log::Style {
                per_atom: scene_log.as_ref().is_some_and(|d| d.per_atom),
                units: scene_log.as_ref().map(|d| d.units).unwrap_or_default(),
            };
            let steps = scene.system.substeps_done() / scene.system.settings.substeps.max(1) as u64;
            // A resumed run continues the log: the rows before the resumed step are kept.
            let mut log = match &a.resume {
                Some(_) => DiagnosticsLog::resume(&path, every, style, steps)?,
                None => DiagnosticsLog::create(&path, every, style)?,
            };
            if a.resume.is_none() || steps.is_multiple_of(every as u64) {
                pool.install(|| log.row(steps, &mut scene.system))?;
            }
            Some(log)
        }
        _ => None,
    };
    let mut out = std::io::stdout();
    if !a.quiet {
        let _ = writeln!(
            out,
            "{:>6} {:>10} {:>9} {:>8} {:>8} {:>10} {:>14}",
            "frame", "time (s)", "alive", "born", "died", "collisions", "kinetic (J)"
        );
    }
    if a.profile {
        scene.system.set_profiling(true);
    }
    let start = Instant::now();
    let mut total = FrameStats::default();
    let every = a.checkpoint_every;
    let mut last_written = None;
    let ran = pool.install(|| {
        let log = std::cell::RefCell::new(&mut log);
        let on_step = |steps: u64, sys: &mut motes::ParticleSystem| match log.borrow_mut().as_mut() {
            Some(log) => log.sample(steps, sys),
            None => Ok(()),
        };
        frames::run_frames(&mut scene, first, a.quiet, &interrupted, on_step, |fs, scene| {
            total.particle_steps += fs.particle_steps;
            total.steps += fs.steps;
            if !a.quiet {
                // A closed pipe (`| head`) ends the run quietly; it is not a crash.
                writeln!(
                    out,
                    "{:>6} {:>10.4} {:>9} {:>8} {:>8} {:>10} {:>14.6e}",
                    fs.index,
                    fs.time,
                    fs.alive,
                    fs.born,
                    fs.died,
                    fs.collisions,
                    scene.system.kinetic_energy()
                )
                .map_err(|_| CliError::PipeClosed)?;
            }
            let frames_done = fs.index as u64 + 1;
            if every.is_some_and(|n| frames_done.is_multiple_of(n)) {
                // The log's rows first: the checkpoint never gets ahead of the published log.
                if let Some(log) = log.borrow_mut().as_mut() {
                    log.publish()?;
                }
                checkpoint::write(&ckp_path, scene, frames_done)?;
                last_written = Some(frames_done);
            }
            Ok(())
        })
    });
    // The log keeps its rows up to an interruption or a blow-up (they say what went wrong);
    // if it cannot be written, that is reported without hiding what stopped the run.
    if let Some(log) = log.take() {
        let rows = log.rows;
        match log.finish() {
            Ok(path) if !a.quiet => eprintln!("diagnostics: {rows} rows written to {}", path.display()),
            Ok(_) => {}
            Err(e) if ran.is_ok() => return Err(e),
            Err(e) => e.print(),
        }
    }
    // A run that blew up still says where its time went.
    if ran.is_err()
        && let Some(p) = scene.system.profile()
    {
        crate::profile_report::print_step(&mut out, p, total.steps);
    }
    let (done, stopped) = ran?;
    write_networks(&a.network, &scene, a.quiet)?;
    if every.is_some() && last_written != Some(done as u64) {
        checkpoint::write(&ckp_path, &scene, done as u64)?;
    }
    let secs = start.elapsed().as_secs_f64();
    let _ = writeln!(
        out,
        "{} frames, {} steps, {:.3e} particle-steps in {secs:.3} s: {:.3e} particle-steps/s",
        done - first.min(done),
        total.steps,
        total.particle_steps,
        total.particle_steps / secs.max(1e-9)
    );
    if let Some(p) = scene.system.profile() {
        crate::profile_report::print_step(&mut out, p, total.steps);
    }
    if a.bench && !stopped {
        let mut bare = frames::load(&a.sim, true)?.system;
        let t = Instant::now();
        let mut particle_steps = 0.0;
        pool.install(|| {
            for _ in 0..total.steps {
                particle_steps += bare.step().map(|s| s.alive as f64).unwrap_or(0.0);
            }
        });
        let bare_secs = t.elapsed().as_secs_f64();
        let (ours, lib) = (total.particle_steps / secs, particle_steps / bare_secs);
        let _ = writeln!(
            out,
            "bare library loop: {lib:.3e} particle-steps/s; motes run: {ours:.3e}; overhead {:+.1} %",
            (lib / ours - 1.0) * 100.0
        );
    }
    if stopped {
        let how = if every.is_some() {
            format!("checkpoint written to {}; resume with: {}", ckp_path.display(), resume_command(&ckp_path))
        } else {
            "run with --checkpoint-every N to be able to resume".to_string()
        };
        return Err(CliError::Interrupted(format!("interrupted after frame {done}; {how}")));
    }
    Ok(())
}

/// The `--network` files: each .obj or .csv, and a scene that grows a network.
fn check_network_outputs(paths: &[std::path::PathBuf], scene: &motes_scene::Scene) -> Result<(), CliError> {
    for p in paths {
        let ext = p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        if !matches!(ext.as_deref(), Some("obj" | "csv")) {
            return Err(CliError::Usage(format!(
                "--network {}: write a network as FILE.obj (OBJ polylines) or FILE.csv",
                p.display()
            )));
        }
    }
    if !paths.is_empty() && !scene.system.interactions.iter().any(|i| i.network().is_some()) {
        return Err(CliError::Usage(
            "--network: this scene grows no network (give it an [[interaction]] venation = { … })".into(),
        ));
    }
    Ok(())
}

/// Writes each interaction's network to every `--network` file (the second network and later
/// to FILE.2.obj, FILE.3.obj …), atomically.
fn write_networks(paths: &[std::path::PathBuf], scene: &motes_scene::Scene, quiet: bool) -> Result<(), CliError> {
    let nets: Vec<&motes::Network> = scene.system.interactions.iter().filter_map(|i| i.network()).collect();
    for path in paths {
        for (k, net) in nets.iter().enumerate() {
            let target = if k == 0 {
                path.clone()
            } else {
                let ext = path.extension().map(|e| e.to_string_lossy().to_string()).unwrap_or_default();
                path.with_extension(format!("{}.{ext}", k + 1))
            };
            let csv = target.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
            let text = if csv { motes_io::network::csv(net) } else { motes_io::network::obj(net) };
            motes_io::write_atomic(&target, text.as_bytes())
                .map_err(|e| CliError::Run(format!("cannot write {}: {e}", target.display())))?;
            if !quiet {
                let lines = net.polylines().len();
                eprintln!("network: {lines} polylines over {} nodes written to {}", net.len(), target.display());
            }
        }
    }
    Ok(())
}

/// This command line again, every flag kept, with `--resume CHECKPOINT` in place of any
/// earlier one: what continues the run as it was asked for.
pub fn resume_command(checkpoint: &std::path::Path) -> String {
    let mut words = vec!["motes".to_string()];
    let mut args = std::env::args_os().skip(1).map(|a| a.to_string_lossy().into_owned());
    while let Some(arg) = args.next() {
        if arg == "--resume" {
            args.next();
        } else if !arg.starts_with("--resume=") {
            words.push(arg);
        }
    }
    words.push("--resume".into());
    words.push(checkpoint.display().to_string());
    let quote = |w: &String| {
        if w.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=:".contains(c)) {
            w.clone()
        } else {
            format!("'{}'", w.replace('\'', "'\\''"))
        }
    };
    words.iter().map(quote).collect::<Vec<_>>().join(" ")
}

pub fn validate(scene: &str) -> Result<(), CliError> {
    let s = motes_scene::load(scene)?;
    // What it asks for, before it is run: the same figures the limits are checked against.
    out!("{}: {}", s.file, s.budget.describe());
    for w in s.warnings_plain() {
        eprintln!("{w}");
    }
    let sys = &s.system;
    out!(
        "{}: ok: {} emitters, {} forces, {} colliders, {} interactions, {} kill rules, {} initial particles; {} steps of dt, ending at t = {} s, {} frames at {} fps; dt {} s, integrator {}, {} warnings",
        s.file,
        sys.emitters.len(),
        sys.forces.len(),
        sys.colliders.len(),
        sys.interactions.len(),
        sys.kill_rules.len(),
        sys.particles().len(),
        s.steps,
        s.end_time(),
        crate::frames::frame_count(s.steps, s.step_length(), s.fps as f64),
        s.fps,
        sys.settings.dt,
        sys.settings.integrator.name(),
        s.warnings.len()
    );
    Ok(())
}
