//! `--profile`: where the time went, as a table a person reads. The step's stages (from the
//! core's profile) with microseconds per step, their share and nanoseconds per particle
//! handled; for `motes render`, the frame's phases too.

use std::io::Write;

/// Prints the step's profile: one row per stage that took time, slowest first.
pub fn print_step(out: &mut impl Write, p: &motes::profile::Profile, steps: u64) {
    let total = p.total();
    let _ = writeln!(
        out,
        "profile: {} steps ({} sub-steps), {:.3} s in the step, {:.3} ms a step",
        steps,
        p.substeps,
        total,
        1e3 * total / steps.max(1) as f64
    );
    let steps = steps.max(1);
    let _ =
        writeln!(out, "  {:<28} {:>10} {:>7} {:>12} {:>12}", "stage", "µs/step", "share", "particles", "ns/particle");
    let mut rows: Vec<_> = p.stages().filter(|(_, s)| s.seconds > 0.0).collect();
    rows.sort_by(|a, b| b.1.seconds.total_cmp(&a.1.seconds));
    for (stage, s) in rows {
        let share = s.seconds / total.max(1e-12);
        if share < 0.0005 {
            continue;
        }
        let per_sub = s.particles as f64 / p.substeps.max(1) as f64;
        // A stage that ran on an empty store has no time per particle.
        let per_particle =
            if s.particles > 0 { format!("{:.2}", 1e9 * s.seconds / s.particles as f64) } else { "-".to_string() };
        let _ = writeln!(
            out,
            "  {:<28} {:>10.1} {:>6.1}% {:>12.0} {:>12}",
            stage.name(),
            1e6 * s.seconds / steps as f64,
            100.0 * share,
            per_sub,
            per_particle
        );
    }
}

/// The frame's phases summed over the frames drawn, seconds.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderTotals {
    pub frames: u64,
    pub particles: u64,
    pub simulate: f64,
    pub cull: f64,
    pub project: f64,
    pub bin: f64,
    pub blend: f64,
    pub volume: f64,
    pub post: f64,
    pub encode: f64,
    /// Closing the output after the last frame (waiting for ffmpeg, writing the GIF).
    pub finish: f64,
}

impl RenderTotals {
    /// The time in the renderer's own phases so far (cull to bloom), seconds.
    pub fn drawing(&self) -> f64 {
        self.cull + self.project + self.bin + self.blend + self.volume + self.post
    }

    /// Adds one frame's renderer timings.
    pub fn add(&mut self, t: &motes_render::Timings) {
        self.project += t.project;
        self.bin += t.bin;
        self.blend += t.blend;
        self.volume += t.volume;
        self.post += t.post;
    }
}

/// Prints the render's phases per frame.
pub fn print_render(out: &mut impl Write, r: &RenderTotals) {
    if r.frames == 0 {
        let _ = writeln!(out, "render profile: no frame was drawn");
        return;
    }
    let n = r.frames as f64;
    let phases = [
        ("simulate", r.simulate),
        ("cull, network meshes", r.cull),
        ("project", r.project),
        ("bin into tiles", r.bin),
        ("depth sort and blend", r.blend),
        ("volume (splat, march)", r.volume),
        ("bloom", r.post),
        ("tone map, encode, write", r.encode),
        ("finish (ffmpeg, GIF)", r.finish),
    ];
    let total: f64 = phases.iter().map(|p| p.1).sum();
    let _ = writeln!(
        out,
        "render profile: {} frame{}, {:.0} particles a frame on average, {:.1} ms a frame ({:.1} frames/s)",
        r.frames,
        if r.frames == 1 { "" } else { "s" },
        r.particles as f64 / n,
        1e3 * total / n,
        n / total.max(1e-12)
    );
    let _ = writeln!(out, "  {:<28} {:>10} {:>7}", "phase", "ms/frame", "share");
    for (name, secs) in phases {
        if secs > 0.0 {
            let _ = writeln!(out, "  {:<28} {:>10.3} {:>6.1}%", name, 1e3 * secs / n, 100.0 * secs / total.max(1e-12));
        }
    }
}
