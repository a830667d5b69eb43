//! `motes export`: one file per frame (or one USDA file), every column an attribute.

use crate::cli::{ExportArgs, FormatArg};
use crate::error::CliError;
use crate::frames;
use motes_io::{usda::UsdaWriter, write_atomic};
use std::time::Instant;

pub fn export(a: &ExportArgs) -> Result<(), CliError> {
    let mut scene = frames::load(&a.sim, a.quiet)?;
    let pool = frames::pool(a.sim.threads)?;
    std::fs::create_dir_all(&a.out).map_err(|e| CliError::Run(format!("cannot create {}: {e}", a.out.display())))?;
    let interrupted = frames::interrupt_flag();
    let mut pvd: Vec<(f64, String)> = Vec::new();
    let mut usda = UsdaWriter::new(scene.fps as f64);
    let stem =
        std::path::Path::new(&a.sim.scene).file_stem().map_or("frame".to_string(), |s| s.to_string_lossy().to_string());
    if a.checkpoint_every == Some(0) {
        return Err(CliError::Usage("--checkpoint-every must be at least 1".into()));
    }
    let ckp_path = a.checkpoint.clone().unwrap_or_else(|| a.out.join(format!("{stem}.checkpoint")));
    let first = match &a.resume {
        Some(_) if matches!(a.format, FormatArg::Usda) => {
            return Err(CliError::Usage(
                "a USDA export is one file written at the end: it cannot be resumed; export it again".into(),
            ));
        }
        Some(path) => {
            let done = crate::checkpoint::resume(path, &mut scene)?;
            let frames = frames::frame_count(scene.steps, scene.step_length(), scene.fps as f64) as u64;
            if matches!(a.format, FormatArg::Vtp) {
                // The collection lists the frames already written, at their times.
                // Each at the time the system had after the frame's last step, as written then.
                let (steps, dt, fps) = (scene.steps, scene.step_length(), scene.fps as f64);
                let (substeps, h) = (scene.system.settings.substeps.max(1) as u64, scene.system.substep_dt64());
                pvd.extend((0..done as usize).map(|k| {
                    let end = frames::frame_end(k, frames as usize, steps, dt, fps);
                    ((end * substeps) as f64 * h, format!("{stem}.{k:05}.vtp"))
                }));
            }
            done as usize
        }
        None => 0,
    };
    let every = a.checkpoint_every;
    let mut last_written = None;
    let start = Instant::now();
    let (done, stopped) = pool.install(|| {
        frames::run_frames(
            &mut scene,
            first,
            a.quiet,
            &interrupted,
            |_, _| Ok(()),
            |fs, scene| {
                let p = scene.system.particles();
                let name = |ext: &str| format!("{stem}.{:05}.{ext}", fs.index);
                let write = |file: &str, bytes: &[u8]| {
                    let path = a.out.join(file);
                    write_atomic(&path, bytes)
                        .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
                };
                match a.format {
                    FormatArg::Ply => write(
                        &name("ply"),
                        &motes_io::ply::to_ply(p, &format!("motes frame {} time {}", fs.index, fs.time)),
                    )?,
                    FormatArg::Csv => {
                        let step = scene.system.substeps_done() / scene.system.settings.substeps.max(1) as u64;
                        write(&name("csv"), motes_io::csv::to_csv(p, fs.time, step).as_bytes())?
                    }
                    FormatArg::Vtp => {
                        let file = name("vtp");
                        write(&file, motes_io::vtp::to_vtp(p).as_bytes())?;
                        pvd.push((fs.time, file));
                        // Keep the collection current, so an interrupted export still opens.
                        write(&format!("{stem}.pvd"), motes_io::vtp::to_pvd(&pvd).as_bytes())?;
                    }
                    FormatArg::Usda => usda.add_frame(fs.time, p),
                }
                let frames_done = fs.index as u64 + 1;
                if every.is_some_and(|n| frames_done.is_multiple_of(n)) {
                    crate::checkpoint::write(&ckp_path, scene, frames_done)?;
                    last_written = Some(frames_done);
                }
                Ok(())
            },
        )
    })?;
    if matches!(a.format, FormatArg::Usda) {
        let path = a.out.join(format!("{stem}.usda"));
        write_atomic(&path, usda.finish().as_bytes())
            .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))?;
    }
    if every.is_some() && last_written != Some(done as u64) {
        crate::checkpoint::write(&ckp_path, &scene, done as u64)?;
    }
    out!("{} frames exported to {} in {:.3} s", done - first.min(done), a.out.display(), start.elapsed().as_secs_f64());
    if stopped {
        let how = if every.is_some() {
            format!("resume with: {}", crate::run::resume_command(&ckp_path))
        } else {
            "export with --checkpoint-every N to be able to resume".into()
        };
        return Err(CliError::Interrupted(format!(
            "interrupted after frame {done}; every file written is complete; {how}"
        )));
    }
    Ok(())
}
