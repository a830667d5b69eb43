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
    let start = Instant::now();
    let (done, stopped) = pool.install(|| {
        frames::run_frames(
            &mut scene,
            0,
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
                Ok(())
            },
        )
    })?;
    if matches!(a.format, FormatArg::Usda) {
        let path = a.out.join(format!("{stem}.usda"));
        write_atomic(&path, usda.finish().as_bytes())
            .map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))?;
    }
    out!("{done} frames exported to {} in {:.3} s", a.out.display(), start.elapsed().as_secs_f64());
    if stopped {
        return Err(CliError::Interrupted(format!("interrupted after frame {done}; every file written is complete")));
    }
    Ok(())
}
