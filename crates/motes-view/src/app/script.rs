//! The scripted run of `motes view --frames N`: lock step or free running, the report of frame
//! rate and the simulation's share, the screenshot of the last frame, and the exit.

use super::ViewerApp;
use crate::worker::Command;
use eframe::egui;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The scripted run of `--frames N`: the simulation advances one output frame per drawn frame
/// (in lock step, so the picture is reproducible), then the window's last frame is saved.
pub struct Script {
    /// Frames still to run.
    pub frames_left: u64,
    /// Where to write the last frame, PNG.
    pub screenshot: Option<PathBuf>,
    /// Print frame rate and the simulation's share.
    pub report: bool,
    /// Let the simulation play on its own thread instead of one output frame per drawn frame
    /// (shows that drawing does not wait for the simulation).
    pub free: bool,
    started: Option<Instant>,
    sim_time_at_start: f64,
    frames_done: u64,
    sim_seconds: f64,
    particles: u64,
    shot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    requested: bool,
    requested_at: Option<Instant>,
    reported: bool,
    /// Why the scripted run failed, if it did (read after the window closes).
    pub failure: Arc<Mutex<Option<String>>>,
}

impl Script {
    /// A script of `frames` frames.
    #[must_use]
    pub fn new(frames: u64, screenshot: Option<PathBuf>, report: bool, free: bool) -> Self {
        Script {
            frames_left: frames,
            screenshot,
            report,
            free,
            started: None,
            sim_time_at_start: 0.0,
            frames_done: 0,
            sim_seconds: 0.0,
            particles: 0,
            shot: Arc::default(),
            requested: false,
            requested_at: None,
            reported: false,
            failure: Arc::default(),
        }
    }
}

impl ViewerApp {
    /// The scripted run's lock step, report, screenshot and exit; otherwise a slow repaint.
    pub(super) fn script_frame(&mut self, ctx: &egui::Context) {
        let Some(script) = &mut self.script else {
            ctx.request_repaint_after(std::time::Duration::from_millis(250));
            return;
        };
        ctx.request_repaint();
        if script.frames_left > 0 && script.free {
            if script.started.is_none() {
                script.started = Some(Instant::now());
                script.sim_time_at_start = self.worker.with_frame(|f| f.time);
                self.worker.send(Command::Play);
            }
            script.particles += self.worker.with_frame(|f| f.positions.len()) as u64;
            script.frames_left -= 1;
            script.frames_done += 1;
            return;
        }
        if script.frames_left > 0 {
            if script.started.is_none() {
                script.started = Some(Instant::now());
            }
            let steps = ((1.0 / (self.look.fps.max(1.0) * self.look.config.settings.dt.max(1e-9) as f32)).round()
                as u32)
                .max(1);
            let t0 = Instant::now();
            self.worker.send(Command::Step(steps));
            self.worker.sync();
            script.sim_seconds += t0.elapsed().as_secs_f64();
            script.particles += self.worker.with_frame(|f| f.positions.len()) as u64;
            script.frames_left -= 1;
            script.frames_done += 1;
            return;
        }
        let report = script.report && !script.reported;
        script.reported = true;
        if report && script.free {
            let wall = script.started.map_or(0.0, |s| s.elapsed().as_secs_f64()).max(1e-9);
            let n = script.frames_done.max(1) as f64;
            let simulated = self.worker.with_frame(|f| f.time) - script.sim_time_at_start;
            println!(
                "{} frames in {wall:.2} s: {:.1} frames/s drawn with {:.0} particles on average while the simulation ran on its own thread at {:.2}× real time ({:.2} ms per step)",
                script.frames_done,
                n / wall,
                script.particles as f64 / n,
                simulated / wall,
                self.plots.mean_step_seconds(200) * 1e3
            );
        } else if report {
            let wall = script.started.map_or(0.0, |s| s.elapsed().as_secs_f64()).max(1e-9);
            let n = script.frames_done.max(1) as f64;
            println!(
                "{} frames in {wall:.2} s: {:.1} frames/s with {:.0} particles on average; simulation {:.1} ms per frame ({:.0} % of the frame)",
                script.frames_done,
                n / wall,
                script.particles as f64 / n,
                script.sim_seconds / n * 1e3,
                100.0 * script.sim_seconds / wall
            );
        }
        match &script.screenshot {
            None => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
            Some(path) => {
                if !script.requested {
                    script.requested = true;
                    let slot = script.shot.clone();
                    let ctx2 = ctx.clone();
                    ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(egui::ScreenshotCallback::new(
                        move |image| {
                            *crate::worker::lock(&slot) = Some(image);
                            ctx2.request_repaint();
                        },
                    )));
                    script.requested_at = Some(Instant::now());
                } else if let Some(image) = crate::worker::lock(&script.shot).take() {
                    match write_png(path, &image) {
                        Ok(()) => println!("wrote {}", path.display()),
                        Err(e) => {
                            *crate::worker::lock(&script.failure) =
                                Some(format!("cannot write {}: {e}", path.display()))
                        }
                    }
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                } else if script.requested_at.is_some_and(|t| t.elapsed().as_secs() >= 20) {
                    *crate::worker::lock(&script.failure) =
                        Some("the window gave no screenshot within 20 s (is OpenGL working?)".into());
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
        }
    }
}

/// Writes the window's image as a PNG, atomically.
fn write_png(path: &std::path::Path, image: &egui::ColorImage) -> std::io::Result<()> {
    let [w, h] = image.size;
    let mut bytes = Vec::with_capacity(w * h * 4);
    for p in &image.pixels {
        bytes.extend_from_slice(&p.to_srgba_unmultiplied());
    }
    let png = motes_render::encode_png(w as u32, h as u32, &bytes).map_err(std::io::Error::other)?;
    motes_io::write_atomic(path, &png)
}
