//! The resources a scene may ask for, checked before anything is allocated or stepped.
//!
//! A scene's memory (its particle columns × capacity, trails, double precision) and its work
//! (sub-steps) are computed at load time in checked arithmetic and refused beyond these limits,
//! with a message that says what was asked, what it costs and how to allow it: `[limits]` in
//! the scene, or `--max-memory` / `--max-steps` on the command line. `motes validate` prints
//! the same figures ([`Budget`]).

use crate::checker::{Checker, span_of};
use crate::spec::SimulationSpec;
use serde::Deserialize;
use toml::Spanned;

/// Limits on what one scene may ask for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Memory for the particle store and `[initial]` files, bytes. Default 8 GiB.
    pub max_memory: u64,
    /// Sub-steps in one run (steps × substeps). Default 10⁹.
    pub max_steps: u64,
    /// `max_memory` was given explicitly (the command line's `--max-memory`, a fuzzer's): a hard
    /// cap that a scene's `[limits]` cannot raise. Default false: a default the scene may raise.
    pub hard_memory: bool,
    /// The same for `max_steps` (`--max-steps`).
    pub hard_steps: bool,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { max_memory: 8 << 30, max_steps: 1_000_000_000, hard_memory: false, hard_steps: false }
    }
}

impl Limits {
    /// The limits in force for a scene with `[limits]` `own`: hard limits as they are, default
    /// ones raised to what the scene declares. (max memory in bytes, max sub-steps)
    #[must_use]
    pub fn with_scene(&self, own: Option<&LimitsSpec>) -> (u64, u64) {
        let memory = own
            .and_then(|l| l.max_memory_mb.as_ref())
            .filter(|_| !self.hard_memory)
            .map_or(self.max_memory, |m| m.get_ref().saturating_mul(1 << 20).max(self.max_memory));
        let steps = own
            .and_then(|l| l.max_steps.as_ref())
            .filter(|_| !self.hard_steps)
            .map_or(self.max_steps, |m| (*m.get_ref()).max(self.max_steps));
        (memory, steps)
    }
}

/// `[limits]`: a scene that needs more than the defaults says so.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Memory for the particle store, MiB.
    pub max_memory_mb: Option<Spanned<u64>>,
    /// Sub-steps in one run.
    pub max_steps: Option<Spanned<u64>>,
}

/// What a scene asks for, as load time computes it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Budget {
    /// Bytes of the particle store and the step's buffers at full capacity (an estimate within
    /// a factor of two; `None` when it overflows 64 bits).
    pub memory: Option<u64>,
    /// Sub-steps the run takes (`None` when it overflows).
    pub substeps: Option<u64>,
    /// Most particles alive at once.
    pub capacity: u64,
    /// The memory limit in force (bytes): the defaults, raised by the scene's `[limits]`, or
    /// the command line's.
    pub max_memory: u64,
    /// The sub-step limit in force.
    pub max_steps: u64,
}

impl Budget {
    /// The figures in words, for `motes validate`.
    #[must_use]
    pub fn describe(&self) -> String {
        let mem = self.memory.map_or("more than 16 EiB".to_string(), human_bytes);
        let steps = self.substeps.map_or("more than 1.8e19".to_string(), |s| s.to_string());
        format!("needs about {mem} for {} particles; {steps} sub-steps", self.capacity)
    }
}

/// Bytes in words: `512 KiB`, `3.2 GiB`.
#[must_use]
pub fn human_bytes(b: u64) -> String {
    let units = ["bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut v = b as f64;
    let mut u = 0;
    while v >= 1024.0 && u + 1 < units.len() {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 { format!("{b} bytes") } else { format!("{v:.1} {}", units[u]) }
}

/// True if the scene's memory and work fit the limits in force (`budget.max_*`: the scene's
/// `[limits]` over the defaults, or the command line's hard ones); an error at the offending
/// key otherwise.
pub(crate) fn within_budget(sim: &SimulationSpec, budget: &Budget, ck: &mut Checker) -> bool {
    let (max_memory, max_steps) = (budget.max_memory, budget.max_steps);
    let mut ok = true;
    if budget.memory.is_none_or(|m| m > max_memory) {
        let asked = budget.memory.map_or("more than 16 EiB".into(), |m| format!("about {}", human_bytes(m)));
        let at = sim
            .trail
            .as_ref()
            .filter(|t| *t.get_ref() > 64)
            .map(span_of)
            .or_else(|| sim.capacity.as_ref().map(span_of));
        ck.error(
            format!(
                "the particle store needs {asked} ({} particles{}), above the limit of {}",
                budget.capacity,
                sim.trail.as_ref().map_or(String::new(), |t| format!(" with a trail of {}", t.get_ref())),
                human_bytes(max_memory)
            ),
            at.flatten(),
            Some("lower capacity (or trail); or allow it: `[limits] max_memory_mb = N` in the scene, or `--max-memory N` (MiB)"),
        );
        ok = false;
    }
    if budget.substeps.is_none_or(|n| n > max_steps) {
        let asked = budget.substeps.map_or("more than 1.8e19".into(), |n| format!("{n:.3e}", n = n as f64));
        let at = sim.substeps.as_ref().filter(|s| *s.get_ref() > 1).map(span_of).or_else(|| {
            sim.dt
                .as_ref()
                .map(span_of)
                .or_else(|| sim.steps.as_ref().map(span_of))
                .or_else(|| sim.duration.as_ref().map(span_of))
        });
        ck.error(
            format!("the run asks for {asked} sub-steps, above the limit of {max_steps:.3e}", max_steps = max_steps as f64),
            at.flatten(),
            Some("raise dt, lower substeps or shorten the run; or allow it: `[limits] max_steps = N` in the scene, or `--max-steps N`"),
        );
        ok = false;
    }
    ok
}
