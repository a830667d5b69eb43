//! # motes-scene — particle systems as text files
//!
//! A scene is a TOML file: `[simulation]` settings, `[[emitter]]`s, `[[force]]`s,
//! `[[collider]]`s, `[[kill]]` rules and optionally an `[initial]` state file. Every key has a
//! default and a unit (see `docs/scene-format.md`). Loading checks every value and reports all
//! problems at once, each with its file, line and column, the text underlined, what was
//! expected, and a hint ("did you mean …?" for misspelt keys).
//!
//! ```
//! let scene = motes_scene::load_str("fountain.toml", r#"
//!     [simulation]
//!     dt = 0.004
//!     duration = 2.0
//!
//!     [[emitter]]
//!     shape = { cone = { angle_deg = 12 } }
//!     rate = 900
//!     speed = { mean = 6.0, range = 1.0 }
//!     lifetime = { mean = 2.4, range = 0.3 }
//!
//!     [[force]]
//!     gravity = [0, -9.81, 0]
//! "#, None).unwrap();
//! let mut sys = scene.system;
//! sys.step().unwrap();
//! assert!(sys.particles().len() > 0);
//!
//! let err = motes_scene::load_str("typo.toml", "[[emitter]]\nrat = 5\n", None).unwrap_err();
//! assert!(err.to_string().starts_with("typo.toml:2:1:"));
//! assert!(err.plain().contains("did you mean `rate`"));
//! ```

#![warn(missing_docs)]

mod animation_config;
mod builtin;
pub mod builtin_mesh;
mod chain_config;
mod checker;
mod collider_config;
mod convert;
mod copies;
pub mod diagnostic;
pub mod estimate;
mod fire_config;
pub mod forces;
mod formula_config;
mod initial;
mod interaction_config;
pub mod limits;
mod render_config;
pub mod schema;
mod spec;
mod trigger_config;
mod venation_config;
mod volume_config;

pub use builtin::{BUILTIN, builtin};
pub use checker::BUILTIN_TEXTURES;
pub use diagnostic::{Finding, SceneError, Severity};
pub use limits::{Budget, Limits};
pub use render_config::{
    BloomConfig, FlipByConfig, FlipbookConfig, LayerConfig, LightConfig, PropConfig, PropShape, RenderBlend,
    RenderConfig, RenderStyle, SplatFalloff, Tone,
};
pub use venation_config::NetworkLook;
pub use volume_config::{VOLUME_LIGHTS, VolumeConfig};

use motes::ParticleSystem;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A loaded scene: the system, ready to step, and how long to run it.
#[derive(Debug)]
pub struct Scene {
    /// The particle system, at time 0, with its initial particles if the scene has any.
    pub system: ParticleSystem,
    /// How long the scene runs, seconds: `steps × dt`, the last whole step at or before the
    /// scene's `duration` (default 10 s). Set it with [`Scene::set_duration`].
    pub duration: f32,
    /// Steps the run takes (of `dt` each): the scene's `steps`, or the whole steps in its
    /// `duration`.
    pub steps: u64,
    /// Output frames per second. Default 30.
    pub fps: f32,
    /// Positions of trail history kept per particle (0: none). Default 0.
    pub trail: u32,
    /// Warnings found while loading (the scene runs, but perhaps not as meant).
    pub warnings: Vec<Finding>,
    /// How to draw it (`[render]`), checked; defaults when the file has none.
    pub render: RenderConfig,
    /// Mesh props (`[[prop]]`), drawn by the renderer; sphere props may also be colliders.
    /// A venation's leaf blade and walls come after the scene's own.
    pub props: Vec<PropConfig>,
    /// How the networks the interactions grow (veins, branches) are drawn.
    pub networks: Vec<NetworkLook>,
    /// What `motes run` logs of the conserved quantities (`[diagnostics]`), if the scene asks.
    pub diagnostics: Option<DiagnosticsConfig>,
    /// What it asks for: memory at full capacity and sub-steps (checked against [`Limits`]).
    pub budget: Budget,
    /// What each particle tag means: `(tag, name)` for every emitter (by name), fire,
    /// interaction particle group (a galaxy's disks apart) and the initial state.
    pub tags: Vec<(u32, String)>,
    /// Where the scene came from.
    pub file: String,
    /// The scene's text.
    pub text: Arc<str>,
}

/// The whole steps of `dt` seconds in `duration` seconds: the last step ends at or before it
/// (a ratio within 1e-6 of a whole number counts as that number, so that 10 s of 0.004 s is
/// 2,500 steps whatever the rounding of either), at least one.
#[must_use]
pub fn steps_in(duration: f64, dt: f64) -> u64 {
    let r = duration / dt;
    let n = if (r - r.round()).abs() <= 1e-6 * r.max(1.0) { r.round() } else { r.floor() };
    n.clamp(1.0, u64::MAX as f64) as u64
}

impl Scene {
    /// Runs the scene for the whole steps in `seconds` (see [`steps_in`]).
    pub fn set_duration(&mut self, seconds: f64) {
        self.set_steps(steps_in(seconds, self.step_length()));
    }

    /// Runs the scene for `steps` steps (at least one).
    pub fn set_steps(&mut self, steps: u64) {
        self.steps = steps.max(1);
        self.duration = self.end_time() as f32;
    }

    /// The time at which the run ends, seconds (`steps × dt`, as the system's clock counts it).
    #[must_use]
    pub fn end_time(&self) -> f64 {
        (self.steps * self.system.settings.substeps.max(1) as u64) as f64 * self.system.substep_dt64()
    }

    /// One step's length as the system takes it, seconds (dt rounded to f32 in f32 systems).
    #[must_use]
    pub fn step_length(&self) -> f64 {
        self.system.substep_dt64() * self.system.settings.substeps.max(1) as f64
    }
}

/// `[diagnostics]`: a CSV of time, kinetic, potential and total energy, momentum and angular
/// momentum ([`motes::Diagnostics`]), written by `motes run`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DiagnosticsConfig {
    /// The CSV file, relative to the working directory (as the CLI's outputs are). Default
    /// none: `motes run --diagnostics FILE` names it.
    pub file: Option<PathBuf>,
    /// Steps between rows (the first row is the state before the first step). Default 1.
    pub every: u32,
    /// Energies per particle (LAMMPS's `thermo_modify norm yes`) instead of totals. Default
    /// false.
    pub per_atom: bool,
    /// The units the scene is written in, which the log's header states. Default SI.
    pub units: Units,
}

/// The units of a scene's numbers, as its `[diagnostics]` log states them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Units {
    /// SI: metres, seconds, kilograms; energies in joules, temperatures in kelvin.
    #[default]
    Si,
    /// Reduced (Lennard-Jones) units: σ, ε, m and k_B = 1; no unit names in the header.
    Reduced,
}

impl Scene {
    /// Every warning rendered as plain text.
    #[must_use]
    pub fn warnings_plain(&self) -> Vec<String> {
        self.warnings.iter().map(|w| diagnostic::render_plain(&self.file, &self.text, w)).collect()
    }
}

/// Loads a scene from a path, or from a built-in name (see [`BUILTIN`]) if no such file exists.
pub fn load(name_or_path: &str) -> Result<Scene, SceneError> {
    load_with_limits(name_or_path, &Limits::default())
}

/// [`load`] within other [`Limits`] than the defaults (the command line's `--max-memory`).
pub fn load_with_limits(name_or_path: &str, limits: &Limits) -> Result<Scene, SceneError> {
    let path = Path::new(name_or_path);
    if !path.exists()
        && let Some(text) = builtin(name_or_path)
    {
        return load_str_with_limits(&format!("builtin:{name_or_path}"), text, None, limits);
    }
    load_file_with_limits(path, limits)
}

/// Loads a scene file; relative paths inside it are relative to its folder.
pub fn load_file(path: &Path) -> Result<Scene, SceneError> {
    load_file_with_limits(path, &Limits::default())
}

/// The largest scene file read, bytes (a scene is text a person writes).
const MAX_SCENE_BYTES: u64 = 16 << 20;

fn load_file_with_limits(path: &Path, limits: &Limits) -> Result<Scene, SceneError> {
    let file = path.display().to_string();
    let unreadable = |msg: String| SceneError {
        file: file.clone(),
        text: Arc::from(""),
        findings: vec![Finding::error(msg, None).with_help("give a scene file (TOML text) of at most 16 MiB")],
    };
    // A device or a pipe is refused before reading; a huge file is refused by its size.
    if let Ok(meta) = std::fs::metadata(path) {
        if !meta.is_file() {
            return Err(unreadable("cannot read the scene file: it is not a regular file".into()));
        }
        if meta.len() > MAX_SCENE_BYTES {
            return Err(unreadable(format!(
                "the scene file is {}, too large for a scene",
                limits::human_bytes(meta.len())
            )));
        }
    }
    let bytes = std::fs::read(path).map_err(|e| {
        let mut f = Finding::error(format!("cannot read the scene file: {e}"), None);
        if e.kind() == std::io::ErrorKind::NotFound {
            // A bare word is a built-in scene's name, perhaps misspelt (`fountian`).
            let word = path.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
            let near = diagnostic::did_you_mean(&word, BUILTIN.iter().map(|b| b.0));
            f = match near {
                Some(name) => {
                    f.with_help(format!("did you mean the built-in scene `{name}`? (`motes scenes` lists them all)"))
                }
                None => f.with_help(format!(
                    "check the path; built-in scenes are {}",
                    BUILTIN.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")
                )),
            };
        }
        SceneError { file: file.clone(), text: Arc::from(""), findings: vec![f] }
    })?;
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            // Pointed at like any finding: the text up to the bad byte is valid, so its place is
            // the same in the text read with replacement characters.
            let at = e.utf8_error().valid_up_to();
            let byte = e.as_bytes()[at];
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let f = Finding::error(
                format!("the scene file is not UTF-8 text (a byte 0x{byte:02x} here)"),
                Some(at..at + 3),
            )
            .with_help("save the scene file as UTF-8");
            return Err(SceneError { file: file.clone(), text: Arc::from(text), findings: vec![f] });
        }
    };
    let dir = path.parent().map(Path::to_path_buf);
    load_str_with_limits(&file, &text, dir, limits)
}

/// Loads a scene from text; `file` names it in messages, `dir` resolves relative paths.
pub fn load_str(file: &str, text: &str, dir: Option<PathBuf>) -> Result<Scene, SceneError> {
    load_str_with_limits(file, text, dir, &Limits::default())
}

/// [`load_str`] within other [`Limits`] than the defaults.
pub fn load_str_with_limits(
    file: &str,
    text: &str,
    dir: Option<PathBuf>,
    limits: &Limits,
) -> Result<Scene, SceneError> {
    let shared: Arc<str> = Arc::from(text);
    let fail = |findings: Vec<Finding>| SceneError { file: file.to_string(), text: shared.clone(), findings };
    let mut spec: spec::SceneSpec = toml::from_str(text).map_err(|e| fail(vec![parse_finding(&e)]))?;
    let mut ck = checker::Checker { findings: Vec::new(), dir: dir.clone(), source: shared.clone() };
    let mut made = 0;
    copies::expand(&mut spec.emitters, &mut made, &mut ck);
    copies::expand(&mut spec.props, &mut made, &mut ck);
    let (mut system, run) = convert::build(&spec, limits, &mut ck);
    if let Some(init) = &spec.initial {
        let rel = init.file.get_ref();
        let path = dir.clone().unwrap_or_default().join(rel);
        if let Err(e) = initial::load_into(&path, &mut system, run.budget.max_memory) {
            ck.findings.push(Finding::error(format!("{}: {e}", path.display()), Some(init.file.span())).with_help(
                "the initial state is a CSV file with a header naming its columns, or a PLY file whose vertex properties are named so: x, y, z (required), id (kept, unique), vx, vy, vz, mass, r, g, b, a (or red, green, blue, alpha as sRGB bytes), size (or radius), lifetime, rotation, spin, birth; fx, fy, fz, tag, time and step are accepted and not read",
            ));
        }
    }
    let (mut errors, warnings): (Vec<_>, Vec<_>) = ck.findings.into_iter().partition(|f| f.severity == Severity::Error);
    if !errors.is_empty() {
        errors.extend(warnings);
        return Err(fail(errors));
    }
    let duration = ((run.steps * system.settings.substeps.max(1) as u64) as f64 * system.substep_dt64()) as f32;
    Ok(Scene {
        system,
        duration,
        steps: run.steps,
        fps: run.fps,
        trail: run.trail,
        warnings,
        render: run.render,
        props: run.props,
        networks: run.networks,
        diagnostics: run.diagnostics,
        budget: run.budget,
        tags: run.tags,
        file: file.to_string(),
        text: shared,
    })
}

/// A TOML or schema error, with the hint a person needs.
fn parse_finding(e: &toml::de::Error) -> Finding {
    let raw = e.message().trim().to_string();
    let mut f = Finding::error(clarify(&raw), e.span());
    if let Some(unknown) = raw.strip_prefix("unknown field `").and_then(|r| r.split('`').next()) {
        let expected: Vec<&str> =
            raw.split("expected ").nth(1).map(|l| l.split('`').skip(1).step_by(2).collect()).unwrap_or_default();
        let list =
            if expected.is_empty() { String::new() } else { format!("the keys here are {}", expected.join(", ")) };
        f = match diagnostic::did_you_mean(unknown, expected.iter().copied()) {
            Some(m) => f.with_help(format!("did you mean `{m}`? {list}")),
            None => f.with_help(list),
        };
    } else if let Some(variant) = raw.strip_prefix("unknown variant `").and_then(|r| r.split('`').next()) {
        let expected: Vec<&str> =
            raw.split("expected ").nth(1).map(|l| l.split('`').skip(1).step_by(2).collect()).unwrap_or_default();
        if let Some(m) = diagnostic::did_you_mean(variant, expected.iter().copied()) {
            f = f.with_help(format!("did you mean `{m}`? the choices are {}", expected.join(", ")));
        }
    }
    f
}

/// serde's messages for the scene's "this or that" values, in words.
fn clarify(raw: &str) -> String {
    let table = [
        (
            "untagged enum DistSpec",
            "expected a number, or a table { mean, range } (uniform) or { mean, deviation } (normal)",
        ),
        (
            "untagged enum CurveSpec",
            "expected a number, or keys [[time, value], ...], or { keys = [[time, value], ...], ease = \"smooth\" }",
        ),
        (
            "untagged enum TrackSpec",
            "expected keys [[time, value], ...] (a value is a number or [x, y, z]), or { keys = [...], ease = \"smooth\" }",
        ),
        (
            "untagged enum ColorDistSpec",
            "expected a colour (\"#rrggbb\", \"#rrggbbaa\" or [r, g, b, a]) or { mean = colour, range = [r, g, b, a] }",
        ),
        ("untagged enum ColorSpec", "expected a colour: \"#rrggbb\", \"#rrggbbaa\" or [r, g, b, a]"),
        (
            "untagged enum StopSpec",
            "expected a ramp stop: a value (stops spread evenly over the life), or [t, value] at age t from 0 to 1",
        ),
        ("untagged enum DirectionSpec", "expected \"normal\" or an axis [x, y, z]"),
        (
            "untagged enum PositionSpec",
            "expected a position [x, y, z] or keys [{ t, value = [x, y, z], ease = \"linear\" }, ...]",
        ),
        (
            "untagged enum RotationSpec",
            "expected { axis = [x, y, z], angle_deg } or keys [{ t, axis, angle_deg }, ...]",
        ),
    ];
    for (pat, msg) in table {
        if raw.contains(pat) {
            return msg.to_string();
        }
    }
    raw.to_string()
}
