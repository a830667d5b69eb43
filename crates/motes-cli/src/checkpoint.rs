//! Checkpoint files: the core's snapshot with what the command line must check on resume.
//!
//! Layout: `MOTESCKP`, a u32 version, the FNV-1a hash of the scene's text, the seed, the frame
//! rate's bits, the number of frames done, the core snapshot (which carries its own checksum),
//! and the FNV-1a hash of everything before it, so that no byte, header included, can change
//! unnoticed. Written atomically; read only from a regular file.

use crate::error::CliError;
use motes::snapshot::fnv1a;
use motes_scene::Scene;
use std::path::Path;

const MAGIC: &[u8; 8] = b"MOTESCKP";
const VERSION: u32 = 2;

/// Writes a checkpoint after `frames_done` frames.
pub fn write(path: &Path, scene: &Scene, frames_done: u64) -> Result<(), CliError> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&fnv1a(scene.text.as_bytes()).to_le_bytes());
    out.extend_from_slice(&scene.system.settings.seed.to_le_bytes());
    out.extend_from_slice(&(scene.fps.to_bits() as u64).to_le_bytes());
    out.extend_from_slice(&frames_done.to_le_bytes());
    out.extend_from_slice(&scene.system.snapshot());
    let sum = fnv1a(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    motes_io::write_atomic(path, &out)
        .map_err(|e| CliError::Run(format!("cannot write the checkpoint {}: {e}", path.display())))
}

/// Restores `scene` from a checkpoint; returns the frames already done, fewer than the run's.
pub fn resume(path: &Path, scene: &mut Scene) -> Result<u64, CliError> {
    let bad = |m: String| CliError::Usage(format!("cannot resume from {}: {m}", path.display()));
    // A device or a pipe (`--resume /dev/zero`) is refused before reading a byte.
    let meta = std::fs::metadata(path).map_err(|e| bad(e.to_string()))?;
    if !meta.is_file() {
        return Err(bad("not a regular file".into()));
    }
    // Its state must fit the scene's memory limit; a larger file is not its checkpoint.
    if meta.len() > scene.budget.max_memory.saturating_mul(2).saturating_add(1 << 20) {
        return Err(bad(format!("it is {} bytes, beyond what this scene's state can be", meta.len())));
    }
    let bytes = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    if bytes.len() < 52 || &bytes[..8] != MAGIC {
        return Err(bad("not a motes checkpoint".into()));
    }
    let (bytes, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a(bytes) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(bad(format!("checkpoint version {version}, this build reads version {VERSION}")));
        }
        return Err(bad("it is corrupt: its checksum does not match, so it cannot be trusted".into()));
    }
    let word = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().expect("8 bytes"));
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        return Err(bad(format!("checkpoint version {version}, this build reads version {VERSION}")));
    }
    if word(12) != fnv1a(scene.text.as_bytes()) {
        return Err(bad("it was written for another scene (or the scene file changed since)".into()));
    }
    if word(20) != scene.system.settings.seed {
        return Err(bad(format!(
            "it was written with seed {}, this run has seed {}",
            word(20),
            scene.system.settings.seed
        )));
    }
    if word(28) != scene.fps.to_bits() as u64 {
        return Err(bad(format!(
            "it was written at {} fps, this run has {}",
            f32::from_bits(word(28) as u32),
            scene.fps
        )));
    }
    scene.system.restore(&bytes[44..]).map_err(|e| bad(e.to_string()))?;
    // A checkpoint at or past the end of what this command runs leaves nothing to do: an
    // error, not "0 frames" and success.
    let (done, frames) =
        (word(36), crate::frames::frame_count(scene.steps, scene.step_length(), scene.fps as f64) as u64);
    if done >= frames {
        return Err(bad(format!(
            "it is at frame {done}, and this run has {frames} frames: nothing is left to run; give a longer --duration (or --steps) to go on"
        )));
    }
    Ok(done)
}
