//! The command line: every flag defined once, help generated from it.

use crate::error::CliError;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

/// A particle-system engine: run, render, view, export, check and describe scenes written as
/// TOML files (or built in: `motes scenes`).
#[derive(Parser, Debug)]
#[command(
    name = "motes",
    version,
    about = "A particle-system engine: run, render, view, export, check and describe particle-system scenes written as TOML files",
    after_help = "Examples:\n  motes render fountain --out fountain.png      a still of a built-in scene\n  motes render fire --out fire.mp4              a video (needs ffmpeg)\n  motes view fireworks                          the live viewer and editor\n  motes export galaxy --format usda --out out/  a cache for Blender or Houdini\n  motes run my-scene.toml --diagnostics e.csv   a run logging energy and momentum\n  motes info campfire                           what a scene holds, in words\n\nScene format: docs/scene-format.md; `motes completions bash` and `motes man` for the shell."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Simulate a scene and print one summary line per frame.
    Run(RunArgs),
    /// Check a scene file and say what it contains; exit code 2 if it is wrong.
    Validate {
        /// A scene file, or the name of a built-in scene (see `motes scenes`).
        scene: String,
    },
    /// Simulate a scene and write every column of every frame for other tools.
    Export(ExportArgs),
    /// Draw a scene: a still (.png), a numbered sequence (frames/%04d.png), a .gif or an .mp4.
    Render(RenderArgs),
    /// List the built-in scenes.
    Scenes,
    /// Simulate and draw scenes for a fixed time each and print particle-steps and frames per
    /// second in a table, headed by the machine's description, to compare machines.
    Bench(BenchArgs),
    /// Open the live viewer and editor: the scene running in a window, every parameter on a
    /// slider, physics plotted as it runs.
    View(ViewArgs),
    /// Describe a scene in words: every table, what each emitter, force, collider and
    /// interaction does, the particles expected alive and the memory.
    Info {
        /// A scene file, or the name of a built-in scene.
        scene: String,
    },
    /// Print a completion script for a shell: `motes completions bash > /etc/bash_completion.d/motes`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff), or with --out write one page per command into a folder.
    Man {
        /// A folder for motes.1, motes-run.1, motes-render.1 … (created if missing).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Options shared by the commands that simulate.
#[derive(Args, Debug, Clone)]
pub struct SimArgs {
    /// A scene file, or the name of a built-in scene (see `motes scenes`).
    pub scene: String,
    /// Simulated seconds, instead of the scene's duration (the whole steps that fit in it).
    #[arg(long)]
    pub duration: Option<f32>,
    /// Steps of dt to simulate, instead of the scene's duration.
    #[arg(long, value_name = "N")]
    pub steps: Option<u64>,
    /// Frames per second of output, instead of the scene's.
    #[arg(long)]
    pub fps: Option<f32>,
    /// Random seed, instead of the scene's.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Allow the particle store this much memory, MiB (default 8192, or the scene's
    /// `[limits] max_memory_mb`).
    #[arg(long, value_name = "MIB")]
    pub max_memory: Option<u64>,
    /// Allow the run this many sub-steps (default 10⁹, or the scene's `[limits] max_steps`).
    #[arg(long, value_name = "N")]
    pub max_steps: Option<u64>,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub sim: SimArgs,
    /// Print nothing but errors and the final line.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write a checkpoint every N frames (and at the end, and when interrupted).
    #[arg(long, value_name = "N")]
    pub checkpoint_every: Option<u64>,
    /// Where checkpoints go. Default: SCENE.checkpoint in the current folder.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Continue from a checkpoint written by an earlier run of the same scene.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Afterwards, time the bare library loop on the same scene for as many steps and report
    /// this command's overhead over it.
    #[arg(long)]
    pub bench: bool,
    /// At the end, print the time each stage of the step took (microseconds per step, share,
    /// nanoseconds per particle handled), slowest first.
    #[arg(long)]
    pub profile: bool,
    /// Log the conserved quantities (kinetic, potential and total energy, momentum, angular
    /// momentum) to this CSV file, overriding the scene's `[diagnostics]` file.
    #[arg(long, value_name = "FILE")]
    pub diagnostics: Option<PathBuf>,
    /// Steps between diagnostics rows (default: the scene's `every`, else 1).
    #[arg(long, value_name = "N")]
    pub diagnostics_every: Option<u32>,
    /// Log nothing, even if the scene has a `[diagnostics]` file.
    #[arg(long, conflicts_with_all = ["diagnostics", "diagnostics_every"])]
    pub no_diagnostics: bool,
    /// At the end, write the network the scene grows (a venation's veins or branches) as
    /// polylines with a radius per vertex: FILE.obj (OBJ lines) or FILE.csv. May be repeated.
    #[arg(long, value_name = "FILE")]
    pub network: Vec<PathBuf>,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Scene files or built-in names (default: fountain, fireworks, fire, smoke, galaxy, lj-melt).
    pub scenes: Vec<String>,
    /// Wall-clock seconds each scene is timed for, after a warm-up of up to as long.
    #[arg(long, default_value_t = 3.0)]
    pub seconds: f64,
    /// Image size of the frames drawn, WIDTHxHEIGHT (default: each scene's).
    #[arg(long)]
    pub size: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub sim: SimArgs,
    /// Output: out.png (a still), frames/%04d.png (a sequence), out.gif or out.mp4 (needs ffmpeg).
    #[arg(long, short)]
    pub out: PathBuf,
    /// At the end, print the time each stage of the step took (slowest first) and each phase of
    /// the frame (simulate, cull, project, bin, sort and blend, volume, bloom, encode).
    #[arg(long)]
    pub profile: bool,
    /// For a still: the frame number to draw (default: the scene's `[render] still` time, else
    /// the frame with the most light).
    #[arg(long)]
    pub frame: Option<usize>,
    /// For a still: the simulation time to draw, seconds.
    #[arg(long, conflicts_with = "frame")]
    pub time: Option<f32>,
    /// Image size, WIDTHxHEIGHT in pixels (default: the size in the scene's render table).
    #[arg(long)]
    pub size: Option<String>,
    /// Number of frames, instead of the scene's duration × fps.
    #[arg(long)]
    pub frames: Option<usize>,
    /// Background colour, #rrggbb.
    #[arg(long)]
    pub background: Option<String>,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum FormatArg {
    /// Binary little-endian PLY, one file per frame, colour as sRGB bytes red, green, blue,
    /// alpha and the radius as radius (Blender, MeshLab, CloudCompare, Houdini).
    Ply,
    /// VTK XML PolyData per frame, compressed binary, plus a .pvd collection (ParaView).
    Vtp,
    /// CSV with a header, one file per frame.
    Csv,
    /// USD text, one file with time samples, streamed (Blender, Houdini, usdview); with
    /// --usd-clips one layer per frame.
    Usda,
    /// Houdini's classic ASCII geometry, one file per frame, Houdini's attribute names and the
    /// emitter's name as a string attribute.
    Geo,
}

/// How exported attributes are named.
#[derive(ValueEnum, Clone, Copy, Debug, Default)]
pub enum AttributesArg {
    /// position, velocity, mass, birth, lifetime, color, size (diameter), rotation, spin, tag, id.
    #[default]
    Motes,
    /// Houdini's: P, v, mass, age, life, Cd, Alpha, pscale (radius), rotation, spin, tag, id.
    Houdini,
}

/// How a PLY export writes colour.
#[derive(ValueEnum, Clone, Copy, Debug, Default)]
pub enum PlyColorArg {
    /// sRGB bytes red, green, blue, alpha (what PLY readers look for), and radius.
    #[default]
    Srgb8,
    /// Linear float r, g, b, a, which keeps colours above 1.
    Linear,
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    #[command(flatten)]
    pub sim: SimArgs,
    /// File format.
    #[arg(long, value_enum)]
    pub format: FormatArg,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Attribute names: motes' own, or Houdini's (P, v, Cd, Alpha, pscale, age, life, id).
    #[arg(long, value_enum, default_value_t)]
    pub attributes: AttributesArg,
    /// Also write the force accumulators (force, newtons: the forces added into them in the
    /// last evaluation; uniform accelerations such as gravity are not among them).
    #[arg(long)]
    pub force: bool,
    /// PLY colour: sRGB bytes (default) or linear floats.
    #[arg(long, value_enum, default_value_t)]
    pub ply_color: PlyColorArg,
    /// With --format usda: write one USD layer per frame (value clips, SCENE.clips/) under a
    /// root SCENE.usda, which opens at once however long the run and can be resumed.
    #[arg(long)]
    pub usd_clips: bool,
    /// With --format vtp: also write each particle's trail as a polyline
    /// (SCENE.trails.NNNNN.vtp and SCENE.trails.pvd); 16 positions unless the scene keeps a trail.
    #[arg(long)]
    pub trails: bool,
    /// Print nothing but errors and the final line.
    #[arg(long, short)]
    pub quiet: bool,
    /// Write a checkpoint every N frames (and at the end, and when interrupted).
    #[arg(long, value_name = "N")]
    pub checkpoint_every: Option<u64>,
    /// Where checkpoints go. Default: OUT/SCENE.checkpoint.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Continue an interrupted export from its checkpoint: the frames after it are written,
    /// those before it are kept (not for USDA, which is one file).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct ViewArgs {
    /// A scene file, or the name of a built-in scene (see `motes scenes`). Default: fountain.
    #[arg(default_value = "fountain")]
    pub scene: String,
    /// Run this many frames (one output frame of the scene each, in lock step), then exit.
    #[arg(long)]
    pub frames: Option<u64>,
    /// With --frames: write the window's last frame to this PNG file.
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// With --frames: print the frame rate and the simulation's share of the frame.
    #[arg(long, requires = "frames")]
    pub report: bool,
    /// Open at this simulation time, seconds (simulated before the window shows).
    #[arg(long, value_name = "SECONDS")]
    pub at: Option<f64>,
    /// With --frames: let the simulation play on its own thread at real time instead of one
    /// output frame per drawn frame (the window does not wait for it).
    #[arg(long, requires = "frames")]
    pub free: bool,
    /// Window size, WIDTHxHEIGHT in points (default 1280x800).
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once('x').ok_or("expected WIDTHxHEIGHT, e.g. 1280x800")?;
    let n = |x: &str| x.trim().parse::<u32>().map_err(|_| format!("`{x}` is not a whole number of points"));
    Ok((n(w)?, n(h)?))
}

pub fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(a) => crate::run::run(&a),
        Command::Validate { scene } => crate::run::validate(&scene),
        Command::Export(a) => crate::export::export(&a),
        Command::Render(a) => crate::render::render(&a),
        Command::Bench(a) => crate::bench::bench(&a),
        Command::Scenes => {
            for (name, about, _) in motes_scene::BUILTIN {
                out!("{name:<10} {about}");
            }
            Ok(())
        }
        Command::Info { scene } => crate::info::info(&scene),
        Command::Completions { shell } => {
            let mut cmd = <Cli as clap::CommandFactory>::command();
            let mut buf = Vec::new();
            clap_complete::generate(shell, &mut cmd, "motes", &mut buf);
            std::io::Write::write_all(&mut std::io::stdout(), &buf).or_else(ignore_closed_pipe)
        }
        Command::Man { out } => man(out.as_deref()),
        Command::View(a) => {
            // A bad scene is bad input (exit code 2), reported before any window opens.
            motes_scene::load(&a.scene).map_err(|e| CliError::Scene(Box::new(e)))?;
            if let Some(t) = a.at
                && !(t.is_finite() && t >= 0.0)
            {
                return Err(CliError::Usage(format!("--at {t}: the time to open at must be a number of seconds ≥ 0")));
            }
            motes_view::run(motes_view::ViewOptions {
                scene: a.scene,
                frames: a.frames,
                screenshot: a.screenshot,
                report: a.report,
                free: a.free,
                at: a.at,
                size: a.size.map(|(w, h)| [w as f32, h as f32]),
            })
            .map_err(CliError::Run)
        }
    }
}

/// A closed stdout (`motes man | head`) is the end of the output, not a failure.
fn ignore_closed_pipe(e: std::io::Error) -> Result<(), CliError> {
    if e.kind() == std::io::ErrorKind::BrokenPipe { Ok(()) } else { Err(CliError::Run(format!("cannot write: {e}"))) }
}

/// `motes man`: the top page to stdout, or every command's page into `out`.
fn man(out: Option<&std::path::Path>) -> Result<(), CliError> {
    let cmd = <Cli as clap::CommandFactory>::command();
    let render = |c: clap::Command| -> Result<Vec<u8>, CliError> {
        let mut buf = Vec::new();
        clap_mangen::Man::new(c)
            .render(&mut buf)
            .map_err(|e| CliError::Run(format!("cannot render the manual: {e}")))?;
        Ok(buf)
    };
    let Some(dir) = out else {
        return std::io::Write::write_all(&mut std::io::stdout(), &render(cmd)?).or_else(ignore_closed_pipe);
    };
    std::fs::create_dir_all(dir).map_err(|e| CliError::Run(format!("cannot create {}: {e}", dir.display())))?;
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        motes_io::write_atomic(&path, bytes).map_err(|e| CliError::Run(format!("cannot write {}: {e}", path.display())))
    };
    for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help") {
        let name = format!("motes-{}", sub.get_name());
        write(&format!("{name}.1"), &render(sub.clone().name(name.clone()))?)?;
    }
    write("motes.1", &render(cmd)?)?;
    out!("manual pages written to {}", dir.display());
    Ok(())
}
