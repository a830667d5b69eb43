//! `motes run`'s diagnostics log: one CSV row of the conserved quantities every N steps,
//! streamed to a temporary file beside the target and renamed over it when the run ends (also
//! when it is interrupted or blows up: the rows up to then are complete), so no half-written
//! file is ever left under the target's name.

use crate::error::CliError;
use motes::ParticleSystem;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// How the log states its numbers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Style {
    /// Energies per particle instead of totals.
    pub per_atom: bool,
    /// The scene's units.
    pub units: motes_scene::Units,
}

impl Style {
    /// The CSV header: LAMMPS's thermo names (temp, pe, ke, etotal, press), units in brackets
    /// in SI and none in reduced units.
    #[must_use]
    pub fn header(&self) -> String {
        let si = self.units == motes_scene::Units::Si;
        let energy = match (si, self.per_atom) {
            (true, false) => " [J]",
            (true, true) => " [J/atom]",
            (false, _) => "",
        };
        let u = |unit: &str| if si { format!(" [{unit}]") } else { String::new() };
        format!(
            "step,time{},alive,temp{},pe{energy},ke{energy},etotal{energy},press{},px{},py{},pz{},lx{},ly{},lz{}",
            u("s"),
            u("K"),
            u("Pa"),
            u("kg m/s"),
            u("kg m/s"),
            u("kg m/s"),
            u("kg m2/s"),
            u("kg m2/s"),
            u("kg m2/s")
        )
    }

    fn boltzmann(&self) -> f64 {
        match self.units {
            motes_scene::Units::Si => motes::diagnostics::BOLTZMANN,
            motes_scene::Units::Reduced => 1.0,
        }
    }
}

/// An open log.
#[derive(Debug)]
pub struct DiagnosticsLog {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<std::fs::File>>,
    every: u64,
    style: Style,
    /// Rows written.
    pub rows: u64,
}

impl DiagnosticsLog {
    /// Starts a log at `path` (written when [`DiagnosticsLog::finish`] is called), a row every
    /// `every` steps.
    pub fn create(path: &Path, every: u32, style: Style) -> Result<Self, CliError> {
        if path.is_dir() {
            return Err(CliError::Usage(format!(
                "{} is a folder: give the diagnostics log a file name",
                path.display()
            )));
        }
        let tmp = motes_io::temp_path(path).map_err(|e| CliError::Usage(format!("{}: {e}", path.display())))?;
        let file = std::fs::File::create(&tmp)
            .map_err(|e| CliError::Run(format!("cannot write the diagnostics log {}: {e}", path.display())))?;
        motes_io::note_pending(&tmp);
        let mut log = DiagnosticsLog {
            path: path.to_path_buf(),
            tmp,
            out: Some(BufWriter::new(file)),
            every: every.max(1) as u64,
            style,
            rows: 0,
        };
        let header = style.header();
        log.write(|w| writeln!(w, "{header}"))?;
        Ok(log)
    }

    /// A log that continues the one at `path` (if any) from step `from`: its rows before
    /// `from` are kept, the rest will be written anew.
    pub fn resume(path: &Path, every: u32, style: Style, from: u64) -> Result<Self, CliError> {
        let earlier = match std::fs::read_to_string(path) {
            Ok(text) => Some(text),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(CliError::Run(format!("cannot read the diagnostics log {}: {e}", path.display()))),
        };
        let mut log = Self::create(path, every, style)?;
        if let Some(text) = earlier {
            let mut lines = text.lines();
            if lines.next() != Some(style.header().as_str()) {
                return Err(CliError::Usage(format!(
                    "{} is not a motes diagnostics log (its first line is not the header): move it away or log elsewhere",
                    path.display()
                )));
            }
            for line in lines {
                let step = line.split(',').next().and_then(|s| s.parse::<u64>().ok());
                if step.is_some_and(|s| s < from) {
                    log.rows += 1;
                    log.write(|w| writeln!(w, "{line}"))?;
                }
            }
        }
        Ok(log)
    }

    fn write(&mut self, f: impl FnOnce(&mut BufWriter<std::fs::File>) -> std::io::Result<()>) -> Result<(), CliError> {
        let out = self.out.as_mut().expect("an open log");
        f(out).map_err(|e| CliError::Run(format!("cannot write the diagnostics log {}: {e}", self.path.display())))
    }

    /// Puts the rows so far at the log's name, atomically, the log staying open: done with
    /// every checkpoint, so that a run killed outright (kill -9, a power cut) and resumed from its
    /// last checkpoint keeps every row before it.
    pub fn publish(&mut self) -> Result<(), CliError> {
        let fail =
            |e: std::io::Error| CliError::Run(format!("cannot write the diagnostics log {}: {e}", self.path.display()));
        self.out.as_mut().expect("an open log").flush().map_err(fail)?;
        let rows = std::fs::read(&self.tmp).map_err(fail)?;
        // Not `write_atomic`: its temporary name is this log's own streaming file.
        let mut copy = self.tmp.clone().into_os_string();
        copy.push(".pub");
        let copy = PathBuf::from(copy);
        motes_io::note_pending(&copy);
        let done = (|| {
            let mut f = std::fs::File::create(&copy)?;
            f.write_all(&rows)?;
            f.sync_all()?;
            std::fs::rename(&copy, &self.path)
        })();
        if done.is_err() {
            let _ = std::fs::remove_file(&copy);
        }
        motes_io::forget_pending(&copy);
        done.map_err(fail)
    }

    /// A row for `sys` after `step` steps, if `step` is a multiple of the interval.
    pub fn sample(&mut self, step: u64, sys: &mut ParticleSystem) -> Result<(), CliError> {
        if step.is_multiple_of(self.every) { self.row(step, sys) } else { Ok(()) }
    }

    /// A row for `sys` after `step` steps.
    pub fn row(&mut self, step: u64, sys: &mut ParticleSystem) -> Result<(), CliError> {
        let d = sys.diagnostics();
        self.rows += 1;
        let norm = if self.style.per_atom { d.alive.max(1) as f64 } else { 1.0 };
        let temp = d.temperature(self.style.boltzmann());
        let press = d.pressure().map_or(String::new(), |p| format!("{p:e}"));
        self.write(|w| {
            writeln!(
                w,
                "{step},{},{},{temp:e},{:e},{:e},{:e},{press},{:e},{:e},{:e},{:e},{:e},{:e}",
                d.time,
                d.alive,
                d.potential / norm,
                d.kinetic / norm,
                d.total() / norm,
                d.momentum.x,
                d.momentum.y,
                d.momentum.z,
                d.angular_momentum.x,
                d.angular_momentum.y,
                d.angular_momentum.z
            )
        })
    }

    /// Flushes the rows and moves the file to its name.
    pub fn finish(mut self) -> Result<PathBuf, CliError> {
        let out = self.out.take().expect("an open log");
        let done = (|| {
            let file = out.into_inner().map_err(std::io::IntoInnerError::into_error)?;
            file.sync_all()?;
            std::fs::rename(&self.tmp, &self.path)
        })();
        match done {
            Ok(()) => Ok(self.path.clone()),
            Err(e) => {
                let _ = std::fs::remove_file(&self.tmp);
                Err(CliError::Run(format!("cannot write the diagnostics log {}: {e}", self.path.display())))
            }
        }
    }
}

impl Drop for DiagnosticsLog {
    fn drop(&mut self) {
        // Not finished (an error on the way out): leave nothing behind.
        if self.out.is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        motes_io::forget_pending(&self.tmp);
    }
}
