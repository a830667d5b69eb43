//! Atomic file writes: a temporary name in the same folder, flushed, then renamed.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written now, so that a process ended by a second Ctrl-C (or a
/// signal handler) can remove them before it exits: [`remove_pending`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Notes `tmp` as a temporary file being written (removed by [`remove_pending`] if the process
/// is ended before [`forget_pending`]).
pub fn note_pending(tmp: &Path) {
    if let Ok(mut p) = PENDING.lock() {
        p.push(tmp.to_path_buf());
    }
}

/// `tmp` is renamed or removed: no longer pending.
pub fn forget_pending(tmp: &Path) {
    if let Ok(mut p) = PENDING.lock() {
        p.retain(|x| x != tmp);
    }
}

/// Removes every temporary file still being written (for a process about to exit at once).
pub fn remove_pending() {
    // A writer holding the lock while the process ends is not waited for.
    if let Ok(mut p) = PENDING.try_lock() {
        for tmp in p.drain(..) {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// The temporary name beside `path` that an atomic write goes to first: `.NAME.tmp-PID` in the
/// same folder (so the final rename stays on one file system).
pub fn temp_path(path: &Path) -> std::io::Result<std::path::PathBuf> {
    let name = path.file_name().ok_or_else(|| std::io::Error::other("the output path has no file name"))?;
    Ok(path.with_file_name(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id())))
}

/// Writes `bytes` to `path` so that `path` either keeps its old contents or has all the new
/// ones, never a part: the data goes to `path.tmp-PID` first and is renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_path(path)?;
    note_pending(&tmp);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    forget_pending(&tmp);
    result
}
