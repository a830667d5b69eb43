//! The resources a scene may ask for, checked before anything is allocated or stepped.
//!
//! A scene's memory (its particle columns × capacity, trails, double precision) and its work
//! (sub-steps) are computed at load time in checked arithmetic and refused beyond these limits,
//! with a message that says what was asked, what it costs and how to allow it: `[limits]` in
//! the scene, or `--max-memory` / `--max-steps` on the command line. `motes validate` prints
//! the same figures ([`Budget`]).

use serde::Deserialize;
use toml::Spanned;

/// Limits on what one scene may ask for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Memory for the particle store, bytes. Default 8 GiB.
    pub max_memory: u64,
    /// Sub-steps in one run (steps × substeps). Default 10⁹.
    pub max_steps: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { max_memory: 8 << 30, max_steps: 1_000_000_000 }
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
