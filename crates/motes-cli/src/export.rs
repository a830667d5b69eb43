//! `motes export`: one file per frame (or one USDA file), every column an attribute, the first
//! frame the state at t = 0; beside them the scene's tag table (`SCENE.tags.csv`).

use crate::cli::{AttributesArg, ExportArgs, FormatArg, PlyColorArg};
use crate::error::CliError;
use crate::frames;
use motes_io::usda::{UsdClipWriter, UsdaWriter};
use motes_io::{ExportOptions, Naming, TagNames, write_atomic};
use std::path::Path;
use std::time::Instant;

/// Writes frames as they come, in one format.
struct Exporter<'a> {
    format: FormatArg,
    out: &'a Path,
    stem: String,
    opts: ExportOptions,
    tags: TagNames,
    trails: bool,
    /// The VTP collection: `(time, file)` of every frame written.
    pvd: Vec<(f64, String)>,
    trail_pvd: Vec<(f64, String)>,
    usd: Option<UsdOut>,
}

/// A USD export: one streamed file, or value clips (a layer per frame).
enum UsdOut {
    File(UsdaWriter),
    Clips(UsdClipWriter),
}

impl UsdOut {
    fn add_frame(&mut self, time: f64, p: &motes::Particles) -> std::io::Result<()> {
        match self {
            UsdOut::File(w) => w.add_frame(time, p),
            UsdOut::Clips(w) => w.add_frame(time, p),
        }
    }

    fn frames(&self) -> usize {
        match self {
            UsdOut::File(w) => w.frames(),
            UsdOut::Clips(w) => w.frames(),
        }
    }

    /// Completes the export: the file is joined from its spools (clips are complete after
    /// every frame).
    fn finish(self) -> std::io::Result<()> {
        match self {
            UsdOut::File(w) => w.finish(),
            UsdOut::Clips(_) => Ok(()),
        }
    }
}

impl Exporter<'_> {
    fn write(&self, file: &str, bytes: &[u8]) -> Result<(), CliError> {
        let path = self.out.join(file);
        write_atomic(&path, bytes).map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
    }

    /// Writes file number `index` (0: the state at t = 0) at simulation time `time` after `step`
    /// steps.
    fn frame(&mut self, index: usize, time: f64, step: u64, p: &motes::Particles) -> Result<(), CliError> {
        let name = |ext: &str| format!("{}.{index:05}.{ext}", self.stem);
        match self.format {
            FormatArg::Ply => self.write(
                &name("ply"),
                &motes_io::ply::to_ply(
                    p,
                    time,
                    &format!("motes frame {index} time {} step {step}", motes_io::clean_time(time)),
                    &self.tags,
                    &self.opts,
                ),
            )?,
            FormatArg::Geo => self.write(&name("geo"), motes_io::geo::to_geo(p, time, &self.tags).as_bytes())?,
            FormatArg::Csv => self.write(&name("csv"), motes_io::csv::to_csv(p, time, step, &self.opts).as_bytes())?,
            FormatArg::Vtp => {
                let file = name("vtp");
                self.write(&file, &motes_io::vtp::to_vtp(p, time, &self.opts))?;
                self.pvd.push((time, file));
                // Keep the collection current, so an interrupted export still opens.
                self.write(&format!("{}.pvd", self.stem), motes_io::vtp::to_pvd(&self.pvd).as_bytes())?;
                if self.trails {
                    let file = format!("{}.trails.{index:05}.vtp", self.stem);
                    self.write(&file, &motes_io::vtp::trails_to_vtp(p, time))?;
                    self.trail_pvd.push((time, file));
                    self.write(
                        &format!("{}.trails.pvd", self.stem),
                        motes_io::vtp::to_pvd(&self.trail_pvd).as_bytes(),
                    )?;
                }
            }
            FormatArg::Usda => {
                let w = self.usd.as_mut().expect("made for USDA exports");
                w.add_frame(time, p)
                    .map_err(|e| CliError::Run(format!("cannot write frame {index} of the USD export: {e}")))?;
            }
        }
        Ok(())
    }
}

/// The time a cache stamps on a frame: the steps taken times the scene's dt as written (an f32
/// system steps by dt rounded to f32, whose sum would print as 10.000000474974513 for 10 s).
fn nominal_time(sys: &motes::ParticleSystem) -> f64 {
    sys.substeps_done() as f64 * sys.settings.dt / f64::from(sys.settings.substeps.max(1))
}

pub fn export(a: &ExportArgs) -> Result<(), CliError> {
    let mut scene = frames::load(&a.sim, a.quiet)?;
    let pool = frames::pool(a.sim.threads)?;
    std::fs::create_dir_all(&a.out).map_err(|e| CliError::Run(format!("cannot create {}: {e}", a.out.display())))?;
    let interrupted = frames::interrupt_flag();
    let stem =
        std::path::Path::new(&a.sim.scene).file_stem().map_or("frame".to_string(), |s| s.to_string_lossy().to_string());
    if a.checkpoint_every == Some(0) {
        return Err(CliError::Usage("--checkpoint-every must be at least 1".into()));
    }
    if a.trails && !matches!(a.format, FormatArg::Vtp) {
        return Err(CliError::Usage("--trails writes polylines as VTP: use it with --format vtp".into()));
    }
    if a.trails && scene.system.particles().history_len().is_none() {
        // The scene keeps no trail: keep 16 positions (the scene's `trail = N` sets another).
        scene.system.particles_mut().enable_history(16);
    }
    let opts = ExportOptions {
        naming: match a.attributes {
            AttributesArg::Motes => Naming::Motes,
            AttributesArg::Houdini => Naming::Houdini,
        },
        force: a.force,
        linear_color: matches!(a.ply_color, PlyColorArg::Linear),
    };
    let tags = TagNames(scene.tags.clone());
    if a.usd_clips && !matches!(a.format, FormatArg::Usda) {
        return Err(CliError::Usage("--usd-clips is a way of writing USD: use it with --format usda".into()));
    }
    let usd = match a.format {
        FormatArg::Usda if a.usd_clips => Some(UsdOut::Clips(
            UsdClipWriter::create(&a.out, &stem, scene.fps as f64, tags.clone(), opts)
                .map_err(|e| CliError::Run(format!("cannot start the USD clips in {}: {e}", a.out.display())))?,
        )),
        FormatArg::Usda => Some(UsdOut::File(
            UsdaWriter::create(&a.out.join(format!("{stem}.usda")), scene.fps as f64, tags.clone(), opts)
                .map_err(|e| CliError::Run(format!("cannot start the USDA file in {}: {e}", a.out.display())))?,
        )),
        _ => None,
    };
    let mut ex = Exporter {
        format: a.format,
        out: &a.out,
        stem: stem.clone(),
        opts,
        tags,
        trails: a.trails,
        pvd: Vec::new(),
        trail_pvd: Vec::new(),
        usd,
    };
    ex.write(&format!("{stem}.tags.csv"), ex.tags.to_csv().as_bytes())?;
    let ckp_path = a.checkpoint.clone().unwrap_or_else(|| a.out.join(format!("{stem}.checkpoint")));
    let substeps = scene.system.settings.substeps.max(1) as u64;
    let first = match &a.resume {
        Some(_) if matches!(a.format, FormatArg::Usda) && !a.usd_clips => {
            return Err(CliError::Usage(
                "a single-file USDA export is written at the end: it cannot be resumed; export it again, or export with --usd-clips (one layer per frame), which resumes".into(),
            ));
        }
        Some(path) => {
            let done = crate::checkpoint::resume(path, &mut scene)?;
            // The frames already written, at their times: t = 0, then each frame at the time
            // the system had after its last step.
            let (steps, dt, fps) = (scene.steps, scene.step_length(), scene.fps as f64);
            let frames = frames::frame_count(steps, dt, fps);
            let h = scene.system.settings.dt;
            // The checkpoint's own frame at the time it holds (it may be a part frame: the
            // first run ended between two frames), the others where their last step fell.
            let resumed_at = nominal_time(&scene.system);
            let at = |k: usize| match k {
                0 => 0.0,
                k if k == done as usize => resumed_at,
                k => frames::frame_end(k - 1, frames, steps, dt, fps) as f64 * h,
            };
            if let Some(UsdOut::Clips(w)) = &mut ex.usd {
                w.resume(done as usize + 1, scene.system.particles());
            }
            if matches!(a.format, FormatArg::Vtp) {
                ex.pvd.extend((0..=done as usize).map(|k| (at(k), format!("{stem}.{k:05}.vtp"))));
                if a.trails {
                    ex.trail_pvd.extend((0..=done as usize).map(|k| (at(k), format!("{stem}.trails.{k:05}.vtp"))));
                }
            }
            done as usize
        }
        None => {
            ex.frame(0, 0.0, 0, scene.system.particles())?;
            0
        }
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
                let step = scene.system.substeps_done() / substeps;
                ex.frame(fs.index + 1, nominal_time(&scene.system), step, scene.system.particles())?;
                let frames_done = fs.index as u64 + 1;
                if every.is_some_and(|n| frames_done.is_multiple_of(n)) {
                    crate::checkpoint::write(&ckp_path, scene, frames_done)?;
                    last_written = Some(frames_done);
                }
                Ok(())
            },
        )
    })?;
    if let Some(w) = ex.usd.take() {
        if stopped {
            // The frames so far make a whole export: the animation ends where the run stopped.
            out!("interrupted: the USD export holds the {} frames written so far", w.frames());
        }
        let path = a.out.join(format!("{stem}.usda"));
        w.finish().map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))?;
    }
    if every.is_some() && last_written != Some(done as u64) {
        crate::checkpoint::write(&ckp_path, &scene, done as u64)?;
    }
    let written = done - first.min(done) + usize::from(a.resume.is_none());
    out!("{written} frames exported to {} in {:.3} s", a.out.display(), start.elapsed().as_secs_f64());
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
